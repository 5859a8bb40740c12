"""The one place where Python meets LAMMPS: loading the library, starting an
instance, and running the input templates of ``lammps_inputs/``.

The PyPI wheel of LAMMPS links against MPICH's ``libmpi.so.12``, shipped by the
``mpich`` wheel in a folder the dynamic loader does not search. It is preloaded
here (``RTLD_GLOBAL``) before ``lammps`` is imported, so no user ever has to set
``LD_LIBRARY_PATH``.
"""
from __future__ import annotations

import ctypes
import importlib.metadata
from pathlib import Path
from typing import Any

import numpy as np

from saltation.lammps_inputs import DIR as INPUTS_DIR

_lammps_module = None


def _preload_mpi() -> None:
    try:
        files = importlib.metadata.files("mpich") or []
    except importlib.metadata.PackageNotFoundError:
        return  # a LAMMPS built without the mpich wheel needs nothing
    for f in files:
        if f.name == "libmpi.so.12":
            ctypes.CDLL(str(f.locate()), mode=ctypes.RTLD_GLOBAL)
            return


def lammps_module():
    """The ``lammps`` Python module, imported once after the MPI preload."""
    global _lammps_module
    if _lammps_module is None:
        _preload_mpi()
        import lammps

        _lammps_module = lammps
    return _lammps_module


def new_lammps(log_file: str | Path | None = None):
    """A LAMMPS instance that prints nothing to the screen (the log goes to ``log_file``)."""
    lammps = lammps_module()
    args = ["-screen", "none", "-nocite", "-log", str(log_file) if log_file else "none"]
    return lammps.lammps(cmdargs=args)


def lammps_version() -> str:
    lmp = new_lammps()
    try:
        return str(lmp.version())
    finally:
        lmp.close()


def _format(value: Any) -> str:
    if isinstance(value, bool):
        return "1" if value else "0"
    if isinstance(value, (float, np.floating)):
        return format(float(value), ".17g")
    return str(value)


def run_template(lmp, name: str, variables: dict[str, Any]) -> Path:
    """Define ``variables`` as LAMMPS index variables, then run ``lammps_inputs/<name>``.

    Index variables behave like ``lmp -var name value``: a template may give its
    own defaults with ``variable x index ...`` and the values passed here win.
    """
    path = INPUTS_DIR / name
    if not path.is_file():
        raise FileNotFoundError(f"LAMMPS template {path} is missing")
    # standalone = 0: the template only sets the system up, Python drives the runs
    variables = {"inputs_dir": str(INPUTS_DIR), "standalone": 0, **variables}
    for key, value in variables.items():
        text = _format(value)
        if any(c in text for c in " \t"):
            text = f'"{text}"'
        lmp.command(f"variable {key} index {text}")
    lmp.file(str(path))
    return path
