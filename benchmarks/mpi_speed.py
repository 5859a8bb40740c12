"""One run on 1 and 2 MPI ranks, side by side (issue 41, item 3): the wall time per step
of the full step (contacts, integration, the wind fix with its reductions) on beds of
250, 1000 and 4000 D (500, 2000 and 8000 grains, 2 per D as the default bed), at rest in
the wind of theta 0.01 and 0.05, each case a process group of its own under the MPI
wheel's mpiexec (tests/mpi_harness.py: 3 blocks of STEPS steps after 200 + STEPS untimed,
their median), the rank counts alternating round by round. Reported: us per step, the
speed-up (1 rank's time over 2 ranks') and the efficiency (speed-up / 2). Needs the two
cores to itself: run it on an otherwise idle machine.

    python benchmarks/mpi_speed.py [--rounds 3] [--steps 500]
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from common import ROOT, WORK, table, write_doc

HARNESS = ROOT / "tests" / "mpi_harness.py"
MPIEXEC = Path(sys.executable).with_name("mpiexec")
WIDTHS = (250, 1000, 4000)


def bed_of(width: int) -> Path:
    """A settled bed of ``width`` D and 2 grains per D, made once."""
    out = WORK / "mpi" / f"bed_L{width}.data"
    if not out.exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        subprocess.run([str(Path(sys.executable).with_name("saltation")), "bed", "--seed", "1",
                        "--out", str(out), "--quiet", "--set", f"box_width={width}", "--set",
                        f"n_grains={2 * width}"], check=True)
    return out


def measure(ranks: int, width: int, theta: float, steps: int) -> float:
    prefix = WORK / "mpi" / f"t_L{width}_n{ranks}_theta{theta}"
    over = {"box_width": float(width), "n_grains": 2 * width}
    env = dict(os.environ, SALTATION_TIME_BLOCKS="3", SALTATION_MPI_CHILD="1")
    done = subprocess.run([str(MPIEXEC), "-n", str(ranks), sys.executable, str(HARNESS),
                           str(bed_of(width)), str(theta), str(steps), str(prefix),
                           json.dumps(over)], capture_output=True, text=True, env=env)
    if done.returncode:
        raise RuntimeError(done.stderr[-2000:])
    return float(np.load(f"{prefix}.rank0.npz")["us_per_step"])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--steps", type=int, default=500)
    args = ap.parse_args(argv)
    t0 = time.time()
    cases = [(w, theta) for w in WIDTHS for theta in (0.01, 0.05)]
    times = {(c, n): [] for c in cases for n in (1, 2)}
    for r in range(args.rounds):
        print(f"round {r + 1}/{args.rounds}", flush=True)
        for c in cases:
            for n in ((1, 2) if r % 2 == 0 else (2, 1)):
                times[(c, n)].append(measure(n, *c, args.steps))
    rows = []
    for w, theta in cases:
        one, two = (statistics.median(times[((w, theta), n)]) for n in (1, 2))
        ratios = [a / b for a, b in zip(times[((w, theta), 1)], times[((w, theta), 2)])]
        rows.append([w, 2 * w, theta, f"{one:.1f}", f"{two:.1f}",
                     f"{statistics.median(ratios):.2f} ({min(ratios):.2f} - {max(ratios):.2f})",
                     f"{statistics.median(ratios) / 2:.2f}"])
    body = table(["L (D)", "grains", "theta", "us/step, 1 rank", "us/step, 2 ranks",
                  "speed-up (rounds' range)", "efficiency"], rows)
    body += (f"\n\n{args.rounds} rounds, the rank counts alternating; wall time of 3 blocks "
             f"of {args.steps} steps after {200 + args.steps} untimed, their median. Took "
             f"{time.time() - t0:.0f} s.\n")
    write_doc("mpi", "One run on 1 and 2 MPI ranks",
              f"python benchmarks/mpi_speed.py --rounds {args.rounds} --steps {args.steps}", body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
