"""Survival statistics against closed forms (analysis/survival.py)."""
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


def test_run_rows_read_a_study(tmp_path):
    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "study.json").write_text(
        '{"config": {"duration": 10.0, "lifetime": {"duration": 5.0}}}')
    header = "theta,seed,start,q_sat,q_sat_err,settle_time,settled\n"
    (tmp_path / "results" / "summary.csv").write_text(
        header + "0.012,1,rest,0.0,0.0,0.17,True\n0.012,2,rest,0.0016,0.0002,nan,False\n"
        "0.01,1,continued,0.0009,0.0001,nan,False\n")  # a chain step: not independent
    (tmp_path / "results" / "lifetimes.csv").write_text(
        header + "0.01,1,continued,0.0009,0.0001,nan,False\n0.01,2,continued,0,0,2.4,True\n")
    rows = survival.run_rows(tmp_path, "normal")
    assert [(r["start"], r["outcome"], r["lifetime"], r["cap"]) for r in rows] == [
        ("rest", "died", 0.17, 10.0), ("rest", "alive", 10.0, 10.0),
        ("saltating", "alive", 5.0, 5.0), ("saltating", "died", 2.4, 5.0)]
    table = survival.per_theta(rows)
    rest = next(t for t in table if t["start"] == "rest")
    assert (rest["runs"], rest["alive"], rest["q_alive"]) == (2, 1, 0.0016)
    salt = next(t for t in table if t["start"] == "saltating")
    # one of two dies at 2.4 s: S falls to exactly 1/2 there, the median lifetime
    assert (salt["runs"], salt["alive"], salt["median_lifetime"]) == (2, 1, 2.4)
