"""Coupling overhead and throughput on a saltating state (issue 4, items 2 and 3).

Several LAMMPS instances in one process start from the same saltating state
(theta = 0.1 after 0.4 s). In each round every instance runs one block of steps,
in a new random order, so machine noise hits every variant alike. A variant's ratio
in a round is its time per step over bare LAMMPS's (no wind fix, same state and time
step) in the same round; the table gives the median ratio over the rounds with a 95 %
confidence interval of that median (order statistics), the median wall time per step
and the physical seconds simulated per wall second.

A second, noise-free measure of the same thing: inside the default instance, the
share of the wall time spent in the wind-fix callback (timed around it), and the
ratio that share implies, 1 / (1 - share). It leaves out the call from LAMMPS into
Python (measured separately, "empty callback every step") and the cost of the grains
moving differently with wind than without (more of them in flight and colliding).

    python benchmarks/overhead.py [--rounds 40] [--steps 1000]
"""
from __future__ import annotations

import argparse
import math
import random
import time

import numpy as np
from common import DOCS, Timer, median, saltating_state, table, write_doc

from saltation import parameters, physics
from saltation.simulation import check_run, open_system

VARIANTS = {
    # name: (parameter overrides, wind fix on, overlap check on, scene, dump every (s))
    "bare LAMMPS": ({}, False, True, "plain", 0),
    "wind fix (defaults)": ({}, True, True, "plain", 0),
    "wind fix, no overlap check": ({}, True, False, "plain", 0),
    "wind fix, overlap check every 40 steps": ({"overlap_check_interval": 40}, True, True,
                                               "plain", 0),
    "wind fix, callback every 10 steps": ({"callback_interval": 10}, True, True, "plain", 0),
    "wind fix, callback every step": ({"callback_interval": 1}, True, True, "plain", 0),
    "empty callback every step": ({"callback_interval": 1}, True, True, "empty", 0),
    "wind fix, lift scene (lift on)": ({}, True, True, "lift", 0),
    "wind fix, dump every 1 ms": ({}, True, True, "plain", 1e-3),
    "bare LAMMPS, skin 1 D": ({"neighbor_skin": 1.0}, False, True, "plain", 0),
    "bare LAMMPS, skin 2 D": ({"neighbor_skin": 2.0}, False, True, "plain", 0),
}


class TimedCallback:
    """Wraps a WindFix's callback and adds up the wall time spent in it."""

    def __init__(self, fix, empty=False):
        self.fix = fix  # keeps the fix alive with its instance
        self.inner = None if empty else fix.callback
        self.s = 0.0
        self.calls = 0

    def __call__(self, *args):
        t0 = time.perf_counter()
        if self.inner is not None:
            self.inner(*args)
        self.s += time.perf_counter() - t0
        self.calls += 1


def instance(state, overrides, with_fix, overlap, scene, dump_s):
    spec = check_run(state, "plain" if scene == "empty" else scene, 1.0, 1,
                     state.with_name("overhead.h5"), theta=0.1, overrides=overrides,
                     dump=False, release=False)
    dt = physics.contact_coefficients(spec.p).dt
    dump_every = int(round(dump_s / dt)) if dump_s else 0
    lmp, fix = open_system(spec, flux_every=10**9, dump_every=dump_every,
                           dump_file=state.with_name("overhead.dump"))
    fix.overlap_check = overlap
    timer = None
    if not with_fix:
        lmp.command("unfix wind")
    else:
        timer = fix.callback = TimedCallback(fix, empty=scene == "empty")
    lmp.command("run 200 pre yes post no")  # set-up and neighbour lists, not timed
    if timer is not None:
        timer.s, timer.calls = 0.0, 0
    return lmp, timer, dt


def median_ci(xs, z=1.96):
    """Median and its 95 % confidence interval from order statistics (n >= 6)."""
    xs = sorted(xs)
    n = len(xs)
    half = z * math.sqrt(n) / 2.0
    lo = max(int(math.floor(n / 2.0 - half)), 0)
    hi = min(int(math.ceil(n / 2.0 + half)), n - 1)
    return median(xs), xs[lo], xs[hi]


