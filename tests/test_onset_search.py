"""The adaptive onset search (analysis/survival/onset_search.py) and the profile-likelihood
interval it stops on (survival.profile_interval), on synthetic outcomes whose law is known."""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from saltation.analysis.survival import onset_search
from saltation.analysis import survival
from saltation.study_config import record_files, validate

ROOT_CONFIG = Path(__file__).resolve().parents[1] / "config"

TRUE_T50, TRUE_W = 0.0145, 0.0007  # the normal law's fit from rest (docs/statistics/)
CONFIG = {"thetas": [0.010, 0.012, 0.014, 0.016, 0.018, 0.020], "seeds": [1, 2, 3, 4],
          "search": {}}


def _world(seed):
    """Outcomes of a logistic law, fixed per (theta, seed) and world: a run asked for twice
    gives the same answer, as a record does."""
    def alive(theta, s):
        u = np.random.default_rng([seed, round(theta * 1e6), s]).random()
        return bool(u < 1.0 / (1.0 + math.exp(-(theta - TRUE_T50) / TRUE_W)))
    return alive


def _search(config, alive, rounds=100):
    seen = {}
    for _ in range(rounds):
        todo, why = onset_search.next_runs(config, seen)
        if not todo:
            return seen, why
        assert not set(todo) & set(seen), "a round asked again for a run already made"
        seen.update({r: alive(*r) for r in todo})
    raise AssertionError("the search did not end")


def test_the_coarse_pass_comes_first_and_then_the_bracket():
    todo, why = onset_search.next_runs(CONFIG, {})
    assert len(todo) == 24 and "coarse pass" in why
    # every start died: the search looks one coarse step higher, with the coarse seeds
    dead = {(t, s): False for t in CONFIG["thetas"] for s in CONFIG["seeds"]}
    todo, why = onset_search.next_runs(CONFIG, dead)
    assert todo == [(0.022, s) for s in (1, 2, 3, 4)] and "higher" in why
    lives = {k: True for k in dead}
    assert onset_search.next_runs(CONFIG, lives)[0] == [(0.008, s) for s in (1, 2, 3, 4)]
    # still all alive at 0.008: the next step is twice as long (0.004), then it would pass
    # 0: halved towards it (0.002)
    lives.update({(0.008, s): True for s in (1, 2, 3, 4)})
    assert onset_search.next_runs(CONFIG, lives)[0] == [(0.004, s) for s in (1, 2, 3, 4)]
    lives.update({(0.004, s): True for s in (1, 2, 3, 4)})
    assert onset_search.next_runs(CONFIG, lives)[0] == [(0.002, s) for s in (1, 2, 3, 4)]
    dead.update({(0.022, s): False for s in (1, 2, 3, 4)})
    assert onset_search.next_runs(CONFIG, dead)[0] == [(0.026, s) for s in (1, 2, 3, 4)]


def test_later_rounds_bracket_theta_50_on_the_fine_grid_with_new_seeds():
    outcomes = {(t, s): t > 0.0145 or (t == 0.014 and s <= 2)
                for t in CONFIG["thetas"] for s in CONFIG["seeds"]}
    fit = onset_search.estimate(outcomes)
    todo, _ = onset_search.next_runs(CONFIG, outcomes)
    below = round(math.floor(fit["theta_50"] / 0.001 + 1e-9) * 0.001, 9)
    assert below <= fit["theta_50"] < below + 0.001
    # a round of four: two runs at each fine-grid point on both sides of theta_50, each
    # with the smallest seed not yet run there
    assert sorted(t for t, _ in todo) == [below] * 2 + [round(below + 0.001, 9)] * 2
    for t in {t for t, _ in todo}:
        used = {s for (tt, s) in outcomes if tt == t}
        new = sorted(s for tt, s in todo if tt == t)
        assert new == sorted(set(range(1, len(used) + 3)) - used)[:2]


