"""The sensitivity table (analysis/reports/sensitivity.py) on records whose answer is known."""
from __future__ import annotations

import math

import numpy as np
import pytest

from saltation.analysis.reports import sensitivity as sr


def _rows(outcomes, q=0.003, died_at=None):
    """Records from rest: alive at the cap of 10 s or died (at 0.3 s: never ignited, unless
    ``died_at`` maps (theta, seed) to a later time)."""
    died_at = died_at or {}
    return [{"start": "rest", "scene": "plain", "theta": t, "seed": s,
             "outcome": "alive" if a else "died", "q_sat": q + 1e-4 * s if a else 0.0,
             "lifetime": 10.0 if a else died_at.get((t, s), 0.3), "cap": 10.0,
             "wall_time": 3600.0} for (t, s), a in outcomes.items()]


def test_a_config_names_its_one_factor():
    assert sr.factor_of({"parameters": {"contact_model": "normal", "contact_time": 1e-4}}) \
        == ("contact_time", "0.0001")
    assert sr.factor_of({"parameters": {"grain_stress": "moving"}}) == ("grain_stress",
                                                                          "moving")
    with pytest.raises(ValueError, match="one parameter"):
        sr.factor_of({"parameters": {"restitution": 0.2, "friction": 0.1}})
    # a combination names all of its changes, and must have two or more
    assert sr.factor_of({"parameters": {"contact_model": "normal", "restitution": 0.2,
                                        "n_released": 0}}, combination=True) \
        == ("combination", "restitution 0.2, n_released 0")
    with pytest.raises(ValueError, match="two parameters or more"):
        sr.factor_of({"parameters": {"restitution": 0.2}}, combination=True)


def test_the_row_takes_theta_50_and_the_survivors_flux_two_steps_above():
    # dead up to 0.013, alive from 0.015 on, half alive at 0.014: theta_50 = 0.014 by
    # symmetry (to the scan's step, 2.5e-5); the survivors' flux is that of the theta run
    # nearest 0.016 (seeds 1-4 alive: mean 0.003 + 2.5e-4, standard error of 4 values)
    outcomes = {(t, s): t > 0.014 or (t == 0.014 and s <= 2)
                for t in (0.012, 0.013, 0.014, 0.015, 0.016, 0.018) for s in (1, 2, 3, 4)}
    row = sr.summarise(_rows(outcomes), "x", "1")
    assert row["theta_50"] == pytest.approx(0.014, abs=2.5e-5)
    assert row["lo"] < 0.014 < row["hi"]
    assert row["q_above_theta"] == 0.016
    assert row["q_above"] == pytest.approx(0.00325, rel=1e-12)
    assert row["q_above_err"] == pytest.approx(1e-4 * math.sqrt(5 / 3) / 2, rel=1e-9)
    assert row["runs"] == 24 and row["cpu_h"] == pytest.approx(24.0)


def test_the_shift_adds_the_half_widths_in_quadrature():
    ref = {"theta_50": 0.0145, "lo": 0.0141, "hi": 0.0148}
    row = {"theta_50": 0.0165, "lo": 0.0150, "hi": 0.0175}
    d, lo, hi = sr.shift(row, ref)
    assert d == pytest.approx(0.002, abs=1e-12)
    assert d - lo == pytest.approx(math.hypot(0.0015, 0.0003), rel=1e-9)
    assert hi - d == pytest.approx(math.hypot(0.0010, 0.0004), rel=1e-9)


def test_the_rigid_limit_is_the_weighted_line_through_the_contact_times():
    # theta_50 = 0.012 + 100 t_c exactly at three contact times: the line gives 0.012 at
    # t_c -> 0 to rounding; two contact times are not enough for a limit with an error
    def row(factor, value, t50, half):
        return {"start": "rest", "factor": factor, "value": value, "theta_50": t50,
                "lo": t50 - half, "hi": t50 + half}
    rows = [row("defaults", "-", 0.012 + 100 * 3e-5, 4e-4),
            row("contact_time", "2e-05", 0.012 + 100 * 2e-5, 6e-4)]
    assert sr.rigid_limit(rows) is None
    rows.append(row("contact_time", "0.0001", 0.012 + 100 * 1e-4, 1e-3))
    lim = sr.rigid_limit(rows)
    assert lim["theta_50"] == pytest.approx(0.012, abs=1e-12)
    assert lim["slope"] == pytest.approx(100, rel=1e-9) and lim["chi2"] < 1e-12
    assert lim["lo"] < 0.012 < lim["hi"] and lim["dof"] == 1


