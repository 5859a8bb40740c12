"""Survival statistics against closed forms (analysis/survival.py)."""
import json
import math

import numpy as np
import pytest

from saltation.analysis import survival


def test_wilson_interval_matches_its_closed_form():
    # 0 of 20: the upper bound is z^2 / (n + z^2) = 0.1611 (z = 1.96); 10 of 20 is
    # symmetric about 1/2: 0.5 -+ z sqrt(n/4 + z^2/4) / (n + z^2) = 0.2993 - 0.7007
    z = 1.959963984540054
    share, lo, hi = survival.wilson_interval(0, 20)
    assert (share, lo) == (0.0, 0.0) and hi == pytest.approx(z * z / (20 + z * z), rel=1e-12)
    share, lo, hi = survival.wilson_interval(10, 20)
    half = z * math.sqrt(20 / 4 + z * z / 4) / (20 + z * z)
    assert share == 0.5
    assert (lo, hi) == (pytest.approx(0.5 - half, rel=1e-12), pytest.approx(0.5 + half, rel=1e-12))
    assert round(lo, 4) == 0.2993 and round(hi, 4) == 0.7007


def test_kaplan_meier_with_censoring_is_the_product_limit():
    # deaths at 1 and 3, alive (censored) at 2 and 4: S = 3/4 after t = 1, and at t = 3
    # two runs are at risk, one dies: S = 3/4 * 1/2 = 3/8 (exact to round-off)
    sf = survival.survival_curve([1.0, 2.0, 3.0, 4.0], [True, False, True, False])
    np.testing.assert_allclose(sf.evaluate([0.5, 1.5, 2.5, 3.5]), [1, 0.75, 0.75, 0.375],
                               rtol=1e-12)


def test_median_lifetime_without_censoring_and_when_most_runs_survive():
    # no censoring: S falls to 1/2 at the second of four deaths
    med, lo, hi = survival.median_lifetime([1.0, 2.0, 3.0, 4.0], [True] * 4)
    assert med == 2.0 and lo <= med <= hi
    # every run died: the interval ends at the last death at the latest, where S = 0
    assert hi <= 4.0
    # three of four alive at the cap: more than half outlive it, the median is beyond
    med, _, _ = survival.median_lifetime([0.3, 10, 10, 10], [True, False, False, False])
    assert med == math.inf
    assert survival.median_lifetime([10, 10], [False, False]) == (math.inf,) * 3


def _record(folder, **kw):
    r = {"law": "normal", "start": "rest", "theta": 0.012, "seed": 1, "outcome": "died",
         "lifetime": 0.17, "cap": 10.0, "q_sat": 0.0, "q_sat_err": 0.0, "wall_time": 3.0,
         "parameters": {"contact_model": "normal", "restitution": 0.5},
         "versions": {"saltation": "0.1.0"}} | kw
    path = folder / r["start"] / f"theta{r['theta']:g}" / f"seed{r['seed']}.json"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(r))
    return path


def test_records_are_read_into_the_per_theta_table(tmp_path):
    _record(tmp_path)
    _record(tmp_path, seed=2, outcome="alive", lifetime=10.0, q_sat=0.0016, q_sat_err=2e-4)
    _record(tmp_path, start="saltating", theta=0.01, outcome="alive", lifetime=5.0, cap=5.0,
            q_sat=0.0009)
    _record(tmp_path, start="saltating", theta=0.01, seed=2, lifetime=2.4, cap=5.0)
    rows = survival.read_records([tmp_path])
    assert [(r["start"], r["outcome"], r["lifetime"], r["cap"]) for r in rows] == [
        ("rest", "died", 0.17, 10.0), ("rest", "alive", 10.0, 10.0),
        ("saltating", "alive", 5.0, 5.0), ("saltating", "died", 2.4, 5.0)]
    table = survival.per_theta(rows)
    rest = next(t for t in table if t["start"] == "rest")
    assert (rest["runs"], rest["alive"], rest["q_alive"], rest["died"]) == (2, 1, 0.0016, 1)
    assert rest["mean_death"] == 0.17 and rest["cpu_time"] == 6.0
    salt = next(t for t in table if t["start"] == "saltating")
    # one of two dies at 2.4 s: S falls to exactly 1/2 there, the median lifetime
    assert (salt["runs"], salt["alive"], salt["median_lifetime"]) == (2, 1, 2.4)
    # one run alive at the cap: no mean lifetime, the restricted mean 2.4 + 0.5 (5 - 2.4)
    assert math.isnan(salt["mean_lifetime"])
    assert salt["restricted_mean"] == pytest.approx(2.4 + 0.5 * 2.6, rel=1e-12)
    lines = survival.csv_text(rows).splitlines()
    assert lines[0] == ",".join(survival.COLUMNS) and len(lines) == 5
    assert lines[1] == "normal,rest,0.012,1,died,0.17,10,0,0"


