"""The finite-size table (analysis/reports/finite_size/) on synthetic records whose answer is known."""
from __future__ import annotations

import pytest

from saltation.analysis.reports import finite_size as fs


def _rows(width_deaths, start="saltating"):
    """Lifetime records: at theta 0.014 every run died at the given times (s), cap 10 s."""
    return [{"start": start, "scene": "plain", "theta": 0.014, "seed": i + 1,
             "outcome": "died" if t < 10 else "alive", "lifetime": min(t, 10.0), "cap": 10.0,
             "q_sat": 0.003 if t >= 10 else 0.0, "wall_time": 360.0, "n_grains": 500}
            for i, t in enumerate(width_deaths)]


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
    assert p["ignited_0.014"] == (2, 4) and p["cpu_h"] == pytest.approx(0.4)


def test_where_half_ignite_does_not_depend_on_where_the_search_put_its_runs():
    # starts from rest that ignite (live past 0.75 s) from theta 0.013 up: theta_ign,50
    # lies in the gap 0.012 - 0.013 whether the runs crowd below it or above it (a
    # share pooled over the runs would read 0.2 and 0.8)
    def runs(counts):
        return [{"start": "rest", "scene": "plain", "theta": t, "seed": i + 1,
                 "outcome": "died", "lifetime": 0.2 if t < 0.0125 else 3.0, "cap": 10.0,
                 "q_sat": 0.0, "wall_time": 10.0, "n_grains": 500}
                for t, n in counts.items() for i in range(n)]
    for counts in ({0.011: 8, 0.012: 8, 0.013: 2, 0.014: 2}, {0.011: 2, 0.012: 2, 0.013: 8,
                                                              0.014: 8}):
        p = fs.point(runs(counts), 250.0, "rest")
        # completely separated outcomes: the interval spans the gap and a little past it
        assert 0.012 <= p["ign_50"] <= 0.013 and p["ign_lo"] < 0.0125 < p["ign_hi"]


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


def test_the_point_has_the_survivors_flux_the_median_lifetime_and_the_cost():
    # at 0.014 (the only theta, so the nearest to theta_50 + 0.002): two of four alive at
    # the cap with q~ 0.003 each; deaths at 1 and 4 s: Kaplan-Meier falls to 1/2 at 4 s;
    # cost: the runs that lived past 2 s (4 s and the two of 10 s), 360 s each: the median
    # of 90, 36 and 36 CPU s per simulated s is 36
    p = fs.point(_rows([1.0, 4.0, 12.0, 12.0]), 250.0, "saltating")
    assert (p["q_above"], p["q_above_theta"], p["n_grains"]) == (0.003, 0.014, 500)
    assert p["q_above_err"] == 0.0
    median, low, high, runs = p["median_0.014"]
    assert (median, runs) == (4.0, 4) and high == float("inf")
    assert "median_0.015" not in p
    assert p["cpu_s_per_s"] == pytest.approx(36.0)
    assert "| saltating | 250 | 500 | 0.0030 +- 0.0000 (0.014) | 4.00" in fs.markdown([p], [])


