"""One run's system on 2 MPI ranks against 1 (issue 41): LAMMPS's domain decomposition
with the project's plugin and the wind fix's reductions (plugins/wind_fix.py, the
plugin's saltation_allreduce). tests/mpi_harness.py builds the run on every rank started
by the MPI wheel's mpiexec and writes what each rank holds.

Tolerances: forces at the set-up step to 1e-12 of the largest (round-off: the same pairs
summed in another order), positions after 200 steps to 1e-9 D (the issue's bound; measured
1e-16 - 1e-14 D), the wind profile bit for bit the same on both ranks (every rank reduces
the same numbers) and to 1e-12 m/s of the 1-rank one."""
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import D

HARNESS = Path(__file__).with_name("mpi_harness.py")
MPIEXEC = Path(sys.executable).with_name("mpiexec")

pytestmark = pytest.mark.skipif(not MPIEXEC.exists(), reason="no mpiexec beside the Python "
                                "(the mpich wheel puts it there)")


def _run(ranks, bed, prefix, theta, steps, overrides=None):
    args = [str(MPIEXEC), "-n", str(ranks), sys.executable, str(HARNESS), str(bed), str(theta),
            str(steps), str(prefix)] + ([json.dumps(overrides)] if overrides else [])
    done = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr[-3000:]
    return [dict(np.load(f"{prefix}.rank{k}.npz")) for k in range(ranks)]


def _compare(one, two):
    (a,), (b, c) = one, two
    assert int(b["ranks"]) == 2 and int(a["ranks"]) == 1
    assert b["nlocal"] > 0 and c["nlocal"] > 0  # the grains are shared between the ranks
    scale = np.abs(a["f0"]).max()
    np.testing.assert_allclose(b["f0"], a["f0"], rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(b["x"], a["x"], rtol=0, atol=1e-9 * D)
    np.testing.assert_allclose(b["v"], a["v"], rtol=0, atol=1e-9)
    for key in ("ut", "ub", "tau", "q", "vmax"):
        np.testing.assert_array_equal(b[key], c[key], err_msg=key)  # every rank the same
        np.testing.assert_allclose(b[key], a[key], rtol=1e-12, atol=1e-15, err_msg=key)
    assert float(b["origin"]) == float(c["origin"])
    assert np.abs(a["v"]).max() > 1e-3  # grains moved: the comparison means something


@pytest.mark.slow  # two LAMMPS runs under mpiexec
def test_two_ranks_give_the_one_rank_forces_trajectories_and_wind(bed_file, tmp_path):
    """The default 2D bed at theta 0.02 (the issue's case), 200 steps."""
    _compare(_run(1, bed_file, tmp_path / "one", 0.02, 200),
             _run(2, bed_file, tmp_path / "two", 0.02, 200))


@pytest.mark.slow
def test_two_ranks_of_a_3d_bed_give_the_one_rank_result(tmp_path):
    """A 3D bed (50 x 4 D, 400 grains) at theta 0.05, 300 steps: the box is cut along x
    and z, never along the height (system.lmp's processors * 1 *)."""
    from saltation import cli

    over = {"dimension": 3, "box_depth": 4.0, "box_width": 50.0, "n_grains": 400}
    bed = tmp_path / "bed3d.data"
    assert cli.main(["bed", "--seed", "2", "--out", str(bed), "--quiet"]
                    + [a for k, v in over.items() for a in ("--set", f"{k}={v}")]) == 0
    _compare(_run(1, bed, tmp_path / "one", 0.05, 300, over),
             _run(2, bed, tmp_path / "two", 0.05, 300, over))
