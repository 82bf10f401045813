"""Loading a catalog: TOML → schema → registered partial models with parameters.

Everything a run needs is resolved and checked here, before any computation:
unknown names get a close-match hint, parameter values are type- and
bound-checked, and partial models check one another (``check_components``).
"""

from __future__ import annotations

import dataclasses
import os
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from modelassess.errors import UserError, did_you_mean, unknown
from modelassess.model import Output, ParameterSpec, PartialModel
from modelassess.registry import Registry, load_registry
from modelassess.schema import CatalogSchema, parse_schema


@dataclass(frozen=True)
class GlobalModel:
    """One choice of partial model per active model class (a path of the graph)."""

    name: str
    components: Mapping[str, PartialModel]
    root: str

    @property
    def has_process(self) -> bool:
        """Whether any partial model of this global model is a random process."""
        return any(pm.is_process for pm in self.components.values())


@dataclass(frozen=True)
class SweepAxis:
    """A parameter swept over a list of values: one result dimension."""

    model_class: str
    parameter: str
    values: np.ndarray
    spec: ParameterSpec

    @property
    def dim(self) -> str:
        """Dimension name in the result (the parameter name)."""
        return self.parameter


@dataclass(frozen=True)
class Catalog:
    """A validated catalog, ready to run."""

    path: str | None
    text: str
    schema: CatalogSchema
    registry: Registry
    models: tuple[GlobalModel, ...]
    sweeps: tuple[SweepAxis, ...]
    responses: tuple[str, ...]
    outputs: Mapping[str, Output]


def load_catalog(path: str | os.PathLike[str], *, plugins: tuple[str, ...] = ()) -> Catalog:
    """Read, validate and resolve a catalog file.

    Parameters
    ----------
    path
        The TOML file.
    plugins
        Extra plugin modules to import (besides the catalog's ``plugins``).

    Raises
    ------
    UserError
        For the first problem found, naming file, table and key.
    """
    file = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise UserError(f"cannot read catalog: {exc.strerror}", file=file) from None
    return parse_catalog(text, file=file, plugins=plugins)