def test_long_caps_tabulate_lifetimes_and_fit_the_divergence_with_the_short_caps():
    # Weibull lifetimes (k = 1) of a mean diverging at theta_c = 0.0165: 12 runs at 0.014 -
    # 0.016 capped at 100 s, 20 runs at 0.010 - 0.013 capped at 10 s; the table has the
    # long caps' theta with their runs, deaths and a Kaplan-Meier median that is the
    # sample's; the fit uses both sets (a theta_c above every death) and gives a p-value
    import numpy as np

    from saltation.analysis import survival

    rng = np.random.default_rng(3)

    def rows(thetas, n, cap):
        out = []
        for t in thetas:
            mean = float(survival.divergence_model(np.array([t]), 0.1, 0.0165, 1.5)[0])
            for s in range(n):
                life = mean * rng.exponential()
                out.append({"start": "saltating", "scene": "plain", "theta": t, "seed": s,
                            "outcome": "died" if life < cap else "alive",
                            "lifetime": min(life, cap), "cap": cap, "q_sat": 0.0,
                            "wall_time": 1.0})
        return out

    long, short = rows((0.014, 0.015, 0.016), 12, 100.0), rows((0.010, 0.011, 0.012,
                                                                 0.013, 0.014), 20, 10.0)
    g = fs.long_caps(long, short, 250.0, sims=30)
    # the 10 s runs at 0.014 of seeds 0-11 are the long runs' trajectories cut short: left
    # out of the fit; seeds 12-19 there, and every other short run, stay
    assert g["runs_in_fit"] == 36 + 4 * 20 + 8
    assert [t["theta"] for t in g["table"]] == [0.014, 0.015, 0.016]
    t0 = g["table"][0]
    sel = [r for r in long if r["theta"] == 0.014]
    assert (t0["runs"], t0["cap"]) == (12, 100.0)
    assert t0["deaths"] == sum(r["outcome"] == "died" for r in sel)
    assert t0["longest_death"] == max(r["lifetime"] for r in sel if r["outcome"] == "died")
    assert t0["median"][0] == survival.median_lifetime(
        [r["lifetime"] for r in sel], [r["outcome"] == "died" for r in sel])[0]
    # a mean lifetime that diverges at 0.0165 over theta = 0.010 - 0.016: the fit puts
    # theta_c within 0.002 of it (the spread of such fits at 36 long runs is a few 1e-4)
    assert g["fit"]["theta_c"] == pytest.approx(0.0165, abs=0.002)
    assert g["sims"] > 0 and 0 <= g["power"] <= 1
    # the same runs read at 10 s: a fit of its own, whose medians at the long caps' theta
    # are its law's (k = 1: the mean times ln 2)
    sf = g["short_fit"]
    assert sf["n_runs"] == g["runs_in_fit"] and set(g["predicted"]) == {0.014, 0.015, 0.016}
    assert g["predicted"][0.014][0] == pytest.approx(survival.median_of_weibull(float(
        survival.divergence_model(np.array([0.014]), sf["t0"], sf["theta_c"], sf["p"])[0]),
        sf["k"]), rel=1e-9)
    assert "long caps" in "\n".join(fs.write._long_markdown([g | {"config": "long_L250"}])).lower()


def test_the_rate_slope_of_two_widths_is_the_log_ratio_of_their_rates():
    # two widths: the model has two parameters, so the maximum-likelihood b is exactly
    # ln(r2 / r1) / (L2 - L1): rates 12 / 60 and 3 / 90 per s at 250 and 500 D give
    # ln((1/30) / (1/5)) / 250 = -0.007167 /D, to the scan's step (2.5e-5 /D); 15 deaths
    # bound it below 0
    import math

    rates = [{"L": 250.0, "theta": 0.016, "counted": 12, "exposure": 60.0},
             {"L": 500.0, "theta": 0.016, "counted": 3, "exposure": 90.0}]
    r = fs.rate_slope(rates)
    assert r["b"] == pytest.approx(math.log((3 / 90) / (12 / 60)) / 250, abs=2.5e-5)
    assert r["b_lo"] < r["b"] < r["b_hi"] < 0 and not (r["open_lo"] or r["open_hi"])
    # no death at 500 D: b goes to the scan's end, but its upper bound is still below 0
    r0 = fs.rate_slope([rates[0], rates[1] | {"counted": 0}])
    assert r0["open_lo"] and r0["b_hi"] < 0
    # equal rates: b within its interval of 0
    flat = fs.rate_slope([rates[0], {"L": 500.0, "theta": 0.016, "counted": 24,
                                     "exposure": 120.0}])
    assert flat["b_lo"] < 0 < flat["b_hi"] and flat["b"] == pytest.approx(0, abs=2.5e-5)
    assert fs.rate_slope(rates[:1]) is None


def _scene(w_power, rate_fall, q_jump, widths=(125.0, 250.0, 500.0, 1000.0),
           theta_inf=0.0145, shift=0.25):
    """Synthetic points and decay rates: w = 0.0007 (L / 250)^w_power with a 10 % error,
    theta_50 = theta_inf + shift / L (+- 2e-4), the survivors' q~ = q_jump + 0.4 (theta -
    theta_inf) +- 3 % at theta_inf + 0.001 - 0.003 in every box (the flux at the infinite
    box's threshold is q_jump), q~ at theta_50 + 0.002 of 0.003 (L / 250)^-0.5, and at
    theta 0.02 (above the edge) 40 deaths' worth of rate 0.1 exp(-rate_fall L) /s at every
    width (exposure 400 s, counted deaths rounded), grains 2 L."""
    import math

    points, rates = [], []
    for L in widths:
        w = 0.0007 * (L / 250) ** w_power
        t50 = theta_inf + shift / L
        q = 0.003 * (L / 250) ** -0.5
        curve = {round(theta_inf + d, 6): (q_jump + 0.4 * d, 0.03 * (q_jump + 0.4 * d), 4, 4)
                 for d in (0.001, 0.002, 0.003)}
        points.append({"L": L, "start": "rest", "theta_50": t50, "lo": t50 - 2e-4,
                       "hi": t50 + 2e-4, "w": w, "w_lo": w * math.exp(-0.196),
                       "w_hi": w * math.exp(0.196), "q_above": q, "q_above_err": 0.03 * q,
                       "q_by_theta": curve, "n_grains": 2 * L, "cpu_s_per_s": 0.05 * 2 * L})
        rates.append({"L": L, "start": "rest", "theta": 0.02, "exposure": 400.0,
                      "counted": round(40 * math.exp(-rate_fall * (L - 125)))})
    return points, rates