def test_the_search_reaches_the_target_within_its_budget_and_covers_the_truth():
    # the target: a 95 % interval no wider than 0.0012 from at most 80 runs. In
    # five synthetic worlds of the normal law the search meets it in four (40 - 64 runs;
    # world 2 ends at max_runs = 80: the budget is tight), and the final interval covers
    # the true theta_50 in four of five. A search that stops once the interval is narrow
    # covers less often than 95 % (optional stopping: 8 of worlds 1 - 10 here, world 4
    # misses); a search that stopped at the first narrow interval (28 runs in world 4)
    # or placed its runs far from theta_50 fails this
    done = covered = 0
    for world in range(1, 6):
        seen, why = _search(CONFIG, _world(world))
        fit = onset_search.estimate(seen)
        assert len(seen) <= 80
        done += why.startswith("done") and onset_search.interval_width(fit) <= 0.0012
        covered += fit["theta_50_low"] <= TRUE_T50 <= fit["theta_50_high"]
    assert done >= 4 and covered >= 4


def _profile_fits(seeds_per_theta: int, seed: int, n: int = 200):
    """n profile fits of fixed grids (CONFIG's thetas x seeds_per_theta) drawn from the
    logistic law with TRUE_T50 and TRUE_W."""
    rng = np.random.default_rng(seed)
    theta = np.repeat(np.array(CONFIG["thetas"]), seeds_per_theta)
    p = 1.0 / (1.0 + np.exp(-(theta - TRUE_T50) / TRUE_W))
    return [survival.profile_interval(theta, rng.random(theta.size) < p) for _ in range(n)]


@pytest.mark.slow  # 200 fits: about 8 s idle
def test_the_profile_interval_covers_the_truth_about_95_percent_of_the_time():
    # 200 fixed grids of 6 theta x 8 seeds from the logistic law: the profile-likelihood
    # interval should cover the true theta_50 in 95 % of them; 200 samples give a standard
    # error of 1.5 points, so 88 - 100 % passes and a 68 % interval (chi2 1.0 instead of
    # 3.84) or the per-theta bootstrap's narrowness on few seeds would fail
    fits = _profile_fits(8, seed=7)
    covered = sum(f["low"] <= TRUE_T50 <= f["high"] for f in fits)
    assert 0.88 <= covered / 200 <= 1.0


@pytest.mark.slow  # 200 fits: about 8 s idle
def test_the_width_interval_covers_the_true_width_nearly_95_percent_of_the_time():
    # as above for w, theta_50 free (what the finite-size report compares across box
    # widths), 200 grids of 6 theta x 16 seeds. A likelihood-ratio interval of a scale
    # undercovers when the thetas are 3 w apart: measured 86 - 89 % (seeds 11 - 13), so
    # the bounds are 80 - 97 %: the chi2 cut not halved (a 99.5 % interval) covers 99 %,
    # a 68 % cut 63 %, and both fail
    fits = _profile_fits(16, seed=11)
    assert all(f["width_low"] <= f["width"] <= f["width_high"] for f in fits)
    covered = sum(f["width_low"] <= TRUE_W <= f["width_high"] for f in fits)
    assert 0.80 <= covered / 200 <= 0.97


def test_separated_outcomes_never_stop_the_search():
    # every start below 0.014 died, every one from 0.014 on lived: the width of the
    # transition is unknown (the likelihood is best for a width of 0), so the interval,
    # which then spans only the gap, must not end the search
    outcomes = {(t, s): t >= 0.014 for t in (0.012, 0.013, 0.014, 0.015) for s in range(4)}
    fit = onset_search.estimate(outcomes)
    assert fit["theta_50_high"] - fit["theta_50_low"] < 0.0012  # the gap alone
    assert onset_search.interval_width(fit) == math.inf
    todo, why = onset_search.next_runs(dict(CONFIG, thetas=[0.012, 0.014], seeds=[0, 1]),
                                       outcomes)
    assert todo and {t for t, _ in todo} == {0.013, 0.014}


