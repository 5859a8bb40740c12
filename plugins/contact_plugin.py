"""Building and loading the project's LAMMPS plugin (``plugins/contact/``, C++).

The plugin holds ``pair_style saltation/contact`` (normal-only 2D contacts with the
restitution exact for every size pair, or the letter's law) and ``fix saltation/step``
(Verlet, gravity, the lid and 2D in one pass). It is compiled by CMake against the
LAMMPS of the PyPI wheel: ``make setup`` runs ``python -m saltation.plugins.contact_plugin``,
and a run builds it on first use if it is missing or older than its sources.
"""
from __future__ import annotations

import ctypes
import importlib.util
import os
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

from saltation.parameters import ConfigError

SOURCE = Path(__file__).resolve().parent / "contact"
LIBRARY = SOURCE / "lib" / "saltation_contact.so"
FALLBACK = ("or run with `--set pair_backend=granular` (LAMMPS's own pair granular, 2.5-4 times "
            "slower per step)")


class PluginError(ConfigError):
    """The plugin could not be built or loaded; the message says how to go on (exit 2)."""


def _lammps_root() -> Path:
    spec = importlib.util.find_spec("lammps")
    if spec is None or not spec.submodule_search_locations:
        raise PluginError(f"the lammps Python package is not installed: `make setup`, {FALLBACK}")
    return Path(list(spec.submodule_search_locations)[0])


def lammps_version_string() -> str:
    """LAMMPS's version string ("22 Jul 2025"), which it compares with the plugin's."""
    from saltation.lammps_driver import lammps_version

    v = int(lammps_version())  # 20250722
    months = "Jan Feb Mar Apr May Jun Jul Aug Sep Oct Nov Dec".split()
    return f"{v % 100} {months[v // 100 % 100 - 1]} {v // 10000}"


def _sources() -> list[Path]:
    return sorted(p for p in SOURCE.iterdir() if p.suffix in (".cpp", ".h", ".txt"))


def up_to_date() -> bool:
    if not LIBRARY.is_file():
        return False
    built = LIBRARY.stat().st_mtime
    return all(p.stat().st_mtime <= built for p in _sources())


def build(quiet: bool = True) -> Path:
    """Configure and compile the plugin into plugins/contact/lib/ (atomically)."""
    cmake = shutil.which("cmake")
    if cmake is None or shutil.which("c++") is None:
        raise PluginError("cannot build the LAMMPS contact plugin: cmake and a C++ compiler are "
                          f"needed (Debian: apt-get install cmake g++), {FALLBACK}")
    root = _lammps_root()
    mpicxx = Path(sys.prefix) / "bin" / "mpicxx"
    LIBRARY.parent.mkdir(exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="build_", dir=LIBRARY.parent) as tmp:
        args = [cmake, "-S", str(SOURCE), "-B", tmp, f"-DLAMMPS_ROOT={root}",
                f"-DSALTATION_LAMMPS_VERSION={lammps_version_string()}"]
        if mpicxx.exists():
            args.append(f"-DMPI_CXX_COMPILER={mpicxx}")
        for cmd in (args, [cmake, "--build", tmp]):
            r = subprocess.run(cmd, capture_output=True, text=True)
            if r.returncode:
                tail = (r.stdout + r.stderr).strip().splitlines()[-12:]
                raise PluginError("building the LAMMPS contact plugin failed (" + " | ".join(tail)
                                  + f"); {FALLBACK}")
            if not quiet:
                print(r.stdout, end="")
        os.replace(Path(tmp) / "saltation_contact.so", LIBRARY)
    return LIBRARY


def library() -> Path:
    """The built plugin, building it first if it is missing or out of date; checked to be
    a loadable LAMMPS plugin (LAMMPS's `plugin load` only warns about a file it cannot
    open, and the run would then fail later on an unknown pair style)."""
    if not up_to_date():
        build()
    try:
        getattr(ctypes.CDLL(str(LIBRARY)), "lammpsplugin_init")
    except (OSError, AttributeError) as exc:
        raise PluginError(f"{LIBRARY} is not a loadable LAMMPS plugin ({exc}): `make setup` "
                          f"rebuilds it, {FALLBACK}") from None
    return LIBRARY