@pytest.mark.parametrize("w_power, rate_fall, q_jump, verdict", [
    (-1.0, 0.004, 0.001, "a sharp transition with a jump"),
    (-1.0, 0.004, 0.0, "a sharp transition without a jump"),
    (-1.0, 0.0, 0.0, "a crossover that sharpens with L"),
    (0.0, 0.0, 0.0, "no sign of a sharp transition in these boxes"),
])
def test_the_verdict_follows_the_width_the_decay_above_and_the_flux(w_power, rate_fall,
                                                                     q_jump, verdict):
    # each synthetic scene built to one answer of the rule; a rule that ignored one of
    # the three observables would give two scenes the same verdict
    sc = fs.scaling(*_scene(w_power, rate_fall, q_jump))
    assert sc["rest"]["verdict"] == verdict
    # theta_50 = 0.0145 + 0.25 / L: the infinite box's theta_50 is 0.0145 (the points lie
    # on the line, so to rounding), and there the survivors' line gives q_jump (the points
    # lie on it too; its error and theta_50's +- 2e-4 make the interval)
    assert sc["rest"]["theta_inf"]["a"] == pytest.approx(0.0145, abs=1e-9)
    e = sc["rest"]["q_edge"]
    assert e["q"] == pytest.approx(q_jump, abs=1e-9) and e["thetas"] == [0.0155, 0.0165,
                                                                         0.0175]
    assert e["theta_0"] == pytest.approx(0.0145 - q_jump / 0.4, abs=1e-9)
    md = "\n".join(fs.write._scaling_markdown(sc))
    assert f"**{verdict}**" in md
    # four widths on the line: chi2 0 for 2 degrees of freedom, p = 1 (1/L describes them)
    assert "the line's chi2 0.0 for 2 degree(s) of freedom (p = 1:" in md


def test_the_cost_is_read_from_the_side_by_side_benchmark(tmp_path):
    # the benchmark's csv (benchmarks/box_cost.py): saltating with exponent 0.7 whose
    # rounds span 0.6 - 0.8 (less than linear), rest with 0.9 - 1.2 (linear within them)
    csv = tmp_path / "box_cost.csv"
    head = ("state,box_width,n_grains,cpu_s_per_s,ratio,ratio_lo,ratio_hi,exponent,"
            "exponent_lo,exponent_hi,rounds")
    csv.write_text(head + "\n" + "\n".join(
        f"{state},{L},{2 * L},{c},1,1,1,{e},{lo},{hi},3"
        for state, e, lo, hi in (("saltating", 0.7, 0.6, 0.8), ("rest", 1.0, 0.9, 1.2))
        for L, c in ((250, 10.0), (1000, 26.4))) + "\n")
    cost = fs.measured_cost(csv)
    assert len(cost) == 4 and cost[0]["n_grains"] == 500.0 and cost[0]["state"] == "saltating"
    md = "\n".join(fs.write._cost_markdown(cost))
    assert "saltating: ~ grains^0.70 (rounds 0.60 - 0.80), less than linear" in md
    assert "rest: ~ grains^1.00 (rounds 0.90 - 1.20), linear" in md
    assert fs.measured_cost(tmp_path / "none.csv") == []
    assert "not measured yet" in "\n".join(fs.write._cost_markdown([]))


def test_two_widths_leave_the_verdict_undecided():
    sc = fs.scaling(*_scene(-1.0, 0.004, 0.0, widths=(250.0, 500.0)))
    assert sc["rest"]["verdict"] == "undecided"
    assert sc["saltating"]["verdict"] == "undecided" and sc["saltating"]["widths"] == []


