"""The adaptive onset search: runs placed where they decide theta_50.

theta_50 is where half of the starts are still transporting at the cap (the logistic fit
of survival.profile_interval): starts from rest, or, with a `lifetime` block in the
config, the saturated state of each seed's run at lifetime/from_theta continued at lower
theta. A fixed grid spends most of its runs far from it, where every start dies or every
start lives. The search instead:

1. runs the config's ``thetas`` (or ``lifetime/thetas``) x ``seeds`` (the coarse pass: a
   few seeds on a coarse grid across the band);
2. while the outcomes do not bracket a share of 1/2, adds the coarse seeds beyond the side
   that lacks it (all alive: lower; all dead: higher), one coarse step, then two, four...
   (halving towards 0 where a step would reach it);
3. then, round by round, puts ``batch`` new runs on the two points of the fine grid
   (``fine_step``) that bracket the running theta_50, half on each, each with the
   smallest seed not yet run at that theta,
4. until the 95 % interval of theta_50 is at most ``target_width`` wide (and the study
   has at least ``min_runs`` runs), or it has ``max_runs`` runs.

The interval is the profile-likelihood one (survival.profile_interval): honest for a few
runs per theta, where a per-theta bootstrap is too narrow. The plan is a function of the
records present, so a
killed search, run again here or on another machine from the committed records, goes on
exactly where it stopped. The workflow owns it: with a ``search`` block in the study
config, the `records` target of the Snakefile asks for the next round's records
(study_config.record_files), and ``python -m saltation.analysis.survival.onset_search run CONFIG``
(``make sensitivity``) calls `snakemake records` round after round until the plan is empty.

    python -m saltation.analysis.survival.onset_search run config/sensitivity/NAME.yaml
    python -m saltation.analysis.survival.onset_search status config/sensitivity/*.yaml
    python -m saltation.analysis.survival.onset_search replay studies/statistics/normal_rest
"""
from __future__ import annotations

import argparse
import math
import subprocess
import sys
from pathlib import Path

import numpy as np

from saltation.analysis import survival
from saltation.parameters import ConfigError, exits_on_bad_input
from saltation.readers import read_record

# the search block of a study config (study_config.schema)
SCHEMA = {
    "type": "object", "additionalProperties": False,
    "description": "adaptive onset search (analysis/survival/onset_search.py) of one scene from rest, "
                   "or of the saltating state with a lifetime block: after the coarse pass "
                   "(thetas x seeds), rounds of runs where they decide theta_50",
    "properties": {
        "fine_step": {"type": "number", "exclusiveMinimum": 0, "default": 0.001,
                      "description": "the grid of the later rounds (Shields number); default "
                                     "0.001, the spacing of the statistics studies"},
        "target_width": {"type": "number", "exclusiveMinimum": 0, "default": 0.0012,
                         "description": "stop once the 95 % interval of theta_50 is this "
                                        "narrow (Shields number); default: the sensitivity study's"},
        "min_runs": {"type": "integer", "minimum": 1, "default": 40,
                     "description": "never stop before this many runs: a few runs that "
                                    "nearly separate in theta give a best width near 0 and "
                                    "an interval that is narrow by chance (seen in the "
                                    "synthetic tests at 28 runs)"},
        "max_runs": {"type": "integer", "minimum": 1, "default": 80,
                     "description": "stop at this many runs (the coarse pass included)"},
        "batch": {"type": "integer", "minimum": 1, "default": 4,
                  "description": "runs per round (two per core on this 2-core machine)"},
    },
}

DEFAULTS = {k: v["default"] for k, v in SCHEMA["properties"].items()}


def settings(config: dict) -> dict:
    """The config's search block with its defaults filled in."""
    return DEFAULTS | dict(config.get("search") or {})


def start_of(config: dict) -> str:
    """What a search config searches: "rest" (its thetas are runs from rest) or
    "saltating" (with a `lifetime` block: its lifetime thetas continue each seed's
    saturated state at lifetime/from_theta)."""
    return "saltating" if config.get("lifetime") else "rest"


def scene_of(config: dict) -> str:
    """The scene a search config's runs use: its one scene from rest (plain, perturb or
    lift), or the lifetime block's scene for the saltating state."""
    if start_of(config) == "saltating":
        return config["lifetime"].get("scene", "plain")
    return config["scenes"][0]


def outcomes_of(config: dict, folder) -> dict:
    """{(theta, seed): alive} of the records a search config has in its study ``folder``."""
    return read_outcomes(folder, start_of(config), scene_of(config))


