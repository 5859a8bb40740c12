"""The statistics a run and its analysis share (saltation/statistics.py) against series
whose answer is known exactly."""
import math

import numpy as np
import pytest

from saltation import statistics
from saltation.statistics import block_average, saturated_flux

# eight block means with a known spread: mean 4.5, sample standard deviation sqrt(6)
BLOCKS = np.arange(1.0, 9.0)


def test_block_average_is_the_mean_and_standard_error_of_the_block_means():
    # each block holds one value, so the block means are BLOCKS exactly; the standard error
    # of their mean is std(ddof=1) / sqrt(8) = sqrt(6 / 8) (to round-off: 1e-12)
    mean, err = block_average(np.repeat(BLOCKS, 25))
    assert mean == pytest.approx(4.5, rel=1e-12)
    assert err == pytest.approx(math.sqrt(6.0) / math.sqrt(8.0), rel=1e-12)
    # another number of blocks: the error scales with 1 / sqrt(n_blocks) of its own spread
    mean, err = block_average(np.repeat([1.0, 3.0, 5.0, 7.0], 10), n_blocks=4)
    assert (mean, err) == (pytest.approx(4.0, rel=1e-12),
                           pytest.approx(np.std([1, 3, 5, 7], ddof=1) / 2.0, rel=1e-12))
    # fewer samples than blocks: the mean, and no error
    mean, err = block_average(np.array([2.0, 4.0]))
    assert mean == 3.0 and math.isnan(err)
    assert all(math.isnan(v) for v in block_average(np.array([])))


@pytest.mark.parametrize("steady_fraction", [0.5, 0.89, 0.3])
def test_saturated_flux_averages_the_steady_fraction_at_the_end(steady_fraction):
    # 10 s sampled every ms; a transient of q~ = 100 over the first (1 - steady_fraction)
    # of the simulated time, then eight equal blocks holding 1 ... 8: the window must start
    # at t[0] + (1 - f) (t[-1] - t[0]) and hold the blocks only (no sample lies within
    # 1e-5 s of that start, so round-off cannot move a sample across it)
    t = (np.arange(10000) + 0.5) * 1e-3
    t0 = t[0] + (1.0 - steady_fraction) * (t[-1] - t[0])
    assert np.min(np.abs(t - t0)) > 1e-5
    steady = t >= t0
    q = np.full(t.size, 100.0)
    q[steady] = np.repeat(BLOCKS, -(-steady.sum() // 8))[:steady.sum()]
    q_sat, err, start = saturated_flux(t, q, steady_fraction)
    assert start == pytest.approx(t0, abs=1e-12)
    mean, block_err = block_average(q[steady])
    assert q_sat == pytest.approx(mean, rel=1e-12) and err == pytest.approx(block_err, rel=1e-12)
    # a window that took in the transient, or left out part of the steady series, would
    # be far from the steady mean of about 4.5 (the blocks are unequal by a few samples:
    # 0.05) with an error near sqrt(6 / 8)
    assert q_sat == pytest.approx(4.5, abs=0.05)
    assert err == pytest.approx(math.sqrt(6.0 / 8.0), rel=0.05)


def test_saturated_flux_window_is_measured_from_the_first_sample():
    # a series that starts at 4 s (a resumed or continued record): the transient is the
    # first half of its 4.0005-7.9995 s, not of 0-8 s
    t = 4.0 + np.arange(4000) * 1e-3 + 5e-4
    q = np.where(t < 6.0, 50.0, 2.0)
    q_sat, err, start = saturated_flux(t, q)
    assert start == pytest.approx(6.0, abs=1e-9)
    assert q_sat == 2.0 and err == 0.0


def test_the_weighted_line_is_exact_on_a_line_and_scales_its_errors_by_the_scatter():
    # theta_50 = 0.014 + 0.5 / L at three widths, errors 1e-4: intercept 0.014 and slope 0.5
    # to rounding; its standard errors those of (X^T W X)^-1 (the points do not scatter)
    x = 1 / np.array([125.0, 250.0, 500.0])
    fit = statistics.weighted_line(x, 0.014 + 0.5 * x, [1e-4] * 3)
    assert fit["a"] == pytest.approx(0.014, abs=1e-12)
    assert fit["b"] == pytest.approx(0.5, rel=1e-9)
    X = np.column_stack([np.ones(3), x])
    cov = np.linalg.inv(X.T @ X / 1e-8)
    assert fit["a_se"] == pytest.approx(cov[0, 0] ** 0.5, rel=1e-9)
    assert fit["cov_ab"] == pytest.approx(cov[0, 1], rel=1e-9) and fit["chi2"] < 1e-12
    # the same points moved off the line by +-3 errors: chi2 / dof > 1 scales the errors
    # up (by sqrt(chi2 / dof)), never down
    off = statistics.weighted_line(x, 0.014 + 0.5 * x + np.array([3e-4, -3e-4, 3e-4]), [1e-4] * 3)
    assert off["a_se"] > 2 * fit["a_se"]
    assert statistics.weighted_line([250.0], [0.0145], [1e-4]) is None