def test_a_search_still_running_is_left_out_of_the_verdict():
    # the 1000 D search has not finished: its theta_50 is no estimate yet, so the verdict
    # stands on the three other widths (and the table says it is running)
    points, rates = _scene(-1.0, 0.004, 0.001)
    points[-1] |= {"finished": False, "runs": 14, "cpu_h": 0.1}
    sc = fs.scaling(points, rates)
    assert sc["rest"]["widths"] == [125.0, 250.0, 500.0]
    assert sc["rest"]["verdict"] == "a sharp transition with a jump"
    for p in points[:-1]:
        p |= {"runs": 60, "cpu_h": 1.0}
    for p in points:
        p["q_above_theta"] = p["theta_50"] + 0.002
    assert "| rest | 1000 | 14 (running) |" in fs.markdown(points, [])


def test_every_table_row_has_its_header_s_cells():
    # a separator or a row with a cell too few or too many breaks the table on the page
    rest = [dict(r, theta=t, seed=r["seed"] + 10 * k) for k, t in enumerate((0.014, 0.016))
            for r in _rows([0.2, 3.0, 12.0, 12.0], start="rest")]
    points = [fs.point(rest, 250.0, "rest"), fs.point(rest, 500.0, "rest"),
              fs.point(_rows([1.0, 12.0]), 125.0, "saltating")]
    rates = (fs.decay_rates(rest, 125.0, "rest") + fs.decay_rates(rest, 250.0, "rest"))
    tables, block = [], []
    for line in fs.markdown(points, rates).splitlines() + [""]:
        if line.startswith("|"):
            block.append(line)
        elif block:
            tables.append(block)
            block = []
    assert len(tables) == 4
    for t in tables:
        assert len({row.count("|") for row in t}) == 1, t
    # the survivors' flux side by side: two of four alive at the cap, q~ 0.003 each, at both
    # widths of the starts from rest (none at 125 D, which ran only the saltating state)
    assert "| rest | 0.014 |  | 0.0030 +- 0.0000 (2/4) | 0.0030 +- 0.0000 (2/4) |" in tables[2]


def test_the_long_caps_replace_the_short_runs_they_continue():
    # seeds 1-4 at theta 0.014 ran 10 s (seed 4 alive at the cap) and seed 4 also 100 s,
    # dying at 40 s: the merged sample has seed 4 once, with its long lifetime, and the
    # 10 s seed 5 that no long run covers
    short = _rows([1.0, 2.0, 3.0, 12.0, 12.0])
    long = [dict(short[3], lifetime=40.0, outcome="died", cap=100.0)]
    merged = fs.with_long_caps(short, long)
    assert sorted((r["seed"], r["lifetime"]) for r in merged) == [
        (1, 1.0), (2, 2.0), (3, 3.0), (4, 40.0), (5, 10.0)]
    # deaths at 1, 2, 3 and 40 s, one alive at 10 s: the delay is 1 s, exposure after it
    # 0 + 1 + 2 + 39 + 9 = 51 s, three deaths after the delay: r = 3/51 /s
    (r,) = fs.decay_rates(merged, 250.0, "saltating")
    assert r["rate"] == pytest.approx(3 / 51, rel=1e-12)


def test_a_theta_above_the_infinite_box_s_threshold_counts_as_above_every_edge_or_not():
    # edges that move far with L (theta_50 = 0.010 + 1.25 / L: 0.020 at 125 D, 0.01125 at
    # 1000 D, +- 2e-4): theta 0.016 lies below the small boxes' edges but above the
    # infinite box's 0.010, and there the decay rate falls with L: the sharp transition the
    # rule looks for. Judged against every width's edge it would be "between", and the
    # verdict only a crossover.
    points, rates = _scene(-1.0, 0.004, 0.0, theta_inf=0.010, shift=1.25)
    for r in rates:
        r["theta"] = 0.016
    sc = fs.scaling(points, rates)
    assert sc["rest"]["theta_inf"]["a"] == pytest.approx(0.010, abs=1e-9)
    (r,) = sc["rest"]["rates"]
    assert r["side"] == "above" and r["b_hi"] < 0
    assert sc["rest"]["verdict"] == "a sharp transition without a jump"


def test_a_rate_slope_at_the_scan_s_end_is_written_as_a_bound():
    # deaths only in the smallest box: the likelihood keeps rising toward the steepest fall
    # scanned (e^(-0.03 x 100) = 0.05 per 100 D), so b and its lower end are bounds there
    points, rates = _scene(-1.0, 0.0, 0.0)
    for r in rates:
        r["counted"] = 40 if r["L"] == 125.0 else 0
    why = "\n".join(fs.scaling(points, rates)["rest"]["why"])
    assert "x <= 0.05 per 100 D (<= 0.05 to " in why


