"""Reading the LAMMPS dumps of runs with MDAnalysis, and the flux computed from them.

A dump holds, per frame, id type x y z vx vy vz diameter mass of the mobile grains
(lammps_inputs/run.lmp). MDAnalysis stores float32 and shifts positions so the
box starts at the origin (our boxes already do); it is read once per file, after
saltation.readers checked its frames.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# checked: a bad dump is a ConfigError naming it, each frame's numbers when it is read
from saltation.readers import open_dump


@dataclass
class Frames:
    """All frames of a dump as float64 arrays, rows sorted by grain id."""

    time: np.ndarray  # (n_frames,) s
    step: np.ndarray  # (n_frames,)
    ids: np.ndarray  # (n_grains,)
    x: np.ndarray  # (n_frames, n_grains) m
    y: np.ndarray
    vx: np.ndarray  # m/s
    vy: np.ndarray
    diameter: np.ndarray  # (n_grains,) m
    mass: np.ndarray  # (n_grains,) kg
    box_x: float  # m
    z: np.ndarray | None = None  # (n_frames, n_grains) m: spanwise (0 in 2D)
    vz: np.ndarray | None = None  # m/s


def read_dump(path, dt: float) -> Frames:
    """Read a run's dump with MDAnalysis; ``dt`` is the MD time step (s)."""
    u = open_dump(path, dt)
    order = np.argsort(u.atoms.ids)
    rows = {k: [] for k in ("x", "y", "z", "vx", "vy", "vz", "step")}
    diam = mass = None
    for ts in u.trajectory:
        pos = ts.positions[order].astype(np.float64)
        vel = ts.velocities[order].astype(np.float64)
        rows["x"].append(pos[:, 0])
        rows["y"].append(pos[:, 1])
        rows["z"].append(pos[:, 2])
        rows["vx"].append(vel[:, 0])
        rows["vy"].append(vel[:, 1])
        rows["vz"].append(vel[:, 2])
        rows["step"].append(ts.data.get("step", ts.frame))
        if diam is None:
            diam = np.asarray(ts.data["diameter"], dtype=np.float64)[order]
            mass = np.asarray(ts.data["mass"], dtype=np.float64)[order]
        box_x = float(ts.dimensions[0])
    step = np.array([int(s) for s in rows["step"]])
    return Frames(time=step * dt, step=step, ids=np.asarray(u.atoms.ids)[order],
                  x=np.array(rows["x"]), y=np.array(rows["y"]), vx=np.array(rows["vx"]),
                  vy=np.array(rows["vy"]), diameter=diam, mass=mass, box_x=box_x,
                  z=np.array(rows["z"]), vz=np.array(rows["vz"]))


def flux(frames: Frames, thickness: float, flux_scale: float) -> np.ndarray:
    """Dimensionless flux per frame: q~ = sum_i m_i v_x,i / (L_x T) / flux_scale, T the
    system's thickness in m (system_thickness D; the wind fix's cross-section)."""
    area = frames.box_x * thickness
    return (frames.vx * frames.mass[None, :]).sum(axis=1) / area / flux_scale
