"""Measurements on a run's HDF5 result: saturated flux, settle time, health."""
from __future__ import annotations


import numpy as np

from saltation.readers import read_result
from saltation.statistics import (block_average, run_saturated_flux,  # noqa: F401
                                  saturated_flux)  # (re-exported)
from saltation.stopping import flux_threshold


# the attributes of a run's result that a row of the study table is made of
SUMMARY_ATTRS = ("theta", "u_star", "scene", "seed", "settled", "settle_time",
                 "settle_flux_threshold", "duration_simulated", "health.lid_contact_share",
                 "health.max_overlap", "health.tau_bed_ratio_mean",
                 "health.clipped_fraction_mean", "health.oscillation_lag1", "flux_scale")


def summarise(path) -> dict:
    """One row of the study table from a run's HDF5 file (a bad file is a ConfigError
    naming it: a NaN flux would make a NaN row)."""
    h5 = read_result(path, ["flux/time", "flux/q"], SUMMARY_ATTRS,
                     finite=["flux/time", "flux/q", "theta", "u_star", "duration_simulated"])
    a = h5.attrs
    settled = bool(a["settled"])
    qs, err, t0 = run_saturated_flux(h5["flux/time"], h5["flux/q"], settled)
    return {
        "theta": float(a["theta"]), "u_star": float(a["u_star"]), "scene": str(a["scene"]),
        "seed": int(a["seed"]),
        "start": "continued" if bool(a.get("continuation", False)) else "rest",
        "q_sat": qs, "q_sat_err": err,
        # the same in kg/(m s): q~ times rho_s sqrt((s-1) g D^3), per metre of a slice of
        # the system's thickness
        "q_sat_kg_per_m_s": qs * float(a["flux_scale"]),
        "q_sat_kg_per_m_s_err": err * float(a["flux_scale"]), "steady_from": t0,
        "settle_time": float(a["settle_time"]), "settled": settled,
        # perturbations keep a run going to its end even where transport dies between
        # them: sustained means alive at the end with a saturated flux above threshold
        "sustained": (not settled) and qs > flux_threshold(a),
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
