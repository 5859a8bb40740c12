"""Throughput and coupling overhead at the onset and in strong saltation (issue 10, item 6).

Three states of seed 1, each the end of a run from rest: theta = 0.01 (transport dies
within 0.2 s: a resting bed full of contacts under the wind), theta = 0.015 after 1 s
(transport alive near the onset, where the statistics study spends most of its time)
and theta = 0.1 after 0.4 s (strong saltation). On each, several LAMMPS instances in one
process continue the same state at its theta. In each round every instance runs one
block of steps, in a new random order, so machine noise hits every variant alike.

* throughput: physical seconds simulated per wall second (median over rounds, and the
  fastest round: on a shared machine the one least slowed by others), and its ratio to
  pair granular at the old defaults (dt_fraction 0.05, skin 0.5 D, no
  restitution correction) in the same round, with the 95 % interval of the median;
* the wind fix's overhead: time per step of the coupled run over the same instance
  without the fix (its grains then move without wind, slightly differently), and,
  noise-free, the share of the run spent inside the callback (timed around it), which
  alone makes a ratio 1 / (1 - share);
* where a step goes: LAMMPS's own timer (Pair, Neigh, Comm, Modify, Other) over a
  final block of each instance.

    python benchmarks/overhead.py [--rounds 30] [--steps 2000] [--seed 1]
"""
from __future__ import annotations

import argparse
import gc
import math
import random
import re
import time

from saltation import parameters, physics  # first: it keeps numpy's BLAS to one thread
from saltation.simulation import check_run, open_system
from saltation.statistics import Z95

import numpy as np
from common import DOCS, Timer, median, saltating_state, table, write_doc

OLD = {"pair_backend": "granular", "dt_fraction": 0.05, "neighbor_skin": 0.5,
       "restitution_correction": False}
VARIANTS = {
    # name: (parameter overrides, wind fix on, scene)
    "pair granular, old defaults, wind fix": (OLD, True, "plain"),
    "pair granular, old defaults, no wind fix": (OLD, False, "plain"),
    "plugin, new defaults, wind fix": ({}, True, "plain"),
    "plugin, new defaults, no wind fix": ({}, False, "plain"),
    "plugin, new defaults, callback every 10 steps": ({"callback_interval": 10}, True, "plain"),
    "plugin, new defaults, lift scene": ({}, True, "lift"),
    "plugin, letter law, wind fix": ({"contact_model": "letter"}, True, "plain"),
    "pair granular, new defaults, wind fix": ({"pair_backend": "granular"}, True, "plain"),
    "plugin, new defaults, without the list changes of 2026-12-17": ({}, True, "plain"),
}
# LAMMPS commands after the set-up of some variants: the plugin as it was before its short
# contact list, its own list check, floor pairs kept and wide bins (the same build with
# these turned off: the state of 2026-12-17, second stop)
COMMANDS = {
    "plugin, new defaults, without the list changes of 2026-12-17": (
        "pair_style saltation/contact pair frozen 2 discrete 1 margin -1",
        "fix_modify step neighbor_check no",
        "neigh_modify every 1 delay 0 check yes exclude type 2 2 binsize 0.0"),
}
STATES = {0.01: 1.0, 0.015: 1.0, 0.1: 0.4}  # theta: seconds from rest before the state
REFERENCE = "pair granular, old defaults, wind fix"
# the change measured head to head in the same rounds: (without it, with it)
CHANGE = ("plugin, new defaults, without the list changes of 2026-12-17",
          "plugin, new defaults, wind fix")


class TimedCallback:
    """Wraps a WindFix's callback and adds up the wall time spent in it."""

    def __init__(self, fix):
        self.fix = fix  # keeps the fix alive with its instance
        self.inner = fix.callback
        self.s = 0.0
        self.calls = 0

    def __call__(self, *args):
        t0 = time.perf_counter()
        self.inner(*args)
        self.s += time.perf_counter() - t0
        self.calls += 1


