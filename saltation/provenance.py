"""Versions and configuration stored with every result."""
from __future__ import annotations

import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import saltation

# The version of the model: what a run computes (its physics, numerics, scenes, release and
# the quantities it records). It goes up with every change that would change a run's
# results beyond round-off, and with nothing else (a faster build that gives the same
# results to round-off keeps it). Records of different model versions are not one sample:
# analysis/survival.read_records refuses to pool them. The history is in docs/model.md
# ("Model versions").
MODEL_VERSION = 2


def versions() -> dict:
    from saltation.lammps_driver import lammps_version

    out = {"saltation": saltation.__version__, "model": MODEL_VERSION, "source": source_commit(),
           "python": sys.version.split()[0],
           "platform": platform.platform(), "lammps": lammps_version()}
    for pkg in ("numpy", "numba", "h5py", "lammps", "MDAnalysis"):
        try:
            out[pkg if pkg != "lammps" else "lammps_wheel"] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def source_commit() -> str:
    """The git commit of the code that ran ("+modified" when tracked files differ from it),
    or "unknown" outside a git checkout: which code made a result, beyond the version
    number (which changes only with a release)."""
    here = Path(saltation.__file__).resolve().parent

    def git(*args):
        return subprocess.run(["git", "-C", str(here), *args], capture_output=True,
                              text=True, timeout=20, check=True).stdout.strip()
    try:
        commit = git("rev-parse", "HEAD")
        dirty = git("status", "--porcelain", "--untracked-files=no")
    except (OSError, subprocess.SubprocessError):
        return "unknown"
    return commit + ("+modified" if dirty else "")
