"""Analytical test functions against published values and SALib's implementations."""

import numpy as np
import pytest
from SALib.test_functions import Ishigami, Sobol_G

from modelassess.sensitivity.test_functions import (
    SOBOL_G_A,
    ishigami,
    ishigami_indices,
    sobol_g,
    sobol_g_indices,
)


def test_ishigami_published_indices():
    # Saltelli et al. (2008), §4.6 / SALib documentation, a = 7, b = 0.1
    exact = ishigami_indices()
    np.testing.assert_allclose(exact.first, [0.3139, 0.4424, 0.0], atol=1e-4)
    np.testing.assert_allclose(exact.total, [0.5576, 0.4424, 0.2437], atol=1e-4)


def test_ishigami_groups():
    exact = ishigami_indices(groups=[[0, 2], [0, 1, 2], [1]])
    single = ishigami_indices()
    s13 = single.total[2]  # the only interaction term is V13
    np.testing.assert_allclose(exact.first, [single.first[0] + single.first[2] + s13, 1.0, single.first[1]])
    np.testing.assert_allclose(exact.total, [1 - single.first[1], 1.0, single.total[1]])


def test_sobol_g_indices_agree_with_salib():
    a = np.array(SOBOL_G_A)
    exact = sobol_g_indices(a)
    np.testing.assert_allclose(exact.first, Sobol_G.sensitivity_index(a), rtol=1e-12)
    np.testing.assert_allclose(exact.total, Sobol_G.total_sensitivity_index(a), rtol=1e-9)


def test_sobol_g_closed_index_of_a_pair():
    v = 1 / (3 * (1 + np.array(SOBOL_G_A)) ** 2)
    total_variance = np.prod(1 + v) - 1
    closed = sobol_g_indices(groups=[[0, 1]]).first[0]
    assert closed == pytest.approx((v[0] + v[1] + v[0] * v[1]) / total_variance)
    assert sobol_g_indices(groups=[list(range(8))]).total[0] == pytest.approx(1.0)


def test_functions_agree_with_salib():
    x = np.random.default_rng(0).random((100, 8))
    np.testing.assert_allclose(sobol_g(x), Sobol_G.evaluate(x, np.array(SOBOL_G_A)), rtol=1e-12)
    xi = (x[:, :3] - 0.5) * 2 * np.pi
    np.testing.assert_allclose(ishigami(xi), Ishigami.evaluate(xi), rtol=1e-12)


def test_sobol_g_shape_and_a_are_checked():
    with pytest.raises(ValueError, match="one column per entry of a"):
        sobol_g(np.ones((3, 2)))
    with pytest.raises(ValueError, match="non-negative"):
        sobol_g_indices([-1.0, 0.0])
