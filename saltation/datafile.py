"""LAMMPS data files (atom_style sphere, 2D or 3D) written from numpy arrays."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from saltation.atomic import write_text

MOBILE, FLOOR = 1, 2


def sidecar(path) -> Path:
    """The JSON beside a bed data file (``saltation bed``'s, or a run's --final-state):
    the parameters its grains were made with, its seed and the versions."""
    path = Path(path)
    return path.with_name(path.name + ".json")


def _f(v) -> str:
    return format(float(v), ".17g")


def write_data(path, *, types, diameters, density, x, y, box_width, box_height,
               vx=None, vy=None, z=None, vz=None, box_depth=None,
               title="saltation grains") -> None:
    """Write grains to a LAMMPS data file. Lengths in m, density in kg/m^3 (sphere mass).
    2D (box_depth None): every grain at z = 0, the box one grain deep around it; 3D: z in
    [0, box_depth), periodic."""
    n = len(types)
    vx = np.zeros(n) if vx is None else vx
    vy = np.zeros(n) if vy is None else vy
    z = np.zeros(n) if z is None else z
    vz = np.zeros(n) if vz is None else vz
    if box_depth is None:
        dz = float(np.max(diameters))
        zlo, zhi = -dz, dz
    else:
        zlo, zhi = 0.0, float(box_depth)
    lines = [f"LAMMPS data file: {title}", "", f"{n} atoms", "2 atom types", "",
             f"0.0 {_f(box_width)} xlo xhi", f"0.0 {_f(box_height)} ylo yhi",
             f"{_f(zlo)} {_f(zhi)} zlo zhi", "", "Atoms # sphere", ""]
    dens = np.broadcast_to(np.asarray(density, dtype=float), (n,))
    flat = box_depth is None  # 2D: z and v_z written as 0.0, as they always were
    for i in range(n):
        zi = "0.0" if flat else _f(z[i])
        lines.append(f"{i + 1} {int(types[i])} {_f(diameters[i])} {_f(dens[i])} {_f(x[i])} "
                     f"{_f(y[i])} {zi}")
    lines += ["", "Velocities", ""]
    for i in range(n):
        vzi = "0.0" if flat else _f(vz[i])
        lines.append(f"{i + 1} {_f(vx[i])} {_f(vy[i])} {vzi} 0.0 0.0 0.0")
    write_text(path, "\n".join(lines) + "\n")


def read_header(path) -> dict:
    """Atom count, per-type counts and box of a data file written by LAMMPS or write_data."""
    info = {"atoms": None, "xlo": None, "xhi": None, "ylo": None, "yhi": None,
            "zlo": None, "zhi": None}
    with Path(path).open() as fh:
        for raw in fh:
            words = raw.split("#")[0].split()
            if raw.startswith("Atoms"):
                break
            if len(words) == 2 and words[1] == "atoms":
                info["atoms"] = int(words[0])
            elif len(words) == 4 and words[2:] in (["xlo", "xhi"], ["ylo", "yhi"],
                                                   ["zlo", "zhi"]):
                info[words[2]], info[words[3]] = float(words[0]), float(words[1])
    types, counts = np.unique(read_atoms(path)["type"], return_counts=True)
    info["types"] = {int(t): int(c) for t, c in zip(types, counts)}
    return info


def read_atoms(path) -> dict:
    """id, type, diameter, density, x, y, z of every atom of a data file (Atoms section,
    sphere style)."""
    rows = []
    with Path(path).open() as fh:
        section = False
        for raw in fh:
            line = raw.split("#")[0].strip()
            if raw.startswith("Atoms"):
                section = True
                continue
            if not section or not line:
                continue
            if line[0].isalpha():
                break
            w = line.split()
            rows.append((int(w[0]), int(w[1]), float(w[2]), float(w[3]), float(w[4]),
                         float(w[5]), float(w[6])))
    if not rows:
        raise ValueError("it has no Atoms section")
    a = np.array(rows)
    order = np.argsort(a[:, 0])
    a = a[order]
    return {"id": a[:, 0].astype(int), "type": a[:, 1].astype(int), "diameter": a[:, 2],
            "density": a[:, 3], "x": a[:, 4], "y": a[:, 5], "z": a[:, 6]}
