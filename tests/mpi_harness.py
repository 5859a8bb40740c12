"""One run's system on however many MPI ranks it is started on (tests/test_mpi.py):

    SALTATION_MPI_CHILD=1 mpiexec -n N python tests/mpi_harness.py BED THETA STEPS OUT_PREFIX \
        [OVERRIDES_JSON]

builds the run of BED at THETA (plain scene, no release, no outputs of its own) through
saltation.simulation.open_system, takes the forces of the set-up step, runs STEPS steps
and writes, from every rank, OUT_PREFIX.rankK.npz: the forces of step 0, positions and
velocities after STEPS steps (all grains, by id, gathered by LAMMPS), and that rank's
wind state (the profile, the relaxed grain stress, the flux records). With
SALTATION_TIME_BLOCKS=B it also times B blocks of STEPS steps after those (wall clock,
every rank in step) and stores their median in us per step (benchmarks/mpi_speed.py)."""
import json
import os
import sys
import time
from pathlib import Path

import numpy as np

from saltation.simulation import check_run, open_system


def main():
    bed, theta, steps, prefix = Path(sys.argv[1]), float(sys.argv[2]), int(sys.argv[3]), \
        sys.argv[4]
    overrides = json.loads(sys.argv[5]) if len(sys.argv) > 5 else None
    rank = int(os.environ.get("PMI_RANK", "0"))
    out = Path(f"{prefix}.rank{rank}.h5")  # every rank its own names: nothing is shared
    spec = check_run(bed, "plain", 1.0, 1, out, theta=theta, dump=False, release=False,
                     overrides=overrides)
    lmp, fix = open_system(spec, flux_every=20, log_file=f"{prefix}.rank{rank}.log")
    try:
        n = lmp.get_natoms()

        def gathered(name):
            return np.ctypeslib.as_array(lmp.gather_atoms(name, 1, 3)).reshape(n, 3).copy()

        lmp.command("run 0 pre yes post no")
        f0 = gathered("f")
        lmp.command(f"run {steps} pre no post no")
        x, v = gathered("x"), gathered("v")
        blocks = []
        for _ in range(int(os.environ.get("SALTATION_TIME_BLOCKS", "0"))):
            t0 = time.perf_counter()
            lmp.command(f"run {steps} pre no post no")
            blocks.append((time.perf_counter() - t0) / steps * 1e6)
        np.savez(f"{prefix}.rank{rank}.npz", f0=f0, x=x, v=v, ut=fix.ut, ub=fix.ub,
                 tau=fix.tau, origin=fix.origin, q=np.asarray(fix.records.flux["q"]),
                 vmax=np.asarray(fix.records.flux["vmax"]),
                 ranks=lmp.extract_setting("world_size"), nlocal=lmp.extract_setting("nlocal"),
                 us_per_step=float(np.median(blocks)) if blocks else np.nan)
    finally:
        lmp.close()


if __name__ == "__main__":
    main()
