"""Analytical test functions with known Sobol' indices: Ishigami and Sobol' G.

Each function comes with its input distributions and its analytical
first-order and total indices, for single inputs or for groups: for a group u
the "first-order" index is the closed index V(E(Y|X_u))/V and the total index
is 1 - V(E(Y|X_~u))/V, which is what the grouped C_i matrices estimate.

References
----------
Ishigami, T. and Homma, T. (1990). An importance quantification technique in
uncertainty analysis for computer models. Proc. ISUMA '90, 398–403.
Sobol', I. M. (1998/2003) and Saltelli, A. et al. (2010), Comput. Phys. Commun.
181, 259–270, §4 (G function).
Saltelli, A. et al. (2008). Global Sensitivity Analysis. The Primer, §4.6
(analytical indices of both functions).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from modelassess.sensitivity.designs import check_groups
from modelassess.sensitivity.estimators import Indices
from modelassess.uncertainty.distributions import Uniform

__all__ = [
    "SOBOL_G_A",
    "ishigami",
    "ishigami_distributions",
    "ishigami_indices",
    "sobol_g",
    "sobol_g_distributions",
    "sobol_g_indices",
]

SOBOL_G_A: tuple[float, ...] = (0.0, 1.0, 4.5, 9.0, 99.0, 99.0, 99.0, 99.0)
"""The a-vector of Saltelli et al. (2010) and SALib's default G function."""


def ishigami(x: ArrayLike, a: float = 7.0, b: float = 0.1) -> np.ndarray:
    """f(x) = sin x₁ + a sin² x₂ + b x₃⁴ sin x₁, for rows of ``x`` (n, 3) in [-π, π]³."""
    x_ = np.asarray(x, dtype=float)
    return np.sin(x_[:, 0]) + a * np.sin(x_[:, 1]) ** 2 + b * x_[:, 2] ** 4 * np.sin(x_[:, 0])


def ishigami_distributions() -> list[Uniform]:
    """Three independent U(-π, π) inputs."""
    return [Uniform(-math.pi, math.pi) for _ in range(3)]


def _ishigami_partial_variances(a: float, b: float) -> dict[frozenset[int], float]:
    """The non-zero terms of the ANOVA decomposition: V₁, V₂ and V₁₃ (V₃ = V₁₂ = V₂₃ = V₁₂₃ = 0)."""
    pi4 = math.pi**4
    return {
        frozenset({0}): 0.5 * (1 + b * pi4 / 5) ** 2,
        frozenset({1}): a**2 / 8,
        frozenset({0, 2}): b**2 * pi4**2 * (1 / 18 - 1 / 50),
    }


def ishigami_indices(a: float = 7.0, b: float = 0.1, groups: Sequence[Sequence[int]] | None = None) -> Indices:
    """Analytical (closed) first-order and total indices of the Ishigami function.

    V = a²/8 + bπ⁴/5 + b²π⁸/18 + 1/2, V₁ = (1 + bπ⁴/5)²/2, V₂ = a²/8,
    V₁₃ = b²π⁸ (1/18 - 1/50) = 8b²π⁸/225, all other terms 0.

    Parameters
    ----------
    a, b : float
    groups : sequence of sequence of int, optional
        Column indices (0, 1, 2) of each group; default one group per input.

    Returns
    -------
    Indices
        For a group u: first = Σ_{w ⊆ u} V_w / V, total = Σ_{w ∩ u ≠ ∅} V_w / V.

    References
    ----------
    Ishigami and Homma (1990); Saltelli et al. (2008), §4.6.
    """
    return _indices(_ishigami_partial_variances(a, b), check_groups(groups, 3))


def sobol_g(x: ArrayLike, a: ArrayLike = SOBOL_G_A) -> np.ndarray:
    """G(x) = Π_i (|4x_i - 2| + a_i) / (1 + a_i), for rows of ``x`` (n, k) in [0, 1]^k."""
    x_, a_ = np.asarray(x, dtype=float), np.asarray(a, dtype=float)
    if x_.ndim != 2 or x_.shape[1] != a_.size:
        raise ValueError(f"x: expected shape (n, {a_.size}) (one column per entry of a), found {x_.shape}")
    return np.prod((np.abs(4 * x_ - 2) + a_) / (1 + a_), axis=1)


def sobol_g_distributions(a: ArrayLike = SOBOL_G_A) -> list[Uniform]:
    """One U(0, 1) input per entry of ``a``."""
    return [Uniform(0.0, 1.0) for _ in np.atleast_1d(np.asarray(a))]


def sobol_g_indices(a: ArrayLike = SOBOL_G_A, groups: Sequence[Sequence[int]] | None = None) -> Indices:
    """Analytical (closed) first-order and total indices of the Sobol' G function.

    With V_i = 1 / (3 (1 + a_i)²) and V = Π(1 + V_i) - 1, the closed index of a
    set u is (Π_{i∈u}(1 + V_i) - 1) / V and its total index is one minus the
    closed index of the complement.  For single inputs: S_i = V_i / V and
    S_Ti = V_i Π_{j≠i}(1 + V_j) / V.

    References
    ----------
    Saltelli et al. (2010), §4; Saltelli et al. (2008), §4.6.
    """
    a_ = np.atleast_1d(np.asarray(a, dtype=float))
    if np.any(a_ < 0):
        raise ValueError(f"a: expected non-negative entries, found {a_.tolist()}")
    v = 1 / (3 * (1 + a_) ** 2)
    members = check_groups(groups, a_.size)
    total_variance = np.prod(1 + v) - 1

    def closed(columns: Sequence[int]) -> float:
        return float((np.prod(1 + v[list(columns)]) - 1) / total_variance)

    everything = set(range(a_.size))
    first = np.array([closed(u) for u in members])
    total = np.array([1 - closed(sorted(everything - set(u))) for u in members])
    return Indices(first, total)


def _indices(partial: dict[frozenset[int], float], groups: list[tuple[int, ...]]) -> Indices:
    """Closed and total indices of ``groups`` from the partial variances of an ANOVA decomposition."""
    total_variance = sum(partial.values())
    first = [sum(v for w, v in partial.items() if w <= set(u)) / total_variance for u in groups]
    total = [sum(v for w, v in partial.items() if w & set(u)) / total_variance for u in groups]
    return Indices(np.array(first), np.array(total))