def plot(names, cis, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 0.35 * len(names) + 1.2))
    y = np.arange(len(names))[::-1]
    m = np.array([c[0] for c in cis])
    err = np.array([[c[0] - c[1] for c in cis], [c[2] - c[0] for c in cis]])
    ax.errorbar(m, y, xerr=err, fmt="o", ms=4, capsize=3)
    ax.axvline(1.0, color="0.5", lw=0.8)
    ax.axvline(1.10, color="C3", lw=0.8, ls="--", label="target 1.10")
    ax.set_yticks(y, names, fontsize=8)
    ax.set_xlabel("wall time per step / bare LAMMPS (median over rounds, 95 % CI)")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=40)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--seed", type=int, default=1, help="seed of the order of the instances")
    args = ap.parse_args()
    state = saltating_state()
    runs = {name: instance(state, *v) for name, v in VARIANTS.items()}
    times = {name: [] for name in runs}
    order = list(runs)
    rng = random.Random(args.seed)
    for r in range(args.rounds):
        rng.shuffle(order)
        for name in order:
            with Timer() as t:
                runs[name][0].command(f"run {args.steps} pre no post no")
            times[name].append(t.s / args.steps)
        if (r + 1) % 10 == 0 or r + 1 == args.rounds:
            print(f"round {r + 1}/{args.rounds}", flush=True)
    bare = times["bare LAMMPS"]
    rows, cis = [], []
    for name, (lmp, _, dt) in runs.items():
        ratios = [a / b for a, b in zip(times[name], bare)]
        ci = median_ci(ratios)
        cis.append(ci)
        m = median(times[name])
        rows.append([name, f"{m * 1e6:.1f}", f"{ci[0]:.3f}", f"{ci[1]:.3f} - {ci[2]:.3f}",
                     f"{dt / m:.4f}"])
    body = table(["variant", "us/step (median)", "ratio to bare (median)", "95 % CI of ratio",
                  "physical s per wall s"], rows)
    plot(list(runs), cis, DOCS / "overhead.png")

    # the noise-free measure: the callback's share of the default instance's run time
    lmp, timer, dt = runs["wind fix (defaults)"]
    total = sum(times["wind fix (defaults)"]) * args.steps
    share = timer.s / total
    _, empty, _ = runs["empty callback every step"]
    entry = (median(times["empty callback every step"]) - median(times["bare LAMMPS"])
             - empty.s / (args.rounds * args.steps))
    n_cb = parameters.resolve({})["callback_interval"]
    body += (f"\n\n{args.rounds} rounds of {args.steps} steps, instances in a new random order "
             f"each round; state: theta = 0.1 after 0.4 s of saltation, 500 mobile + floor "
             f"grains, dt = {dt * 1e6:.3f} us.\n\n"
             f"Inside the default instance: {timer.calls} callbacks took {timer.s * 1e3:.1f} ms "
             f"of {total * 1e3:.0f} ms, {1e6 * timer.s / timer.calls:.1f} us per callback, a share "
             f"of {100 * share:.1f} %, which alone makes a ratio of {1 / (1 - share):.3f}. The call "
             f"from LAMMPS into Python (an empty callback every step, whose zero forces leave "
             f"the grains moving as in bare LAMMPS) costs about {entry * 1e6:.1f} us, "
             f"{entry * 1e6 / n_cb:.2f} us per step at one callback every {n_cb} steps.\n\n"
             "![ratios](overhead.png)\n")
    for lmp, _, _ in runs.values():
        lmp.close()
    write_doc("overhead", "Coupling overhead and throughput",
              f"python benchmarks/overhead.py --rounds {args.rounds} --steps {args.steps} "
              f"--seed {args.seed}", body)


if __name__ == "__main__":
    t0 = time.time()
    main()
    print(f"took {time.time() - t0:.0f} s")