def test_records_of_different_parameters_are_refused(tmp_path):
    _record(tmp_path)
    _record(tmp_path, seed=2, parameters={"contact_model": "normal", "restitution": 0.6})
    with pytest.raises(ValueError, match="different parameters"):
        survival.read_records([tmp_path])


def test_restricted_mean_is_the_mean_when_every_run_died():
    assert survival.restricted_mean([1.0, 2.0, 6.0], [True] * 3) == pytest.approx(3.0, rel=1e-12)


def test_divergence_fit_recovers_the_law_it_was_drawn_from():
    # exponential lifetimes with mean t0 [theta/(theta_c - theta)]^p, censored at a cap of
    # 10 s, 200 runs per theta: the fit recovers theta_c to about the grid spacing over
    # sqrt(runs) and t0, p to ~20 %; the tolerances are about three times the bootstrap
    # spread seen for this sample, and the intervals must hold the true values
    rng = np.random.default_rng(3)
    t0, theta_c, p, cap = 0.2, 0.014, 1.0, 10.0
    thetas = np.repeat(np.arange(0.006, 0.0135, 0.001), 200)
    life = rng.exponential(survival.divergence_model(thetas, t0, theta_c, p))
    died = life < cap
    fit = survival.fit_divergence(thetas, np.minimum(life, cap), died, bootstrap=40)
    assert fit["theta_c"] == pytest.approx(theta_c, abs=3e-4)
    assert fit["t0"] == pytest.approx(t0, rel=0.3) and fit["p"] == pytest.approx(p, rel=0.3)
    for name, true in (("theta_c", theta_c), ("p", p), ("t0", t0)):
        assert fit[name + "_low"] <= true <= fit[name + "_high"], name


def test_share_fit_finds_where_half_the_runs_live():
    # outcomes drawn from a logistic curve of known midpoint and width, 100 runs per theta
    rng = np.random.default_rng(5)
    thetas = np.repeat(np.arange(0.010, 0.0185, 0.001), 100)
    p_alive = 1 / (1 + np.exp(-(thetas - 0.0143) / 0.0008))
    fit = survival.fit_share(thetas, rng.random(thetas.size) < p_alive, bootstrap=40)
    # the midpoint is known to ~ width / sqrt(runs in the transition) ~ 1e-4
    assert fit["theta_50"] == pytest.approx(0.0143, abs=2.5e-4)
    assert fit["theta_50_low"] <= 0.0143 <= fit["theta_50_high"]
    assert fit["width"] == pytest.approx(0.0008, rel=0.35)
    # no transition in the data: no midpoint
    assert math.isnan(survival.fit_share([0.01, 0.02], [True, True])["theta_50"])


def test_perturbation_outcomes_on_a_synthetic_flux_record():
    # kicks every 1 s; the flux record (1 ms samples) is at rest before the kicks at 1 and
    # 3 s; the kick at 1 s is followed by transport that lives past 2 s (restarted), the
    # kick at 3 s by a burst that dies at 3.3 s (failed); the kick at 2 s hits a moving bed
    # and is left out; the kick at 4 s is onto a bed at rest, and the record ends at 4.5 s
    # with the bed at rest again (failed); a kick at 5 s would be after the record
    t = np.arange(0, 4.5, 0.001)
    q = np.where((t >= 1.0) & (t < 2.6), 0.003, 0.0) + np.where((t >= 3) & (t < 3.3), 0.002, 0)
    q = q + np.where((t >= 4) & (t < 4.2), 0.002, 0)
    out = survival.perturbation_outcomes(t, q, [1, 2, 3, 4, 5], period=1.0, threshold=1e-4,
                                         t_end=4.5)
    assert out == [{"time": 1.0, "restarted": True}, {"time": 3.0, "restarted": False},
                   {"time": 4.0, "restarted": False}]
    # a run at its cap still moving: the last kick's outcome is unknown, left out
    q2 = np.where(t >= 4.0, 0.003, 0.0)
    assert survival.perturbation_outcomes(t, q2, [4], 1.0, 1e-4, t_end=4.5) == []
