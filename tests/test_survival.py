"""Survival statistics against closed forms (analysis/survival/records.py)."""
import json
import math
from pathlib import Path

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
    # four runs, all dead: the band is undefined past the last death (S = 0) and never
    # reaches 1/2 before it, so the upper limit is open: the true median may lie beyond
    # the last of four deaths (all four fall below it with probability 1/16)
    assert hi == math.inf
    # three of four alive at the cap: more than half outlive it, the median is beyond
    med, _, _ = survival.median_lifetime([0.3, 10, 10, 10], [True, False, False, False])
    assert med == math.inf
    assert survival.median_lifetime([10, 10], [False, False]) == (math.inf,) * 3


def _record(folder, **kw):
    r = {"law": "normal", "start": "rest", "theta": 0.012, "seed": 1, "outcome": "died",
         "lifetime": 0.17, "cap": 10.0, "q_sat": 0.0, "q_sat_err": 0.0, "wall_time": 3.0,
         "parameters": {"contact_model": "normal", "restitution": 0.5},
         "versions": {"saltation": "0.1.0", "model": 2}} | kw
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
    assert lines[0] == ",".join(survival.COLUMNS + survival.BOX_COLUMNS) + ",model"
    assert len(lines) == 5
    # (these records' parameters name no box: its fields are empty)
    assert lines[1] == "normal,rest,0.012,1,died,0.17,10,0,0,,,2"


def test_records_of_different_parameters_are_refused(tmp_path):
    _record(tmp_path)
    _record(tmp_path, seed=2, parameters={"contact_model": "normal", "restitution": 0.6})
    with pytest.raises(ValueError, match="different parameters"):
        survival.read_records([tmp_path])


def test_records_of_different_models_are_refused_unless_pooled(tmp_path):
    # a record made before a change to what runs compute is another sample: the two
    # model versions are named, and --pool-models is the way to pool them anyway
    _record(tmp_path)
    _record(tmp_path, seed=2, versions={"saltation": "0.1.0", "model": 1})
    with pytest.raises(ValueError, match=r"model version 2\).*model version 1\).*"
                                         r"--pool-models"):
        survival.read_records([tmp_path])
    rows = survival.read_records([tmp_path], pool_models=True)
    assert sorted(r["model"] for r in rows) == [1, 2]
    # a record with no model version at all is refused even when pooling
    _record(tmp_path, seed=3, versions={"saltation": "0.1.0"})
    with pytest.raises(ValueError, match="no model version"):
        survival.read_records([tmp_path], pool_models=True)


def test_a_record_knows_its_study_from_its_path():
    assert survival.study_of("studies/statistics/normal_rest/records/rest/plain/theta0.012/"
                             "seed1.json") == "statistics/normal_rest"
    # the last "records" folder counts; a path without one names its folder
    assert survival.study_of("/x/records/finite_size/rest_L125/records/rest/seed1.json") == \
        "finite_size/rest_L125"
    assert survival.study_of("control/seed3.json") == "control"


def test_other_studies_join_the_csv_each_read_on_its_own(tmp_path):
    # two box widths are two parameter sets: read together they are refused (one sample
    # per law), read as two studies each keeps its box and the CSV names the study
    from saltation.analysis.reports.statistics import CSV_EXTRA, other_studies

    for width, seeds in ((125.0, (1, 2)), (500.0, (1,))):
        for seed in seeds:
            _record(tmp_path / "finite_size" / f"rest_L{width:g}" / "records", seed=seed,
                    parameters={"contact_model": "normal", "box_width": width,
                                "n_grains": int(2 * width)})
    # (the same law, start, theta and seed: "the same run" to one sample)
    with pytest.raises(ValueError, match="same run"):
        survival.read_records([tmp_path])
    rows = other_studies([tmp_path])
    assert [(r["study"], r["box_width"], r["n_grains"], r["seed"]) for r in rows] == [
        ("finite_size/rest_L125", 125.0, 250, 1), ("finite_size/rest_L125", 125.0, 250, 2),
        ("finite_size/rest_L500", 500.0, 1000, 1)]
    for r in rows:
        r["ignited"] = False
    lines = survival.csv_text(rows, extra=CSV_EXTRA).splitlines()
    assert lines[0].endswith(",box_width,n_grains,model,ignited,study")
    assert lines[-1].endswith(",500,1000,2,0,finite_size/rest_L500")