def load(lmp) -> None:
    """``plugin load`` the plugin into the LAMMPS instance ``lmp``."""
    path = library()
    try:
        lmp.command(f"plugin load {path}")
    except Exception as exc:  # noqa: BLE001 - LAMMPS errors arrive as plain exceptions
        raise PluginError(f"LAMMPS could not load the contact plugin {path} "
                          f"({str(exc).splitlines()[0]}): `make setup` rebuilds it, {FALLBACK}")
    if not lmp.has_style("pair", "saltation/contact"):
        raise PluginError(f"the plugin {path} did not register pair saltation/contact: "
                          f"`make setup` rebuilds it, {FALLBACK}")


def _pair_doubles(lmp, name: bytes, n: int):
    """A live numpy view of ``n`` doubles that pair saltation/contact's extract hands out
    under ``name``; None for another pair style."""
    getter = lmp.lib["lammps_extract_pair"]  # a fresh handle: its types are ours to set
    getter.argtypes = [ctypes.c_void_p, ctypes.c_char_p]
    getter.restype = ctypes.c_void_p
    ptr = getter(lmp.lmp, name)
    if not ptr:
        return None
    import numpy as np

    return np.ctypeslib.as_array(ctypes.cast(ptr, ctypes.POINTER(ctypes.c_double)), shape=(n,))


def overlap_record(lmp):
    """A live numpy view of the deepest contact pair saltation/contact has seen in ``lmp``:
    [overlap / pair mean diameter, grain id, grain id, step]; None for another pair style."""
    return _pair_doubles(lmp, b"overlap", 4)


def contact_list_builds(lmp) -> int:
    """How often pair saltation/contact in ``lmp`` has made its short contact list (at
    every neighbour-list build, and in between whenever grains moved half the margin)."""
    view = _pair_doubles(lmp, b"builds", 1)
    if view is None:
        raise PluginError("the pair style is not saltation/contact: it has no contact list")
    return int(view[0])


_ALLREDUCE = {}  # the plugin's saltation_allreduce, with its argument types, once


def allreduce(lmp, values, op: str = "sum"):
    """``values`` (a contiguous float64 numpy array) summed ("sum") or maximised ("max")
    over the MPI ranks of ``lmp``, in place, and returned: every rank gets the same. One
    call of MPI_Allreduce in the plugin (compiled against LAMMPS's MPI)."""
    import numpy as np

    if not _ALLREDUCE:
        f = ctypes.CDLL(str(LIBRARY))["saltation_allreduce"]
        f.argtypes = [ctypes.c_void_p, ctypes.c_void_p, ctypes.c_int, ctypes.c_int]
        f.restype = ctypes.c_int
        _ALLREDUCE["f"] = f
    if not (isinstance(values, np.ndarray) and values.dtype == np.float64
            and values.flags.c_contiguous):
        raise TypeError("allreduce takes a contiguous float64 numpy array")
    rc = _ALLREDUCE["f"](lmp.lmp, values.ctypes.data, values.size, {"sum": 0, "max": 1}[op])
    if rc != 0:
        raise PluginError(f"saltation_allreduce refused op {op!r}")
    return values


def set_wind_callback(lmp, fix_id: str, cfunc) -> None:
    """Register the ctypes callback ``cfunc`` (fix external's pf/callback signature) on
    the project's fix saltation/step ``fix_id`` in ``lmp`` (run.lmp turns its wind on)."""
    setter = ctypes.CDLL(str(LIBRARY))["saltation_set_wind_callback"]
    # the caller argument is a Python object (None, not NULL: ctypes refuses a NULL one)
    setter.argtypes = [ctypes.c_void_p, ctypes.c_char_p, type(cfunc), ctypes.py_object]
    setter.restype = ctypes.c_int
    rc = setter(lmp.lmp, fix_id.encode(), cfunc, None)
    if rc != 0:
        raise PluginError(f"no fix saltation/step {fix_id!r} to take the wind callback "
                          f"({'no such fix' if rc == 1 else 'another fix style'}): the run "
                          "template and plugins/wind_fix.py disagree")


if __name__ == "__main__":
    try:
        print(f"built {build(quiet=True)}")
    except PluginError as exc:
        print(f"warning: {exc}", file=sys.stderr)
        sys.exit(1)
