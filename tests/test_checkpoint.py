"""Checkpoints: a run killed with SIGKILL mid-way and resumed gives the uninterrupted
run's result bit for bit (saltation/checkpoint.py)."""
from __future__ import annotations

import os
import signal
import subprocess
import sys
import time

import h5py
import numpy as np
import pytest

from saltation import checkpoint
from saltation.parameters import ConfigError
from saltation.simulation import check_run, run

INTERVAL = 0.02  # s between checkpoints
DURATION = 0.12  # s: the kill comes after the first checkpoint, well before the end


def _cli(*args):
    return [sys.executable, "-m", "saltation.cli", "run", *map(str, args), "--quiet"]


def _run_killed_then_resumed(bed, out, extra):
    """Start the run, SIGKILL it once its first checkpoint exists, then resume it."""
    args = ["--bed", bed, "--theta", 0.1, "--duration", DURATION, "--seed", 2, "--out", out,
            "--checkpoint-interval", INTERVAL, *extra]
    proc = subprocess.Popen(_cli(*args), stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    folder = checkpoint.directory(out)
    deadline = time.monotonic() + 120
    while not list(folder.glob("step*.npz")):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no checkpoint written in 2 min"
        time.sleep(0.005)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    assert not out.exists()  # killed before its result: nothing that looks finished
    killed_at = [checkpoint._step_of(f) for f in folder.glob("step*.npz")]
    done = subprocess.run(_cli(*args, "--resume"), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert not folder.exists()  # removed once the result is written
    return killed_at


def _series(path):
    with h5py.File(path) as h5:
        return ({k: h5[k][:] for k in ("flux/time", "flux/q", "flux/vmax", "wind/u",
                                       "wind/tau_g", "wind/h0", "release/id", "release/y")},
                dict(h5.attrs))


@pytest.mark.parametrize("variant", [
    [],  # the default: the project's plugin, normal contacts
    ["--set", "contact_model=friction", "--no-dump"],  # pair granular with contact history
])
def test_a_killed_run_resumes_to_the_uninterrupted_result(bed_file, tmp_path, variant):
    straight, killed = tmp_path / "straight.h5", tmp_path / "killed.h5"
    done = subprocess.run(_cli("--bed", bed_file, "--theta", 0.1, "--duration", DURATION,
                               "--seed", 2, "--out", straight, "--checkpoint-interval",
                               INTERVAL, *variant), capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    killed_at = _run_killed_then_resumed(bed_file, killed, variant)
    a, attrs_a = _series(straight)
    b, attrs_b = _series(killed)
    assert attrs_b["resumed_at"].size >= 1 and attrs_a["resumed_at"].size == 0
    assert 0 < attrs_b["resumed_at"][0] < DURATION and min(killed_at) > 0
    # bit for bit: the same grains, velocities, contact history, wind state and random
    # state after the restart, and the same LAMMPS set-up at the checkpoint in both runs
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert a["flux/q"].max() > 0.005  # transport was under way (not a trivially equal rest)
    for key in ("duration_simulated", "health.max_overlap", "health.lid_contact_share"):
        assert attrs_a[key] == attrs_b[key], key
    if "--no-dump" not in variant:  # the dump was cut back to the checkpoint and appended
        dumps = [path.with_suffix(".dump").read_bytes() for path in (straight, killed)]
        assert dumps[0] == dumps[1]


def test_resume_without_a_checkpoint_starts_afresh(bed_file, tmp_path):
    out = tmp_path / "fresh.h5"
    spec = check_run(bed_file, "plain", 0.02, 2, out, theta=0.1, dump=False, resume=True)
    assert spec.resume_from is None
    summary = run(spec, quiet=True)
    assert summary["resumed_at"].size == 0 and out.is_file()


def test_a_checkpoint_of_another_run_is_refused_before_lammps_starts(bed_file, tmp_path,
                                                                     monkeypatch):
    out = tmp_path / "r.h5"
    spec = check_run(bed_file, "plain", 0.04, 2, out, theta=0.1, dump=False,
                     checkpoint_interval=0.01)

    class Stop(Exception):
        pass

    save = checkpoint.save

    def stop_after_first(*args, **kwargs):
        save(*args, **kwargs)
        raise Stop

    monkeypatch.setattr(checkpoint, "save", stop_after_first)
    with pytest.raises(Stop):
        run(spec, quiet=True)
    monkeypatch.undo()
    assert list(checkpoint.directory(out).glob("step*.npz"))
    with pytest.raises(ConfigError, match=r"another run \(it differs in theta\)"):
        check_run(bed_file, "plain", 0.04, 2, out, theta=0.05, dump=False, resume=True)
    with pytest.raises(ConfigError, match="differs in restitution"):
        check_run(bed_file, "plain", 0.04, 2, out, theta=0.1, dump=False, resume=True,
                  overrides={"restitution": 0.5})
    # a longer duration is allowed: the run goes on further
    assert check_run(bed_file, "plain", 0.08, 2, out, theta=0.1, dump=False, resume=True)


@pytest.mark.parametrize("block", [1 << 20, 7, 15])  # blocks far smaller than a snapshot too
def test_the_dump_is_cut_back_to_the_checkpoint(tmp_path, block):
    frames = [b"ITEM: TIMESTEP\n%d\nITEM: NUMBER OF ATOMS\n2\n" % s + b"1 2 3\n" * 500
              for s in (0, 100, 200, 300)]
    dump = tmp_path / "r.dump.partial"
    at_checkpoint = len(b"".join(frames[:3]))  # the size when step 200 was checkpointed
    # the checkpoint's own snapshot goes (the resumed set-up writes it again), as does
    # what the killed run wrote after the checkpoint
    dump.write_bytes(b"".join(frames))
    checkpoint.truncate_dump(dump, at_checkpoint, 200, block=block)
    assert dump.read_bytes() == b"".join(frames[:2])
    # a checkpoint at a step with no snapshot keeps all it had
    dump.write_bytes(b"".join(frames))
    checkpoint.truncate_dump(dump, at_checkpoint, 250, block=block)
    assert dump.read_bytes() == b"".join(frames[:3])