def instance(state, theta, name, overrides, with_fix, scene):
    tag = re.sub(r"\W+", "_", name)
    spec = check_run(state, scene, 1.0, 1, state.with_name(f"overhead_{theta}_{tag}.h5"),
                     theta=theta, overrides=overrides, dump=False, release=False)
    dt = physics.contact_coefficients(spec.p).dt
    lmp, fix = open_system(spec, flux_every=10**9)
    timer = None
    if not with_fix:  # the wind off: fix saltation/step's (plugin) or fix external "wind"
        lmp.command("fix_modify step wind 0" if parameters.uses_plugin(spec.p) else "unfix wind")
    else:
        timer = fix.callback = TimedCallback(fix)
    for command in COMMANDS.get(name, ()):
        lmp.command(command)
    lmp.command("run 200 pre yes post no")  # set-up and neighbour lists, not timed
    if timer is not None:
        timer.s, timer.calls = 0.0, 0
    return {"lmp": lmp, "timer": timer, "dt": dt, "log": spec.out.with_suffix(".lammps.log")}


def describe(state):
    """What the run that made ``state`` ended in (its result file beside it)."""
    import h5py

    with h5py.File(state.with_suffix(".h5")) as h5:
        a = h5.attrs
        if a["settled"]:
            return f"transport died at {a['settle_time']:.2f} s: a bed at rest"
        return f"transport alive after {a['duration_simulated']:.1f} s"


def median_ci(xs, z=Z95):
    """Median and its 95 % confidence interval from order statistics (n >= 6)."""
    xs = sorted(xs)
    n = len(xs)
    half = z * math.sqrt(n) / 2.0
    lo = max(int(math.floor(n / 2.0 - half)), 0)
    hi = min(int(math.ceil(n / 2.0 + half)), n - 1)
    return median(xs), xs[lo], xs[hi]


def breakdown(inst, steps):
    """us per step of LAMMPS's timer sections over one more block (pre yes: the counters,
    such as the number of neighbour-list builds, start from zero; post yes: the summary)."""
    inst["lmp"].command(f"run {steps} pre yes post yes")
    log = inst["log"].read_text().split("Loop time")[-1]
    out = {k: float(v) / steps * 1e6 for k, v in
           re.findall(r"^(Pair|Neigh|Comm|Modify|Output)\s+\|\s+\S+\s+\|\s+(\S+)", log, re.M)}
    out["total"] = float(re.search(r"of (\S+) on", log).group(1)) / steps * 1e6
    out["builds"] = int(re.search(r"Neighbor list builds = (\d+)", log).group(1))
    return out