def test_a_parameter_added_later_compares_equal_at_its_old_value(tmp_path):
    # records made before grain_stress existed were made with "all": the same sample as
    # new records that say so, another one than records with "moving"
    _record(tmp_path)
    _record(tmp_path, seed=2, parameters={"contact_model": "normal", "restitution": 0.5,
                                          "grain_stress": "all", "system_thickness": 1.0})
    assert len(survival.read_records([tmp_path])) == 2
    _record(tmp_path, seed=3, parameters={"contact_model": "normal", "restitution": 0.5,
                                          "grain_stress": "moving"})
    with pytest.raises(ValueError, match="different parameters"):
        survival.read_records([tmp_path])


def test_the_statistics_report_passes_pool_models_on(tmp_path, monkeypatch):
    from saltation.analysis.reports import statistics as statistics_report

    seen = {}
    monkeypatch.setattr(statistics_report.write, "build",
                        lambda *a, pool_models=False, **k: seen.setdefault("pool", pool_models))
    monkeypatch.setattr(statistics_report.write.Path, "read_text", lambda self: "")
    statistics_report.main([str(tmp_path), "--docs", str(tmp_path)])
    statistics_report.main([str(tmp_path), "--docs", str(tmp_path), "--pool-models"])
    assert seen == {"pool": False}  # setdefault: the first call's value
    seen.clear()
    statistics_report.main([str(tmp_path), "--docs", str(tmp_path), "--pool-models"])
    assert seen == {"pool": True}


def test_a_run_recorded_twice_is_refused(tmp_path):
    # the same study's records given twice (say a copy in another checkout): counting
    # them twice would halve every interval
    first = _record(tmp_path / "a")
    _record(tmp_path / "b")
    with pytest.raises(ValueError, match="same run"):
        survival.read_records([tmp_path / "a", tmp_path / "b"])
    # another seed, or the same seed in another scene, is another run
    _record(tmp_path / "a", seed=2)
    _record(tmp_path / "c", scene="lift")
    assert len(survival.read_records([first.parent.parent.parent, tmp_path / "c"])) == 3


def test_restricted_mean_is_the_mean_when_every_run_died():
    assert survival.restricted_mean([1.0, 2.0, 6.0], [True] * 3) == pytest.approx(3.0, rel=1e-12)


@pytest.mark.parametrize("k", [1.0, pytest.param(2.5, marks=pytest.mark.slow)])
def test_divergence_fit_recovers_the_law_it_was_drawn_from(k):
    # Weibull lifetimes of shape k (1: exponential) with mean t0 [theta/(theta_c - theta)]^p,
    # censored at a cap of 10 s, 200 runs per theta: the fit recovers theta_c to a few
    # 1e-4 and t0, p, k to ~30 % (theta_c and p trade off: only the last two theta feel
    # the divergence); the tolerances are about three times the bootstrap spread seen for
    # these samples, and the 95 % intervals must hold the true values
    from scipy.special import gamma

    rng = np.random.default_rng(3)
    t0, theta_c, p, cap = 0.2, 0.014, 1.0, 10.0
    thetas = np.repeat(np.arange(0.006, 0.0135, 0.001), 200)
    mean = survival.divergence_model(thetas, t0, theta_c, p)
    life = mean / gamma(1 + 1 / k) * rng.weibull(k, thetas.size)
    died = life < cap
    fit = survival.fit_divergence(thetas, np.minimum(life, cap), died, bootstrap=30)
    assert fit["theta_c"] == pytest.approx(theta_c, abs=4e-4)
    for name, true in (("t0", t0), ("p", p), ("k", k)):
        assert fit[name] == pytest.approx(true, rel=0.3), name
    for name, true in (("theta_c", theta_c), ("p", p), ("t0", t0), ("k", k)):
        assert fit[name + "_low"] <= true <= fit[name + "_high"], name
    # the fitted law's median at theta is the sample's, within sampling error (~10 %)
    at = thetas == 0.008
    assert survival.weibull_median(0.008, fit) == pytest.approx(np.median(life[at]), rel=0.2)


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
    # before the next one; a kick at 5 s would be after the record
    t = np.arange(0, 4.5, 0.001)
    q = np.where((t >= 1.0) & (t < 2.6), 0.003, 0.0) + np.where((t >= 3) & (t < 3.3), 0.002, 0)
    q = q + np.where((t >= 4) & (t < 4.2), 0.002, 0)
    # with the bed at rest again (the run stopped: transport died, a failed kick)
    out = survival.perturbation_outcomes(t, q, [1, 2, 3, 4, 5], period=1.0, threshold=1e-4,
                                         t_end=4.5, settled=True)
    assert out == [{"time": 1.0, "restarted": True}, {"time": 3.0, "restarted": False},
                   {"time": 4.0, "restarted": False}]
    # the same record ending at the cap (not settled): the last kick's outcome is unknown,
    # left out, whatever the flux just after it
    out = survival.perturbation_outcomes(t, q, [1, 2, 3, 4], 1.0, 1e-4, t_end=4.5,
                                         settled=False)
    assert [o["time"] for o in out] == [1.0, 3.0]


