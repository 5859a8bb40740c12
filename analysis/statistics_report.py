"""The onset statistics (issue 12) from whatever per-run records exist: the table of
runs (docs/onset_statistics.csv), the numbers (the band's edges, the lifetime fits, the
jump test on the surviving runs, the field thresholds, the compute budget) as JSON, a
generated page with them and the figures (analysis/survival_figures.py).

    python -m saltation.analysis.statistics_report studies/statistics/*/records
    python -m saltation.analysis.statistics_report --status config/statistics/*.yaml
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from saltation.analysis import survival, survival_figures
from saltation.analysis.aggregate import jump_test
from saltation.analysis.field import FIELD_THRESHOLDS, field_thresholds
from saltation.atomic import write_text
from saltation.parameters import check_writable, exits_on_bad_input

FIGURES = ["share_vs_theta", "survival_curves", "lifetimes_vs_theta", "flux_of_survivors"]
FULL_SEEDS = 60  # the letter's runs per point, for the cost of the full version
DIVERGENCE_SIMS = 50  # null samples of the divergence test (p-values to 1/51; ~30 s a law)


def _groups(rows):
    return sorted({(r["law"], r["start"]) for r in rows})


def survivors_jump(table, law, start="rest"):
    """Claim 1: the mean flux of the live runs at the lowest theta where two runs or more
    live to the cap (theta_1), against the most a continuous onset could give there if it
    began at the highest theta below where none lived (analysis.aggregate.jump_test on
    that bracket; a theta between the two, with a single live run, is left out: one run
    gives no error over runs). The margin is the Student t quantile (95 %, two-sided) of
    the live runs at theta_1 times their error."""
    from scipy import stats

    series = [t for t in table if t["law"] == law and t["start"] == start]
    first = next((t for t in series if t["alive"] >= 2), None)
    if first is None:
        return None
    below = [t for t in series if t["theta"] < first["theta"] and t["alive"] == 0]
    points = [{"theta": t["theta"], "sustained": 0.0, "q": 0.0, "q_err": 0.0} for t in below]
    points += [{"theta": t["theta"], "sustained": 1.0, "q": t["q_alive"],
                "q_err": t["q_alive_err"]} for t in series if t["theta"] >= first["theta"]
               and t["alive"] >= 1]
    z = float(stats.t.ppf(0.975, first["alive"] - 1))
    out = jump_test(points, z=z)
    out["live_runs"], out["z"] = first["alive"], z
    return out


def restarts(rows) -> dict:
    """The perturb scene: per (law, theta) the share of perturbations onto a bed at rest
    that restarted transport, and per law theta_t, where half of them do (fit_share on
    the perturbations)."""
    table = survival.restart_table(rows)
    fits = {}
    for law in sorted({t["law"] for t in table if t["kicks"]}):
        # each outcome with its run (the kicks of one run share its bed: resampled whole)
        kicks = [(r["theta"], o["restarted"], i) for i, r in enumerate(rows)
                 if r["law"] == law and r["scene"] == "perturb"
                 for o in (r["perturbations"] or [])]
        fits[law] = survival.fit_share([k[0] for k in kicks], [k[1] for k in kicks],
                                       clusters=[k[2] for k in kicks])
    return {"table": table, "theta_t": fits}


def lift_branch(rows) -> dict:
    """The lift scene (aerodynamic lift on, started from rest like the plain runs): per
    (law, theta) the share of runs alive at the cap (survival.per_theta), and per law
    theta_50, where half of them live (fit_share)."""
    lift = [r for r in rows if r["scene"] == "lift"]
    fits = {}
    for law in sorted({r["law"] for r in lift}):
        sel = [r for r in lift if r["law"] == law]
        fits[law] = survival.fit_share([r["theta"] for r in sel],
                                       [r["outcome"] == "alive" for r in sel])
    return {"table": survival.per_theta(lift), "theta_50": fits}


def numbers(rows, field_path=FIELD_THRESHOLDS) -> dict:
    """Everything the claims are built from, per (law, start), from the runs of the plain
    scene; the perturb scene's restarts and the lift scene's branch apart."""
    kicked, lifted = restarts(rows), lift_branch(rows)
    rows = [r for r in rows if r["scene"] == "plain"]
    table = survival.per_theta(rows)
    out = {"groups": {}, "field": field_thresholds(field_path), "table": table,
           "restarts": kicked, "lift": lifted}
    for law, start in _groups(rows):
        sel = [r for r in rows if r["law"] == law and r["start"] == start]
        theta = [r["theta"] for r in sel]
        alive = [r["outcome"] == "alive" for r in sel]
        g = {"runs": len(sel), "thetas": len(set(theta)),
             "share_fit": survival.fit_share(theta, alive)}
        if start == "saltating":
            try:
                g["lifetime_fit"] = survival.fit_divergence(
                    theta, [r["lifetime"] for r in sel], [not a for a in alive])
                g["divergence_test"] = survival.divergence_test(
                    theta, [r["lifetime"] for r in sel], [not a for a in alive],
                    [r["cap"] for r in sel], sims=DIVERGENCE_SIMS,
                    observed=g["lifetime_fit"])
            except ValueError as e:
                g["lifetime_fit"] = {"error": str(e)}
        else:
            # from rest, most deaths are failed ignitions within the first second, not
            # the decay of a state: their mean time is tabled, not fitted
            g["lifetime_fit"] = {"error": "not fitted: runs from rest"}
        timed = [r["wall_time"] for r in sel if math.isfinite(r["wall_time"])]
        g["cpu_hours"] = sum(timed) / 3600
        g["runs_timed"] = len(timed)
        # the full version: FULL_SEEDS runs at each theta with records, each at the mean
        # CPU time of the timed runs at that theta (the saltating starts' own runs, 2 s
        # each, not included)
        per_theta_cost = []
        for v in sorted(set(theta)):
            w = [r["wall_time"] for r in sel if r["theta"] == v and math.isfinite(r["wall_time"])]
            if w:
                per_theta_cost.append(sum(w) / len(w) * FULL_SEEDS)
        g["cpu_hours_full"] = sum(per_theta_cost) / 3600 if per_theta_cost else math.nan
        g["thetas_timed"] = len(per_theta_cost)
        g["jump"] = survivors_jump(table, law, start)
        out["groups"][f"{law}/{start}"] = g
    # the hysteresis: how much lower the saltating state lives to the cap than a start
    # from rest ignites, per law with both
    out["hysteresis"] = {}
    for law in sorted({r["law"] for r in rows}):
        samples = [([r["theta"] for r in rows if (r["law"], r["start"]) == (law, s)],
                    [r["outcome"] == "alive" for r in rows if (r["law"], r["start"]) == (law, s)])
                   for s in ("rest", "saltating")]
        if all(samples[i][0] for i in (0, 1)) and all(
                math.isfinite(out["groups"][f"{law}/{s}"]["share_fit"]["theta_50"])
                for s in ("rest", "saltating")):
            out["hysteresis"][law] = survival.share_gap(*samples)
    return out


def _interval(fit, name, fmt):
    v, lo, hi = fit[name], fit[name + "_low"], fit[name + "_high"]
    if not math.isfinite(v):
        return "-"
    if fit.get("separated") and name == "theta_50":
        return f"between {lo:{fmt}} and {hi:{fmt}} (outcomes separate: all die below)"

    def f(x):
        return format(x, fmt) if math.isfinite(x) else "-"
    return f"{v:{fmt}} ({f(lo)} - {f(hi)})"


def page(rows, num) -> str:
    """docs/statistics/README.md: what has been run so far and what it gives."""
    lines = ["# Onset statistics (generated)", "",
             "Made by `make statistics-report` (workflow/statistics.smk) from the per-run "
             "records in `studies/statistics/*/records/`, whatever has finished so far. "
             "docs/results.md discusses it. " + survival_figures.footer(rows) + ".", "",
             "## Per theta", "", survival.markdown(num["table"]),
             "Alive at the cap: 95 % Wilson interval. Median lifetime: Kaplan-Meier "
             "(scipy.stats.ecdf, right-censored at the cap), 95 % interval from the "
             "pointwise band; '> cap' where more than half the runs outlive the cap, 'open' "
             "where the band's upper edge never falls to 1/2 (the median may lie beyond the "
             "longest time seen). Where every run died, the mean death time is the mean "
             "lifetime.", "",
             "## Per contact law and start", "",
             "| law / start | runs | theta | theta_50: half alive at the cap (95 %) | "
             "logistic width | lifetime fit: theta_c (95 %) | p (95 %) | t0 (s, 95 %) | "
             "Weibull shape k (95 %) | CPU (h) | the same at 60 seeds (h) |",
             "|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, g in num["groups"].items():
        s, f = g["share_fit"], g["lifetime_fit"]
        fit = ("(" + f["error"] + ")", "-", "-", "-") if "error" in f else (
            _interval(f, "theta_c", ".4g"), _interval(f, "p", ".3g"), _interval(f, "t0", ".3g"),
            _interval(f, "k", ".2f"))
        lines.append(f"| {key} | {g['runs']} | {g['thetas']} | {_interval(s, 'theta_50', '.4f')}"
                     f" | {_interval(s, 'width', '.4f')} | {fit[0]} | {fit[1]} | {fit[2]} | "
                     f"{fit[3]} | "
                     f"{g['cpu_hours']:.2f} ({g['runs_timed']} runs timed) | "
                     + (f"{g['cpu_hours_full']:.1f} ({g['thetas_timed']} theta)"
                        if math.isfinite(g["cpu_hours_full"]) else "-") + " |")
    lines += ["", "theta_50: a logistic curve fitted to the outcomes (alive at the cap or not) "
              "by maximum likelihood, 95 % interval from 200 bootstrap resamples of the runs "
              "per theta. Lifetime fit: t_s = t0 [theta/(theta_c - theta)]^p is the mean "
              "lifetime; the lifetimes at each theta are Weibull of one shape k (k = 1: "
              "exponential, memoryless), censored at the cap; maximum likelihood, intervals "
              "from 200 bootstrap resamples of the runs per theta. The cost at 60 seeds: 60 "
              "runs at each theta that has timed runs, at their mean CPU time (the 2-s start "
              "runs of the saltating states not counted).", ""]
    for key, g in num["groups"].items():
        f = g["lifetime_fit"]
        if "error" in f:
            continue
        lines += [f"How the fit ({key}) meets the data: the Kaplan-Meier median against the "
                  "fitted law's median per theta.", "",
                  "| theta | runs | median lifetime (s, Kaplan-Meier) | fitted law's median (s) |",
                  "|---|---|---|---|"]
        law, start = key.split("/")
        for t in num["table"]:
            if (t["law"], t["start"]) == (law, start):
                model = float(survival.weibull_median(t["theta"], f))
                km = t["median_lifetime"]
                lines.append(f"| {t['theta']:g} | {t['runs']} | "
                             + ("> cap" if km == math.inf else f"{km:.2f}") + " | "
                             + ("inf" if not math.isfinite(model) else f"{model:.2f}") + " |")
        lines.append("")
        d, e = g["divergence_test"], f["exponential"]
        lines += [f"Does it diverge ({key})? The same lifetimes under a mean that grows "
                  f"without diverging, a exp(theta / b): a = {e['a']:.3g} s, b = {e['b']:.5f}, "
                  f"k = {e['k']:.2f}. Akaike's criterion, exponential minus power law: "
                  f"{d['delta_aic']:.1f} (> 0 favours the divergence); in {d['sims']} samples "
                  "drawn from the exponential law and fitted again it exceeds "
                  f"{d['null_delta_aic_95']:.1f} in 5 %: p = {d['p_value']:.2f} "
                  + ("(the data favour a divergence)." if d["p_value"] < 0.05 else
                     "(no evidence of a divergence over growth without one)."), ""]
    for law, h in num["hysteresis"].items():
        lines += [f"Hysteresis ({law} law): theta_50 from rest minus theta_50 of the saltating "
                  f"state = {h['gap']:.4f} (95 %: {h['low']:.4f} - {h['high']:.4f}; runs of "
                  "both resampled at each theta): the band where the saltating state lives "
                  "to the cap more often than a resting bed ignites.", ""]
    jumps = [(k, g["jump"]) for k, g in num["groups"].items() if g.get("jump")]
    if jumps:
        lines += ["## Claim 1: the flux of the first surviving runs", "",
                  "| law / start | lowest theta with two runs alive or more | q~ of its live runs | "
                  "the most a continuous onset gives there | verdict |", "|---|---|---|---|---|"]
        for k, j in jumps:
            if not math.isfinite(j["theta_1"]):
                lines.append(f"| {k} | - | - | - | not yet: runs alive at two theta at least "
                             "above one where none lived are needed |")
                continue
            lines.append(f"| {k} | {j['theta_1']:g} ({j['live_runs']} live) | "
                         f"{j['q_1']:.4f} +- {j['q_1_err']:.4f} | {j['q_allowed']:.4f} | "
                         f"{j['verdict']} |")
        lines += ["", "A continuous onset that grows no faster than linearly from the highest "
                  "theta below where no run survived, with the steepest chord of the points above "
                  "gives at most the fourth column; 'jump' when q~ exceeds it by the Student t "
                  "quantile (95 %) of its live runs times its error (the larger of their "
                  "scatter and their mean error within a run).", ""]
    if num["restarts"]["table"]:
        lines += ["## Perturbations that restart transport (perturb scene)", "",
                  "| law | theta | runs | perturbations onto a bed at rest | restarted (95 % "
                  "Wilson) |", "|---|---|---|---|---|"]
        for t in num["restarts"]["table"]:
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['kicks']} | "
                         f"{t['restarted']}/{t['kicks']} ({t['share_low']:.2f} - "
                         f"{t['share_high']:.2f}) |")
        for law, f in num["restarts"]["theta_t"].items():
            top = max(t["theta"] for t in num["restarts"]["table"] if t["law"] == law)
            none = not any(t["restarted"] for t in num["restarts"]["table"] if t["law"] == law)
            where = (f"above {top:g}, the grid's top (no perturbation restarted transport)"
                     if none else _interval(f, "theta_50", ".4f"))
            lines.append(f"\ntheta_t ({law} law), where half the perturbations restart "
                         f"transport: {where}.")
        lines += ["", "A perturbation (perturb_probability of the surface grains lifted by "
                  "perturb_height) onto a bed at rest restarted transport when the bed is "
                  "not at rest one perturb_period later (analysis/survival.py, "
                  "perturbation_outcomes).", ""]
    if num["lift"]["table"]:
        lines += ["## Ignition with aerodynamic lift (lift scene)", "",
                  "| law | theta | runs | alive at the cap (95 % Wilson) | median lifetime (s) |",
                  "|---|---|---|---|---|"]
        for t in num["lift"]["table"]:
            med = t["median_lifetime"]
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['alive']}/"
                         f"{t['runs']} ({t['share_low']:.2f} - {t['share_high']:.2f}) | "
                         + ("> cap" if med == math.inf else f"{med:.2f}") + " |")
        for law, f in num["lift"]["theta_50"].items():
            lines.append(f"\ntheta_50 with lift ({law} law), where half the starts from rest "
                         f"live to the cap: {_interval(f, 'theta_50', '.4f')}.")
        lines += ["", "Started from rest as the plain runs (same beds and released grains), "
                  "with the lift force on (lift_ratio C_d; docs/model.md).", ""]
    lines += ["## Field thresholds (data/field_thresholds.csv)", "",
              "| site | d50 (mm) | theta_it (impact, cessation) | theta_ft (fluid, initiation) "
              "| theta_it / theta_ft |", "|---|---|---|---|---|"]
    for f in num["field"]:
        lines.append(f"| {f['site']} | {f['d50_mm']:.3f} | {f['theta_it']:.4f} +- "
                     f"{f['theta_it_err']:.4f} | {f['theta_ft']:.4f} +- {f['theta_ft_err']:.4f}"
                     f" | {f['ratio']:.3f} +- {f['ratio_err']:.3f} |")
    lines += ["", "theta = tau / ((rho_grain - rho_air) g d50), g = 9.81 m/s^2; errors from the "
              "stress fits and the spread of the samples' d50.", "", "## Figures", ""]
    lines += [f"![{n}]({n}.png)" for n in FIGURES]
    return "\n".join(lines) + "\n"


def _plain(x):
    """``x`` as strict JSON: numpy numbers as floats, NaN as null, infinities as the
    strings "inf" and "-inf"."""
    if isinstance(x, dict):
        return {k: _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, (bool, str, type(None))):
        return x
    if isinstance(x, (int, float)) or hasattr(x, "dtype"):
        v = float(x) if not isinstance(x, (bool, int)) else x
        if isinstance(v, float) and not math.isfinite(v):
            return None if math.isnan(v) else ("inf" if v > 0 else "-inf")
        return v
    return x


def build(records, field_csv, csv_out, readme_out, numbers_out, figures: dict,
          pool_models: bool = False) -> dict:
    """The CSV, the page, numbers.json and the figures from the records (``pool_models``:
    pool records of different model versions, survival.read_records)."""
    every = survival.read_records(records, pool_models=pool_models)
    if not every:
        raise SystemExit("no per-run records found: run a statistics study first "
                         "(make statistics)")
    rows = [r for r in every if r["scene"] == "plain"]
    write_text(csv_out, survival.csv_text(rows))
    num = numbers(every, field_csv)
    write_text(numbers_out, json.dumps(_plain(num), indent=1) + "\n")
    write_text(readme_out, page(rows, num))
    shares = {tuple(k.split("/")): g["share_fit"] for k, g in num["groups"].items()}
    fits = {tuple(k.split("/")): g["lifetime_fit"] for k, g in num["groups"].items()
            if "error" not in g["lifetime_fit"]}
    survival_figures.share_vs_theta(rows, figures["share_vs_theta"], num["field"], shares,
                                    num["restarts"]["table"], num["lift"]["table"])
    survival_figures.survival_curves(rows, figures["survival_curves"])
    survival_figures.lifetimes_vs_theta(rows, figures["lifetimes_vs_theta"], fits)
    survival_figures.flux_of_survivors(rows, figures["flux_of_survivors"])
    return num


def status(configs, studies=Path("studies/statistics")) -> str:
    """How far each statistics study is: records present against the runs its config
    plans (the `records` target's files, study_config.record_files), per start, scene
    and theta."""
    from saltation.study_config import load_and_validate, record_files

    lines = ["| study | start | theta | records | planned |", "|---|---|---|---|---|"]
    for path in map(Path, configs):
        folder = studies / path.stem
        by_point = {}  # records/START/SCENE/thetaT -> [present, planned]
        for f in record_files(load_and_validate(path), folder):
            count = by_point.setdefault(str(Path(f).parent), [0, 0])
            count[0] += (folder / f).exists()
            count[1] += 1
        for point, (done, planned) in by_point.items():
            _, start, scene, theta = point.split("/")
            lines.append(f"| {path.stem} | {start}{'' if scene == 'plain' else ', ' + scene} | "
                         f"{theta.removeprefix('theta')} | {done} | {planned} |")
    return "\n".join(lines) + "\n"


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="*", help="record files or folders holding them")
    ap.add_argument("--docs", default="docs", help="where the CSV and statistics/ go")
    ap.add_argument("--status", nargs="+", metavar="CONFIG",
                    help="only print how many records each study config has of its plan")
    ap.add_argument("--pool-models", action="store_true",
                    help="pool records of different model versions (refused by default)")
    args = ap.parse_args(argv)
    if args.status:
        print(status(args.status), end="")
        return 0
    if not args.records:
        ap.error("give the records (files or folders), or --status CONFIG...")
    docs = Path(args.docs)
    for path in (docs / "onset_statistics.csv", docs / "statistics" / "README.md"):
        check_writable(path, "statistics report's file")  # one of each folder, first
    build(args.records, FIELD_THRESHOLDS, docs / "onset_statistics.csv",
          docs / "statistics" / "README.md", docs / "statistics" / "numbers.json",
          {n: docs / "statistics" / f"{n}.png" for n in FIGURES}, pool_models=args.pool_models)
    print((docs / "statistics" / "README.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