def test_the_workflow_asks_for_the_next_round_from_the_records_present(tmp_path, write_record):
    config = validate({"thetas": [0.012, 0.014], "seeds": [1, 2], "duration": 1.0,
                       "dump": False, "records": ["rest"],
                       "search": {"max_runs": 6, "min_runs": 4}})
    first = record_files(config, tmp_path)
    assert sorted(first) == sorted(f"records/rest/plain/theta{t}/seed{s}.json"
                                   for t in ("0.012", "0.014") for s in (1, 2))
    for path, alive in zip(sorted(first), [False, False, True, False]):
        write_record(tmp_path / path, theta=float(path.split("theta")[1].split("/")[0]),
                     seed=int(path.split("seed")[1].split(".")[0]),
                     outcome="alive" if alive else "died")
    after = record_files(config, tmp_path)
    new = sorted(set(after) - set(first))
    assert set(first) <= set(after) and len(new) == 2  # max_runs 6: two more
    assert onset_search.read_outcomes(tmp_path)[(0.014, 1)] is True


def test_the_replay_looks_runs_up_and_stops_where_the_grid_ends():
    alive = _world(4)
    grid = {(t, s): alive(t, s) for t in np.round(np.arange(0.010, 0.0205, 0.001), 9)
            for s in range(1, 21)}
    config = dict(CONFIG, search={"max_runs": len(grid)})
    rep = onset_search.replay(grid, config)
    assert rep["runs"] <= 80 and not rep["exhausted"]
    assert onset_search.interval_width(rep["fit"]) <= 0.0012
    # with two seeds per theta it asks for a third somewhere: the replay ends there
    short = {k: a for k, a in grid.items() if k[1] <= 2}
    config2 = dict(CONFIG, seeds=[1, 2])
    assert onset_search.replay(short, config2)["exhausted"]


@pytest.mark.parametrize("extra, message", [
    ("scenes: [plain, lift]\n", "runs one scene"),
    ("records: [rest, saltating]\n", "records its runs from rest"),
    ("lifetime: {from_theta: 0.012, thetas: [0.011], duration: 1.0}\n",
     "records its runs from saltating"),
    ("continuation: {from_theta: 0.012, thetas: [0.011]}\n", "no continuation"),
    ("search: {min_runs: 90}\n", "more than max_runs"),
    ("search: {batch: 0}\n", "search/batch"),
])
def test_a_search_config_it_cannot_run_is_refused_in_one_line(tmp_path, capsys, extra,
                                                               message):
    from saltation.cli import main

    body = "thetas: [0.012, 0.014]\nseeds: [1, 2]\nduration: 1.0\nrecords: [rest]\n"
    if not extra.startswith("search"):
        body += "search: {}\n"
    if extra.startswith("records"):
        body = body.replace("records: [rest]\n", "")
    path = tmp_path / "s.yaml"
    path.write_text(body + extra)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1, err


def test_a_search_of_the_lift_scene_plans_and_reads_lift_records_only(tmp_path, write_record):
    # a search from rest of one scene other than plain (issue 38: perturb and lift):
    # its records sit under that scene, and the plain scene's in the folder do not count
    config = validate({"thetas": [0.012, 0.014], "seeds": [1, 2], "duration": 1.0,
                       "dump": False, "records": ["rest"], "scenes": ["lift"],
                       "search": {"max_runs": 6, "min_runs": 4}})
    write_record(tmp_path / "records/rest/plain/theta0.012/seed1.json", outcome="alive")
    first = record_files(config, tmp_path)
    assert sorted(first) == sorted(f"records/rest/lift/theta{t}/seed{s}.json"
                                   for t in ("0.012", "0.014") for s in (1, 2))
    assert onset_search.outcomes_of(config, tmp_path) == {}
    write_record(tmp_path / first[0], scene="lift")
    assert onset_search.outcomes_of(config, tmp_path) == {(0.012, 1): False}


