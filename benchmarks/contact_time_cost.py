"""What a stiffer contact costs: CPU time per simulated second at several contact times,
measured side by side (docs/model.md, "Why 3e-5 s stays the default"; issue 24).

Each round runs every contact time once, in an order shuffled per round, from the same
saltating state (theta = 0.1 for 0.4 s from rest, made once) at ``--theta`` for
``--duration`` simulated seconds; a round's ratio is a contact time's wall time over the
defaults' (3e-5 s) in that round, so load shared by the round cancels. Prints and writes
docs/benchmarks/contact_time_cost.md: per contact time the time step, the median CPU s
per simulated s and the median ratio with its range over the rounds.

    python benchmarks/contact_time_cost.py --rounds 5 --theta 0.02 --duration 1.0
"""
from __future__ import annotations

import argparse
import random
import sys

from common import WORK, median, saltating_state, table, timed_run, write_doc

DEFAULT = 3e-5  # s, the defaults' contact_time


def run_once(state, contact_time: float, theta: float, duration: float, seed: int) -> dict:
    return timed_run(state, theta, duration, seed, WORK / f"contact_cost_tc{contact_time:g}.h5",
                     [f"contact_time={contact_time}"])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--contact-times", type=float, nargs="+", default=[1e-5, 2e-5, 3e-5])
    ap.add_argument("--theta", type=float, default=0.02)
    ap.add_argument("--duration", type=float, default=1.0, help="simulated s per run")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)
    if DEFAULT not in args.contact_times:
        ap.error(f"--contact-times must include the defaults' {DEFAULT:g} s (the ratios' base)")
    state = saltating_state(seed=args.seed)
    rng = random.Random(args.seed)
    runs = {t: [] for t in args.contact_times}
    for k in range(args.rounds):
        order = list(args.contact_times)
        rng.shuffle(order)
        for t in order:
            runs[t].append(run_once(state, t, args.theta, args.duration, args.seed))
            print(f"round {k + 1}/{args.rounds}: t_c {t:g} s, "
                  f"{runs[t][-1]['wall'] / runs[t][-1]['simulated']:.1f} CPU s per simulated s",
                  file=sys.stderr)
    cost = {t: [r["wall"] / r["simulated"] for r in rs] for t, rs in runs.items()}
    rows = []
    for t in sorted(args.contact_times):
        ratio = [a / b for a, b in zip(cost[t], cost[DEFAULT])]
        rows.append([f"{t:g}", f"{runs[t][0]['dt'] * 1e6:.3f}", f"{median(cost[t]):.1f}",
                     f"{median(ratio):.2f} ({min(ratio):.2f} - {max(ratio):.2f})",
                     f"{DEFAULT / t:.2f}"])
    body = (f"From the saltating state of seed {args.seed} (theta = 0.1, 0.4 s from rest), "
            f"{args.duration:g} s at theta = {args.theta:g} per run, {args.rounds} rounds, "
            "each contact time once per round in a shuffled order, one run at a time (other "
            "work on the machine shares the rounds alike).\n\n"
            + table(["contact_time (s)", "dt (us)", "CPU s per simulated s (median)",
                     f"over the defaults' {DEFAULT:g} s, same round (median, range)",
                     "steps over the defaults'"], rows))
    command = ("python benchmarks/contact_time_cost.py --rounds "
               f"{args.rounds} --theta {args.theta:g} --duration {args.duration:g}")
    write_doc("contact_time_cost", "What a stiffer contact costs", command, body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
