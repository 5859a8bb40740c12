"""The onset statistics (issue 12) from whatever per-run records exist: the table of
runs (docs/onset_statistics.csv), the numbers (the band's edges, the lifetime fits, the
jump test on the surviving runs, the field thresholds, the compute budget) as JSON, a
generated page with them and the figures (analysis/survival_figures.py).

    python -m saltation.analysis.statistics_report studies/statistics/*/records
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

FIGURES = ["share_vs_theta", "survival_curves", "lifetimes_vs_theta", "flux_of_survivors"]
FULL_SEEDS = 60  # the letter's runs per point, for the cost of the full version


def _groups(rows):
    return sorted({(r["law"], r["start"]) for r in rows})


def survivors_jump(table, law):
    """Claim 1 on the runs from rest: the mean flux of the runs alive at the lowest theta
    where any survive, against the most a continuous onset could give there
    (analysis.aggregate.jump_test, with "sustained" meaning any run alive)."""
    points = [{"theta": t["theta"], "sustained": 1.0 if t["alive"] else 0.0,
               "q": t["q_alive"], "q_err": t["q_alive_err"]}
              for t in table if t["law"] == law and t["start"] == "rest"]
    return jump_test(points) if points else None


def restarts(rows) -> dict:
    """The perturb scene: per (law, theta) the share of perturbations onto a bed at rest
    that restarted transport, and per law theta_t, where half of them do (fit_share on
    the perturbations)."""
    table = survival.restart_table(rows)
    fits = {}
    for law in sorted({t["law"] for t in table}):
        kicks = [(r["theta"], o["restarted"]) for r in rows if r["law"] == law
                 and r["scene"] == "perturb" for o in (r["perturbations"] or [])]
        fits[law] = survival.fit_share([k[0] for k in kicks], [k[1] for k in kicks])
    return {"table": table, "theta_t": fits}


def numbers(rows, field_path=FIELD_THRESHOLDS) -> dict:
    """Everything the claims are built from, per (law, start), from the runs of the plain
    scene; the perturb scene's restarts apart."""
    kicked = restarts(rows)
    rows = [r for r in rows if r["scene"] == "plain"]
    table = survival.per_theta(rows)
    out = {"groups": {}, "field": field_thresholds(field_path), "table": table,
           "restarts": kicked}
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
            except ValueError as e:
                g["lifetime_fit"] = {"error": str(e)}
        else:
            # from rest, most deaths are failed ignitions within the first second, not
            # the decay of a state: their mean time is tabled, not fitted
            g["lifetime_fit"] = {"error": "not fitted: runs from rest"}
        timed = [r["wall_time"] for r in sel if math.isfinite(r["wall_time"])]
        g["cpu_hours"] = sum(timed) / 3600
        g["runs_timed"] = len(timed)
        # the full version: FULL_SEEDS runs at each theta, at the mean CPU time per run
        g["cpu_hours_full"] = (sum(timed) / len(timed) * FULL_SEEDS * g["thetas"] / 3600
                               if timed else math.nan)
        if start == "rest":
            g["jump"] = survivors_jump(table, law)
        out["groups"][f"{law}/{start}"] = g
    return out


def _interval(fit, name, fmt):
    v, lo, hi = fit[name], fit[name + "_low"], fit[name + "_high"]
    if not math.isfinite(v):
        return "-"
    return f"{v:{fmt}} ({lo:{fmt}} - {hi:{fmt}})"