def test_the_thickness_that_reaches_a_target_is_interpolated_in_log_log():
    # theta_50 = 0.015 T^-0.8 exactly at T = 1 (the defaults), 0.5 and 0.125, with intervals
    # of +-10 %: the exponent is 0.8 between every pair, the target 0.048 is reached at
    # T = (0.048 / 0.015)^(-1/0.8) = 0.2336 D, inside the interval ends' range, between
    # 0.125 and 0.5 D; a target no pair brackets gives no T. Exact to rounding (power law)
    def row(factor, value, T):
        t50 = 0.015 * T ** -0.8
        return {"start": "rest", "factor": factor, "value": value, "theta_50": t50,
                "lo": 0.9 * t50, "hi": 1.1 * t50}
    rows = [row("defaults", "-", 1.0), row("system_thickness", "0.5", 0.5),
            row("system_thickness", "0.125", 0.125), row("restitution", "0.2", 0.3)]
    got = sr.thickness_reaching(rows, 0.048)
    assert [x["b"] for x in got["slopes"]] == pytest.approx([0.8, 0.8], rel=1e-9)
    assert got["between"] == (0.125, 0.5)
    assert got["T"] == pytest.approx((0.048 / 0.015) ** (-1 / 0.8), rel=1e-9)
    assert got["T_lo"] < got["T"] < got["T_hi"]
    # the hi end (1.1 theta_50) reaches 0.048 at a larger T: T (1.1)^(1/0.8)
    assert got["T_hi"] == pytest.approx(got["T"] * 1.1 ** (1 / 0.8), rel=1e-9)
    assert sr.thickness_reaching(rows, 0.2)["between"] is None
    assert sr.thickness_reaching(rows[:1], 0.048) is None


def test_the_row_has_the_ignition_edge_and_the_decay_rate_at_theta_50():
    # ignition: every start ignites from 0.014 on, none below (deaths at 0.3 s): theta_ign,50
    # in the gap 0.013 - 0.014; at 0.014 (nearest theta_50) two of four ignited starts died,
    # at 2 and 4 s: delay 2 s, then one death over 0 + 2 + 8 + 8 = 18 s after it: 1/18 per s
    outcomes = {(t, s): t > 0.014 or (t == 0.014 and s <= 2)
                for t in (0.012, 0.013, 0.014, 0.015, 0.016) for s in (1, 2, 3, 4)}
    row = sr.summarise(_rows(outcomes, died_at={(0.014, 3): 2.0, (0.014, 4): 4.0}), "x", "1")
    assert 0.013 <= row["ign_50"] <= 0.014 and row["ign_lo"] < 0.0135 < row["ign_hi"]
    assert (row["decay_theta"], row["decay_runs"]) == (0.014, 4)
    assert row["decay_rate"] == pytest.approx(1 / 18, rel=1e-12)
    assert row["decay_lo"] < 1 / 18 < row["decay_hi"]


def test_the_tornado_draws_large_shifts_and_open_intervals(tmp_path):
    # a shift of +0.07 (a thin system) beside one of 0.001 puts the axis on a symmetric-log
    # scale; a search whose interval is still open on one side (nan) must not break it
    def row(factor, value, t50, lo, hi):
        return {"start": "rest", "factor": factor, "value": value, "theta_50": t50,
                "lo": lo, "hi": hi, "runs": 40}
    rows = [row("defaults", "-", 0.0146, 0.0142, 0.0149),
            row("system_thickness", "0.125", 0.085, 0.083, 0.098),
            row("restitution", "0.2", 0.0152, 0.0146, 0.0157),
            row("n_released", "40", 0.018, math.nan, 0.021)]
    sr.tornado(rows, tmp_path / "t.png")
    assert (tmp_path / "t.png").stat().st_size > 10_000


