"""Coupling overhead and throughput on a saltating state (issue 4, items 2 and 3).

Several LAMMPS instances in one process start from the same saltating state
(theta = 0.1 after 0.4 s); they take turns running blocks of steps, so machine
noise hits every variant alike. Reported: wall time per step (median over the
blocks), the ratio to bare LAMMPS (no wind fix, same state and time step), and
physical seconds per wall second.

    python benchmarks/overhead.py [--blocks 7] [--steps 2000]
"""
from __future__ import annotations

import argparse
import time

from common import Timer, median, saltating_state, table, write_doc

from saltation import physics
from saltation.simulation import check_run, open_system

VARIANTS = {
    # name: (parameter overrides, wind fix on, overlap check on, scene, dump every (s))
    "bare LAMMPS": ({}, False, True, "plain", 0),
    "wind fix (defaults)": ({}, True, True, "plain", 0),
    "wind fix, no overlap check": ({}, True, False, "plain", 0),
    "wind fix, overlap check every 20 steps": ({"overlap_check_interval": 20}, True, True,
                                               "plain", 0),
    "wind fix, callback every 10 steps": ({"callback_interval": 10}, True, True, "plain", 0),
    "wind fix, callback every step": ({"callback_interval": 1}, True, True, "plain", 0),
    "wind fix, lift scene (lift on)": ({}, True, True, "lift", 0),
    "wind fix, dump every 1 ms": ({}, True, True, "plain", 1e-3),
    "bare LAMMPS, skin 1 D": ({"neighbor_skin": 1.0}, False, True, "plain", 0),
    "bare LAMMPS, skin 2 D": ({"neighbor_skin": 2.0}, False, True, "plain", 0),
}


def instance(state, overrides, with_fix, overlap, scene, dump_s):
    spec = check_run(state, scene, 1.0, 1, state.with_name("overhead.h5"), theta=0.1,
                     overrides=overrides, dump=False, release=False)
    dt = physics.contact_coefficients(spec.p).dt
    dump_every = int(round(dump_s / dt)) if dump_s else 0
    lmp, fix = open_system(spec, flux_every=10**9, dump_every=dump_every,
                           dump_file=state.with_name("overhead.dump"))
    fix.overlap_check = overlap
    if not with_fix:
        lmp.command("unfix wind")
    lmp.command("run 200 pre yes post no")  # set-up and neighbour lists, not timed
    return lmp, fix, physics.contact_coefficients(spec.p).dt


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--blocks", type=int, default=7)
    ap.add_argument("--steps", type=int, default=2000)
    args = ap.parse_args()
    state = saltating_state()
    runs = {name: instance(state, *v) for name, v in VARIANTS.items()}
    times = {name: [] for name in runs}
    for b in range(args.blocks):
        for name, (lmp, _, _) in runs.items():
            with Timer() as t:
                lmp.command(f"run {args.steps} pre no post no")
            times[name].append(t.s / args.steps)
        print(f"block {b + 1}/{args.blocks}", flush=True)
    bare = median(times["bare LAMMPS"])
    rows = []
    for name, (lmp, fix, dt) in runs.items():
        m = median(times[name])
        rows.append([name, f"{m * 1e6:.1f}", f"{m / bare:.3f}",
                     f"{min(times[name]) * 1e6:.1f} - {max(times[name]) * 1e6:.1f}",
                     f"{dt / m:.4f}"])
        lmp.close()
    body = table(["variant", "us/step (median)", "ratio to bare", "range (us/step)",
                  "physical s per wall s"], rows)
    body += (f"\n\n{args.blocks} blocks of {args.steps} steps each, taken in turn; state: "
             "theta = 0.1 after 0.4 s of saltation, 500 mobile + floor grains, dt = "
             f"{runs['bare LAMMPS'][2] * 1e6:.3f} us.\n")
    write_doc("overhead", "Coupling overhead and throughput",
              f"python benchmarks/overhead.py --blocks {args.blocks} --steps {args.steps}", body)


if __name__ == "__main__":
    t0 = time.time()
    main()
    print(f"took {time.time() - t0:.0f} s")
