"""Speed of 3D runs against 2D and against LAMMPS's pair granular (issue 40, item 3).

States as deep in grain layers as the default 2D bed: 2D, 250 D and 500 grains; 3D,
250 x L_z D and 2 x 250 x L_z grains (L_z = 4 D: 2000 grains). On each, at rest (the
final state of 1 s at theta 0.01, where transport died: contacts only) and saltating (the
final state of 0.4 s at theta 0.1), the full run step (contacts, integration, the wind fix) is timed with the
project's plugin and with pair granular, each in a process of its own
(benchmarks/time_state.py: the median of 5 blocks, CPU time), the settings alternating
round by round so that a shared machine's drift hits all alike. Reported: us per step,
the CPU seconds per simulated second, ns per mobile grain-step, 3D over 2D per
grain-step, and pair granular over the plugin.

    python benchmarks/three_d_speed.py [--rounds 4] [--steps 1000] [--depth 4]
"""
from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time

from common import ROOT, WORK, saltating_state, table, write_doc


def settings(depth: float) -> dict:
    """(dimension label) -> the parameter overrides of its bed and runs."""
    three = {"dimension": 3, "box_depth": depth, "n_grains": int(2 * 250 * depth)}
    return {"2D": {}, f"3D, L_z = {depth:g} D": three}


def measure(state, theta, steps, work, overrides) -> float:
    r = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "time_state.py"), str(state),
                        str(theta), str(steps), str(work), json.dumps(overrides)],
                       capture_output=True, text=True)
    if r.returncode:
        raise RuntimeError(f"{state.name} {overrides} failed:\n{r.stderr[-2000:]}")
    us, phys_per_wall = map(float, r.stdout.split()[:2])
    return us, 1.0 / phys_per_wall


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=4)
    ap.add_argument("--steps", type=int, default=1000)
    ap.add_argument("--depth", type=float, default=4.0, help="L_z of the 3D box (D)")
    args = ap.parse_args(argv)
    t_start = time.time()
    cases = []  # (dimension label, state label, state file, theta, overrides, n_grains)
    for label, over in settings(args.depth).items():
        sets = [f"{k}={v}" for k, v in over.items()]
        n = over.get("n_grains", 500)
        rest = saltating_state(0.01, 1.0, 1, sets)  # transport died: a bed at rest
        salt = saltating_state(0.1, 0.4, 1, sets)
        for state_label, state, theta in (("at rest (theta 0.01)", rest, 0.01),
                                          ("saltating (theta 0.1)", salt, 0.1)):
            for backend in ("plugin", "granular"):
                cases.append((label, state_label, state, theta, over | {"pair_backend": backend},
                              n))
    times = {i: [] for i in range(len(cases))}
    for r in range(args.rounds):
        print(f"round {r + 1}/{args.rounds}", flush=True)
        for i, (label, state_label, state, theta, over, n) in enumerate(cases):
            times[i].append(measure(state, theta, args.steps, WORK / "three_d" / str(i), over))
    wall = {i: statistics.median(w for _, w in v) for i, v in times.items()}
    times = {i: [us for us, _ in v] for i, v in times.items()}
    med = {i: statistics.median(v) for i, v in times.items()}
    rows = []
    for i, (label, state_label, state, theta, over, n) in enumerate(cases):
        per_grain = med[i] / n
        twin = next(k for k, c in enumerate(cases) if c[1] == state_label and c[4][
            "pair_backend"] == over["pair_backend"] and c[0] == "2D")
        granular_vs = (med[i] / med[i - 1]) if over["pair_backend"] == "granular" else None
        rows.append([label, state_label, over["pair_backend"], n, f"{med[i]:.1f}",
                     f"{wall[i]:.0f}",
                     f"{1e3 * per_grain:.1f}",
                     f"{per_grain / (med[twin] / cases[twin][5]):.2f}",
                     f"{granular_vs:.2f}" if granular_vs else "-",
                     f"{min(times[i]):.1f} - {max(times[i]):.1f}"])
    body = table(["box", "state", "backend", "mobile grains", "us/step",
                  "s per simulated s (one core)", "ns per grain-step",
                  "per grain-step over 2D's", "pair granular over the plugin",
                  "us/step over the rounds"], rows)
    body += (f"\n\n{args.rounds} rounds; in each, every case runs in a process of its own: 5 "
             f"blocks of {args.steps} steps after 200 untimed, the median block, by CPU time. "
             "The full step with the wind fix on; the defaults otherwise. "
             f"Took {time.time() - t_start:.0f} s.\n")
    write_doc("three_d", "3D against 2D, and the plugin against pair granular",
              f"python benchmarks/three_d_speed.py --rounds {args.rounds} --steps "
              f"{args.steps} --depth {args.depth:g}", body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
