"""Catalog parts about uncertainty: uncertain inputs, their distributions, and the meta-models of [sensitivity].

Split from :mod:`modelassess.catalog`, whose resolver mixes this class in.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from modelassess.errors import Described, UserError, render_value, unknown
from modelassess.model import ParameterSpec, PartialModel
from modelassess.schema import location_text
from modelassess.uncertainty import Distribution, from_table

if TYPE_CHECKING:
    from modelassess.catalog import GlobalModel, SweepAxis


@dataclass(frozen=True)
class UncertainInput:
    """A parameter given by a distribution: one column of the sample matrix."""

    model_class: str
    partial_model: str
    parameter: str
    distribution: Distribution
    spec: ParameterSpec

    @property
    def key(self) -> str:
        """``"class/partial_model/parameter"``: the coordinate of the result's ``parameter`` dimension."""
        return f"{self.model_class}/{self.partial_model}/{self.parameter}"

    def used_by(self, model: GlobalModel) -> bool:
        """Whether ``model`` uses the partial model of this input."""
        pm = model.components.get(self.model_class)
        return pm is not None and pm.name == self.partial_model


_NOUNS = {"float": "a number", "int": "an integer", "floats": "a list of numbers", "str": "a string",
          "bool": "true or false"}


def expected_value(spec: ParameterSpec, *, finite: bool = False) -> str:
    """What a catalog value of ``spec`` must be, in words, with its unit."""
    if spec.choices is not None:
        text = "one of " + ", ".join(render_value(c) for c in spec.choices)
    else:
        limits = ((">", spec.gt), (">=", spec.ge), ("<", spec.lt), ("<=", spec.le))
        bounds = " and ".join(f"{op} {value:g}" for op, value in limits if value is not None)
        noun = "a finite number" if finite and spec.kind in ("float", "int") else _NOUNS.get(spec.kind, spec.kind)
        if spec.kind == "floats":
            text = "a non-empty list of numbers" + (f", each {bounds}" if bounds else "")
        else:
            text = noun + (f" {bounds}" if bounds else "")
    return f"{text} [{spec.unit}]" if spec.unit not in ("", "1") else text


class InputResolver:
    """Resolution of distributions and meta-models; mixed into the catalog resolver."""

    schema: Any
    registry: Any
    file: str | None

    if TYPE_CHECKING:  # provided by the catalog resolver

        def error(self, message: str, location: str, **kw: Any) -> UserError: ...

        def partial_model(self, model_class: str, name: str, location: str) -> type[PartialModel]: ...

        def instance(self, cls: type[PartialModel], overrides: Mapping[str, Any], where: str,
                     model_name: str = "") -> PartialModel: ...

    def distribution(self, spec: ParameterSpec, raw: Mapping[str, Any], loc: str) -> Distribution:
        """An uncertain parameter's distribution, checked against the parameter's bounds."""
        if not spec.batchable:
            raise self.error(f"parameter {spec.name!r} cannot be uncertain", loc,
                             expected=expected_value(spec), found=raw, hint="only numeric scalars take distributions")
        if loc.startswith("models["):
            raise self.error("a distribution must be declared in the top-level [parameters] tables", loc,
                             expected="a fixed value in a per-model override", found=raw,
                             hint="every model then shares one sample of that input")
        try:
            dist = from_table(raw, location=loc)
        except UserError as exc:
            raise exc.at(self.file) if self.file is not None else exc from None
        low, high = (float(dist.ppf(q)) for q in (1e-9, 1 - 1e-9))
        for value in (low, high):
            if spec.violation(value) is not None:
                raise self.error(f"the distribution of {spec.name!r} reaches inadmissible values", loc,
                                 expected=f"values that are {expected_value(spec)} (checked at the 1e-9 and "
                                          "1 - 1e-9 quantiles)", found=Described(f"{value:.6g}"),
                                 hint="truncate it (truncnormal with lower/upper) or use a log-normal")
        return dist

    def uncertain_inputs(self, sweeps: tuple[SweepAxis, ...]) -> tuple[UncertainInput, ...]:
        """Every parameter given by a distribution in the top-level [parameters] tables."""
        inputs = []
        swept = {(a.model_class, a.parameter) for a in sweeps}
        for model_class, by_name in self.schema.parameters.items():
            for name, table in by_name.items():
                cls = self.registry.partial_model(model_class, name)
                specs = {sp.name: sp for sp in cls.parameter_specs()}
                for key, raw in table.items():
                    if not isinstance(raw, dict):
                        continue
                    loc = f"parameters.{model_class}.{name}.{key}"
                    if (model_class, key) in swept:
                        raise self.error(f"parameter {key!r} is both swept and uncertain", loc,
                                         expected="either a sweep value list or a distribution", found=raw)
                    dist = self.distribution(specs[key], raw, loc)
                    inputs.append(UncertainInput(model_class, name, key, dist, specs[key]))
        if inputs and self.schema.sampling.samples < 2:
            raise self.error("uncertain parameters need parameter samples", "sampling.samples",
                             expected="an integer >= 2", found=self.schema.sampling.samples)
        return tuple(inputs)

    def metamodels(self, inputs: tuple[UncertainInput, ...]) -> dict[str, PartialModel]:
        """The candidate meta-models of ``[sensitivity]`` (one, or every registered one for 'auto')."""
        spec = self.schema.sensitivity
        if spec is None:
            return {}
        if len(inputs) < 2:
            raise self.error("sensitivity indices need at least two uncertain parameters", "sensitivity",
                             expected="two or more parameters given by distributions", found=len(inputs))
        if self.schema.sampling.samples < 20:
            raise self.error("a meta-model needs support points for its cross-validation", "sampling.samples",
                             expected="an integer >= 20 (subsets of 10 samples, thesis §2.4.2.4)",
                             found=self.schema.sampling.samples)
        keys = [i.key for i in inputs]
        for group, members in spec.groups.items():
            for j, member in enumerate(members):
                if member not in keys:
                    raise unknown("uncertain parameter", member, keys, file=self.file,
                                  location=f"sensitivity.groups.{location_text((group,))}[{j}]")
        grouped = [m for members in spec.groups.values() for m in members]
        if spec.groups and (sorted(grouped) != sorted(keys)):
            missing = sorted(set(keys) - set(grouped)) or sorted(m for m in grouped if grouped.count(m) > 1)
            raise self.error("the groups must cover every uncertain parameter exactly once", "sensitivity.groups",
                             expected="each of " + ", ".join(keys) + " in one group", found=Described(
                                 "left out or repeated: " + ", ".join(missing)))
        if "metamodel" not in self.registry.model_classes:
            raise self.error("no meta-model plugin is installed", "sensitivity.metamodel",
                             expected="a plugin registering the model class 'metamodel'", found=spec.metamodel)
        if spec.metamodel == "auto":
            classes = self.registry.of_class("metamodel")
        else:
            classes = [self.partial_model("metamodel", spec.metamodel, "sensitivity.metamodel")]
        return {cls.name: self.instance(cls, {}, "sensitivity") for cls in classes}

