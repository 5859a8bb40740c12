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
    import os

    from saltation import mpi

    done = subprocess.run(args, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, **{mpi.CHILD: "1"}))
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


def _cli(*args, env=None):
    import os

    return subprocess.run([sys.executable, "-m", "saltation.cli", *map(str, args)],
                          capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, **(env or {})))


@pytest.mark.slow  # a state and two continuations of it
def test_saltation_run_on_two_ranks_follows_the_one_rank_run(bed_file, tmp_path):
    """`saltation run --ranks 2` from a saltating state (--continue: no grains released,
    so both runs start alike): the result says 2 ranks, every output is in place, and the
    flux follows the 1-rank run's to 1e-9 of its largest value for the first 10 ms
    (measured 8e-12; after that the round-off of the other summation order grows as any
    perturbation of granular flow does: 1e-3 at 20 ms)."""
    import h5py

    state = tmp_path / "state.data"
    done = _cli("run", "--bed", bed_file, "--theta", 0.1, "--duration", 0.05, "--seed", 1,
                "--out", tmp_path / "make.h5", "--no-dump", "--final-state", state, "--quiet")
    assert done.returncode == 0, done.stderr
    q = {}
    for n in (1, 2):
        out = tmp_path / f"c{n}.h5"
        done = _cli("run", "--bed", state, "--theta", 0.1, "--duration", 0.012, "--seed", 3,
                    "--out", out, "--continue", "--ranks", n, "--quiet")
        assert done.returncode == 0, done.stderr
        with h5py.File(out) as h5:
            assert int(h5.attrs["ranks"]) == n
            q[n] = h5["flux/q"][:]
        assert out.with_suffix(".dump").is_file() and not list(tmp_path.glob("c*.partial"))
    assert q[1].size == q[2].size >= 10
    np.testing.assert_allclose(q[2][:10], q[1][:10], rtol=0, atol=1e-9 * np.abs(q[1]).max())
    # the per-run record of the 2-rank run says so, and passes the records' schema; the
    # 1-rank one is as records always were
    from saltation.analysis.survival import records
    from saltation.readers import read_record

    for n in (1, 2):
        path = tmp_path / f"record{n}.json"
        records.write_record(tmp_path / f"c{n}.h5", "rest", path)
        assert read_record(path).get("ranks", 1) == n
        assert ("ranks" in read_record(path)) == (n == 2)


@pytest.mark.slow
def test_a_checkpoint_of_two_ranks_resumes_on_one(bed_file, tmp_path):
    """A 2-rank run that kills itself after its first checkpoint (the test hook of
    saltation/checkpoint.py) goes on with --resume on one rank to its end."""
    import h5py

    from saltation import checkpoint

    out = tmp_path / "r.h5"
    args = ["run", "--bed", bed_file, "--theta", 0.1, "--duration", 0.04, "--seed", 2,
            "--out", out, "--checkpoint-interval", 0.02, "--quiet"]
    killed = _cli(*args, "--ranks", 2, env={checkpoint.KILL_AFTER_CHECKPOINT: "1"})
    assert killed.returncode != 0 and not out.exists()
    assert list(checkpoint.directory(out).glob("step*.npz"))
    done = _cli(*args, "--resume")
    assert done.returncode == 0, done.stderr
    with h5py.File(out) as h5:
        assert h5.attrs["resumed_at"].tolist() == pytest.approx([0.02], abs=1e-4)
        assert int(h5.attrs["ranks"]) == 1 and h5.attrs["duration_simulated"] >= 0.04 - 1e-9


@pytest.mark.parametrize("extra, words", [
    (["--ranks", "0"], "at least 1 rank"),
    (["--ranks", "200"], "at most 100 pieces"),
    (["--ranks", "2", "--scene", "perturb"], "runs on one rank so far"),
    (["--ranks", "2", "--set", "pair_backend=granular"], "needs the project's plugin"),
])
def test_bad_rank_counts_are_refused_before_any_run(bed_file, tmp_path, capsys, extra, words):
    from saltation import cli

    code = cli.main(["run", "--bed", str(bed_file), "--theta", "0.1", "--duration", "0.01",
                     "--seed", "1", "--out", str(tmp_path / "r.h5"), "--quiet", *extra])
    err = capsys.readouterr().err
    assert code == 2 and words in err and err.count("\n") == 1, err
    assert not list(tmp_path.iterdir())  # nothing made


def test_no_launcher_is_refused_with_the_way_out(bed_file, tmp_path, capsys, monkeypatch):
    from saltation import cli, mpi

    monkeypatch.setattr(mpi, "launcher", lambda: None)
    code = cli.main(["run", "--bed", str(bed_file), "--theta", "0.1", "--duration", "0.01",
                     "--seed", "1", "--out", str(tmp_path / "r.h5"), "--quiet", "--ranks", "2"])
    err = capsys.readouterr().err
    assert code == 2 and "no mpiexec found" in err and "--ranks 1" in err, err


@pytest.mark.slow
def test_a_run_started_on_several_ranks_by_hand_is_refused(bed_file, tmp_path):
    """`mpiexec -n 2 saltation run ...` without --ranks: exit 2 on every rank, with the
    command to use instead, and nothing written."""
    args = [str(MPIEXEC), "-n", "2", sys.executable, "-m", "saltation.cli", "run", "--bed",
            str(bed_file), "--theta", "0.1", "--duration", "0.01", "--seed", "1", "--out",
            str(tmp_path / "r.h5"), "--quiet"]
    done = subprocess.run(args, capture_output=True, text=True, timeout=300)
    assert done.returncode == 2, done.stderr
    assert "--ranks 2" in done.stderr and not list(tmp_path.iterdir())
