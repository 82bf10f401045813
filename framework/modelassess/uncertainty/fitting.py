"""Maximum-likelihood fits of candidate distributions to sub-sampled responses (thesis §5.3, Fig. 5.3).

The thesis fits a normal, a log-normal and an extreme-value type I (Gumbel,
largest values) distribution to the responses of the process sub-samples of one
parameter sample and compares their log-likelihoods (appendix Tables 1–4).
The fits are scipy.stats maximum-likelihood fits; the log-normal is the
two-parameter one (location fixed at 0).

References
----------
Thesis §5.3, Fig. 5.3 and appendix Tables 1–4; E. J. Gumbel, *Statistics of
Extremes*, Columbia University Press, 1958.
"""

from __future__ import annotations

import numpy as np
from scipy import stats

FITS = {
    "normal": (stats.norm, {}),
    "lognormal": (stats.lognorm, {"floc": 0.0}),
    "gumbel": (stats.gumbel_r, {}),
}
"""Candidate distributions by name: the scipy.stats family and fixed parameters of the fit."""


def log_likelihood(values: np.ndarray, family: str) -> np.ndarray:
    """Maximised log-likelihood of ``family`` fitted to each row of ``values``.

    Parameters
    ----------
    values : ndarray, shape (..., n)
        Samples, fitted separately along the last axis.
    family : {"normal", "lognormal", "gumbel"}
        Candidate distribution.

    Returns
    -------
    ndarray, shape (...)
        ``Σ log f(x_i; θ̂)`` at the maximum-likelihood estimate θ̂; NaN where
        the fit is undefined (a constant row, or values ≤ 0 for the log-normal).
    """
    dist, fixed = FITS[family]
    flat = np.asarray(values, dtype=float).reshape(-1, np.shape(values)[-1])
    out = np.full(len(flat), np.nan)
    for i, row in enumerate(flat):  # scipy fits one sample at a time
        if np.ptp(row) == 0 or (family == "lognormal" and np.any(row <= 0)):
            continue
        params = dist.fit(row, **fixed)
        out[i] = float(np.sum(dist.logpdf(row, *params)))
    return out.reshape(np.shape(values)[:-1])