def test_share_fit_of_separated_outcomes_is_the_gap():
    # every run dies up to 0.011 and lives from 0.012: any midpoint in the gap fits
    # perfectly (the width goes to 0); the answer is the gap, not a fake-precise number
    fit = survival.fit_share([0.01] * 5 + [0.011] * 5 + [0.012] * 5, [0] * 10 + [1] * 5)
    assert fit["separated"] and (fit["theta_50_low"], fit["theta_50_high"]) == (0.011, 0.012)
    assert fit["theta_50"] == pytest.approx(0.0115, abs=1e-12)


def test_restart_shares_resample_runs_not_perturbations():
    # two runs per theta, each with 10 perturbations all restarting or all failing: the
    # outcomes of one run are one sample, so the interval of theta_t is wide (resampling
    # perturbations would make it look ten times better informed)
    from saltation.analysis.reports import statistics as statistics_report

    def run(theta, seed, restarted):
        return {"law": "normal", "scene": "perturb", "theta": theta, "seed": seed,
                "perturbations": [{"time": float(i), "restarted": restarted}
                                  for i in range(1, 11)]}
    rows = [run(0.010, 1, False), run(0.010, 2, False), run(0.011, 1, True),
            run(0.011, 2, False), run(0.012, 1, True), run(0.012, 2, True)]
    out = statistics_report.restarts(rows)
    assert [(t["theta"], t["kicks"], t["restarted"]) for t in out["table"]] == [
        (0.01, 20, 0), (0.011, 20, 10), (0.012, 20, 20)]
    fit = out["theta_t"]["normal"]
    assert fit["theta_50"] == pytest.approx(0.011, abs=2e-4)
    # resampling the runs at 0.011 gives 0, 1 or 2 of 2 restarting: the midpoint moves
    # across the whole grid step on either side
    assert fit["theta_50_low"] <= 0.0105 and fit["theta_50_high"] >= 0.0115
    # no perturbation onto a bed at rest yet: no theta_t, and no error
    empty = statistics_report.restarts([run(0.01, 1, False) | {"perturbations": []}])
    assert empty["theta_t"] == {} and [t["kicks"] for t in empty["table"]] == [0]


def test_lift_runs_are_their_own_branch_not_the_plain_starts():
    # plain starts from rest die below 0.014 and live above; with lift the same beds live
    # from 0.011: the lift branch's theta_50 must come from the lift runs only, and the
    # plain groups must not see them
    from saltation.analysis.reports import statistics as statistics_report

    def run(scene, theta, seed, alive):
        return {"law": "normal", "start": "rest", "scene": scene, "theta": theta,
                "seed": seed, "outcome": "alive" if alive else "died",
                "lifetime": 10.0 if alive else 0.5, "cap": 10.0, "q_sat": 0.002 * alive,
                "q_sat_err": 0.0001 * alive, "wall_time": 1.0, "perturbations": None}
    rows = [run("plain", t, s, t >= 0.014) for t in (0.012, 0.013, 0.014, 0.015)
            for s in range(1, 5)]
    rows += [run("lift", t, s, t >= 0.011) for t in (0.01, 0.011, 0.012) for s in range(1, 5)]
    num = statistics_report.numbers(rows)
    plain = num["groups"]["normal/rest"]
    assert plain["runs"] == 16
    assert plain["share_fit"]["theta_50"] == pytest.approx(0.0135, abs=1e-12)
    lift = num["lift"]
    assert [(t["theta"], t["runs"], t["alive"]) for t in lift["table"]] == [
        (0.01, 4, 0), (0.011, 4, 4), (0.012, 4, 4)]
    assert lift["theta_50"]["normal"]["theta_50"] == pytest.approx(0.0105, abs=1e-12)
    assert "with lift" in statistics_report.page([r for r in rows if r["scene"] == "plain"],
                                                 num)