def coarse_thetas(config: dict) -> list[float]:
    """The thetas of the coarse pass: the config's, or its lifetime block's."""
    return list(config["lifetime"]["thetas"] if start_of(config) == "saltating"
                else config["thetas"])


def _key(theta: float) -> float:
    return round(float(theta), 9)


def estimate(outcomes: dict) -> dict:
    """theta_50 with its 95 % profile-likelihood interval (survival.profile_interval) from
    {(theta, seed): alive}: {theta_50, theta_50_low, theta_50_high, width, open_low,
    open_high, n_outcomes, separated}."""
    theta = np.array([t for t, _ in outcomes], dtype=float)
    alive = np.array(list(outcomes.values()), dtype=bool)
    fit = survival.profile_interval(theta, alive)
    return {"theta_50": fit["theta_50"], "theta_50_low": fit["low"],
            "theta_50_high": fit["high"], "width": fit["width"], "open_low": fit["open_low"],
            "open_high": fit["open_high"], "n_outcomes": int(theta.size),
            "separated": survival.separated(theta, alive)}


def interval_width(fit: dict) -> float:
    """The width of theta_50's 95 % interval; infinite while the interval is open (the
    outcomes do not yet bound it on one side) or the outcomes separate completely (every
    death below every survivor: the best width is then 0 and the interval only the gap
    between them, which says nothing of how wide the transition is)."""
    if (not math.isfinite(fit["theta_50"]) or fit["open_low"] or fit["open_high"]
            or fit["separated"]):
        return math.inf
    return fit["theta_50_high"] - fit["theta_50_low"]


def next_runs(config: dict, outcomes: dict) -> tuple[list[tuple[float, int]], str]:
    """The next round of the search, [(theta, seed)], and why (a sentence); an empty list
    when the search is done. ``outcomes``: {(theta, seed): alive at the cap} so far."""
    s = settings(config)
    outcomes = {(_key(t), int(sd)): bool(a) for (t, sd), a in outcomes.items()}
    coarse = [(_key(t), int(sd)) for t in coarse_thetas(config) for sd in config["seeds"]]
    missing = [c for c in coarse if c not in outcomes]
    if missing:
        return missing, f"the coarse pass ({len(coarse) - len(missing)} of {len(coarse)} done)"
    n = len(outcomes)
    if n >= s["max_runs"]:
        return [], f"stopped at max_runs = {s['max_runs']}"
    left = s["max_runs"] - n
    theta = np.array([t for t, _ in outcomes])
    alive = np.array(list(outcomes.values()))
    shares = {float(t): alive[theta == t].mean() for t in np.unique(theta)}
    if not min(shares.values()) < 0.5 < max(shares.values()):
        grid = sorted(_key(t) for t in coarse_thetas(config))
        step = min(np.diff(grid), default=s["fine_step"])
        # the step doubles with every theta already added on that side: a band far from
        # the coarse grid is reached in a few rounds, not one coarse step per round
        if min(shares.values()) >= 0.5:  # everything lives: look lower
            k = sum(t < grid[0] for t in shares)
            t_new, side = min(shares) - step * 2**k, "lower"
            if t_new <= 0:
                t_new = min(shares) / 2  # halve towards 0
        else:  # everything dies: look higher
            k = sum(t > grid[-1] for t in shares)
            t_new, side = max(shares) + step * 2**k, "higher"
        t_new = _key(t_new)
        if t_new < 1e-4:
            return [], "every start lives down to theta = 1e-4: no onset to find"
        return ([(t_new, int(sd)) for sd in config["seeds"]][:left],
                f"the outcomes do not bracket 1/2 yet: {side}, at {t_new:g}")
    fit = estimate(outcomes)
    width = interval_width(fit)
    if width <= s["target_width"] and n >= s["min_runs"]:
        return [], (f"done: theta_50 = {fit['theta_50']:.5f} ({fit['theta_50_low']:.5f} - "
                    f"{fit['theta_50_high']:.5f}), width {width:.5f} <= {s['target_width']:g}"
                    f" from {n} runs")
    fine = s["fine_step"]
    below = _key(math.floor(fit["theta_50"] / fine + 1e-9) * fine)
    points = [below, _key(below + fine)]
    runs = []
    for i in range(min(s["batch"], left)):
        t = points[i % 2]
        used = {sd for (tt, sd) in outcomes if tt == t} | {sd for (tt, sd) in runs if tt == t}
        runs.append((t, min(set(range(1, len(used) + 2)) - used)))
    short = (f"> {s['target_width']:g}" if width > s["target_width"]
             else f"<= {s['target_width']:g} but only {n} of min_runs = {s['min_runs']} runs")
    return runs, (f"theta_50 = {fit['theta_50']:.5f} ({fit['theta_50_low']:.5f} - "
                  f"{fit['theta_50_high']:.5f}), width {width:.5f} {short}: "
                  f"{len(runs)} runs at {points[0]:g} and {points[1]:g}")


