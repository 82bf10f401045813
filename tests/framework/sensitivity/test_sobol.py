"""The result Dataset and the sobol_indices convenience."""

import numpy as np
import pytest
import xarray as xr

from modelassess.sensitivity.designs import base_matrices, saltelli_matrices, split_outputs, stack_design
from modelassess.sensitivity.estimators import estimate
from modelassess.sensitivity.sobol import analyze, sobol_indices
from modelassess.sensitivity.test_functions import ishigami, ishigami_distributions

NAMES = ["x1", "x2", "x3"]
VARIABLES = ["S1", "S1_conf", "S1_lower", "S1_upper", "ST", "ST_conf", "ST_lower", "ST_upper"]


def _run(**kwargs):
    arguments = {"model": ishigami, "distributions": ishigami_distributions(), "names": NAMES, "n": 256, "seed": 1,
                 "replicates": 4, "n_resamples": 100} | kwargs
    return sobol_indices(**arguments)


def _check_labelled(ds):
    for name in [*ds.data_vars, *ds.coords]:
        assert "units" in ds[name].attrs and "long_name" in ds[name].attrs, name
    for value in ds.attrs.values():
        assert isinstance(value, str | int | float)


@pytest.mark.parametrize("interval", ["replicated", "bootstrap"])
def test_dataset_layout(interval):
    ds = _run(interval=interval, method="jansen")
    assert list(ds.data_vars) == VARIABLES
    assert ds.S1.dims == ("parameter",) and list(ds.parameter.values) == NAMES
    assert ds.S1.attrs["units"] == "1"
    _check_labelled(ds)
    assert ds.attrs["method"] == "jansen" and ds.attrs["N"] == 256 and ds.attrs["interval"] == interval
    assert ds.attrs["confidence_level"] == 0.95 and ds.attrs["design"] == "sobol"
    runs = 4 * 5 * 256 if interval == "replicated" else 5 * 256
    assert ds.attrs["n_evaluations"] == runs
    np.testing.assert_allclose(ds.S1_conf, (ds.S1_upper - ds.S1_lower) / 2)


def test_grouped_dataset_has_a_group_dimension():
    ds = _run(groups={"x1+x3": ["x1", "x3"], "x2": ["x2"]})
    assert ds.S1.dims == ("group",)
    assert list(ds.group.values) == ["x1+x3", "x2"]
    assert list(ds.group_members.values) == ["x1,x3", "x2"]
    _check_labelled(ds)


def test_netcdf_round_trip(tmp_path):
    ds = _run(groups={"x13": ["x1", "x3"]})
    ds.to_netcdf(tmp_path / "indices.nc")
    with xr.open_dataset(tmp_path / "indices.nc") as back:
        xr.testing.assert_identical(back.load(), ds)


@pytest.mark.parametrize("interval", ["replicated", "bootstrap"])
def test_same_seed_same_result(interval):
    xr.testing.assert_identical(_run(interval=interval), _run(interval=interval))
    assert not _run(interval=interval).S1.equals(_run(interval=interval, seed=2).S1)


def test_bootstrap_estimate_is_the_first_replicate_and_matches_the_pure_functions():
    from modelassess.uncertainty.sampling import derive_seed

    a, b = base_matrices(ishigami_distributions(), 256, derive_seed(1, 0, 0), "sobol")
    runs = split_outputs(ishigami(stack_design(a, b, saltelli_matrices(a, b))), 256)
    ds = _run(interval="bootstrap")
    np.testing.assert_allclose(ds.S1, estimate(*runs).first)
    pure = analyze(*runs, NAMES, n_resamples=100, seed=derive_seed(1, 1))
    xr.testing.assert_allclose(pure[VARIABLES], ds[VARIABLES])


def test_model_called_once_per_design_with_all_rows():
    calls = []

    def model(x):
        calls.append(x.shape)
        return ishigami(x)

    _run(model=model, replicates=3)
    assert calls == [(5 * 256, 3)] * 3


@pytest.mark.parametrize(
    ("kwargs", "needle"),
    [
        ({"names": ["x1", "x2"]}, "names: expected 3 names"),
        ({"groups": {"g": ["x1", "x4"]}}, r"groups\['g'\]: expected parameter names"),
        ({"groups": {}}, "at least one group"),
        ({"model": lambda x: ishigami(x)[:-1]}, "model: expected 1280 outputs"),
        ({"model": lambda x: np.full(len(x), np.nan)}, "expected finite model outputs"),
        ({"interval": "jackknife"}, "interval: expected"),
        ({"replicates": 1}, "replicates: expected at least 2"),
        ({"method": "sobol"}, "method: expected one of"),
    ],
)
def test_bad_arguments(kwargs, needle):
    with pytest.raises(ValueError, match=needle):
        _run(**kwargs)


def test_analyze_checks_the_names():
    a, b = base_matrices(ishigami_distributions(), 64, 0, "random")
    runs = split_outputs(ishigami(stack_design(a, b, saltelli_matrices(a, b))), 64)
    with pytest.raises(ValueError, match="names: expected 3 names"):
        analyze(*runs, ["x1"])
