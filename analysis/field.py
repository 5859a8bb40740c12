"""The simulated saturated flux in physical units beside empirical laws fitted to
wind-tunnel and field measurements (data/flux_laws.csv, with their sources)."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

LAWS = Path(__file__).resolve().parents[1] / "data" / "flux_laws.csv"
THRESHOLD_A = 0.082  # Bagnold's impact-threshold coefficient (data/flux_laws.csv header)


def read_laws(path=LAWS) -> list[dict]:
    with open(path) as fh:
        rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    return rows


def threshold(p) -> float:
    """Impact threshold u*_t (m/s) of Bagnold (1941) for the grains of parameters p."""
    rho_s, rho_a, g, d = p["grain_density"], p["air_density"], p["gravity"], p["diameter"]
    return THRESHOLD_A * math.sqrt((rho_s - rho_a) / rho_a * g * d)


def law_flux(name, u_star, p, constant, d_ref=None) -> np.ndarray:
    """q (kg/(m s)) of one law at shear velocities u_star (m/s); 0 below the threshold."""
    u = np.asarray(u_star, dtype=float)
    rho_a, g, d = p["air_density"], p["gravity"], p["diameter"]
    ut = threshold(p)
    c = float(constant)
    size = math.sqrt(d / float(d_ref)) if d_ref else 1.0
    if name == "bagnold":
        q = c * size * rho_a / g * u**3
    elif name == "kawamura":
        q = c * rho_a / g * (u - ut) * (u + ut) ** 2
    elif name == "lettau":
        q = c * size * rho_a / g * u**2 * (u - ut)
    else:
        raise ValueError(f"unknown flux law {name!r} in {LAWS}")
    return np.where(u > ut, q, 0.0)


def comparison_figure(rows, p, out):
    """Simulated q (kg/(m s)) against u* with the laws; rows: from-rest summary rows."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation import physics
    from saltation.analysis.figures import _save

    scale = physics.flux_scale(p)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for scene in sorted({r["scene"] for r in rows}):
        sel = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["u_star"])
        u = np.array([r["u_star"] for r in sel])
        q = np.array([r["q_sat"] for r in sel]) * scale
        e = np.array([r["q_sat_err"] for r in sel]) * scale
        ax.errorbar(u, q, yerr=np.nan_to_num(e), fmt="o", capsize=3, label=f"simulated ({scene})")
    grid = np.linspace(0.05, max(r["u_star"] for r in rows) * 1.05, 200)
    for law in read_laws():
        ax.plot(grid, law_flux(law["name"], grid, p, law["constant"], law["d_ref"] or None),
                lw=1, label=f"{law['name']} (C = {law['constant']})")
    ax.axvline(threshold(p), color="0.6", ls=":", lw=0.8,
               label=f"impact threshold {threshold(p):.2f} m/s (Bagnold)")
    ax.set_xlabel("shear velocity u* (m/s)")
    ax.set_ylabel("saturated flux q (kg/(m s))")
    ax.set_title(f"D = {p['diameter'] * 1e3:.2f} mm: simulation and measured-flux laws")
    ax.legend(fontsize=7)
    _save(fig, out)


FIELD_THRESHOLDS = Path(__file__).resolve().parents[1] / "data" / "field_thresholds.csv"


def field_thresholds(path=FIELD_THRESHOLDS, gravity: float = 9.81) -> list[dict]:
    """The impact (cessation) and fluid (initiation) thresholds measured at Martin and
    Kok's field sites (data/field_thresholds.csv, with its sources) as Shields numbers
    theta = tau / ((rho_grain - rho_air) g d50), with errors (1 sigma) from the stress
    fit errors and the spread of the samples' d50 (which dominates), and their ratio
    theta_it / theta_ft (the d50 cancels in it; its error the source's)."""
    out = []
    for r in read_laws(path):
        d, sd = float(r["d50_mm"]) * 1e-3, float(r["d50_spread_mm"]) * 1e-3
        scale = (float(r["rho_grain_kg_m3"]) - float(r["rho_air_kg_m3"])) * gravity * d
        row = {"site": r["site"], "d50_mm": float(r["d50_mm"])}
        for kind in ("it", "ft"):
            tau, err = float(r[f"tau_{kind}_Pa"]), float(r[f"tau_{kind}_err_Pa"])
            theta = tau / scale
            row[f"theta_{kind}"] = theta
            row[f"theta_{kind}_err"] = theta * math.hypot(err / tau, sd / d)
        # the ratio of Shields numbers is that of the stresses, the square of the source's
        # u*_it / u*_ft; its error from the source's (the two thresholds come from one line
        # fit, their errors are correlated: not from tau_it_err and tau_ft_err)
        ratio_u, err_u = float(r["ratio_ust_it_ft"]), float(r["ratio_err"])
        row["ratio"] = row["theta_it"] / row["theta_ft"]
        row["ratio_err"] = 2 * ratio_u * err_u
        out.append(row)
    return out
