"""Running a catalog: rows over (sweep points × samples × sub-samples), in blocks.

Each global model is evaluated by its root partial model on batches of rows;
swept parameters become array-valued fields over the rows of a batch.  The
random stream of a row depends only on (seed, sample, subsample), never on the
block, so results are identical for any block size.

References
----------
Thesis §2.2 (Monte Carlo simulation), §2.4.1.1 (sub-sampling setting).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping

import numpy as np
import xarray as xr

from modelassess.batch import Batch, RowStreams
from modelassess.catalog import Catalog, GlobalModel, load_catalog
from modelassess.model import PartialModel
from modelassess.results import build_dataset
from modelassess.schema import statistic_quantile
from modelassess.uncertainty import sample
from modelassess.uncertainty.fitting import log_likelihood


@dataclasses.dataclass(frozen=True)
class RowLayout:
    """How the rows of one global model map onto result dimensions."""

    shape: tuple[int, ...]  # sweep lengths..., samples, subsamples
    sweep_values: tuple[np.ndarray, ...]  # per sweep axis, one value per row
    sample: np.ndarray
    subsample: np.ndarray

    @property
    def size(self) -> int:
        return int(np.prod(self.shape))


def row_layout(catalog: Catalog, subsamples: int) -> RowLayout:
    """Flatten (sweep points, samples, sub-samples) into rows, C order."""
    lengths = [len(a.values) for a in catalog.sweeps]
    shape = (*lengths, catalog.schema.sampling.samples, subsamples)
    index = np.indices(shape).reshape(len(shape), -1)
    sweep_values = tuple(axis.values[index[k]] for k, axis in enumerate(catalog.sweeps))
    return RowLayout(shape, sweep_values, index[-2], index[-1])


def _rows(pm: PartialModel, arrays: Mapping[str, np.ndarray], rows: slice) -> PartialModel:
    if not arrays:
        return pm
    return dataclasses.replace(pm, **{k: v[rows] for k, v in arrays.items()})  # type: ignore[type-var]


def evaluate_model(catalog: Catalog, model: GlobalModel) -> dict[str, np.ndarray]:
    """Evaluate one global model over all rows.

    Returns
    -------
    dict of str to ndarray
        Response arrays of shape (sweep lengths..., samples, subsamples).
    """
    sampling = catalog.schema.sampling
    n_sub = sampling.subsamples if model.has_process else 1
    layout = row_layout(catalog, n_sub)
    varying: dict[str, dict[str, np.ndarray]] = {c: {} for c in model.components}
    for axis, values in zip(catalog.sweeps, layout.sweep_values, strict=True):
        varying[axis.model_class][axis.parameter] = values
    samples = sample_matrix(catalog)
    for j, uncertain in enumerate(catalog.inputs):
        if uncertain.used_by(model):
            values = samples[layout.sample, j]
            varying[uncertain.model_class][uncertain.parameter] = values if uncertain.spec.kind == "float" else (
                np.rint(values).astype(int))
    out = {name: np.empty(layout.size) for name in catalog.responses}
    histories: dict[str, list[np.ndarray]] = {name: [] for name in catalog.histories}
    step = catalog.schema.history_time_step if catalog.histories else None
    for start in range(0, layout.size, sampling.block_size):
        rows = slice(start, min(start + sampling.block_size, layout.size))
        components = {c: _rows(pm, varying[c], rows) for c, pm in model.components.items()}
        streams = RowStreams(catalog.schema.seed, layout.sample[rows], layout.subsample[rows])
        batch = Batch(rows.stop - rows.start, components, streams, catalog.responses, tuple(catalog.histories), step)
        result = components[model.root].evaluate(batch)
        for name in catalog.responses:
            out[name][rows] = np.asarray(result[name], dtype=float)
        for name in histories:
            histories[name].append(np.asarray(result[name], dtype=float))
    shape = layout.shape
    full = (*shape[:-1], sampling.subsamples)
    if sampling.statistics:
        return {name: subsample_statistics(values.reshape(shape), sampling.statistics) for name, values in out.items()}
    arrays = {name: np.broadcast_to(values.reshape(shape), full) for name, values in out.items()}
    for name, blocks in histories.items():
        joined = pad_time(blocks)
        arrays[name] = np.broadcast_to(joined.reshape(*shape, -1), (*full, joined.shape[-1]))
    return arrays


def pad_time(blocks: list[np.ndarray]) -> np.ndarray:
    """Join (rows, T_b) blocks along rows, padding shorter histories with NaN to the longest T."""
    length = max(b.shape[-1] for b in blocks)
    return np.concatenate([np.pad(b, ((0, 0), (0, length - b.shape[-1])), constant_values=np.nan) for b in blocks])


def sample_matrix(catalog: Catalog) -> np.ndarray:
    """The (samples, inputs) matrix of the uncertain parameters, drawn once from the catalog seed.

    References
    ----------
    Thesis §2.2, steps 1–2 (samples of the input distributions; LHS by default).
    """
    if not catalog.inputs:
        return np.empty((catalog.schema.sampling.samples, 0))
    sampling = catalog.schema.sampling
    return sample([i.distribution for i in catalog.inputs], sampling.samples, catalog.schema.seed, sampling.method)


def subsample_statistics(values: np.ndarray, statistics: list[str]) -> np.ndarray:
    """Reduce the last axis (sub-samples) to the named statistics, stacked on a new last axis.

    ``q95`` is the empirical 95 % quantile (linear interpolation), ``std`` the
    sample standard deviation (ddof = 1; 0 for a single sub-sample),
    ``loglik_<family>`` the maximised log-likelihood of a normal, log-normal or
    Gumbel fit (:mod:`modelassess.uncertainty.fitting`).

    References
    ----------
    Thesis §2.4.1.1 (the response of a parameter sample is a statistic of its sub-sampled processes).
    """
    out = []
    for name in statistics:
        q = statistic_quantile(name)
        if q is not None:
            out.append(np.quantile(values, q, axis=-1))
        elif name.startswith("loglik_"):
            out.append(log_likelihood(values, name.removeprefix("loglik_")))
        elif name == "std":
            out.append(values.std(axis=-1, ddof=1) if values.shape[-1] > 1 else np.zeros(values.shape[:-1]))
        else:
            out.append(getattr(np, name)(values, axis=-1))
    return np.stack(out, axis=-1)


def run_catalog(catalog: Catalog | str | os.PathLike[str]) -> xr.Dataset:
    """Run every global model of a catalog and return the labelled result.

    Parameters
    ----------
    catalog
        A :class:`~modelassess.catalog.Catalog` or the path of a catalog file.

    Returns
    -------
    xarray.Dataset
        Responses over ``model``, the sweep dimensions, and ``sample`` /
        ``subsample`` where their sizes exceed one.
    """
    if not isinstance(catalog, Catalog):
        catalog = load_catalog(catalog)
    results = [evaluate_model(catalog, model) for model in catalog.models]
    ds = build_dataset(catalog, results)
    if catalog.schema.sensitivity is not None:
        from modelassess.sensitivity.study import metamodel_indices

        indices = metamodel_indices(ds, catalog)
        ds = ds.merge(indices, combine_attrs="override")
        ds.attrs.update(indices.attrs)
    return ds