def read_outcomes(folder, start: str = "rest", scene: str = "plain") -> dict:
    """{(theta, seed): alive} of a study folder's records of runs from ``start`` (rest, or
    saltating: the lifetime runs) of ``scene``, alive as survival.sustained reads it (in
    the perturb scene: with a flux at the cap); a record that fails the schema
    (read_record: empty, cut short, an outcome neither died nor alive) is named, not
    counted."""
    out = {}
    for f in sorted(Path(folder).glob(f"records/{start}/{scene}/theta*/seed*.json")):
        r = read_record(f)
        out[(_key(r["theta"]), int(r["seed"]))] = survival.sustained(r)
    return out


def plan(config: dict, folder=".") -> list[tuple[float, int]]:
    """The runs the search asks for next, given the records in ``folder``."""
    return next_runs(config, outcomes_of(config, folder))[0]


def study_folder(config_path) -> Path:
    """Where a search config's study lives: studies/<its folder under config/>/<name>."""
    path = Path(config_path)
    return Path("studies") / path.parent.name / path.stem


DEFAULT_PROFILE = "workflow/profiles/default"


def run(config_path, cores: int = 1, folder=None, snakemake=None,
        profile: str = DEFAULT_PROFILE) -> int:
    """Round after round: `snakemake records` for the runs the plan asks for, until the
    plan is empty. ``profile``: the Snakemake workflow profile (workflow/profiles/slurm
    submits each run as a SLURM job; ``cores`` is then how many run at once). Returns 0,
    or the exit code of a failed round."""
    from saltation.study_config import load_and_validate

    if not (Path(profile) / "config.yaml").is_file():
        raise ConfigError(f"no Snakemake profile at {profile} (no config.yaml there): give "
                          "workflow/profiles/default or workflow/profiles/slurm")
    config = load_and_validate(config_path)
    folder = Path(folder) if folder else study_folder(config_path)
    folder.mkdir(parents=True, exist_ok=True)
    snakemake = snakemake or str(Path(sys.executable).with_name("snakemake"))
    rounds = 0
    while True:
        outcomes = outcomes_of(config, folder)
        todo, why = next_runs(config, outcomes)
        print(f"[{folder.name}] {len(outcomes)} runs: {why}", flush=True)
        if not todo:
            return 0
        rounds += 1
        done = subprocess.run([snakemake, "records", "--directory", str(folder),
                               "--configfile", str(Path(config_path).resolve()),
                               "--workflow-profile", str(profile),
                               "--cores", str(cores), "--quiet", "rules"])
        if done.returncode:
            return done.returncode
        if outcomes_of(config, folder).keys() == outcomes.keys():
            print(f"[{folder.name}] the round made no new record: stopping (see "
                  f"{folder}/results/logs/)", file=sys.stderr)
            return 1


def cost(folder: Path, runs_done: int, config: dict, done: bool) -> tuple[float, float]:
    """(CPU hours spent, CPU hours still needed at most) of a search: the records' CPU
    time, and the runs left to max_runs at its mean CPU time per run so far (0 when done;
    NaN before its first record)."""
    from saltation.analysis import survival

    records = Path(folder) / "records"
    rows = survival.read_records([records]) if records.is_dir() else []
    spent = sum(r["wall_time"] for r in rows if math.isfinite(r["wall_time"])) / 3600
    if done:
        return spent, 0.0
    if not rows:
        return spent, math.nan
    left = max(settings(config)["max_runs"] - runs_done, 0)
    return spent, spent / len(rows) * left


