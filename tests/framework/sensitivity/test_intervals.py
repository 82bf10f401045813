"""Confidence intervals: percentile bootstrap and replicated designs."""

import numpy as np
import pytest
from scipy import stats

from modelassess.sensitivity.designs import base_matrices, saltelli_matrices, split_outputs, stack_design
from modelassess.sensitivity.estimators import Indices, estimate
from modelassess.sensitivity.intervals import bootstrap, replicated
from modelassess.sensitivity.test_functions import ishigami, ishigami_distributions, ishigami_indices


def _runs(n, seed, design="random"):
    a, b = base_matrices(ishigami_distributions(), n, seed, design)
    return split_outputs(ishigami(stack_design(a, b, saltelli_matrices(a, b))), n)


def test_bootstrap_is_reproducible_and_brackets_the_estimate():
    runs = _runs(1024, 0)
    first = bootstrap(*runs, n_resamples=200, seed=5)
    again = bootstrap(*runs, n_resamples=200, seed=5)
    np.testing.assert_array_equal(first.first_lower, again.first_lower)
    np.testing.assert_array_equal(first.first, estimate(*runs).first)
    assert np.all(first.first_lower <= first.first_upper)
    assert np.all(first.total_lower <= first.total) and np.all(first.total <= first.total_upper)
    other = bootstrap(*runs, n_resamples=200, seed=6)
    assert not np.array_equal(first.first_lower, other.first_lower)


def test_bootstrap_interval_of_a_random_design_covers_the_analytical_values():
    interval = bootstrap(*_runs(4096, 1), n_resamples=500, seed=0)
    exact = ishigami_indices()
    assert np.all((interval.first_lower <= exact.first) & (exact.first <= interval.first_upper))
    assert np.all((interval.total_lower <= exact.total) & (exact.total <= interval.total_upper))


def test_bootstrap_width_shrinks_with_the_confidence_level():
    runs = _runs(512, 2)
    wide = bootstrap(*runs, n_resamples=300, confidence_level=0.99, seed=0)
    narrow = bootstrap(*runs, n_resamples=300, confidence_level=0.5, seed=0)
    assert np.all(narrow.first_conf < wide.first_conf)


def test_replicated_interval_is_mean_plus_minus_t_sd_over_sqrt_r():
    values = np.array([[0.1, 0.5], [0.2, 0.7], [0.3, 0.6], [0.2, 0.4]])
    estimates = [Indices(v, 1 - v) for v in values]
    interval = replicated(estimates, confidence_level=0.9)
    half = stats.t.ppf(0.95, 3) * values.std(axis=0, ddof=1) / 2
    np.testing.assert_allclose(interval.first, values.mean(axis=0))
    np.testing.assert_allclose(interval.first_conf, half)
    np.testing.assert_allclose(interval.total_upper, 1 - values.mean(axis=0) + half)


@pytest.mark.parametrize("level", [0.0, 1.0, 1.5, -0.1])
def test_confidence_level_must_be_inside_zero_one(level):
    runs = _runs(64, 0)
    with pytest.raises(ValueError, match="confidence_level"):
        bootstrap(*runs, confidence_level=level)
    with pytest.raises(ValueError, match="confidence_level"):
        replicated([estimate(*runs)] * 2, confidence_level=level)


def test_replicated_needs_two_replicates():
    with pytest.raises(ValueError, match="at least 2 replicates"):
        replicated([estimate(*_runs(64, 0))])
