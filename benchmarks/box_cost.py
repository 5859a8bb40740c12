"""What a wider box costs: CPU time per simulated second against the box width (and the
grains, n_grains = 2 L/D as the finite-size study's boxes), measured side by side
(issue 25: is the cost linear in the grains?).

Each round runs every box width once per state, in an order shuffled per round: the
saltating state (theta = 0.1 for 0.4 s from rest, made once per width) continued at
``--theta``, and the bed at rest at ``--rest-theta`` (the start from rest of an onset
search below its edge). A round's ratio is a width's wall time over the 250 D box's in that
round, so load shared by the round cancels; the exponent is the slope of log(ratio) against
log(grains), fitted per round (1 is linear). Prints and writes docs/benchmarks/box_cost.md
and box_cost.csv (read by the finite-size report: analysis/reports/finite_size/, "Cost").

    python benchmarks/box_cost.py --rounds 3 --duration 1
"""
from __future__ import annotations

import argparse
import random
import sys

import numpy as np

from common import DOCS, WORK, bed, median, saltating_state, table, timed_run, write_doc

from saltation.atomic import write_text

REFERENCE = 250.0  # D, the defaults' box_width: the ratios' base
# docs/benchmarks/box_cost.csv: per (state, width) the median cost, its ratio to 250 D's
# (median, range over the rounds) and the state's exponent in the grains (the same on each
# of its rows: median and range of the per-round fits)
CSV_COLUMNS = ("state", "box_width", "n_grains", "cpu_s_per_s", "ratio", "ratio_lo",
               "ratio_hi", "exponent", "exponent_lo", "exponent_hi", "rounds")


def sets_of(width: float) -> tuple[str, ...]:
    return (f"box_width={width:g}", f"n_grains={int(round(2 * width))}")


def run_once(start, width: float, theta: float, duration: float, seed: int,
             cont: bool) -> float:
    """Wall seconds per simulated second of one run."""
    r = timed_run(start, theta, duration, seed, WORK / f"box_cost_L{width:g}.h5",
                  sets_of(width), cont)
    return r["wall"] / r["simulated"]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--widths", type=float, nargs="+", default=[125.0, 250.0, 500.0, 1000.0],
                    help="box widths (D)")
    ap.add_argument("--theta", type=float, default=0.02, help="the saltating state's theta")
    # below every box's edge (theta_50 0.0100 at 1000 D, docs/finite_size.md): the grains
    # released at wind-on land and the bed stays put, at every width
    ap.add_argument("--rest-theta", type=float, default=0.006,
                    help="theta of the runs from rest (below the onset: the bed stays put)")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated s per run")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    if REFERENCE not in args.widths:
        ap.error(f"--widths must include the defaults' {REFERENCE:g} D (the ratios' base)")
    starts = {}
    for w in args.widths:
        print(f"making the bed and the saltating state at {w:g} D", file=sys.stderr)
        starts[("saltating", w)] = saltating_state(seed=args.seed, sets=sets_of(w))
        starts[("rest", w)] = bed(args.seed, sets_of(w))
    rng = random.Random(args.seed)
    cost = {key: [] for key in starts}
    for k in range(args.rounds):
        order = list(starts)
        rng.shuffle(order)
        for state, w in order:
            theta = args.theta if state == "saltating" else args.rest_theta
            cost[(state, w)].append(run_once(starts[(state, w)], w, theta, args.duration,
                                             args.seed, cont=state == "saltating"))
            print(f"round {k + 1}/{args.rounds}: {state} {w:g} D, "
                  f"{cost[(state, w)][-1]:.1f} CPU s per simulated s", file=sys.stderr)
    rows, slopes, csv = [], {}, []
    for state in ("saltating", "rest"):
        ratios = {w: [a / b for a, b in zip(cost[(state, w)], cost[(state, REFERENCE)])]
                  for w in args.widths}
        per_round = [np.polyfit(np.log([2 * w for w in args.widths]),
                                np.log([ratios[w][k] for w in args.widths]), 1)[0]
                     for k in range(args.rounds)]
        slopes[state] = per_round
        for w in sorted(args.widths):
            r = ratios[w]
            csv.append(f"{state},{w:g},{2 * w:.0f},{median(cost[(state, w)]):.3f},"
                       f"{median(r):.4f},{min(r):.4f},{max(r):.4f},{median(per_round):.4f},"
                       f"{min(per_round):.4f},{max(per_round):.4f},{args.rounds}")
            rows.append([state, f"{w:g}", f"{2 * w:.0f}", f"{median(cost[(state, w)]):.1f}",
                         f"{median(r):.2f} ({min(r):.2f} - {max(r):.2f})",
                         f"{w / REFERENCE:.2f}"])
    theta_of = {"saltating": args.theta, "rest": args.rest_theta}
    lines = [f"- {state} (theta = {theta_of[state]:g}): cost ~ grains^"
             f"{median(s):.2f} (rounds {min(s):.2f} - {max(s):.2f}; 1 is linear)"
             for state, s in slopes.items()]
    body = (f"Seed {args.seed}, n_grains = 2 L/D; the saltating state made at theta = 0.1 "
            f"for 0.4 s from rest and continued at theta = {args.theta:g}; the bed at rest run "
            f"at theta = {args.rest_theta:g}; {args.duration:g} s per run, {args.rounds} "
            "rounds, each (state, width) once per round in a shuffled order, one run at a "
            "time (other work on the machine shares the rounds alike).\n\n"
            + table(["state", "box width (D)", "grains", "CPU s per simulated s (median)",
                     f"over {REFERENCE:g} D, same round (median, range)", "grains over 250 D's"],
                    rows)
            + "\n\nThe exponent of the cost in the grains (a straight line through log ratio "
            "against log grains, per round):\n\n" + "\n".join(lines))
    command = (f"python benchmarks/box_cost.py --rounds {args.rounds} "
               f"--duration {args.duration:g}")
    write_doc("box_cost", "What a wider box costs", command, body)
    write_text(DOCS / "box_cost.csv", ",".join(CSV_COLUMNS) + "\n" + "\n".join(csv) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