def test_a_search_of_the_saltating_state_plans_lifetime_records(tmp_path, write_record):
    # with a lifetime block the coarse pass is the lifetime thetas x seeds, its records
    # those of the saltating starts; records from rest in the folder do not count
    config = validate({"thetas": [0.03], "seeds": [1, 2], "duration": 2.0, "dump": False,
                       "records": ["saltating"], "search": {"max_runs": 8, "min_runs": 4},
                       "lifetime": {"from_theta": 0.03, "thetas": [0.012, 0.014],
                                    "duration": 10.0}})
    write_record(tmp_path / "records/rest/plain/theta0.012/seed1.json", outcome="alive")
    first = record_files(config, tmp_path)
    assert sorted(first) == sorted(f"records/saltating/plain/theta{t}/seed{s}.json"
                                   for t in ("0.012", "0.014") for s in (1, 2))
    assert onset_search.read_outcomes(tmp_path, "saltating") == {}


def test_a_flux_study_plans_flux_records_of_its_runs_from_rest(tmp_path):
    # records: [flux] (the flux-law studies): one record per run from rest, under flux/
    config = validate({"thetas": [0.05, 0.1], "seeds": [1, 2], "duration": 30.0,
                       "dump": False, "records": ["flux"],
                       "parameters": {"flux_precision": 0.03}})
    assert sorted(record_files(config, tmp_path)) == sorted(
        f"records/flux/plain/theta{t}/seed{s}.json" for t in ("0.05", "0.1") for s in (1, 2))


def test_the_cost_is_the_records_cpu_time_and_the_runs_left_at_its_mean(tmp_path, write_record):
    # two records of 1800 and 5400 s: 2 CPU h spent, a mean of 1 h per run; max_runs 6:
    # at most 4 runs, 4 h, still to go (0 once the search is done)
    config = validate({"thetas": [0.012], "seeds": [1, 2], "duration": 1.0, "dump": False,
                       "records": ["rest"], "search": {"max_runs": 6, "min_runs": 4}})
    for seed, wall in ((1, 1800.0), (2, 5400.0)):
        write_record(tmp_path / f"records/rest/plain/theta0.012/seed{seed}.json", seed=seed,
                     wall_time=wall)
    assert onset_search.cost(tmp_path, 2, config, done=False) == pytest.approx((2.0, 4.0))
    assert onset_search.cost(tmp_path, 2, config, done=True) == pytest.approx((2.0, 0.0))
    spent, left = onset_search.cost(tmp_path / "none", 0, config, done=False)
    assert spent == 0.0 and math.isnan(left)


def test_the_status_of_a_fixed_design_counts_its_planned_runs(tmp_path, monkeypatch,
                                                             write_record):
    # a config without ``search`` (long caps): 2 theta x 2 seeds planned, one record of
    # 3600 s: "1 of 4 runs", 1 CPU h spent and 3 still to go at that mean
    import yaml

    monkeypatch.chdir(tmp_path)
    path = tmp_path / "config" / "finite_size" / "long.yaml"
    path.parent.mkdir(parents=True)
    path.write_text(yaml.safe_dump({
        "name": "long", "thetas": [0.03], "seeds": [1, 2], "duration": 2.0, "dump": False,
        "records": ["saltating"], "lifetime": {"from_theta": 0.03, "thetas": [0.01, 0.011],
                                               "duration": 30.0}}))
    write_record(tmp_path / "studies/finite_size/long/records/saltating/plain/theta0.01/"
                 "seed1.json", start="saltating", theta=0.01, lifetime=3.0, cap=30.0,
                 wall_time=3600.0)
    row = onset_search.status([path]).splitlines()[2]
    assert "| finite_size/long | 1 |" in row and "a fixed design: 1 of 4 runs |" in row
    assert row.endswith("| 1.00 | 3.0 |")


def test_a_search_with_a_missing_profile_is_refused_before_any_run(tmp_path, capsys):
    """`onset_search run CONFIG --profile P` with no Snakemake profile at P: exit 2, one
    line naming it, no study folder made."""
    config = ROOT_CONFIG / "three_d" / "rest_Lz2.yaml"
    folder = tmp_path / "study"
    assert onset_search.main(["run", str(config), "--folder", str(folder), "--profile",
                              str(tmp_path / "nowhere")]) == 2
    err = capsys.readouterr().err
    assert "no Snakemake profile at" in err and err.count("\n") == 1
    assert not folder.exists()
