"""The statistics a run and its analysis share: block averages and the saturated-flux
rule (used by the precision stop during a run and by the study tables after it), and
the weighted straight line the analysis fits its laws with."""
from __future__ import annotations

import math

import numpy as np

# the normal distribution's 97.5 % quantile: a 95 % interval is +- Z95 standard errors
Z95 = 1.959964


def block_average(x: np.ndarray, n_blocks: int = 8) -> tuple[float, float]:
    """Mean and its standard error from ``n_blocks`` contiguous block means."""
    x = np.asarray(x, dtype=float)
    if x.size < n_blocks:
        return (float(x.mean()) if x.size else math.nan), math.nan
    blocks = np.array([b.mean() for b in np.array_split(x, n_blocks)])
    return float(blocks.mean()), float(blocks.std(ddof=1) / math.sqrt(n_blocks))


def saturated_flux(t: np.ndarray, q: np.ndarray, steady_fraction: float = 0.5,
                   n_blocks: int = 8) -> tuple[float, float, float]:
    """(q_sat, standard error, start of the averaging window in s).

    Rule: the transient is the first (1 - steady_fraction) of the simulated time;
    q_sat is the mean of q~ over the rest, its error from ``n_blocks`` block means.
    """
    t = np.asarray(t)
    t0 = t[0] + (1.0 - steady_fraction) * (t[-1] - t[0])
    mean, err = block_average(np.asarray(q)[t >= t0], n_blocks)
    return mean, err, float(t0)


def run_saturated_flux(t, q, settled: bool) -> tuple[float, float, float]:
    """A run's saturated flux (q_sat, standard error, start of the window in s): 0 (no
    window) when transport died, else ``saturated_flux``. The one rule for what a run
    reports (saltation/simulation.py) and what the study table reads back from its file
    (analysis/run/results.py)."""
    if settled or len(q) == 0:
        return 0.0, 0.0, float("nan")
    return saturated_flux(t, q)


def weighted_line(x, y, sigma) -> dict | None:
    """y = a + b x by weighted least squares with the standard errors ``sigma`` of y (points
    with a non-finite value or sigma <= 0 left out). Above two points the errors are
    scaled up by sqrt(chi2 / dof) where the points scatter more than their errors say (never
    down). Returns {a, a_se, b, b_se, cov_ab (the covariance of a and b), n, chi2, dof} or
    None below two points. (The reports of the onset searches, the finite-size scaling and
    the flux laws fit their lines with it.)"""
    x, y, sigma = (np.asarray(v, dtype=float) for v in (x, y, sigma))
    ok = np.isfinite(x) & np.isfinite(y) & np.isfinite(sigma) & (sigma > 0)
    x, y, sigma = x[ok], y[ok], sigma[ok]
    if x.size < 2 or np.ptp(x) == 0:
        return None
    design = np.column_stack([np.ones_like(x), x])
    weight = 1.0 / sigma**2
    cov = np.linalg.inv(design.T @ (design * weight[:, None]))
    a, b = cov @ design.T @ (weight * y)
    chi2 = float(np.sum(weight * (y - a - b * x) ** 2))
    if x.size > 2:
        cov = cov * max(1.0, chi2 / (x.size - 2))
    return {"a": float(a), "a_se": float(math.sqrt(cov[0, 0])), "b": float(b),
            "b_se": float(math.sqrt(cov[1, 1])), "cov_ab": float(cov[0, 1]),
            "n": int(x.size), "chi2": chi2,
            "dof": int(x.size) - 2}
