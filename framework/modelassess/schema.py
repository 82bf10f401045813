"""The structure of a catalog file, validated by pydantic before any computation.

Only the shape is checked here; what depends on the registered plugins
(model classes, partial models, parameter names, units and bounds) is checked
in :mod:`modelassess.catalog`.  See ``docs/catalogs.md`` for the reference.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from modelassess.errors import UserError

ParameterTables = dict[str, dict[str, dict[str, Any]]]
"""``{model_class: {partial_model: {parameter: value}}}``."""


class Sampling(BaseModel):
    """How many parameter samples and process sub-samples to evaluate."""

    model_config = ConfigDict(extra="forbid", strict=True)

    samples: int = Field(1, ge=1, description="parameter samples (thesis N)")
    subsamples: int = Field(1, ge=1, description="process realisations per parameter sample (thesis n, §2.4.1.1)")
    block_size: int = Field(512, ge=1, description="rows evaluated per batched call")


class ModelEntry(BaseModel):
    """One global model: a partial-model name per model class."""

    model_config = ConfigDict(extra="allow", strict=True)

    name: str = Field(min_length=1, description="label of the global model (coordinate `model`)")
    parameters: ParameterTables = Field(default_factory=dict, description="overrides for this model only")

    def choices(self) -> dict[str, Any]:
        """``{model_class: partial_model_name}`` as written in the catalog."""
        return dict(self.model_extra or {})


class CatalogSchema(BaseModel):
    """A whole catalog file."""

    model_config = ConfigDict(extra="forbid", strict=True)

    title: str = ""
    seed: int = Field(0, ge=0, description="seed of every random stream of the run")
    output: str | None = Field(None, description="netCDF file written by `modelassess run`")
    plugins: list[str] = Field(default_factory=list, description="extra plugin modules to import")
    responses: list[str] | None = Field(None, description="responses to keep (default: all)")
    sweep: dict[str, list[float]] = Field(default_factory=dict, description="'class.parameter' -> values")
    sampling: Sampling = Field(default_factory=Sampling)
    parameters: ParameterTables = Field(default_factory=dict)
    models: list[ModelEntry] = Field(min_length=1)

    @field_validator("sweep", mode="before")
    @classmethod
    def _floats(cls, value: Any) -> Any:
        # strict mode refuses ints for floats; a speed written as 10 is fine
        if isinstance(value, dict):
            return {k: [float(v) if isinstance(v, int) and not isinstance(v, bool) else v for v in vals]
                    if isinstance(vals, list) else vals for k, vals in value.items()}
        return value


def _location(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        out += f"[{part}]" if isinstance(part, int) else (f".{part}" if out else str(part))
    return out


_EXPECTED = {
    "missing": "this key (it is required)",
    "extra_forbidden": "no such key here",
    "int_type": "an integer",
    "float_type": "a number",
    "string_type": "a string",
    "list_type": "a list",
    "dict_type": "a table",
    "model_type": "a table",
    "too_short": "at least one entry",
}


def parse_schema(data: dict[str, Any], file: str | None) -> CatalogSchema:
    """Validate ``data`` (parsed TOML) against :class:`CatalogSchema`.

    Raises
    ------
    UserError
        For the first problem found, naming the table and key.
    """
    try:
        return CatalogSchema.model_validate(data)
    except ValidationError as exc:
        err = exc.errors()[0]
        loc = _location(err["loc"])
        kind = err["type"]
        if kind == "missing":
            parent = loc.rsplit(".", 1)[0] if "." in loc else None
            raise UserError(f"missing required key {loc!r}", file=file, location=parent) from None
        found = None if kind == "missing" else err.get("input")
        hint = None
        if kind == "extra_forbidden":
            from modelassess.errors import did_you_mean

            known = _known_keys(err["loc"])
            hint = did_you_mean(str(err["loc"][-1]), known) or ("allowed keys: " + ", ".join(known))
            raise UserError(f"unknown key {str(err['loc'][-1])!r}", file=file, location=loc, hint=hint) from None
        raise UserError(err["msg"], file=file, location=loc, expected=_EXPECTED.get(kind), found=found) from None


def _known_keys(loc: tuple[Any, ...]) -> list[str]:
    model: type[BaseModel] = CatalogSchema
    for part in loc[:-1]:
        field = model.model_fields.get(str(part))
        annotation = getattr(field, "annotation", None)
        if isinstance(annotation, type) and issubclass(annotation, BaseModel):
            model = annotation
    return sorted(model.model_fields)