def test_numbers_are_written_as_strict_json():
    from saltation.output import strict_json

    text = json.dumps(strict_json({"a": math.nan, "b": [math.inf, np.float64(2.5)], "c": True}),
                      allow_nan=False)
    assert json.loads(text) == {"a": None, "b": ["inf", 2.5], "c": True}


def test_survivors_jump_brackets_from_the_last_theta_where_none_lived():
    # none alive at 0.012, one at 0.013 (left out: no error over runs), three at 0.014:
    # a linear onset from 0.012 with the chord to 0.016 (slope 0.25) allows
    # 0.25 * 0.002 = 0.0005 at 0.014, against 0.0024 - t(2 dof) 0.0002 = 0.00154: a jump
    from saltation.analysis.reports.statistics import survivors_jump

    def point(theta, alive, q=math.nan, err=math.nan):
        return {"law": "normal", "start": "rest", "theta": theta, "alive": alive,
                "q_alive": q, "q_alive_err": err}
    table = [point(0.012, 0), point(0.013, 1, 0.002, 0.0002), point(0.014, 3, 0.0024, 0.0002),
             point(0.016, 8, 0.0029, 0.0001)]
    j = survivors_jump(table, "normal")
    assert (j["theta_1"], j["live_runs"]) == (0.014, 3)
    assert j["q_allowed"] == pytest.approx(0.0005, rel=1e-9)
    assert j["z"] == pytest.approx(4.3027, abs=1e-4) and j["verdict"] == "jump"
    # a flux that a linear onset from 0.012 reaches: undecided
    table[2]["q_alive"] = 0.0012
    assert survivors_jump(table, "normal")["verdict"] == "undecided"


def test_status_counts_records_against_the_plan(tmp_path):
    from pathlib import Path

    from saltation.analysis.reports.statistics import status

    cfg = Path(__file__).resolve().parents[1] / "config" / "statistics" / "normal_rest.yaml"
    for seed in (1, 7):
        _record(tmp_path / "normal_rest" / "records", theta=0.013, seed=seed)
    # _record writes records/<start>/theta*/..., the studies write records/<start>/<scene>/
    (tmp_path / "normal_rest/records/rest/plain").mkdir()
    (tmp_path / "normal_rest/records/rest/theta0.013").rename(
        tmp_path / "normal_rest/records/rest/plain/theta0.013")
    table = status([cfg], studies=tmp_path)
    assert "| normal_rest | rest | 0.013 | 2 | 20 |" in table
    assert "| normal_rest | rest | 0.018 | 0 | 20 |" in table


@pytest.mark.slow
def test_share_gap_between_two_logistic_samples():
    # two samples of 100 runs per theta whose midpoints differ by 0.001: the gap is found
    # within about two grid-spacing-over-sqrt(runs) and its interval holds the truth
    rng = np.random.default_rng(8)
    thetas = np.repeat(np.arange(0.010, 0.0185, 0.001), 100)

    def sample(mid):
        return thetas, rng.random(thetas.size) < 1 / (1 + np.exp(-(thetas - mid) / 0.0007))
    gap = survival.share_gap(sample(0.0145), sample(0.0135), bootstrap=40)
    assert gap["gap"] == pytest.approx(0.001, abs=3e-4)
    assert gap["low"] <= 0.001 <= gap["high"] and gap["low"] > 0


def _row(theta, seed, outcome, lifetime, q=0.0, q_err=0.0, start="rest", cap=10.0):
    """A row of read_records (a plain-scene run), for the tables built from rows."""
    return {"law": "normal", "start": start, "scene": "plain", "theta": theta, "seed": seed,
            "outcome": outcome, "lifetime": lifetime, "cap": cap, "q_sat": q,
            "q_sat_err": q_err, "wall_time": 1.0, "perturbations": None, "model": 1}


