"""Transport as statistics over many runs (issue 12): the share of runs alive at the cap
with its Wilson interval, the Kaplan-Meier survival curve of lifetimes right-censored at
the cap (scipy.stats.ecdf on CensoredData), its median with an interval, and the table of
every run that the study's claims are built from.

    python -m saltation.analysis.survival normal=studies/ignition_coarse_normal \\
        letter=studies/ignition_coarse_letter --out docs/onset_statistics.csv
"""
from __future__ import annotations

import argparse
import csv
import json
import math
import warnings
from pathlib import Path

import numpy as np
from scipy import stats

from saltation.atomic import write_text

COLUMNS = ("law", "start", "theta", "seed", "outcome", "lifetime", "cap", "q_sat", "q_sat_err")


def wilson_interval(alive: int, n: int, confidence: float = 0.95) -> tuple[float, float, float]:
    """(share, low, high) of ``alive`` runs out of ``n``: the Wilson score interval."""
    if n <= 0:
        return math.nan, 0.0, 1.0
    z = stats.norm.ppf(0.5 + confidence / 2)
    share = alive / n
    centre = (share + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(share * (1 - share) / n + z * z / (4 * n * n))
    return share, max(0.0, centre - half), min(1.0, centre + half)


def survival_curve(lifetimes, died):
    """The Kaplan-Meier estimate S(t) (scipy's EmpiricalDistributionFunction of the
    survival function): ``lifetimes`` (s) are death times where ``died``, else the cap
    at which the run was still alive (right-censored)."""
    lifetimes = np.asarray(lifetimes, dtype=float)
    died = np.asarray(died, dtype=bool)
    data = stats.CensoredData(uncensored=lifetimes[died], right=lifetimes[~died])
    return stats.ecdf(data).sf


def median_lifetime(lifetimes, died, confidence: float = 0.95) -> tuple[float, float, float]:
    """(median, low, high) of the lifetime (s): where S(t) and its pointwise confidence
    band fall to 1/2; inf where they stay above it up to the last time (more than half
    of the runs outlive it)."""
    if not np.any(died):
        return math.inf, math.inf, math.inf
    sf = survival_curve(lifetimes, died)
    with warnings.catch_warnings():
        # where every run at risk dies (or S = 1) the Greenwood band is undefined (NaN)
        warnings.simplefilter("ignore", RuntimeWarning)
        band = sf.confidence_interval(confidence_level=confidence)
    times = sf.quantiles
    estimate = sf.evaluate(times)

    def crossing(curve):
        # where the band is undefined (S = 0 after the last death) it is S itself
        values = curve.evaluate(times)
        values = np.where(np.isnan(values), estimate, values)
        below = np.flatnonzero(values <= 0.5)
        return float(times[below[0]]) if below.size else math.inf

    return crossing(sf), crossing(band.low), crossing(band.high)


def run_rows(study: Path, law: str) -> list[dict]:
    """One row per independent run of a study: its runs from rest (results/summary.csv;
    the stepped-down chain is left out, its steps are not independent) and its lifetime
    runs (results/lifetimes.csv, if the config has `lifetime`). A run died (lifetime =
    its settle time, the last time transport was active) or was alive at the cap
    (lifetime = the cap)."""
    config = json.loads((study / "results" / "study.json").read_text())["config"]
    tables = [("rest", study / "results" / "summary.csv", float(config["duration"]))]
    if config.get("lifetime"):
        tables.append(("saltating", study / "results" / "lifetimes.csv",
                       float(config["lifetime"]["duration"])))
    rows = []
    for start, path, cap in tables:
        with open(path) as fh:
            for r in csv.DictReader(fh):
                if start == "rest" and r["start"] != "rest":
                    continue
                died = r["settled"] == "True"
                rows.append({"law": law, "start": start, "theta": float(r["theta"]),
                             "seed": int(r["seed"]), "outcome": "died" if died else "alive",
                             "lifetime": float(r["settle_time"]) if died else cap,
                             "cap": cap, "q_sat": float(r["q_sat"]),
                             "q_sat_err": float(r["q_sat_err"])})
    return rows


def per_theta(rows: list[dict]) -> list[dict]:
    """Per (law, start, theta): runs, share alive at the cap with its Wilson interval,
    median lifetime with its interval, mean saturated flux of the live runs."""
    out = []
    keys = sorted({(r["law"], r["start"], r["theta"]) for r in rows})
    for law, start, theta in keys:
        group = [r for r in rows if (r["law"], r["start"], r["theta"]) == (law, start, theta)]
        alive = [r for r in group if r["outcome"] == "alive"]
        share, lo, hi = wilson_interval(len(alive), len(group))
        med = median_lifetime([r["lifetime"] for r in group],
                              [r["outcome"] == "died" for r in group])
        q = [r["q_sat"] for r in alive]
        out.append({"law": law, "start": start, "theta": theta, "runs": len(group),
                    "alive": len(alive), "share": share, "share_low": lo, "share_high": hi,
                    "median_lifetime": med[0], "median_low": med[1], "median_high": med[2],
                    "cap": max(r["cap"] for r in group),
                    "q_alive": float(np.mean(q)) if q else math.nan,
                    "q_alive_err": float(np.std(q, ddof=1) / math.sqrt(len(q)))
                    if len(q) > 1 else math.nan})
    return out


def markdown(table: list[dict]) -> str:
    """The per-theta table with units."""
    def s(x, fmt):
        return "> cap" if x == math.inf else ("-" if math.isnan(x) else format(x, fmt))

    lines = ["| law | start | theta | runs | alive at the cap (95 % Wilson) | median lifetime "
             "(s, 95 %) | cap (s) | q~ of the live runs |", "|---|---|---|---|---|---|---|---|"]
    for t in table:
        lines.append(f"| {t['law']} | {t['start']} | {t['theta']:g} | {t['runs']} | "
                     f"{t['alive']}/{t['runs']} ({t['share_low']:.2f} - {t['share_high']:.2f}) | "
                     f"{s(t['median_lifetime'], '.3f')} ({s(t['median_low'], '.3f')} - "
                     f"{s(t['median_high'], '.3f')}) | {t['cap']:g} | "
                     f"{s(t['q_alive'], '.4f')}"
                     + ("" if math.isnan(t["q_alive_err"]) else f" +- {t['q_alive_err']:.4f}")
                     + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="+", metavar="LAW=DIR",
                    help="contact law and study folder, e.g. normal=studies/ignition_normal")
    ap.add_argument("--out", required=True, help="CSV of every run (docs/onset_statistics.csv)")
    ap.add_argument("--table", help="also write the per-theta table (markdown) here")
    args = ap.parse_args(argv)
    rows = []
    for item in args.studies:
        law, _, folder = item.partition("=")
        rows += run_rows(Path(folder), law)
    lines = [",".join(COLUMNS)]
    lines += [",".join(format(r[c], ".6g") if isinstance(r[c], float) else str(r[c])
                       for c in COLUMNS) for r in rows]
    write_text(args.out, "\n".join(lines) + "\n")
    table = markdown(per_theta(rows))
    if args.table:
        write_text(args.table, table)
    print(table, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