@pytest.mark.parametrize("below_fall, verdict", [
    (0.0, "a sharp transition without a jump"),
    (0.004, "a crossover that sharpens with L"),
])
def test_a_decay_that_falls_below_the_threshold_too_is_no_sharp_transition(below_fall,
                                                                           verdict):
    # the sharp scene (w shrinks, the decay at 0.02 falls with L) plus rates at theta 0.012,
    # below the infinite box's 0.0145: a threshold separates a decay that does not depend
    # on L from one that falls; where the decay falls below it as well, nothing separates
    # them and the rule reads a crossover
    import math

    points, rates = _scene(-1.0, 0.004, 0.0)
    rates += [{"L": r["L"], "start": "rest", "theta": 0.012, "exposure": 40.0,
               "counted": round(40 * math.exp(-below_fall * (r["L"] - 125)))} for r in rates]
    sc = fs.scaling(points, rates)
    low = next(r for r in sc["rest"]["rates"] if r["theta"] == 0.012)
    assert low["side"] == "below"
    assert sc["rest"]["verdict"] == verdict
    why = "\n".join(sc["rest"]["why"])
    assert "decay rate at theta 0.012 (below the threshold" in why
    assert ("below the threshold, 160 deaths" in why) == (below_fall == 0)


def test_only_fixed_designs_capped_beyond_the_search_are_long_caps():
    life = {"from_theta": 0.03, "thetas": [0.014], "duration": 100.0}
    assert fs.is_long_cap({"lifetime": life})
    # the 10 s designs below the threshold add decay rates, not a divergence test
    assert not fs.is_long_cap({"lifetime": life | {"duration": 10.0}})
    assert not fs.is_long_cap({"lifetime": life, "search": {}})
    # from rest (no lifetime block) the cap is the runs' duration
    assert fs.is_long_cap({"duration": 30.0}) and not fs.is_long_cap({"duration": 10.0})


def test_a_longer_cap_is_read_at_the_search_s_cap():
    # a 100 s run that died at 40 s was alive at 10 s (the same trajectory up to then),
    # without a survivors' flux; one that died at 3 s died; a 10 s run is left as it is
    import math

    long = [dict(r, cap=100.0) for r in _rows([40.0, 3.0])]
    alive, died = fs.read_at_cap(long)
    assert (alive["outcome"], alive["lifetime"], alive["cap"]) == ("alive", 10.0, 10.0)
    assert math.isnan(alive["q_sat"])
    assert (died["outcome"], died["lifetime"], died["cap"]) == ("died", 3.0, 10.0)
    short = _rows([12.0])
    assert fs.read_at_cap(short) == short


def test_the_fixed_designs_join_the_edge_read_at_the_cap_once_per_run():
    # the search ran seeds 1-2 (both died), the fixed design seeds 1-4 with 100 s caps
    # (seeds 1-2 the same trajectories followed longer, so left out there): the edge counts
    # seeds 1-2 from the search and 3-4 from the fixed design, alive at 10 s
    search = _rows([1.0, 2.0])
    fixed = [dict(r, cap=100.0) for r in _rows([1.0, 2.0, 40.0, 50.0])]
    ran = {(r["theta"], r["seed"]) for r in search}
    at_cap = fs.read_at_cap([r for r in fixed if (r["theta"], r["seed"]) not in ran])
    p = fs.point(search, 250.0, "saltating", at_cap)
    assert (p["runs"], p["from_fixed"]) == (4, 2)
    # the survivors' flux comes from the search's runs only: none alive there
    import math
    assert math.isnan(p["q_above"])


