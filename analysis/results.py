"""Measurements on a run's HDF5 result: saturated flux, settle time, health."""
from __future__ import annotations

import math

import h5py
import numpy as np


def block_average(x: np.ndarray, n_blocks: int = 8) -> tuple[float, float]:
    """Mean and its standard error from ``n_blocks`` contiguous block means."""
    x = np.asarray(x, dtype=float)
    if x.size < n_blocks:
        return (float(x.mean()) if x.size else math.nan), math.nan
    blocks = np.array([b.mean() for b in np.array_split(x, n_blocks)])
    return float(blocks.mean()), float(blocks.std(ddof=1) / math.sqrt(n_blocks))


def saturated_flux(t: np.ndarray, q: np.ndarray, steady_fraction: float = 0.5,
                   n_blocks: int = 8) -> tuple[float, float, float]:
    """(q_sat, standard error, start of the averaging window in s).

    Rule: the transient is the first (1 - steady_fraction) of the simulated time;
    q_sat is the mean of q~ over the rest, its error from ``n_blocks`` block means.
    """
    t = np.asarray(t)
    t0 = t[0] + (1.0 - steady_fraction) * (t[-1] - t[0])
    mean, err = block_average(np.asarray(q)[t >= t0], n_blocks)
    return mean, err, float(t0)


def summarise(path) -> dict:
    """One row of the study table from a run's HDF5 file."""
    with h5py.File(path, "r") as h5:
        a = h5.attrs
        t, q = h5["flux/time"][:], h5["flux/q"][:]
        settled = bool(a["settled"])
        if settled:
            qs, err, t0 = 0.0, 0.0, float("nan")
        else:
            qs, err, t0 = saturated_flux(t, q)
        return {
            "theta": float(a["theta"]), "u_star": float(a["u_star"]), "scene": str(a["scene"]),
            "seed": int(a["seed"]),
            "start": "continued" if bool(a.get("continuation", False)) else "rest",
            "q_sat": qs, "q_sat_err": err, "steady_from": t0,
            "settle_time": float(a["settle_time"]), "settled": settled,
            # perturbations keep a run going to its end even where transport dies between
            # them: sustained means alive at the end with a saturated flux above threshold
            "sustained": (not settled) and qs > float(a["settle_flux_threshold"]),
            "duration": float(a["duration_simulated"]),
            "lid_contact_share": float(a["health.lid_contact_share"]),
            "max_overlap": float(a["health.max_overlap"]),
            "tau_bed_ratio": float(a["health.tau_bed_ratio_mean"]),
            "clipped_fraction": float(a["health.clipped_fraction_mean"]),
            "oscillation_lag1": float(a["health.oscillation_lag1"]),
        }


def sustained(row) -> bool:
    """Whether transport lived in a run of the study table. Tables written before the
    ``sustained`` column existed count a run as sustained if it did not settle."""
    return bool(row.get("sustained", not row["settled"]))


def write_summary(rows, out):
    """The study table as CSV (atomically), sorted by start, scene, theta, seed."""
    import csv
    import os

    from saltation.atomic import atomic_path

    rows = sorted(rows, key=lambda r: (r["start"], r["scene"], r["theta"], r["seed"]))
    with atomic_path(out) as tmp, open(tmp, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


def read_summary(path) -> list[dict]:
    """Rows of the study table with numbers as floats and flags as bools."""
    import csv

    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k, v in r.items():
            if v in ("True", "False"):
                r[k] = v == "True"
            elif k not in ("scene", "start"):
                r[k] = float(v)
    return rows