def test_per_theta_errors_are_standard_errors_of_the_runs():
    # four deaths at 1, 2, 3 and 6 s: mean 3 s, sample variance (4 + 1 + 0 + 9) / 3, so the
    # standard error of the mean death time is sqrt(14 / 3) / 2 (exact to round-off)
    rows = [_row(0.012, s, "died", t) for s, t in enumerate((1.0, 2.0, 3.0, 6.0), 1)]
    # two live runs whose fluxes scatter more than their own errors say: the error of
    # their mean is the scatter, std(ddof=1) / sqrt(2) = 0.001
    rows += [_row(0.012, 5, "alive", 10.0, q=0.002, q_err=1e-5),
             _row(0.012, 6, "alive", 10.0, q=0.004, q_err=3e-5)]
    # at 0.013 two live runs that agree better than their errors: the mean error within a
    # run (0.003) is the larger; at 0.014 one live run keeps its own error, and its one
    # death gives no spread (NaN)
    rows += [_row(0.013, 1, "alive", 10.0, q=0.0050, q_err=0.002),
             _row(0.013, 2, "alive", 10.0, q=0.0051, q_err=0.004),
             _row(0.014, 1, "alive", 10.0, q=0.006, q_err=0.0007),
             _row(0.014, 2, "died", 0.5)]
    table = {t["theta"]: t for t in survival.per_theta(rows)}
    a, b, c = table[0.012], table[0.013], table[0.014]
    assert (a["died"], a["mean_death"]) == (4, pytest.approx(3.0, rel=1e-12))
    assert a["mean_death_err"] == pytest.approx(math.sqrt(14 / 3) / 2, rel=1e-12)
    assert a["q_alive"] == pytest.approx(0.003, rel=1e-12)
    assert a["q_alive_err"] == pytest.approx(0.001, rel=1e-9)
    assert b["q_alive_err"] == pytest.approx(0.003, rel=1e-12)
    assert math.isnan(b["mean_death_err"]) and math.isnan(b["mean_death"])
    assert c["q_alive_err"] == 0.0007 and math.isnan(c["mean_death_err"])
    # the jump verdict's margin is built on q_alive_err: the table and the markdown agree
    assert "3.00 +- 1.08 (4)" in survival.markdown([a])


def test_the_hysteresis_is_rest_minus_saltating():
    # from rest every run dies below 0.014 and lives from 0.014 (theta_50 in the gap: 0.0135);
    # the saltating states live from 0.011 (0.0105): the saltating state lives to the cap
    # 0.003 lower than a resting bed ignites, a positive gap. The outcomes separate, so
    # every resample gives the same gap: its interval is the gap itself (to round-off).
    from saltation.analysis.reports import statistics as statistics_report

    rows = [_row(t, s, "alive" if t >= 0.014 else "died", 10.0 if t >= 0.014 else 0.4,
                 q=0.002 * (t >= 0.014), q_err=1e-4 * (t >= 0.014))
            for t in (0.012, 0.013, 0.014, 0.015) for s in (1, 2, 3)]
    rows += [_row(t, s, "alive" if t >= 0.011 else "died", 5.0 if t >= 0.011 else 2.0,
                  q=0.001 * (t >= 0.011), q_err=1e-4 * (t >= 0.011), start="saltating",
                  cap=5.0)
             for t in (0.009, 0.010, 0.011, 0.012) for s in (1, 2, 3)]
    num = statistics_report.numbers(rows)
    assert num["groups"]["normal/rest"]["share_fit"]["theta_50"] == pytest.approx(0.0135,
                                                                                  abs=1e-12)
    assert num["groups"]["normal/saltating"]["share_fit"]["theta_50"] == pytest.approx(
        0.0105, abs=1e-12)
    h = num["hysteresis"]["normal"]
    assert h["gap"] == pytest.approx(0.003, abs=1e-12)
    assert h["low"] == pytest.approx(0.003, abs=1e-12) and h["high"] == pytest.approx(
        0.003, abs=1e-12)
    assert "theta_50 of the saltating state = 0.0030" in statistics_report.page(rows, num)


@pytest.fixture(scope="module")
def finished_run(bed_file, tmp_path_factory):
    """A real run's result (0.02 s at theta = 0.1 from rest), whose attributes the record
    tests then edit into the cases they need."""
    from saltation.simulation import check_run, run

    out = tmp_path_factory.mktemp("record") / "run.h5"
    run(check_run(bed_file, "plain", 0.02, 1, out, theta=0.1, dump=False,
                  checkpoint_interval=0), quiet=True)
    return out