def parse_catalog(text: str, *, file: str | None = None, plugins: tuple[str, ...] = ()) -> Catalog:
    """Validate and resolve catalog ``text`` (see :func:`load_catalog`)."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise UserError(f"invalid TOML: {exc}", file=file, hint="see https://toml.io for the syntax") from None
    schema = parse_schema(data, file)
    registry = load_registry((*plugins, *schema.plugins))
    resolver = _Resolver(schema, registry, file)
    models = tuple(resolver.global_model(i, entry) for i, entry in enumerate(schema.models))
    names = [m.name for m in models]
    for i, name in enumerate(names):
        if names.index(name) != i:
            raise UserError(f"model name {name!r} is used twice", file=file, location=f"models[{i}].name")
    sweeps = resolver.sweeps(models)
    outputs, responses = resolver.responses(models)
    for i, model in enumerate(models):
        swept = _with_sweeps(model, sweeps)
        try:
            swept[model.root].check_components(swept)
        except ValueError as exc:
            raise UserError(str(exc), file=file, location=f"models[{i}] ({model.name})") from None
    return Catalog(file, text, schema, registry, models, sweeps, responses, outputs)


def _with_sweeps(model: GlobalModel, sweeps: tuple[SweepAxis, ...]) -> dict[str, PartialModel]:
    components = dict(model.components)
    for axis in sweeps:
        pm = components[axis.model_class]
        components[axis.model_class] = dataclasses.replace(pm, **{axis.parameter: axis.values})  # type: ignore[type-var]
    return components


class _Resolver:
    def __init__(self, schema: CatalogSchema, registry: Registry, file: str | None) -> None:
        self.schema = schema
        self.registry = registry
        self.file = file

    def error(self, message: str, location: str, **kw: Any) -> UserError:
        return UserError(message, file=self.file, location=location, **kw)

    def global_model(self, index: int, entry: Any) -> GlobalModel:
        where = f"models[{index}]"
        chosen: dict[str, type[PartialModel]] = {}
        for model_class, name in entry.choices().items():
            if not isinstance(name, str):
                raise self.error("a partial model name must be a string", f"{where}.{model_class}",
                                 expected="a string such as 'bvi_smooth'", found=name)
            loc = f"{where}.{model_class}"
            chosen[model_class] = self.registry.partial_model(model_class, name, file=self.file, location=loc)
        required = {c for cls in chosen.values() for c in cls.requires}
        for cls in chosen.values():
            for need in cls.requires:
                if need not in chosen:
                    options = [pm.name for pm in self.registry.of_class(need)]
                    raise self.error(f"partial model {cls.key()!r} requires a partial model of class {need!r}",
                                     where, expected=f"a key {need} = one of {', '.join(options)}")
        roots = [c for c in chosen if c not in required]
        if len(roots) != 1:
            raise self.error(f"the chosen partial models must form one tree, but {sorted(roots)} consume nothing "
                             "and are consumed by nothing", where,
                             hint="remove the classes the response-producing model does not use")
        root = roots[0]
        if not chosen[root].outputs:
            raise self.error(f"partial model {chosen[root].key()!r} produces no responses", where)
        components = {c: self.instance(cls, entry.parameters, where) for c, cls in chosen.items()}
        return GlobalModel(entry.name, components, root)

    def instance(self, cls: type[PartialModel], overrides: Mapping[str, Any], where: str) -> PartialModel:
        values: dict[str, Any] = {}
        specs = {s.name: s for s in cls.parameter_specs()}
        for tables, loc in ((self.schema.parameters, "parameters"), (overrides, f"{where}.parameters")):
            self._check_tables(tables, loc)
            table = tables.get(cls.model_class, {}).get(cls.name, {})
            loc = f"{loc}.{cls.model_class}.{cls.name}"
            if "preset" in table:
                values.update(self._preset(cls, table["preset"], f"{loc}.preset"))
            for key, raw in table.items():
                if key == "preset":
                    continue
                if key not in specs:
                    raise unknown(f"parameter of {cls.key()!r}", key, specs, file=self.file, location=loc)
                values[key] = self.coerce(specs[key], raw, f"{loc}.{key}")
        pm = cls(**values)
        try:
            pm.check()
        except ValueError as exc:
            raise self.error(str(exc), where) from None
        return pm

    def _check_tables(self, tables: Mapping[str, Any], loc: str) -> None:
        for model_class, by_name in tables.items():
            for name in by_name:
                self.registry.partial_model(model_class, name, file=self.file, location=f"{loc}.{model_class}")

    def _preset(self, cls: type[PartialModel], name: Any, loc: str) -> Mapping[str, Any]:
        if name not in cls.presets:
            raise unknown(f"preset of {cls.key()!r}", str(name), cls.presets, file=self.file, location=loc)
        return cls.presets[name]

    def coerce(self, spec: ParameterSpec, raw: Any, loc: str) -> Any:
        expected = f"{spec.bounds_text()} [{spec.unit}]" if spec.unit not in ("", "1") else spec.bounds_text()
        if isinstance(raw, dict):
            raise self.error("uncertain parameters (distributions) are not supported yet", loc,
                             expected=f"a fixed value: {expected}", found=raw)
        value: Any
        if spec.kind == "float" and isinstance(raw, int | float) and not isinstance(raw, bool):
            value = float(raw)
        elif spec.kind == "int" and isinstance(raw, int) and not isinstance(raw, bool):
            value = raw
        elif spec.kind == "floats" and isinstance(raw, list) and all(
            isinstance(v, int | float) and not isinstance(v, bool) for v in raw
        ):
            value = tuple(float(v) for v in raw)
        elif spec.kind == "str" and isinstance(raw, str):
            value = raw
        elif spec.kind == "bool" and isinstance(raw, bool):
            value = raw
        else:
            raise self.error(f"wrong type for parameter {spec.name!r}", loc, expected=expected, found=raw)
        why = spec.violation(value)
        if why is not None:
            hint = did_you_mean(value, spec.choices) if spec.choices and isinstance(value, str) else None
            raise self.error(f"inadmissible value of {spec.name!r} ({spec.doc})", loc,
                             expected=f"{why} [{spec.unit}]" if spec.unit not in ("", "1") else why,
                             found=raw, hint=hint)
        return value

    def sweeps(self, models: tuple[GlobalModel, ...]) -> tuple[SweepAxis, ...]:
        axes = []
        for key, values in self.schema.sweep.items():
            loc = f"sweep.{key}"
            model_class, _, name = key.partition(".")
            if not name:
                raise self.error("a sweep key names 'model_class.parameter'", loc,
                                 expected="for example 'loading.speed'", found=key)
            for model in models:
                pm = model.components.get(model_class)
                if pm is None:
                    raise self.error(f"model {model.name!r} has no partial model of class {model_class!r}", loc)
                specs = {s.name: s for s in pm.parameter_specs()}
                if name not in specs:
                    raise unknown(f"parameter of {pm.key()!r}", name, specs, file=self.file, location=loc)
                spec = specs[name]
                if not spec.batchable:
                    raise self.error(f"parameter {name!r} cannot be swept", loc, expected="a numeric scalar parameter")
            if not values:
                raise self.error("a sweep needs at least one value", loc, found=values)
            for i, v in enumerate(values):
                self.coerce(spec, v, f"{loc}[{i}]")
            axes.append(SweepAxis(model_class, name, np.asarray(values, dtype=float), spec))
        dims = [a.dim for a in axes]
        if len(set(dims)) != len(dims):
            raise self.error("two sweeps would give the same dimension name", "sweep", found=dims)
        return tuple(axes)

    def responses(self, models: tuple[GlobalModel, ...]) -> tuple[dict[str, Output], tuple[str, ...]]:
        common: dict[str, Output] | None = None
        for model in models:
            outs = dict(type(model.components[model.root]).outputs)
            common = outs if common is None else {k: v for k, v in common.items() if k in outs}
        assert common is not None
        wanted = self.schema.responses
        if wanted is None:
            return common, tuple(common)
        for i, name in enumerate(wanted):
            if name not in common:
                raise unknown("response", name, common, file=self.file, location=f"responses[{i}]")
        return common, tuple(wanted)
