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


def _flux_record(path, t, q, duration):
    """A run's HDF5 result as flux_accuracy.measure reads it: the flux series and the
    attributes it takes (wall time 30 s for the simulated time)."""
    import h5py

    with h5py.File(path, "w") as h5:
        h5["flux/time"], h5["flux/q"] = t, q
        h5.attrs.update({"wall_time": 30.0 * float(t[-1]), "duration_simulated": float(t[-1]),
                         "duration_requested": duration, "health.max_overlap": 0.07})


@pytest.mark.parametrize("t_last", [4.49966, 4.500028])
def test_measure_cuts_the_transient_and_bins_the_whole_series(tmp_path, t_last):
    """4.5 s of flux sampled every ~1 ms: a transient of q~ = 5 in the first 0.5 s (the
    cut), then a ramp 1 + 0.1 (t - 0.5). q_sat is the ramp's mean after the cut, 1.2 (the
    samples' mean to 1e-4); a window that kept the transient or took only the last 0.5 s
    is off by 0.02 or more. The bins: nine of 0.5 s, the first the transient, the rest the
    ramp's means (to the 1e-4 of the sampling); the last sample lies just before the
    duration or, for a step that does not divide it, just after it (the callback every 40
    steps at 4.5 s: 4.500028 s): nine bins either way, none of a sample or two."""
    t = np.linspace(0.001, t_last, 4500)
    q = np.where(t < 0.5, 5.0, 1.0 + 0.1 * (t - 0.5))
    path = tmp_path / "run.h5"
    _flux_record(path, t, q, duration=4.5)
    r = flux_accuracy.measure(path, cut=0.5)
    assert r["q"] == pytest.approx(1.2, abs=1e-3)
    assert r["err"] > 0 and r["wall_per_s"] == pytest.approx(30.0, rel=1e-12)
    assert r["overlap"] == 0.07
    assert len(r["q_bins"]) == 9
    assert r["q_bins"][0] == 5.0
    np.testing.assert_allclose(r["q_bins"][1:], 1.0 + 0.1 * (0.5 * np.arange(1, 9) - 0.25),
                               atol=2e-4)


def test_the_contact_time_part_is_the_defaults_against_the_stiffer_contacts():
    """The defaults (t_c 3e-5 s) 4 % below t_c 2e-5 s at the same step: a negative part
    (the softer contacts carry less flux), -4.00 %, not the +4.17 % of the ratio taken the
    other way round; its error, the two means' standard errors (0.01 each, their runs'
    scatter over sqrt(2)) combined: 0.96 hypot(0.01 / 0.96, 0.01 / 1.00) = 1.39 %."""
    soft, stiff = "t_c 3e-5 s, dt_fraction 0.15", "t_c 2e-5 s, dt_fraction 0.15"
    recs = {soft: {1: {"q": 0.95, "err": 0.001}, 2: {"q": 0.97, "err": 0.001}},
            stiff: {1: {"q": 0.99, "err": 0.001}, 2: {"q": 1.01, "err": 0.001}}}
    text = flux_accuracy._contact_time_part(recs)
    assert "**-4.00 +- 1.39 %**" in text and "(2 runs)" in text
    assert flux_accuracy._contact_time_part({soft: recs[soft], stiff: {}}) == ""


def test_the_flux_rigid_limit_is_the_line_through_three_contact_times():
    """q_sat = 0.0050 - 20 t_c exactly (runs of equal flux, block errors 1 %) at t_c = 1, 2
    and 3e-5 s: the page's line gives 0.00500 at t_c -> 0 and the defaults' (3e-5 s)
    0.00440 as -12.0 % from it; with only two contact times it says what is missing."""
    def runs(t_c):
        return {s: {"q": 0.0050 - 20 * t_c, "err": 0.01 * (0.0050 - 20 * t_c)}
                for s in range(1, 5)}
    recs = {f"t_c {label} s, dt_fraction 0.15": runs(t)
            for t, label in ((1e-5, "1e-5"), (2e-5, "2e-5"), (3e-5, "3e-5"))}
    assert set(recs) <= set(flux_accuracy.AT[0.02])  # the labels the benchmark runs at 0.02
    text = flux_accuracy._contact_time_part(recs)
    assert "q_sat = 0.00500 (" in text and "flux is -12.0 % from it" in text
    del recs["t_c 1e-5 s, dt_fraction 0.15"]
    assert "needs t_c 1e-5, 2e-5 and 3e-5 s" in flux_accuracy._contact_time_part(recs)