def _as_if(run_h5, out, **attrs):
    """A copy of the result ``run_h5`` at ``out`` with some attributes changed."""
    import shutil

    import h5py

    shutil.copy(run_h5, out)
    with h5py.File(out, "a") as h5:
        h5.attrs.update(attrs)
    return out


def test_the_record_of_a_run_that_died_and_of_one_alive_at_the_cap(finished_run, tmp_path):
    from saltation.analysis.run.results import summarise

    # died: last active at 0.37 s, stopped once transport had stayed dead (at 0.57 s), far
    # before its cap of 10 s: the lifetime is the settle time, not the time simulated, and
    # its flux is none (whatever the series held before it died)
    died = _as_if(finished_run, tmp_path / "died.h5", settled=True, settle_time=0.37,
                  duration_simulated=0.57, duration_requested=10.0)
    r = survival.record(died, "rest")
    assert (r["outcome"], r["lifetime"], r["cap"]) == ("died", 0.37, 10.0)
    assert (r["q_sat"], r["q_sat_err"], r["duration_simulated"]) == (0.0, 0.0, 0.57)
    assert (r["theta"], r["seed"], r["scene"], r["start"]) == (0.1, 1, "plain", "rest")
    # the record says which model made it: the run's own stamp, the code's version now
    from saltation.provenance import MODEL_VERSION

    assert r["versions"]["model"] == MODEL_VERSION and "source" in r["versions"]
    # what the writer writes, the reader takes: every field within the record schema
    from saltation.readers import read_record

    survival.write_record(died, "rest", tmp_path / "died.json")
    again = read_record(tmp_path / "died.json")  # NaN (the wind after its first second) too
    assert json.dumps(again, sort_keys=True) == json.dumps(r, sort_keys=True)
    # alive at its end, a whole callback step short of the cap (within 1 %): censored at
    # the cap, with the saturated flux of its series
    alive = _as_if(finished_run, tmp_path / "alive.h5", settled=False,
                   settle_time=float("nan"), duration_simulated=9.95, duration_requested=10.0)
    r = survival.record(alive, "rest")
    assert (r["outcome"], r["lifetime"], r["cap"]) == ("alive", 10.0, 10.0)
    assert r["q_sat"] == summarise(alive)["q_sat"] and r["q_sat"] > 0
    # alive but stopped 1.5 % short of the cap: no sample of a lifetime
    early = _as_if(finished_run, tmp_path / "early.h5", settled=False,
                   settle_time=float("nan"), duration_simulated=9.85, duration_requested=10.0)
    with pytest.raises(ValueError, match="stopped at 9.850 s with transport alive"):
        survival.record(early, "rest")
    # as a sample of the saturated flux (records: [flux]) the early stop is the precision
    # stop: accepted, alive, and it lived as long as it ran
    r = survival.record(early, "flux")
    assert (r["start"], r["outcome"], r["lifetime"]) == ("flux", "alive", 9.85)
    assert r["q_sat"] == summarise(early)["q_sat"]
    survival.write_record(early, "flux", tmp_path / "flux.json")  # profiles and bed too
    assert read_record(tmp_path / "flux.json")["bed"] == json.loads(json.dumps(r["bed"]))
    # and it keeps its steady-state profiles (claims 5 and 6 over seeds) and its bed against
    # time (bed depletion), in JSON; a lifetime record keeps neither
    prof = json.loads(json.dumps(r))["profiles"]
    n = len(prof["wind_heights_D"])
    assert n > 10 and len(prof["u_over_u_star"]) == n and len(prof["tau_g_over_stress"]) == n - 1
    assert prof["dump_frames"] == 0 and prof["concentration"] == []  # run without a dump
    # the wind grows with height above the bed, to a log-law value of order 10 u* at 20 D
    u = np.interp(20.0, prof["wind_heights_D"], prof["u_over_u_star"])
    assert 5.0 < u < 25.0
    assert len(r["bed"]["time_s"]) == len(r["bed"]["h_grain_D"]) > 0
    assert 1.0 < r["bed"]["h_grain_D"][0] < 5.0  # the two-layer bed on its floor (in D)
    assert "profiles" not in survival.record(alive, "rest")


