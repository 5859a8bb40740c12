"""One run on several MPI ranks (`saltation run --ranks N`): the command checks the run once,
holds its output lock, and starts N copies of itself under the MPI wheel's ``mpiexec``;
every copy (a rank) runs the same driver on its own share of the grains (LAMMPS's domain
decomposition), and only rank 0 writes the run's own files (docs/model.md, "One run on
several ranks"). What a rank is, is read from the launcher's environment before LAMMPS
starts."""
from __future__ import annotations

import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

from saltation.parameters import ConfigError

CHILD = "SALTATION_MPI_CHILD"  # set in the ranks' environment by ``relaunch``
# the smallest piece of the box one rank may take along x or z (D): LAMMPS needs a
# sub-domain at least as wide as the neighbour cutoff (the largest grain, 1.3 D at the
# default spread, plus the skin, 0.75 D), with room
MIN_PIECE_D = 2.5


def rank() -> int:
    """This process's rank (0 outside MPI), from the launcher's environment (hydra's
    PMI_RANK; Open MPI's OMPI_COMM_WORLD_RANK)."""
    for name in ("PMI_RANK", "OMPI_COMM_WORLD_RANK"):
        if name in os.environ:
            return int(os.environ[name])
    return 0


def size() -> int:
    """How many ranks this process's run has (1 outside MPI)."""
    for name in ("PMI_SIZE", "OMPI_COMM_WORLD_SIZE"):
        if name in os.environ:
            return int(os.environ[name])
    return 1


def is_child() -> bool:
    """This process is one of the ranks a ``relaunch`` started."""
    return os.environ.get(CHILD) == "1" and size() > 1


def launcher() -> Path | None:
    """The mpiexec of the MPI that LAMMPS uses: the one beside this Python (the mpich wheel
    puts it there), else one on the PATH; None if there is none."""
    beside = Path(sys.executable).with_name("mpiexec")
    if beside.exists():
        return beside
    found = shutil.which("mpiexec")
    return Path(found) if found else None


def check_ranks(ranks: int, p: dict) -> None:
    """ConfigError unless ``ranks`` ranks can share the box of parameters ``p`` (cut along x,
    and z in 3D, never along the height: lammps_inputs/system.lmp) and a launcher exists."""
    if ranks < 1:
        raise ConfigError(f"--ranks {ranks}: a run needs at least 1 rank")
    if ranks == 1:
        return
    pieces = math.floor(p["box_width"] / MIN_PIECE_D)
    if p["dimension"] == 3:
        pieces *= math.floor(p["box_depth"] / MIN_PIECE_D) or 1
    if ranks > pieces:
        raise ConfigError(f"--ranks {ranks}: the box ({p['box_width']:g} D long"
                          + (f", {p['box_depth']:g} D deep" if p["dimension"] == 3 else "")
                          + f") can be cut into at most {pieces} pieces of {MIN_PIECE_D:g} D "
                          "(the neighbour cutoff with room): use fewer ranks or a larger box")
    if p["pair_backend"] != "plugin" or p["contact_model"] not in ("normal", "letter"):
        raise ConfigError("--ranks needs the project's plugin (pair_backend=plugin, "
                          "contact_model normal or letter): the wind fix reduces through it")
    if launcher() is None:
        raise ConfigError("--ranks: no mpiexec found (neither beside this Python nor on the "
                          "PATH): install the project's environment (make setup), whose MPI "
                          "wheel brings it, or run with --ranks 1")


def finalize() -> None:
    """End MPI on this rank (the plugin's saltation_mpi_finalize): every rank waits there
    for all, so rank 0 finishes writing before any rank leaves."""
    import ctypes

    from saltation.plugins import contact_plugin

    ctypes.CDLL(str(contact_plugin.LIBRARY))["saltation_mpi_finalize"]()


def relaunch(argv: list[str], ranks: int) -> int:
    """Run ``python -m saltation.cli ARGV`` on ``ranks`` ranks under mpiexec; its exit code."""
    env = dict(os.environ, **{CHILD: "1"})
    # the ranks on this machine, started by mpiexec itself: inside a SLURM job its default
    # would be srun, which waits for the job's cores that the job's own step holds
    env.setdefault("HYDRA_LAUNCHER", "fork")
    cmd = [str(launcher()), "-n", str(ranks), sys.executable, "-m", "saltation.cli", *argv]
    return subprocess.run(cmd, env=env).returncode
