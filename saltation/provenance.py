"""Versions and configuration stored with every result."""
from __future__ import annotations

import platform
import sys
from importlib import metadata

import saltation


def versions() -> dict[str, str]:
    from saltation.lammps_driver import lammps_version

    out = {"saltation": saltation.__version__, "python": sys.version.split()[0],
           "platform": platform.platform(), "lammps": lammps_version()}
    for pkg in ("numpy", "numba", "h5py", "lammps", "MDAnalysis"):
        try:
            out[pkg if pkg != "lammps" else "lammps_wheel"] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out
