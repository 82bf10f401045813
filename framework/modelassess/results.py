"""Labelled results: building the xarray Dataset and writing it safely.

Conventions: responses over ``model`` (with one ``model_<class>``
coordinate per model class), the sweep dimensions, then ``sample`` and
``subsample`` when their sizes exceed one; ``units`` and ``long_name`` on every
variable and coordinate; provenance in attrs as plain strings and numbers.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import xarray as xr

from modelassess.errors import UserError

if TYPE_CHECKING:
    from modelassess.catalog import Catalog


def package_version() -> str:
    """Installed version of modelassess."""
    from modelassess import __version__

    return __version__


def build_dataset(catalog: Catalog, results: list[dict[str, np.ndarray]]) -> xr.Dataset:
    """Stack per-model response arrays into one labelled Dataset."""
    sampling = catalog.schema.sampling
    last = "statistic" if sampling.statistics else "subsample"
    dims = ["model", *(a.dim for a in catalog.sweeps), "sample", last]
    data_vars = {}
    for name in catalog.responses:
        values = np.stack([r[name] for r in results])
        out = catalog.outputs[name]
        data_vars[name] = (dims, values, {"units": out.unit, "long_name": out.long_name})
    if catalog.histories:
        length = max(r[name].shape[-1] for r in results for name in catalog.histories)
        for name, out in catalog.histories.items():
            values = np.stack([np.pad(r[name], [(0, 0)] * (r[name].ndim - 1) + [(0, length - r[name].shape[-1])],
                                      constant_values=np.nan) for r in results])
            data_vars[name] = ((*dims, "time"), values, {"units": out.unit, "long_name": out.long_name})
    coords: dict[str, tuple] = {
        "model": ("model", [m.name for m in catalog.models], {"units": "", "long_name": "global model"}),
        "sample": ("sample", np.arange(sampling.samples), {"units": "1", "long_name": "parameter sample"}),
        "subsample": ("subsample", np.arange(sampling.subsamples), {"units": "1", "long_name": "process realisation"}),
    }
    for axis in catalog.sweeps:
        coords[axis.dim] = (axis.dim, axis.values, {"units": axis.spec.unit, "long_name": axis.spec.doc})
    if catalog.histories:
        step = catalog.schema.history_time_step
        coords["time"] = ("time", step * np.arange(length),
                          {"units": "s", "long_name": "time since the start of the simulation (NaN after its end)"})
    classes = sorted({c for m in catalog.models for c in m.components})
    for model_class in classes:
        names = [m.components[model_class].name if model_class in m.components else "" for m in catalog.models]
        coords[f"model_{model_class}"] = ("model", names, {"units": "", "long_name": f"partial model of {model_class}"})
    if sampling.statistics:
        del coords["subsample"]
        coords["statistic"] = ("statistic", list(sampling.statistics),
                               {"units": "", "long_name": f"statistic over {sampling.subsamples} process realisations"})
    if catalog.inputs:
        from modelassess.engine import sample_matrix

        data_vars["inputs"] = (("sample", "parameter"), sample_matrix(catalog),
                               {"units": "", "long_name": "sampled value of each uncertain parameter "
                                "(unit: coordinate parameter_units)"})
        coords["parameter"] = ("parameter", [i.key for i in catalog.inputs],
                               {"units": "", "long_name": "uncertain parameter (class/partial model/parameter)"})
        coords["parameter_units"] = ("parameter", [i.spec.unit for i in catalog.inputs],
                                     {"units": "", "long_name": "unit of the parameter"})
        coords["parameter_distribution"] = ("parameter", [repr(i.distribution) for i in catalog.inputs],
                                            {"units": "", "long_name": "distribution of the parameter"})
    ds = xr.Dataset(data_vars, coords=coords, attrs=provenance(catalog))
    for dim in ("sample", "subsample"):
        if dim in ds.dims and ds.sizes[dim] == 1:
            ds = ds.isel({dim: 0}, drop=True)
    return ds


def provenance(catalog: Catalog) -> dict[str, str | int]:
    """Everything needed to rerun a result, as plain attrs."""
    plugins = catalog.registry.plugin_versions()
    return {
        "title": catalog.schema.title,
        "catalog": catalog.text,
        "catalog_file": catalog.path or "",
        "seed": catalog.schema.seed,
        "modelassess_version": package_version(),
        "plugins": json.dumps(plugins, sort_keys=True),
        "Conventions": "CF-1.10",
    }


def check_writable(path: str | os.PathLike[str]) -> Path:
    """Raise :class:`UserError` unless a file can be created at ``path`` (nothing is created)."""
    target = Path(path)
    if target.is_dir():
        raise UserError("the output path is a directory", file=str(target), expected="a file name ending in .nc")
    ancestor = target.absolute().parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise UserError("the output path lies below a file", file=str(target), found=str(ancestor))
    if not os.access(ancestor, os.W_OK):
        raise UserError("the output directory is not writable", file=str(ancestor))
    return target


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike[str]) -> Path:
    """Write ``ds`` to ``path`` atomically: a temporary file, then a rename.

    Nothing appears at ``path`` unless the whole file was written.
    """
    target = check_writable(path)
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UserError(f"cannot create the output directory: {exc.strerror}", file=str(target.parent)) from None
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=".part", dir=target.parent)
    os.close(fd)
    try:
        ds.to_netcdf(tmp, engine="netcdf4")
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp creates 0600; a result file is an ordinary file
        os.replace(tmp, target)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise
    return target
