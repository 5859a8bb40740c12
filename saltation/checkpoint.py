"""Checkpoints of a run, so that a killed run resumes (``saltation run ... --resume``).

A checkpoint of RUN.h5 is a pair of files in RUN.checkpoint/, both written atomically:
``stepN.restart`` (LAMMPS's restart: grains, velocities and the contact history of the
friction variant) and then ``stepN.npz`` (the wind fix's state and records, the time
loop's state, the random generator's state and what identifies the run). The .npz is
written last, so a checkpoint counts only once both exist; older ones are then removed,
and the folder is removed when the run has written its result.

A checkpoint is a full LAMMPS set-up of the next chunk (neighbour lists rebuilt, atoms
sorted), in the uninterrupted run as in the resumed one: a resumed run repeats the
uninterrupted run bit for bit (tests/test_checkpoint.py). Runs with different
checkpoint intervals differ at round-off and then, chaotically, in the details.

A test hook: with the environment variable SALTATION_KILL_AFTER_CHECKPOINT=1 a run kills
itself with SIGKILL (no clean-up, as ``kill -9`` or a lost node) right after its first
checkpoint is complete, and with SALTATION_KILL_AFTER_CHECKPOINT=group it kills its whole
process group (a Snakemake sweep started in a session of its own, with all its jobs): the
tests kill a run at a known point, whatever the machine's speed.
"""
from __future__ import annotations

import hashlib
import json
import os
import shutil
import signal
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from saltation.atomic import atomic_path, partial_path
from saltation.parameters import ConfigError

# physical time (s) between checkpoints when --checkpoint-interval is not given: a killed
# run at the onset (about 15 s of wall time per physical second on this project's 2-core
# machine, docs/benchmarks/) loses at most about 15 s of work
DEFAULT_INTERVAL = 1.0
KILL_AFTER_CHECKPOINT = "SALTATION_KILL_AFTER_CHECKPOINT"  # the test hook (module docstring)


def directory(out) -> Path:
    """The checkpoint folder of the result file ``out``."""
    out = Path(out)
    return out.with_name(out.stem + ".checkpoint")


@dataclass
class LoopState:
    """Where the time loop stands: everything it needs to go on after a checkpoint."""
    step: int = 0
    t_active: float = 0.0  # s, the last time transport was active
    n_seen: int = 0  # flux records already scanned for activity
    hits: int = 0  # consecutive checks with the flux known to flux_precision
    next_perturb: int = -1  # step of the next perturbation (-1: none)
    perturb_t: list = field(default_factory=list)  # s
    perturb_n: list = field(default_factory=list)  # grains lifted
    wall_time: float = 0.0  # s of wall time in the loop before this segment
    resumed_at: list = field(default_factory=list)  # s of physical time of each resume


@dataclass
class Checkpoint:
    step: int
    restart: Path
    loop: LoopState
    fix: dict
    rng: dict
    release: dict
    carried: bool
    dump_bytes: int


def identity(spec) -> dict:
    """What a checkpoint must share with the run that resumes it (the duration may grow)."""
    return {"theta": spec.theta, "scene": spec.scene, "seed": spec.seed,
            "release": spec.release, "dump": spec.dump, "bed_sha256": _sha256(spec.bed),
            "parameters": spec.p}


