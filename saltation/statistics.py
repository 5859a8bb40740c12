"""The statistics a run and its analysis share: block averages and the saturated-flux
rule (used by the precision stop during a run and by the study tables after it)."""
from __future__ import annotations

import math

import numpy as np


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