def plot(rows, out):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(8, 0.32 * len(rows) + 1.4))
    y = np.arange(len(rows))[::-1]
    for k, (label, theta, ci) in enumerate(rows):
        ax.errorbar(ci[0], y[k], xerr=[[ci[0] - ci[1]], [ci[2] - ci[0]]], fmt="o", ms=4,
                    capsize=3, color=f"C{list(STATES).index(theta)}")
    ax.set_yticks(y, [f"theta {t}: {n}" for n, t, _ in rows], fontsize=7)
    ax.axvline(1.0, color="0.5", lw=0.8)
    ax.set_xscale("log")
    ax.set_xlabel("throughput over pair granular, old defaults, wind fix\n"
                  "(physical s per wall s; median over rounds, 95 % CI)")
    fig.tight_layout()
    fig.savefig(out, dpi=130)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--rounds", type=int, default=30)
    ap.add_argument("--steps", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=1, help="seed of the order of the instances")
    args = ap.parse_args()
    runs, described = {}, {}
    for theta, dur in STATES.items():
        state = saltating_state(theta=theta, duration=dur)
        described[theta] = describe(state)
        for name, (ov, with_fix, scene) in VARIANTS.items():
            runs[(theta, name)] = instance(state, theta, name, ov, with_fix, scene)
    gc.freeze()  # as a run does (saltation/simulation.py)
    per_step = {k: [] for k in runs}
    order = list(runs)
    rng = random.Random(args.seed)
    for r in range(args.rounds):
        rng.shuffle(order)
        for k in order:
            with Timer() as t:
                runs[k]["lmp"].command(f"run {args.steps} pre no post no")
            per_step[k].append(t.s / args.steps)
        if (r + 1) % 5 == 0 or r + 1 == args.rounds:
            print(f"round {r + 1}/{args.rounds}", flush=True)
    body, plot_rows = "", []
    for theta in STATES:
        rows = []
        ref = per_step[(theta, REFERENCE)]
        ref_dt = runs[(theta, REFERENCE)]["dt"]
        for name, (ov, with_fix, _) in VARIANTS.items():
            inst = runs[(theta, name)]
            ts = per_step[(theta, name)]
            speed = [inst["dt"] / t for t in ts]
            ratio = median_ci([inst["dt"] / t / (ref_dt / tr) for t, tr in zip(ts, ref)])
            plot_rows.append((name, theta, ratio))
            bare = name.replace("wind fix", "no wind fix")
            over = ""
            if with_fix and (theta, bare) in runs and bare != name:
                o = median_ci([a / b for a, b in zip(ts, per_step[(theta, bare)])])
                share = inst["timer"].s / (sum(ts) * args.steps)
                over = (f"{o[0]:.3f} ({o[1]:.3f} - {o[2]:.3f}); in callback {100 * share:.1f} %"
                        f" = {1 / (1 - share):.3f}")
            rows.append([name, f"{inst['dt'] * 1e6:.2f}", f"{median(ts) * 1e6:.1f}",
                         f"{median(speed):.4f}", f"{max(speed):.4f}",
                         f"{ratio[0]:.2f} ({ratio[1]:.2f} - {ratio[2]:.2f})", over])
        gain = median_ci([a / b for a, b in zip(per_step[(theta, CHANGE[0])],
                                                 per_step[(theta, CHANGE[1])])])
        body += (f"## theta = {theta} (state: {STATES[theta]} s from rest, {described[theta]})"
                 f"\n\nThis stop's list changes (the short contact list, fix saltation/step's "
                 f"list check, floor pairs in LAMMPS's list, wide bins): time per "
                 f"step without them (\"{CHANGE[0]}\") over the new defaults with the wind "
                 f"fix, in the same rounds: **{gain[0]:.3f}** ({gain[1]:.3f} - {gain[2]:.3f})."
                 "\n\n" + table(
            ["variant", "dt (us)", "us/step (median)", "physical s per wall s (median)",
             "fastest round", "throughput / pair granular at the old defaults (95 % CI)",
             "wind fix: time per step / without it (95 % CI); share in the callback"], rows)
            + "\n\n")
        secs = []
        for name in VARIANTS:
            b = breakdown(runs[(theta, name)], args.steps)
            secs.append([name] + [f"{b.get(k, 0.0):.1f}" for k in
                                  ("total", "Pair", "Neigh", "Comm", "Modify")]
                        + [f"{b['total'] - sum(b.get(k, 0.0) for k in ('Pair', 'Neigh', 'Comm', 'Modify', 'Output')):.1f}",
                           f"{args.steps / max(b['builds'], 1):.0f}"])
        body += (f"Where a step goes at theta = {theta} (LAMMPS's timer, us per step, one block "
                 f"of {args.steps} steps; Modify includes the wind callback):\n\n"
                 + table(["variant", "total", "Pair", "Neigh", "Comm", "Modify", "Other",
                          "steps per list build"], secs) + "\n\n")
    plot(plot_rows, DOCS / "overhead.png")
    for inst in runs.values():
        inst["lmp"].close()
    body += (f"{args.rounds} rounds of {args.steps} steps, instances in a new random order each "
             "round, one core; 500 mobile + floor grains. 'Old defaults': the defaults before "
             "issue 10 (pair granular, dt_fraction 0.05, skin 0.5 D). 'No wind fix' instances "
             "run the same state without wind, so their grains move a little differently.\n\n"
             "![throughput ratios](overhead.png)\n")
    write_doc("overhead", "Throughput and coupling overhead",
              f"python benchmarks/overhead.py --rounds {args.rounds} --steps {args.steps} "
              f"--seed {args.seed}", body)


if __name__ == "__main__":
    t0 = time.time()
    main()
    print(f"took {time.time() - t0:.0f} s")