def test_collect_reads_searches_and_fixed_designs_per_width(tmp_path, monkeypatch):
    # a saltating search at 500 D and a 10 s fixed design there; at 1000 D a 30 s fixed
    # design alone, one of its two planned runs done: the 500 D edge takes in the fixed
    # runs, the 1000 D box gets an edge from its fixed design, marked running
    import json

    import yaml

    monkeypatch.chdir(tmp_path)

    def config(name, width, thetas, cap, search, start="saltating"):
        c = {"name": name, "thetas": [0.03], "scenes": ["plain"], "seeds": [1, 2],
             "duration": 2.0, "dump": False, "records": [start],
             "lifetime": {"from_theta": 0.03, "thetas": thetas, "duration": cap},
             "parameters": {"contact_model": "normal", "box_width": width,
                            "n_grains": int(2 * width)}} | ({"search": {}} if search else {})
        if start == "rest":  # runs from rest at the thetas, capped at their duration
            del c["lifetime"]
            c |= {"thetas": thetas, "duration": cap}
        path = tmp_path / "config" / "finite_size" / f"{name}.yaml"
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(yaml.safe_dump(c))
        return path

    def record(name, width, theta, seed, lifetime, cap, start="saltating"):
        r = {"law": "normal", "start": start, "scene": "plain", "theta": theta,
             "seed": seed, "outcome": "died" if lifetime < cap else "alive",
             "lifetime": min(lifetime, cap), "cap": cap, "q_sat": 0.0, "q_sat_err": 0.0,
             "wall_time": 10.0, "versions": {"saltation": "0", "model": 2},
             "parameters": {"contact_model": "normal", "box_width": width,
                            "n_grains": int(2 * width)}}
        path = (tmp_path / "studies" / "finite_size" / name / "records" / start /
                "plain" / f"theta{theta:g}" / f"seed{seed}.json")
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(r))

    configs = [config("s500", 500.0, [0.01, 0.012], 10.0, True),
               config("b500", 500.0, [0.008], 10.0, False),
               config("l1000", 1000.0, [0.01], 30.0, False)]
    for seed in (1, 2):
        record("s500", 500.0, 0.01, seed, 1.0 + seed, 10.0)
        record("s500", 500.0, 0.012, seed, 20.0, 10.0)
        record("b500", 500.0, 0.008, seed, 0.5 * seed, 10.0)
    record("l1000", 1000.0, 0.01, 1, 25.0, 30.0)
    # from rest at 1000 D: a search (seed 1 alive at 10 s, seed 2 never ignited) and a 30 s
    # fixed design of the same seeds, in which seed 1 dies at 20 s: the same trajectory
    # followed longer, so the edge still has two runs and the decay rate counts that death
    configs += [config("r1000", 1000.0, [0.011], 10.0, True, "rest"),
                config("lr1000", 1000.0, [0.011], 30.0, False, "rest")]
    for name, cap in (("r1000", 10.0), ("lr1000", 30.0)):
        record(name, 1000.0, 0.011, 1, 20.0, cap, "rest")
        record(name, 1000.0, 0.011, 2, 0.2, cap, "rest")
    points, rates = fs.collect(configs, references={})
    rest = next(p for p in points if p["start"] == "rest")
    assert (rest["L"], rest["runs"], rest["from_fixed"]) == (1000.0, 2, 0)
    decay = next(r for r in rates if r["start"] == "rest")
    assert (decay["theta"], decay["runs"], decay["deaths"]) == (0.011, 1, 1)
    longs = fs.collect_long(configs, references={}, sims=0)
    lr = next(g for g in longs if g["config"] == "lr1000")
    assert lr["start"] == "rest" and "error" in lr["fit"]  # from rest: the table only
    assert lr["table"][0]["deaths"] == 2
    by_width = {p["L"]: p for p in points if p["start"] == "saltating"}
    assert (by_width[500.0]["runs"], by_width[500.0]["from_fixed"]) == (6, 2)
    # the 1000 D edge from its one fixed run, alive at 10 s; one run of two still missing
    assert (by_width[1000.0]["runs"], by_width[1000.0]["from_fixed"]) == (1, 1)
    assert by_width[1000.0]["finished"] is False
    # decay rates: 500 D at 0.008 from the fixed design, at 0.01 from the search
    assert {(r["L"], r["theta"]) for r in rates} >= {(500.0, 0.008), (500.0, 0.01)}
    # the 30 s design is a long cap, the 10 s one is not
    assert [g["config"] for g in longs] == ["l1000", "lr1000"]
    record("l1000", 1000.0, 0.01, 2, 3.0, 30.0)  # its plan complete: finished
    points, _ = fs.collect(configs, references={})
    assert next(p for p in points if p["L"] == 1000.0
                and p["start"] == "saltating")["finished"] is True


