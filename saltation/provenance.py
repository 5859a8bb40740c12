"""Versions and configuration stored with every result."""
from __future__ import annotations

import platform
import subprocess
import sys
from importlib import metadata
from pathlib import Path

import saltation


def versions() -> dict[str, str]:
    from saltation.lammps_driver import lammps_version

    out = {"saltation": saltation.__version__, "source": source_commit(),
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
