"""Time one run of the defaults on a benchmark state; prints 'us_per_step phys_s_per_wall_s'.

The time is the process's CPU time (LAMMPS runs on one thread here), not the wall clock:
on a machine shared with study runs, the time a process waits for a core does not count,
so two builds timed one after the other compare far more closely.

Run by benchmarks/compare_builds.py with the Python of each build (so it imports that
build's package and plugin): it must work with older builds, so it uses only
check_run and open_system, which every build since the plugin has.

    python benchmarks/time_state.py STATE_DATA_FILE THETA STEPS WORKDIR [OVERRIDES_JSON]

OVERRIDES_JSON: parameters of the state and the run (benchmarks/three_d_speed.py: the
dimension, the box and the backend), the defaults otherwise.
"""
import gc
import json
import shutil
import sys
import time
from pathlib import Path

from saltation import physics  # first: it keeps numpy's BLAS to one thread
from saltation.simulation import check_run, open_system


def main():
    src, theta, steps, work = Path(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), Path(sys.argv[4])
    overrides = json.loads(sys.argv[5]) if len(sys.argv) > 5 else None
    work.mkdir(parents=True, exist_ok=True)
    for suffix in ("", ".restart", ".wind.json"):  # a private copy: the builds never share files
        shutil.copy(str(src) + suffix, work / (src.name + suffix))
    spec = check_run(work / src.name, "plain", 1.0, 1, work / f"time_{theta}.h5", theta=theta,
                     dump=False, release=False, overrides=overrides)
    dt = physics.contact_coefficients(spec.p).dt
    lmp, _fix = open_system(spec, flux_every=10**9)
    try:
        lmp.command("run 200 pre yes post no")  # set-up, not timed
        gc.freeze()  # as a run does
        per_step = []
        for _ in range(5):
            t0 = time.process_time()
            lmp.command(f"run {steps} pre no post no")
            per_step.append((time.process_time() - t0) / steps)
    finally:
        lmp.close()
    t = sorted(per_step)[2]
    print(f"{t * 1e6:.3f} {dt / t:.5f}")


if __name__ == "__main__":
    main()