def status(config_paths) -> str:
    """One line per search: runs so far, the estimate, what it does next and its cost (for
    a fixed design, a config without ``search``: how many of its planned runs are done)."""
    from saltation.study_config import load_and_validate

    lines = ["| study | runs | theta_50 | 95 % interval | next | CPU h spent | CPU h to "
             "max_runs at most |", "|---|---|---|---|---|---|---|"]
    total = [0.0, 0.0]
    for path in config_paths:
        config = load_and_validate(path)
        outcomes = outcomes_of(config, study_folder(path))
        fit = estimate(outcomes)
        if "search" in config:
            todo, why = next_runs(config, outcomes)
            spent, left = cost(study_folder(path), len(outcomes), config, not todo)
        else:  # a fixed design (such as long caps): its planned runs, not a search's next
            from saltation.study_config import record_files

            planned = len(record_files(config, study_folder(path)))
            n = len(outcomes)
            why = f"a fixed design: {n} of {planned} runs" + (" (done)" if n >= planned else "")
            spent, _ = cost(study_folder(path), n, config, True)
            left = 0.0 if n >= planned else spent / n * (planned - n) if n else math.nan
        total[0] += spent
        total[1] += left if math.isfinite(left) else 0.0
        lines.append(f"| {Path(path).parent.name}/{Path(path).stem} | {len(outcomes)} | "
                     f"{fit['theta_50']:.5f} | "
                     f"{fit['theta_50_low']:.5f} - {fit['theta_50_high']:.5f} | {why} | "
                     f"{spent:.2f} | " + (f"{left:.1f}" if math.isfinite(left) else
                                          "not started") + " |")
    lines.append(f"| all | | | | | {total[0]:.1f} | {total[1]:.1f} (and the searches not "
                 "started) |")
    return "\n".join(lines) + "\n"


def replay(outcomes: dict, config: dict) -> dict:
    """The search replayed on outcomes that already exist (a full grid of seeds): each run
    it asks for is looked up instead of made. A point it asks for that the grid lacks ends
    the replay (``exhausted``). Returns {runs, fit, exhausted, rounds}."""
    have = {(_key(t), int(sd)): a for (t, sd), a in outcomes.items()}
    seen, rounds = {}, 0
    while True:
        todo, why = next_runs(config, seen)
        if not todo:
            return {"runs": len(seen), "fit": estimate(seen),
                    "exhausted": False, "rounds": rounds, "why": why}
        if any(r not in have for r in todo):
            return {"runs": len(seen), "fit": estimate(seen),
                    "exhausted": True, "rounds": rounds, "why": why}
        seen.update({r: have[r] for r in todo})
        rounds += 1


def fixed_grid(outcomes: dict, target_width: float) -> list[dict]:
    """What a fixed grid of every theta with the first n seeds gives, n = 1, 2, ...: the
    runs and the width of theta_50's interval (the comparison for the replay)."""
    thetas = sorted({t for t, _ in outcomes})
    seeds = sorted({sd for _, sd in outcomes})
    rows = []
    for n in range(1, len(seeds) + 1):
        sub = {k: a for k, a in outcomes.items() if k[1] in seeds[:n]}
        fit = estimate(sub)
        rows.append({"seeds": n, "runs": len(sub), "theta_50": fit["theta_50"],
                     "width": interval_width(fit),
                     "meets": interval_width(fit) <= target_width})
    return rows


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run", help="run a search to its end (resumes from its records)")
    r.add_argument("config")
    r.add_argument("--cores", type=int, default=1)
    r.add_argument("--folder", help="the study folder (default studies/<dir>/<name>)")
    r.add_argument("--profile", default=DEFAULT_PROFILE,
                   help="the Snakemake workflow profile (workflow/profiles/slurm: each run a "
                        "SLURM job, --cores of them at once)")
    st = sub.add_parser("status", help="where each search stands")
    st.add_argument("configs", nargs="+")
    rp = sub.add_parser("replay", help="replay the search on a full grid of records")
    rp.add_argument("records", help="a study folder holding records/rest/plain/")
    rp.add_argument("--coarse-step", type=float, default=0.002)
    rp.add_argument("--coarse-seeds", type=int, default=4)
    rp.add_argument("--target-width", type=float, default=DEFAULTS["target_width"])
    rp.add_argument("--orders", type=int, default=20,
                    help="orders of the seeds to replay (the spread of the saving)")
    args = ap.parse_args(argv)
    if args.cmd == "run":
        return run(args.config, args.cores, args.folder, profile=args.profile)
    if args.cmd == "status":
        print(status(args.configs), end="")
        return 0
    print(replay_report(args.records, args.coarse_step, args.coarse_seeds, args.target_width,
                        args.orders))
    return 0


