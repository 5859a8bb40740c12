"""The finite-size table (analysis/finite_size.py) on synthetic records whose answer is known."""
from __future__ import annotations

import pytest

from saltation.analysis import finite_size as fs


def _rows(width_deaths, start="saltating"):
    """Lifetime records: at theta 0.014 every run died at the given times (s), cap 10 s."""
    return [{"start": start, "scene": "plain", "theta": 0.014, "seed": i + 1,
             "outcome": "died" if t < 10 else "alive", "lifetime": min(t, 10.0), "cap": 10.0,
             "wall_time": 360.0} for i, t in enumerate(width_deaths)]


def test_the_decay_rate_is_deaths_over_exposure_after_the_delay():
    # deaths at 1, 2 and 3 s and one alive at the cap: delay 1 s, exposure 0 + 1 + 2 + 9 =
    # 12 s, two deaths after the one that fixed the delay: r = 2/12 /s exactly
    (r,) = fs.decay_rates(_rows([1.0, 2.0, 3.0, 12.0]), 500.0, "saltating")
    assert (r["L"], r["theta"], r["runs"], r["deaths"]) == (500.0, 0.014, 4, 3)
    assert r["rate"] == pytest.approx(2 / 12, rel=1e-12)
    assert r["rate_lo"] < 2 / 12 < r["rate_hi"]


def test_starts_from_rest_that_never_ignited_are_left_out_of_the_decay():
    # two starts died within the ignition time (never ignited): only the two others decay
    rows = _rows([0.2, 0.3, 2.0, 12.0], start="rest")
    (r,) = fs.decay_rates(rows, 250.0, "rest")
    assert r["runs"] == 2 and r["deaths"] == 1
    p = fs.point(rows, 250.0, "rest")
    assert p["share_ignited"] == 0.5 and p["cpu_h"] == pytest.approx(0.4)


def test_the_table_sets_widths_side_by_side():
    points = [fs.point(_rows([1.0, 12.0]), L, "saltating") for L in (125.0, 500.0)]
    rates = (fs.decay_rates(_rows([1.0, 2.0, 12.0]), 125.0, "saltating")
             + fs.decay_rates(_rows([1.0, 12.0, 12.0]), 500.0, "saltating"))
    md = fs.markdown(points, rates)
    assert "L = 125 D" in md and "L = 500 D" in md
    assert "| saltating | 0.014 | " in md  # the theta run at both widths
    assert fs.width_of({"parameters": {"box_width": 1000.0}}) == 1000.0
    assert fs.width_of({"parameters": {}}) == 250.0
    # one theta only: theta_50 is not bounded, the interval spans the scan (theta +- 0.005)
    assert points[0]["lo"] <= 0.009 + 1e-9 and points[0]["hi"] >= 0.019 - 1e-9