def _sha256(path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def save(lmp, spec, loop: LoopState, fix_state: dict, rng, release: dict, carried: bool,
         dump_bytes: int, lead: bool = True) -> Path:
    """Write the checkpoint of the current step; remove older ones. Returns the .npz.
    The test hook SALTATION_KILL_AFTER_CHECKPOINT (module docstring) kills the process
    here, once the first checkpoint is complete. On several MPI ranks every rank calls it
    (LAMMPS writes the restart together) and only the ``lead`` rank (0) writes the rest."""
    folder = directory(spec.out)
    folder.mkdir(parents=True, exist_ok=True)
    step = loop.step
    if not lead:
        lmp.command(f"write_restart {partial_path(folder / f'step{step}.restart')}")
        return folder / f"step{step}.npz"
    with atomic_path(folder / f"step{step}.restart") as tmp:
        lmp.command(f"write_restart {tmp}")
    meta = {"identity": identity(spec), "loop": loop.__dict__, "rng": rng.bit_generator.state,
            "carried": bool(carried), "dump_bytes": int(dump_bytes),
            "scalars": fix_state["scalars"]}
    arrays = {"meta": np.array(json.dumps(meta))}
    arrays.update({"fix." + k: v for k, v in fix_state["arrays"].items()})
    arrays.update({"release." + k: np.asarray(v) for k, v in release.items()})
    npz = folder / f"step{step}.npz"
    with atomic_path(npz) as tmp, open(tmp, "wb") as fh:
        np.savez(fh, **arrays)
    for old in folder.glob("step*.*"):
        if old.suffix in (".restart", ".npz") and _step_of(old) != step:
            old.unlink(missing_ok=True)
    hook = os.environ.get(KILL_AFTER_CHECKPOINT)
    if hook == "group":
        os.killpg(os.getpgrp(), signal.SIGKILL)
    elif hook == "1":
        os.kill(os.getpid(), signal.SIGKILL)
    return npz


def _step_of(path: Path) -> int:
    try:
        return int(path.stem[4:])
    except ValueError:
        return -1


def latest(spec) -> Checkpoint | None:
    """The last complete checkpoint of ``spec.out``, or None. Raises ConfigError when it
    belongs to another run (other parameters, theta, seed, scene or bed)."""
    folder = directory(spec.out)
    steps = sorted((_step_of(f) for f in folder.glob("step*.npz")), reverse=True)
    for step in steps:
        restart = folder / f"step{step}.restart"
        if not restart.is_file():
            continue
        npz = folder / f"step{step}.npz"
        try:
            with np.load(npz) as data:
                meta = json.loads(str(data["meta"]))
                arrays = {k[4:]: data[k] for k in data.files if k.startswith("fix.")}
                release = {k[8:]: data[k] for k in data.files if k.startswith("release.")}
            loop = LoopState(**meta["loop"])
            saved_identity = meta["identity"]
            fix = {"arrays": arrays, "scalars": meta["scalars"]}
            rng, carried, dump_bytes = meta["rng"], meta["carried"], int(meta["dump_bytes"])
        except Exception as exc:  # noqa: BLE001 - whatever a damaged file raises
            raise ConfigError(f"the checkpoint {npz} is damaged ({type(exc).__name__}: "
                              f"{str(exc).splitlines()[0] if str(exc) else 'unreadable'}): "
                              f"remove {folder} to start the run afresh") from None
        from saltation.readers import check_restart

        check_restart(restart, "checkpoint's restart", f"remove {folder} to start the run "
                      "afresh")
        _check_identity(saved_identity, identity(spec), folder)
        _check_dump(spec, dump_bytes, folder)
        return Checkpoint(step=step, restart=restart, loop=loop, fix=fix, rng=rng,
                          release=release, carried=carried, dump_bytes=dump_bytes)
    return None


def _check_identity(saved: dict, wanted: dict, folder: Path) -> None:
    wanted = json.loads(json.dumps(wanted))  # the same types as the saved copy
    differ = [k for k in wanted if saved.get(k) != wanted[k]]
    if "parameters" in differ:
        a, b = saved["parameters"], wanted["parameters"]
        differ.remove("parameters")
        differ += [k for k in sorted(set(a) | set(b)) if a.get(k) != b.get(k)]
    if differ:
        raise ConfigError(f"the checkpoint in {folder} is of another run (it differs in "
                          f"{', '.join(differ)}): remove that folder to start afresh, or "
                          "resume with the settings it was made with")


def _check_dump(spec, dump_bytes: int, folder: Path) -> None:
    """The dump a resumed run appends to (RUN.dump.partial) must hold at least what it held
    at the checkpoint, from its first frame on, and a frame must begin where the checkpoint
    cut it: else the resumed dump would lack its first frames or begin with padding."""
    if not dump_bytes:
        return

    dump = partial_path(Path(spec.out).with_suffix(".dump"))
    how = f"remove {folder} to start the run afresh"
    if not dump.is_file():
        raise ConfigError(f"the checkpoint in {folder} goes on from the dump {dump}, which "
                          f"is missing: {how}")
    size = dump.stat().st_size
    if size < dump_bytes:
        raise ConfigError(f"the dump {dump} holds {size} bytes, less than the {dump_bytes} it "
                          f"held at the checkpoint in {folder} (cut short?): {how}")
    with open(dump, "rb") as fh:
        head = fh.read(len(_SNAPSHOT))
        fh.seek(dump_bytes)
        at_cut = fh.read(len(_SNAPSHOT))
    where = ("at its start" if head != _SNAPSHOT else "where the checkpoint cut it"
             if at_cut not in (b"", _SNAPSHOT) else None)
    if where:
        raise ConfigError(f"the dump {dump} does not match the checkpoint in {folder} (no "
                          f"frame begins {where}): {how}")


def remove(out) -> None:
    """Remove the checkpoints of ``out`` (its result is written)."""
    shutil.rmtree(directory(out), ignore_errors=True)


_SNAPSHOT = b"ITEM: TIMESTEP\n"


def truncate_dump(dump_path: Path, nbytes: int, step: int, block: int = 1 << 20) -> None:
    """Cut the dump back to what it held at the checkpoint, minus the snapshot of the
    checkpoint's own step, which the resumed run's set-up writes again. Only the last
    snapshot before ``nbytes`` is read (backwards, a block at a time), not the dump."""
    if not dump_path.is_file():
        return
    with open(dump_path, "r+b") as fh:
        pos = nbytes
        while pos > 0:
            start = max(0, pos - block)
            fh.seek(start)  # (the overlap finds a header that straddles two blocks)
            at = fh.read(min(pos + len(_SNAPSHOT), nbytes) - start).rfind(_SNAPSHOT)
            if at >= 0:
                fh.seek(start + at + len(_SNAPSHOT))
                if fh.readline().strip() == b"%d" % step:
                    nbytes = start + at
                break
            pos = start
        fh.truncate(nbytes)