def page(rows, num) -> str:
    """docs/statistics/README.md: what has been run so far and what it gives."""
    lines = ["# Onset statistics (generated)", "",
             "Made by `make statistics-report` (workflow/statistics.smk) from the per-run "
             "records in `studies/statistics/*/records/`, whatever has finished so far. "
             "docs/results.md discusses it. " + survival_figures.footer(rows) + ".", "",
             "## Per theta", "", survival.markdown(num["table"]),
             "Alive at the cap: 95 % Wilson interval. Median lifetime: Kaplan-Meier "
             "(scipy.stats.ecdf, right-censored at the cap), 95 % interval from the "
             "pointwise band; '> cap' where more than half the runs outlive the cap.", "",
             "## Per contact law and start", "",
             "| law / start | runs | theta | theta_50: half alive at the cap (95 %) | "
             "logistic width | lifetime fit: theta_c (95 %) | p (95 %) | t0 (s, 95 %) | "
             "CPU (h) | the same at 60 seeds (h) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for key, g in num["groups"].items():
        s, f = g["share_fit"], g["lifetime_fit"]
        fit = ("(" + f["error"] + ")", "-", "-") if "error" in f else (
            _interval(f, "theta_c", ".4f"), _interval(f, "p", ".2f"), _interval(f, "t0", ".3f"))
        lines.append(f"| {key} | {g['runs']} | {g['thetas']} | {_interval(s, 'theta_50', '.4f')}"
                     f" | {_interval(s, 'width', '.4f')} | {fit[0]} | {fit[1]} | {fit[2]} | "
                     f"{g['cpu_hours']:.2f} ({g['runs_timed']} runs timed) | "
                     f"{g['cpu_hours_full']:.1f} |")
    lines += ["", "theta_50: a logistic curve fitted to the outcomes (alive at the cap or not) "
              "by maximum likelihood. Lifetime fit: t_s = t0 [theta/(theta_c - theta)]^p, "
              "exponential lifetimes of mean t_s at each theta, censored at the cap, maximum "
              "likelihood; intervals from 200 bootstrap resamples of the runs per theta.", ""]
    jumps = [(k, g["jump"]) for k, g in num["groups"].items() if g.get("jump")]
    if jumps:
        lines += ["## Claim 1: the flux of the first surviving runs", "",
                  "| law | lowest theta with a run alive | q~ of its live runs | "
                  "the most a continuous onset gives there | verdict |", "|---|---|---|---|---|"]
        for k, j in jumps:
            if not math.isfinite(j["theta_1"]):
                lines.append(f"| {k.split('/')[0]} | - | - | - | not yet: runs alive at two "
                             "theta at least above one where none lived are needed |")
                continue
            lines.append(f"| {k.split('/')[0]} | {j['theta_1']:g} | {j['q_1']:.4f} +- "
                         f"{j['q_1_err']:.4f} | {j['q_allowed']:.4f} | {j['verdict']} |")
        lines += ["", "A continuous onset that grows no faster than linearly from the theta "
                  "below (where no run survived) with the steepest chord of the points above "
                  "gives at most the third column; 'jump' when q~ exceeds it by 2 errors.", ""]
    if num["restarts"]["table"]:
        lines += ["## Perturbations that restart transport (perturb scene)", "",
                  "| law | theta | runs | perturbations onto a bed at rest | restarted (95 % "
                  "Wilson) |", "|---|---|---|---|---|"]
        for t in num["restarts"]["table"]:
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['kicks']} | "
                         f"{t['restarted']}/{t['kicks']} ({t['share_low']:.2f} - "
                         f"{t['share_high']:.2f}) |")
        for law, f in num["restarts"]["theta_t"].items():
            lines.append(f"\ntheta_t ({law} law), where half the perturbations restart "
                         f"transport: {_interval(f, 'theta_50', '.4f')}.")
        lines += ["", "A perturbation (perturb_probability of the surface grains lifted by "
                  "perturb_height) onto a bed at rest restarted transport when the bed is "
                  "not at rest one perturb_period later (analysis/survival.py, "
                  "perturbation_outcomes).", ""]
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


def build(records, field_csv, csv_out, readme_out, numbers_out, figures: dict) -> dict:
    every = survival.read_records(records)
    if not every:
        raise SystemExit("no per-run records found: run a statistics study first "
                         "(make statistics)")
    rows = [r for r in every if r["scene"] == "plain"]
    write_text(csv_out, survival.csv_text(rows))
    num = numbers(every, field_csv)
    write_text(numbers_out, json.dumps(num, indent=1, default=float, allow_nan=True) + "\n")
    write_text(readme_out, page(rows, num))
    shares = {tuple(k.split("/")): g["share_fit"] for k, g in num["groups"].items()}
    fits = {tuple(k.split("/")): g["lifetime_fit"] for k, g in num["groups"].items()
            if "error" not in g["lifetime_fit"]}
    survival_figures.share_vs_theta(rows, figures["share_vs_theta"], num["field"], shares,
                                    num["restarts"]["table"])
    survival_figures.survival_curves(rows, figures["survival_curves"])
    survival_figures.lifetimes_vs_theta(rows, figures["lifetimes_vs_theta"], fits)
    survival_figures.flux_of_survivors(rows, figures["flux_of_survivors"])
    return num


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="+", help="record files or folders holding them")
    ap.add_argument("--docs", default="docs", help="where the CSV and statistics/ go")
    args = ap.parse_args(argv)
    docs = Path(args.docs)
    build(args.records, FIELD_THRESHOLDS, docs / "onset_statistics.csv",
          docs / "statistics" / "README.md", docs / "statistics" / "numbers.json",
          {n: docs / "statistics" / f"{n}.png" for n in FIGURES})
    print((docs / "statistics" / "README.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
