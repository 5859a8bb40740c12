"""Bed preparation: pour the mobile grains on a floor of immobile grains and let them settle.

The floor is one layer of grains (same size distribution) side by side along x,
resting on y = 0, with equal gaps far smaller than any grain; in 3D (dimension=3) such
rows at z spaced by at most one diameter (frozen floor grains may overlap: they never
touch each other), so that no grain passes between four of them. The mobile grains
start on a loose staggered lattice above it (in 3D, layers of an x-z lattice) with a
little random jitter and fall under gravity, with no wind, until the fastest one is
slower than ``bed_speed_tolerance``. The result is a LAMMPS data file (atom types: 1 mobile,
2 floor) plus a JSON sidecar with the seed, parameters and versions.
"""
from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from saltation import datafile, parameters, physics
from saltation.atomic import exclusive_lock, partial_path
from saltation.interrupt import watch_signals
from saltation.lammps_driver import new_lammps, run_template
from saltation.progress import Progress
from saltation.system import mobile_views, system_variables


class BedError(RuntimeError):
    pass


def floor_row(p: dict, rng: np.random.Generator):
    """Diameters and x, y (m) of one row of floor grains filling the periodic width."""
    width = p["box_width"] * p["diameter"]
    d = physics.draw_diameters(int(2 * p["box_width"]) + 16, p, rng)
    n = int(np.searchsorted(np.cumsum(d), width))  # as many as fit side by side
    d = d[:n]
    gap = (width - d.sum()) / n
    x = np.cumsum(np.concatenate([[d[0] / 2], (d[:-1] + d[1:]) / 2 + gap]))
    return d, x, d / 2


def floor_layer(p: dict, rng: np.random.Generator):
    """Diameters and x, y, z (m) of the floor grains: one row along x in 2D (z = 0); in 3D
    ceil(box_depth) rows evenly spaced along the periodic z, each drawn anew."""
    if p["dimension"] == 2:
        d, x, y = floor_row(p, rng)
        return d, x, y, np.zeros_like(x)
    rows = int(np.ceil(p["box_depth"] - 1e-9))
    pitch = p["box_depth"] * p["diameter"] / rows
    parts = [floor_row(p, rng) for _ in range(rows)]
    z = np.concatenate([np.full(part[0].size, (k + 0.5) * pitch) for k, part in enumerate(parts)])
    d, x, y = (np.concatenate([part[i] for part in parts]) for i in range(3))
    return d, x, y, z