def test_the_medians_a_divergence_fit_predicts():
    import math

    # k = 1 is the exponential law: its median is the mean times ln 2; k = 2 (Rayleigh):
    # mean sqrt(pi)/2 times scale, median scale sqrt(ln 2)
    from saltation.analysis import survival

    assert survival.median_of_weibull(10.0, 1.0) == pytest.approx(10 * math.log(2), rel=1e-12)
    assert survival.median_of_weibull(10.0, 2.0) == pytest.approx(
        10 / (math.sqrt(math.pi) / 2) * math.sqrt(math.log(2)), rel=1e-12)
    fit = {"t0": 1.0, "theta_c": 0.02, "p": 2.0, "k": 1.0,
           "exponential": {"a": 0.5, "b": 0.005, "k": 1.0}}
    pred = fs.predicted_medians(fit, [0.01, 0.02])
    # at 0.01: the mean 1 s x (0.01 / 0.01)^2 = 1 s, and 0.5 e^2 s for the exponential law
    assert pred[0.01] == pytest.approx((math.log(2), 0.5 * math.exp(2) * math.log(2)),
                                       rel=1e-12)
    assert pred[0.02][0] == math.inf  # at theta_c the power law's mean has diverged


def test_the_flux_at_the_threshold_uses_the_lowest_survivors_only():
    # survivors on q~ = 0.4 (theta - 0.008) from 0.010 to 0.013 and far off that line at
    # 0.02 (curvature higher up): the line near the edge takes 0.010 - 0.013 only (the
    # window, 0.003 above the lowest), reaches 0 at 0.008 and gives q~ = 0.4 x 0.001 at a
    # threshold of 0.009; theta where fewer than two live are left out
    curve = {t: (0.4 * (t - 0.008), 2e-5, 3, 4) for t in (0.010, 0.011, 0.012, 0.013)}
    curve[0.02] = (0.01, 2e-5, 4, 4)
    curve[0.009] = (0.0001, 2e-5, 1, 4)
    points = [{"start": "rest", "L": 500.0, "q_by_theta": curve}]
    e = fs.flux_at_threshold(points, "rest", {"a": 0.009, "a_se": 1e-4})
    assert e["thetas"] == [0.010, 0.011, 0.012, 0.013]
    assert e["theta_0"] == pytest.approx(0.008, abs=1e-9)
    assert e["q"] == pytest.approx(0.0004, abs=1e-9)
    # the interval: the threshold's +- 1.96e-4 moves q~ by 0.4 x 1.96e-4, the line's error
    # adds a little more
    assert e["q_lo"] < 0.0004 - 0.4 * 1.95e-4 and e["q_hi"] > 0.0004 + 0.4 * 1.95e-4
    # claim 1's test beside it: the points start at 0.008, below the threshold's lower
    # end (0.0088): a continuous onset from there cannot fit them (errors of 2e-5)
    assert e["shape"]["theta_below"] == pytest.approx(0.009 - 1.96e-4, abs=1e-6)
    assert e["shape"]["jump_needed"] is True
    # without the lowest survivors (0.010) the window is 0.011 - 0.013 (0.02 still beyond
    # it): the same line, the same q~
    w = e["without_lowest"]
    assert e["lowest"] == 0.010 and w["thetas"] == [0.011, 0.012, 0.013]
    assert w["q"] == pytest.approx(0.0004, abs=1e-9) and w["without_lowest"] is None
    # the same points with the threshold at 0.008: the line itself, a linear onset, fits
    at = fs.flux_at_threshold(points, "rest", {"a": 0.008, "a_se": 1e-4})
    assert at["shape"]["jump_needed"] is False and at["q"] == pytest.approx(0.0, abs=1e-9)
    assert fs.flux_at_threshold(points, "rest", None) is None


def test_the_figure_draws_every_panel_of_a_scene(tmp_path):
    # the synthetic sharp scene with its verdict and a cost table: the figure is written
    # (a panel that fails on these inputs, as a variable shadowing an axis once did, raises)
    points, rates = _scene(-1.0, 0.004, 0.001)
    for r in rates:
        r |= {"rate": r["counted"] / r["exposure"], "rate_lo": 0.5 * r["counted"] / 400,
              "rate_hi": 2 * max(r["counted"], 1) / 400}
    rates[-1] |= {"counted": 0, "rate": 0.0, "rate_lo": 0.0}  # drawn as an upper bound
    cost = [{"state": s, "n_grains": g, "cpu_s_per_s": 0.01 * g, "exponent": 1.0}
            for s in ("rest", "saltating") for g in (250.0, 500.0)]
    out = tmp_path / "finite_size.png"
    longs = [{"L": 1000.0, "table": [{"theta": 0.0155, "runs": 12, "alive": 12, "q": 0.0015,
                                      "q_err": 1e-5, "cap": 30.0}]}]  # its open diamond
    fs.figure(points, rates, out, fs.scaling(points, rates, longs), cost, longs)
    assert out.stat().st_size > 10_000