def test_the_band_is_the_ratio_with_relative_half_widths_in_quadrature():
    rest = {"theta_50": 0.04, "lo": 0.038, "hi": 0.044}
    lift = {"theta_50": 0.03, "lo": 0.027, "hi": 0.032}
    b = sr.band(lift, rest)
    assert b["ratio"] == pytest.approx(0.75, rel=1e-12)
    # below: lift's 10 % down and rest's 10 % up; above: 6.7 % and 5 %
    assert b["lo"] == pytest.approx(0.75 * (1 - math.hypot(0.1, 0.1)), rel=1e-12)
    assert b["hi"] == pytest.approx(0.75 * (1 + math.hypot(0.002 / 0.03, 0.05)), rel=1e-12)
    assert b["opens"]  # the interval ends below 1
    assert not sr.band(rest, lift)["opens"]


def test_rows_by_thickness_take_the_defaults_at_one_diameter():
    rows = [{"factor": "defaults", "value": "-", "start": "rest", "theta_50": 0.015},
            {"factor": "system_thickness", "value": "0.25", "start": "lift",
             "theta_50": 0.03},
            {"factor": "system_thickness", "value": "0.25", "start": "rest",
             "theta_50": math.nan},  # no estimate yet: left out
            {"factor": "restitution", "value": "0.2", "start": "rest", "theta_50": 0.016}]
    t = sr.by_thickness(rows)
    assert list(t) == [0.25, 1.0] and list(t[0.25]) == ["lift"] and list(t[1.0]) == ["rest"]


def test_the_logistic_check_tells_a_logistic_rise_from_one_that_falls_again():
    """Outcomes that follow a logistic (each theta's count of 12 the rounded expectation)
    pass (p far above 0.05), and the runs below and above the interval are counted; a
    share alive that falls again (3 of 4 alive at the low end, 1 of 4 at the top, as no
    logistic rise can be) fails (p < 0.05). The p-values come from 200 parametric
    resamples: their resolution, 0.005, is far below these margins."""
    from saltation.analysis import survival

    levels = np.round(np.arange(0.010, 0.0205, 0.001), 4)
    share = 1 / (1 + np.exp(-(levels - 0.015) / 0.0015))
    theta = np.repeat(levels, 12)

    def outcomes(shares):
        return np.concatenate([np.arange(12) < round(12 * p) for p in shares])

    alive = outcomes(share)
    good = survival.logistic_fit_check(theta, alive, survival.profile_interval(theta, alive))
    assert good["gof_p"] > 0.3 and good["gof_dof"] == levels.size - 2
    # the interval is 0.0143 - 0.0157: five thetas of 12 runs on each side; below it,
    # at 0.010 - 0.014, round(12 p) = 0 1 1 3 4 are alive (and as many dead above)
    assert (good["runs_below"], good["alive_below"]) == (60, 9)
    assert (good["runs_above"], good["dead_above"]) == (60, 9)
    alive = outcomes(np.where(levels < 0.0125, 0.75, np.where(levels > 0.0175, 0.25, share)))
    bad = survival.logistic_fit_check(theta, alive, survival.profile_interval(theta, alive))
    assert bad["gof_p"] < 0.05


def test_the_flux_per_grain_layer_scales_q_by_the_thickness():
    """q~ is over A = L_x T: the same grains in a slice of T = 0.25 D give four times the
    q~ of T = D, so per grain layer (q~ T / D) the two compare."""
    outcomes = {(t, s): t > 0.014 for t in (0.012, 0.013, 0.015, 0.016) for s in (1, 2)}
    thin = sr.summarise(_rows(outcomes, q=0.012), "system_thickness", "0.25")
    assert thin["q_above_per_layer"] == pytest.approx(0.25 * thin["q_above"], rel=1e-12)
    other = sr.summarise(_rows(outcomes), "restitution", "0.2")
    assert other["q_above_per_layer"] == other["q_above"]
    assert "q_above_per_layer" in sr.csv_text([thin]).splitlines()[0].split(",")
