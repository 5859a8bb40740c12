"""The statistics of the flux accuracy benchmark (benchmarks/flux_accuracy.py): the error
it reports for a setting's deviation from the reference must cover the truth as a
standard error does, also when the two settings have different numbers of runs."""
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import flux_accuracy  # noqa: E402


def _runs(rng, n, mean, scatter, block_err):
    return [{"q": float(q), "err": block_err * mean} for q in rng.normal(mean, scatter * mean, n)]


@pytest.mark.parametrize("n_a, n_ref", [(26, 26), (100, 45)])
def test_the_deviation_error_is_a_standard_error(n_a, n_ref):
    """2000 synthetic benchmarks with a true deviation of -6 %, 6 % scatter per run and
    block errors smaller than the scatter (as at theta = 0.02): |dev - truth| < err in 68.3 %
    of them. The tolerance, 3.5 points, is 3.4 binomial standard deviations of a fraction
    over 2000 draws (1.04 points) plus the bias of the ratio's first-order error (a few
    tenths at this scatter): an error too small or too large by 10 % moves the coverage by
    about 5 points and fails."""
    rng = np.random.default_rng(7)
    hits = 0
    for _ in range(2000):
        ref = _runs(rng, n_ref, 0.0047, 0.06, 0.035)
        a = _runs(rng, n_a, 0.0047 * 0.94, 0.06, 0.035)
        dev, err = flux_accuracy._deviation(a, ref)
        hits += abs(dev - (-0.06)) < err
    assert abs(hits / 2000 - 0.683) < 0.035


def test_block_errors_take_over_when_they_are_larger():
    """Runs that agree with each other better than their own block errors say (a few long,
    well-averaged runs) get the block errors combined: sqrt(n) err / n."""
    recs = [{"q": 1.0 + 1e-6 * i, "err": 0.05} for i in range(4)]
    q, se = flux_accuracy._mean_flux(recs)
    assert q == pytest.approx(1.0, abs=1e-5)
    assert se == pytest.approx(0.05 / 2, rel=1e-12)


def test_the_page_command_keeps_the_seeds():
    assert flux_accuracy._ranges([5, 1, 2, 3, 4, 7, 8, 10]) == "$(seq 1 5) 7 8 10"