def _relabelled(outcomes: dict, k: int) -> dict:
    """The same outcomes with the seeds at each theta shuffled (k = 0: as they are): another
    order in which the runs could have been made."""
    if k == 0:
        return dict(outcomes)
    rng = np.random.default_rng(k)
    out = {}
    for t in sorted({t for t, _ in outcomes}):
        seeds = sorted(sd for tt, sd in outcomes if tt == t)
        for sd, src in zip(seeds, rng.permutation(seeds)):
            out[(t, sd)] = outcomes[(t, int(src))]
    return out


def replay_report(folder, coarse_step: float, coarse_seeds: int, target_width: float,
                  orders: int = 20) -> str:
    """The replay on one study's records against the fixed grid, as markdown: the records
    as they are, then over ``orders`` orders of the seeds at each theta (the median and
    range of the runs each design needs for the target width)."""
    outcomes = read_outcomes(folder)
    if not outcomes:
        where = "does not exist" if not Path(folder).is_dir() else "holds none"
        raise ConfigError(f"{folder} {where}: give a study folder that holds records of "
                          "plain runs from rest (records/rest/plain/theta*/seed*.json), such "
                          "as studies/statistics/normal_rest")
    thetas = sorted({t for t, _ in outcomes})
    coarse = [t for t in thetas if abs(round((t - thetas[0]) / coarse_step)
                                       - (t - thetas[0]) / coarse_step) < 1e-6]
    config = {"thetas": coarse, "seeds": list(range(1, coarse_seeds + 1)),
              "search": {"target_width": target_width, "max_runs": len(outcomes)}}

    def first_meeting(grid):
        # the fewest seeds from which on every larger grid meets the target too (a grid of
        # two or three seeds can meet it by chance and lose it again with more)
        return next((g for i, g in enumerate(grid) if all(h["meets"] for h in grid[i:])),
                    None)

    rep = replay(outcomes, config)
    fit = rep["fit"]
    grid = fixed_grid(outcomes, target_width)
    first = first_meeting(grid)
    lines = [f"Replay on {folder} ({len(outcomes)} runs at {len(thetas)} theta):", "",
             "| design | runs | theta_50 | 95 % interval | width |", "|---|---|---|---|---|",
             f"| adaptive (coarse {coarse_step:g} x {coarse_seeds} seeds, then rounds of "
             f"{DEFAULTS['batch']}) | {rep['runs']} | {fit['theta_50']:.5f} | "
             f"{fit['theta_50_low']:.5f} - {fit['theta_50_high']:.5f} | "
             f"{interval_width(fit):.5f} |"]
    for g in grid:
        if g["seeds"] % 4 and g is not first:
            continue
        lines.append(f"| fixed grid, {g['seeds']} seeds per theta | {g['runs']} | "
                     f"{g['theta_50']:.5f} | | {g['width']:.5f} |")
    lines += ["", "Fixed grid: " + (f"from {first['seeds']} seeds per theta on, every grid "
                                    f"has a width <= {target_width:g}" if first else
                                    f"no number of seeds reaches a width <= {target_width:g}"),
              "", f"The adaptive search: {rep['why']}"
              + (" (the grid had no more runs where it asked)" if rep["exhausted"] else "")]
    adaptive, fixed, short = [], [], 0
    for k in range(orders):
        shuffled = _relabelled(outcomes, k)
        r = replay(shuffled, config)
        if r["exhausted"] or interval_width(r["fit"]) > target_width:
            short += 1
        else:
            adaptive.append(r["runs"])
        f = first_meeting(fixed_grid(shuffled, target_width))
        fixed.append(f["runs"] if f else math.nan)
    if orders > 1:
        ok = [x for x in fixed if math.isfinite(x)]
        lines += ["", f"Over {orders} orders of the seeds at each theta (the first as "
                  f"recorded): the adaptive search reaches the width in "
                  f"{len(adaptive)} of them with a median of "
                  f"{np.median(adaptive) if adaptive else math.nan:g} runs (range "
                  f"{min(adaptive, default=math.nan)} - {max(adaptive, default=math.nan)}), "
                  f"{short} ran out of recorded runs first; the fixed grid needs a median of "
                  f"{np.median(ok) if ok else math.nan:g} runs (range "
                  f"{min(ok, default=math.nan)} - {max(ok, default=math.nan)}; "
                  f"{len(fixed) - len(ok)} never got there)."]
    return "\n".join(lines)

if __name__ == "__main__":
    raise SystemExit(main())