def test_a_record_keeps_the_wind_diagnostics_of_its_first_second_and_the_rest():
    # a state whose wind is clipped in every slab for its first second and never after:
    # the two means say so exactly (the check of a saltating state carried to a lower theta)
    t = np.arange(0, 3.0, 0.25)
    clipped = np.where(t < 1.0, 1.0, 0.0)
    w = survival.wind_summary(t, clipped, 0.5 + 0 * t, 2.0 + t)
    assert (w["clipped_fraction_first"], w["clipped_fraction_rest"]) == (1.0, 0.0)
    assert w["tau_bed_ratio_first"] == 0.5 and w["first_s"] == 1.0
    assert w["u_5D_first"] == pytest.approx(2.375) and w["u_5D_rest"] == pytest.approx(3.875)


def test_bed_series_samples_the_surface_every_tenth_of_a_second_in_diameters():
    # wind updates every 0.01 s over 1 s, a surface falling by one D per second: eleven
    # samples 0.1 s apart (the first and last update included), in D, exact
    from saltation.analysis.run.profiles import bed_series

    D = 2e-4
    t = np.round(np.arange(0.0, 1.0 + 1e-9, 0.01), 10)
    b = bed_series(t, (3.0 - t) * D, (3.1 - t) * D, D)
    assert b["time_s"] == pytest.approx(np.arange(0.0, 1.01, 0.1), abs=1e-9)
    assert b["h_grain_D"] == pytest.approx(3.0 - np.array(b["time_s"]), abs=1e-9)
    assert b["h0_D"] == pytest.approx(3.1 - np.array(b["time_s"]), abs=1e-9)
    assert bed_series([], [], [], D) == {"time_s": [], "h_grain_D": [], "h0_D": []}


def test_every_row_says_its_box_width_and_grains():
    # the committed records of the normal law from rest: the default box (250 D, 500
    # grains) on every row of the table, as the finite-size study needs (issue 25)
    root = Path(__file__).resolve().parents[1]
    rows = survival.read_records([root / "studies/statistics/normal_rest/records"])
    assert rows and {(r["box_width"], r["n_grains"]) for r in rows} == {(250.0, 500)}
    lines = survival.csv_text(rows).splitlines()
    head = lines[0].split(",")
    assert head[-3:] == ["box_width", "n_grains", "model"]
    assert all(line.split(",")[-3:-1] == ["250", "500"] for line in lines[1:])


def test_an_optimum_at_the_scans_end_says_which_end():
    # two thirds alive at every theta (alive, dead, alive at 0.010, 0.011, 0.012): the
    # likelihood is best with theta_50 as far below the thetas run as the scan goes, its
    # low end; one third alive (dead, alive, dead): its high end; a rising share: neither
    theta = [0.010, 0.011, 0.012] * 5
    low = survival.profile_interval(theta, [1, 0, 1] * 5)
    high = survival.profile_interval(theta, [0, 1, 0] * 5)
    mid = survival.profile_interval(theta, [0, 0, 1] * 5)
    assert (low["at_end"], high["at_end"], mid["at_end"]) == ("low", "high", False)
    from saltation.analysis.reports.statistics.write import _profile

    assert _profile(low).startswith("below ") and _profile(high).startswith("above ")


def test_a_perturbed_run_that_only_kicks_is_not_sustained():
    """In the perturb scene the kicks keep every run 'alive' by the settle rule; sustained
    transport needs a flux above the threshold (1e-4 / T) as well."""
    p = {"settle_flux_threshold": 1e-4, "system_thickness": 0.25}
    kicks = {"outcome": "alive", "scene": "perturb", "q_sat": 2e-5, "parameters": p}
    moving = kicks | {"q_sat": 0.009}
    assert not survival.sustained(kicks) and survival.sustained(moving)
    assert not survival.sustained(moving | {"q_sat": 3.9e-4})  # below 1e-4 / 0.25
    assert survival.sustained(kicks | {"scene": "plain"})  # the plain scene: the outcome
    assert not survival.sustained(moving | {"outcome": "died"})
    rows, _ = survival.edge_of_records([kicks | {"start": "rest", "theta": 0.03},
                                        moving | {"start": "rest", "theta": 0.04}],
                                       "rest", "perturb")
    assert [r["outcome"] for r in rows] == ["died", "alive"]