def initial_grains(p: dict, rng: np.random.Generator, floor_top: float):
    """Diameters and a loose staggered lattice of start positions (x, y, z) of the mobile
    grains (in 3D, each row of the lattice is an x-z layer)."""
    D = p["diameter"]
    width = p["box_width"] * D
    n = p["n_grains"]
    d = physics.draw_diameters(n, p, rng)
    _, dmax = physics.diameter_range(p)
    s = 1.1 * dmax
    per_row = int(width / s)
    across = 1 if p["dimension"] == 2 else max(int(p["box_depth"] * D / s), 1)
    rows = int(np.ceil(n / (per_row * across)))
    if floor_top + (rows + 1) * s > 0.9 * p["box_height"] * D:
        raise parameters.ConfigError(f"{n} grains do not fit below the lid at "
                                     f"{p['box_height']} D: raise box_height or lower "
                                     "n_grains")
    i = np.arange(n)
    row, col = i // (per_row * across), i % per_row
    x = (col + 0.5 * (row % 2) + 0.5) * (width / per_row)
    x += rng.uniform(-0.04, 0.04, n) * s
    y = floor_top + s * (row + 1.0)
    if p["dimension"] == 2:
        return d, x % width, y, np.zeros(n)
    depth = p["box_depth"] * D
    lane = (i // per_row) % across
    z = (lane + 0.5 * (row % 2) + 0.5) * (depth / across) + rng.uniform(-0.04, 0.04, n) * s
    return d, x % width, y, z % depth


def prepare_bed(out: str | Path, seed: int, overrides: dict | None = None, quiet=False) -> dict:
    """Pour and settle a bed; write the LAMMPS data file ``out`` and ``out.json``, both
    moved into place once the bed has settled (the sidecar first: a bed file means its
    sidecar is there). SIGINT or SIGTERM stops it after the chunk (interrupt.Interrupted),
    with nothing written."""
    p = parameters.resolve(overrides)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with exclusive_lock(out, "bed"), watch_signals() as watch:
        staged = partial_path(out), partial_path(datafile.sidecar(out))
        try:
            info = _pour(out, seed, p, quiet, watch, staged)
            os.replace(staged[1], datafile.sidecar(out))
            os.replace(staged[0], out)
        finally:
            for path in staged:
                path.unlink(missing_ok=True)
    return info


def _pour(out: Path, seed: int, p: dict, quiet: bool, watch, staged) -> dict:
    rng = np.random.default_rng(seed)
    D = p["diameter"]
    fd, fx, fy, fz = floor_layer(p, rng)
    md, mx, my, mz = initial_grains(p, rng, floor_top=float(fd.max()))
    n_floor = fd.size
    types = np.concatenate([np.full(md.size, datafile.MOBILE), np.full(n_floor, datafile.FLOOR)])
    start = out.with_name(out.name + ".start")
    three = p["dimension"] == 3
    datafile.write_data(start, types=types, diameters=np.concatenate([md, fd]),
                        density=p["grain_density"], x=np.concatenate([mx, fx]),
                        y=np.concatenate([my, fy]), box_width=p["box_width"] * D,
                        box_height=p["box_height"] * D, title=f"bed start, seed {seed}",
                        z=np.concatenate([mz, fz]) if three else None,
                        box_depth=p["box_depth"] * D if three else None)
    variables = system_variables(p, str(start))
    dt = variables["dt"]
    lmp = new_lammps()
    try:
        try:
            run_template(lmp, "bed.lmp", variables)
        finally:
            start.unlink(missing_ok=True)
        chunk = max(int(round(0.01 / dt)), 1)
        t, vmax = 0.0, np.inf
        progress = Progress(p["bed_max_time"], f"bed seed {seed}", every=5.0, quiet=quiet)
        while True:
            lmp.command(f"run {chunk} pre no post no")
            t += chunk * dt
            a = mobile_views(lmp)
            mob = a["type"] == datafile.MOBILE
            vmax = float(np.sqrt((a["v"][mob, :p["dimension"]] ** 2).sum(axis=1)).max())
            progress.update(t, f"fastest grain {vmax:.2e} m/s")
            watch.check(f"pouring the bed at t = {t:.3f} s: {out} not written")
            if t > 0.05 and vmax < p["bed_speed_tolerance"]:
                break
            if t >= p["bed_max_time"]:
                raise BedError(f"the bed did not settle within bed_max_time = {p['bed_max_time']} s"
                               f": the fastest grain still moves at {vmax:.3g} m/s (tolerance "
                               f"{p['bed_speed_tolerance']} m/s)")
        a = mobile_views(lmp)
        mob = a["type"] == datafile.MOBILE
        top = float((a["x"][mob, 1] + a["radius"][mob]).max())
        lmp.command(f"write_data {staged[0]} nocoeff")
    finally:
        lmp.close()
    from saltation.provenance import versions

    info = {"seed": seed, "settle_time_s": t, "fastest_grain_m_per_s": vmax,
            "n_mobile": int(md.size), "n_floor": int(n_floor),
            "highest_grain_top_D": top / D, "parameters": p, "units": parameters.units(),
            "versions": versions()}
    staged[1].write_text(json.dumps(info, indent=1, default=float))
    progress.done(f"settled after {t:.3f} s (fastest grain {vmax:.1e} m/s) -> {out}")
    return info