def test_the_long_caps_flux_takes_the_place_of_the_10_s_flux_at_its_width_and_theta():
    # a jump of 0.001 in the 10 s survivors' flux (q~ = 0.001 + 0.4 (theta - 0.0145) at
    # every width); a 30 s cap at 1000 D whose survivors at 0.0155 carry much less (their
    # flux still falling at 10 s): in its place the line steepens and the jump is no longer
    # resolved, so the rule no longer says "with a jump"; a long cap at a width with no
    # point of the start replaces nothing
    points, rates = _scene(-1.0, 0.004, 0.001)
    assert fs.scaling(points, rates)["rest"]["verdict"] == "a sharp transition with a jump"
    table = [{"theta": 0.0155, "runs": 12, "alive": 12, "q": 0.0002, "q_err": 1e-5},
             {"theta": 0.0165, "runs": 12, "alive": 1, "q": 0.005, "q_err": float("nan")}]
    longs = [{"L": 1000.0, "table": table}, {"L": 2000.0, "table": table}]
    steady = fs.steady_flux(longs)  # one survivor (no standard error) is not a mean
    assert set(steady) == {(1000.0, 0.0155), (2000.0, 0.0155)}
    sc = fs.scaling(points, rates, longs)
    st = sc["rest"]["q_edge_steady"]
    assert st["replaced"] == [(1000.0, 0.0155)]
    assert st["q"] < sc["rest"]["q_edge"]["q"] and st["q_lo"] < 0
    assert sc["rest"]["verdict"] == "a sharp transition without a jump"
    assert any("(1000 D, 0.0155)" in w and "no jump resolved" in w for w in sc["rest"]["why"])
    # long caps of both starts at one (L, theta): a start's own are used
    rest = {"L": 1000.0, "start": "rest", "table": [table[0] | {"q": 0.0014}]}
    salt = [g | {"start": "saltating"} for g in longs]
    assert fs.steady_flux(salt + [rest], "rest")[(1000.0, 0.0155)][0] == 0.0014
    assert fs.steady_flux([rest] + salt, "saltating")[(1000.0, 0.0155)][0] == 0.0002
    # the long caps' table sets their survivors' flux beside the 10 s survivors' there
    g = {"config": "long_L1000", "L": 1000.0, "fit": {"error": "none"},
         "table": [t | {"cap": 30.0, "deaths": 0, "longest_death": float("nan"),
                        "median": (float("inf"),) * 3, "restricted_mean": 30.0}
                   for t in table]}
    row = next(x for x in fs.write._long_markdown([g], points) if "| 0.0155 |" in x)
    q10 = points[-1]["q_by_theta"][0.0155][0]
    assert "0.0002 +- 0.0000 (12/12)" in row and f"rest: {q10:.4f}" in row


def test_the_thin_slice_section_says_where_the_band_goes_as_the_box_grows():
    """At T = 0.2 D: the band (saltating over rest) per width and its trend: 0.68 (0.63 -
    0.72) at 250 D against 0.90 (0.85 - 0.95) at 1000 D is a band that closes; equal
    bands stay within the intervals; one width alone says what is missing."""
    def pt(L, start, t50, lo, hi):
        return {"T": 0.2, "L": L, "start": start, "runs": 40, "theta_50": t50, "lo": lo,
                "hi": hi, "finished": True}

    rest = [pt(250.0, "rest", 0.0488, 0.0478, 0.0498), pt(1000.0, "rest", 0.0400, 0.0392, 0.0408)]
    closing = rest + [pt(250.0, "saltating", 0.0332, 0.0308, 0.0352),
                      pt(1000.0, "saltating", 0.0360, 0.0340, 0.0380)]
    text = "\n".join(fs.write._thickness_markdown(closing))
    assert "## At T = 0.2 D" in text and "L = 250 D: band 0.68" in text
    assert "From 250 to 1000 D the band closes." in text
    same = rest + [pt(250.0, "saltating", 0.0332, 0.0308, 0.0352),
                   pt(1000.0, "saltating", 0.0272, 0.0252, 0.0292)]
    assert "stays within the intervals" in "\n".join(fs.write._thickness_markdown(same))
    alone = "\n".join(fs.write._thickness_markdown(closing[:1] + closing[2:3]))
    assert "needs both starts at two widths" in alone
    assert ",0.2,250," in fs.csv_text(closing)  # the thickness is a column of the CSV
