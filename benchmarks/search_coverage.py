"""How often the adaptive onset search's interval covers the truth, and what it costs.

Synthetic worlds of the logistic law P(alive) = 1 / (1 + exp(-(theta - theta_50) / w)) with
the normal law's theta_50 = 0.0145 and w = 0.0007 (docs/statistics/), and with a wider and
a narrower w: each world fixes the outcome of every (theta, seed) as a record would, and the
search of analysis/survival/onset_search.py runs in it from the coarse pass to its stop, exactly as
it places real runs. Printed: per w, the share of worlds whose final 95 % interval covers
the true theta_50 (with its binomial standard error), how often the target width was met,
and the runs used (median and range). A search that stops once its interval is narrow
covers less often than a fixed design (optional stopping); this says by how much.

    python benchmarks/search_coverage.py [--worlds 40] [--doc search_coverage]
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from saltation.analysis.survival import onset_search

DOCS = Path(__file__).resolve().parents[1] / "docs" / "benchmarks"
T50 = 0.0145
CONFIG = {"thetas": [0.010, 0.012, 0.014, 0.016, 0.018, 0.020], "seeds": [1, 2, 3, 4],
          "search": {}}


def world(seed: int, t50: float, w: float):
    def alive(theta, s):
        u = np.random.default_rng([seed, round(theta * 1e6), s]).random()
        return bool(u < 1.0 / (1.0 + math.exp(-(theta - t50) / w)))
    return alive


def search(alive, rounds: int = 200):
    seen = {}
    for _ in range(rounds):
        todo, why = onset_search.next_runs(CONFIG, seen)
        if not todo:
            return seen, why
        seen.update({r: alive(*r) for r in todo})
    raise RuntimeError("the search did not end")


def measure(worlds: int, w: float) -> dict:
    covered, met, runs = 0, 0, []
    for k in range(worlds):
        seen, why = search(world(1000 + k, T50, w))
        fit = onset_search.estimate(seen)
        covered += fit["theta_50_low"] <= T50 <= fit["theta_50_high"]
        met += why.startswith("done")
        runs.append(len(seen))
    share = covered / worlds
    return {"w": w, "worlds": worlds, "coverage": share,
            "coverage_se": math.sqrt(share * (1 - share) / worlds), "met": met / worlds,
            "runs_median": float(np.median(runs)), "runs_min": min(runs),
            "runs_max": max(runs)}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--worlds", type=int, default=40)
    ap.add_argument("--doc", default="search_coverage", help="docs/benchmarks/NAME.md")
    args = ap.parse_args(argv)
    rows = [measure(args.worlds, w) for w in (0.0004, 0.0007, 0.0012)]
    s = onset_search.DEFAULTS
    lines = ["# The adaptive onset search: coverage and cost", "",
             f"Produced by `python benchmarks/search_coverage.py --worlds {args.worlds}`: "
             f"synthetic logistic worlds with theta_50 = {T50} and width w, the search of "
             "analysis/survival/onset_search.py with its defaults (coarse pass 0.010 - 0.020 x 4 "
             f"seeds, rounds of {s['batch']}, target width {s['target_width']}, "
             f"{s['min_runs']} - {s['max_runs']} runs) run in each to its stop.", "",
             "| w | worlds | final 95 % interval covers theta_50 | target met | runs "
             "(median, range) |", "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['w']:g} | {r['worlds']} | {100 * r['coverage']:.0f} % +- "
                     f"{100 * r['coverage_se']:.0f} | {100 * r['met']:.0f} % | "
                     f"{r['runs_median']:g} ({r['runs_min']} - {r['runs_max']}) |")
    lines += ["", "w = 0.0007 is the normal law's width from rest (docs/statistics/). A "
              "coverage below 95 % is the price of stopping once the interval is narrow: "
              "read the sensitivity table's intervals as that much too narrow.", ""]
    text = "\n".join(lines)
    (DOCS / f"{args.doc}.md").write_text(text)
    print(text)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
