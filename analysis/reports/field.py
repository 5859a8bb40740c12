"""Field and laboratory data and the simulated flux beside them: empirical flux laws fitted
to wind-tunnel and field measurements (data/flux_laws.csv), Martin and Kok's field
thresholds (data/field_thresholds.csv) and their binned fluxes and flux-law fits
(data/field_fluxes.csv, data/field_flux_fits.csv), each file with its sources in its
header. Units are those of the files (SI except where a column name says otherwise: u* in
m/s, tau in Pa, Q in g/(m s), z_q in m, d50 in mm); nothing here changes a value."""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

DATA = Path(__file__).resolve().parents[2] / "data"
LAWS = DATA / "flux_laws.csv"
FIELD_FLUXES = DATA / "field_fluxes.csv"
FIELD_FLUX_FITS = DATA / "field_flux_fits.csv"
THRESHOLD_A = 0.082  # Bagnold's impact-threshold coefficient (data/flux_laws.csv header)


def read_table(path=LAWS) -> list[dict]:
    """The rows of a data/ table as dicts of strings: the comment lines (#) of its header
    skipped, the first other line the column names."""
    with open(path, newline="") as fh:
        return list(csv.DictReader(line for line in fh if not line.startswith("#")))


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
    from saltation.analysis.run.figures import _save

    scale = physics.flux_scale(p)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for scene in sorted({r["scene"] for r in rows}):
        sel = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["u_star"])
        u = np.array([r["u_star"] for r in sel])
        q = np.array([r["q_sat"] for r in sel]) * scale
        e = np.array([r["q_sat_err"] for r in sel]) * scale
        ax.errorbar(u, q, yerr=np.nan_to_num(e), fmt="o", capsize=3, label=f"simulated ({scene})")
    grid = np.linspace(0.05, max(r["u_star"] for r in rows) * 1.05, 200)
    for law in read_table():
        ax.plot(grid, law_flux(law["name"], grid, p, law["constant"], law["d_ref"] or None),
                lw=1, label=f"{law['name']} (C = {law['constant']})")
    ax.axvline(threshold(p), color="0.6", ls=":", lw=0.8,
               label=f"impact threshold {threshold(p):.2f} m/s (Bagnold)")
    ax.set_xlabel("shear velocity u* (m/s)")
    ax.set_ylabel("saturated flux q (kg/(m s))")
    ax.set_title(f"D = {p['diameter'] * 1e3:.2f} mm: simulation and measured-flux laws")
    ax.legend(fontsize=7)
    _save(fig, out)


FIELD_THRESHOLDS = DATA / "field_thresholds.csv"


def field_thresholds(path=FIELD_THRESHOLDS, gravity: float = 9.81) -> list[dict]:
    """The impact (cessation) and fluid (initiation) thresholds measured at Martin and
    Kok's field sites (data/field_thresholds.csv, with its sources) as Shields numbers
    theta = tau / ((rho_grain - rho_air) g d50), with errors (1 sigma) from the stress
    fit errors and the spread of the samples' d50 (which dominates), and their ratio
    theta_it / theta_ft (the d50 cancels in it; its error the source's)."""
    out = []
    for r in read_table(path):
        d, sd = float(r["d50_mm"]) * 1e-3, float(r["d50_spread_mm"]) * 1e-3
        rho_s, rho_a = float(r["rho_grain_kg_m3"]), float(r["rho_air_kg_m3"])
        row = {"site": r["site"], "d50_mm": float(r["d50_mm"])}
        for kind in ("it", "ft"):
            tau, err = float(r[f"tau_{kind}_Pa"]), float(r[f"tau_{kind}_err_Pa"])
            theta = shields_number(tau, rho_s, rho_a, gravity, d)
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


# the numeric columns of data/field_fluxes.csv besides site and source (bin_N is a count)
FLUX_COLUMNS = ("d50_mm", "d50_spread_mm", "bin_N", "u_star_m_s", "u_star_err_m_s", "tau_Pa",
                "tau_err_Pa", "tau_ex_Pa", "tau_ex_err_Pa", "z_q_m", "z_q_err_m", "Q_g_m_s",
                "Q_err_g_m_s", "Q_hat_Pa", "Q_hat_err_Pa", "f_Q", "f_Q_err")
FIT_COLUMNS = ("d50_mm", "d50_spread_mm", "C_lin_g_per_m_s_Pa", "C_lin_err", "tau_it_lin_Pa",
               "tau_it_lin_err_Pa", "chi2nu_lin", "C_32_g_per_m2_Pa", "C_32_err", "tau_it_32_Pa",
               "tau_it_32_err_Pa", "chi2nu_32")


def _check_columns(rows, columns, path):
    missing = [c for c in ("site", *columns) if rows and c not in rows[0]]
    if not rows or missing:
        raise ValueError(f"{path}: no rows or missing columns {missing}")


def flux_bins(path=FIELD_FLUXES) -> dict[str, dict[str, np.ndarray]]:
    """The binned field fluxes per site, in the file's order of sites and bins (bins sorted
    by tau, as reported).

    Returns {site: {column: array}} with one array entry per bin for every column of
    FLUX_COLUMNS (float; bin_N int), plus "source" (list of str). Units are in the names:
    u_star_m_s, u_star_err_m_s (m/s); tau_Pa, tau_err_Pa, tau_ex_Pa, tau_ex_err_Pa,
    Q_hat_Pa, Q_hat_err_Pa (Pa); Q_g_m_s, Q_err_g_m_s (g/(m s): 1 g/(m s) = 1e-3 kg/(m s));
    z_q_m, z_q_err_m (m; 0 where a bin has no flux); d50_mm, d50_spread_mm (mm); f_Q,
    f_Q_err (1); bin_N (number of 30-min intervals). Errors are 1 sigma. The header of
    data/field_fluxes.csv says how each was measured and from which file it comes.
    """
    rows = read_table(path)
    _check_columns(rows, FLUX_COLUMNS, path)
    out: dict[str, dict] = {}
    for r in rows:
        site = out.setdefault(r["site"], {c: [] for c in (*FLUX_COLUMNS, "source")})
        for c in FLUX_COLUMNS:
            site[c].append(float(r[c]))
        site["source"].append(r["source"])
    for site in out.values():
        for c in FLUX_COLUMNS:
            site[c] = np.array(site[c], dtype=int if c == "bin_N" else float)
    return out


def flux_fits(path=FIELD_FLUX_FITS) -> dict[str, dict]:
    """The flux-law fits per site: {site: {column: float, "source": str}}.

    Linear law Q = C (tau - tau_it): C_lin_g_per_m_s_Pa and C_lin_err in g m^-1 s^-1 Pa^-1,
    tau_it_lin_Pa and tau_it_lin_err_Pa in Pa, chi2nu_lin (1). Three-halves law
    Q = C u* (tau - tau_it): C_32_g_per_m2_Pa and C_32_err in g m^-2 Pa^-1, tau_it_32_Pa and
    tau_it_32_err_Pa in Pa, chi2nu_32 (1). d50_mm, d50_spread_mm in mm. Errors 1 sigma.
    These tau_it are flux-law intercepts, not the impact thresholds of
    data/field_thresholds.csv (see the header of data/field_flux_fits.csv).
    """
    rows = read_table(path)
    _check_columns(rows, FIT_COLUMNS, path)
    out = {}
    for r in rows:
        if r["site"] in out:
            raise ValueError(f"{path}: site {r['site']!r} twice")
        out[r["site"]] = {**{c: float(r[c]) for c in FIT_COLUMNS}, "source": r["source"]}
    return out


def shields_number(tau, rho_s, rho_a, g, d):
    """The Shields number theta = tau / ((rho_s - rho_a) g d) of a bed shear stress.

    tau: stress in Pa (a number or an array, e.g. flux_bins()[site]["tau_Pa"]); rho_s,
    rho_a: grain and air density in kg/m^3; g: gravity in m/s^2; d: grain diameter in m
    (not mm: d50_mm * 1e-3). All SI; theta is dimensionless: a float for a number, an
    array of tau's shape for an array. Because theta is linear in tau, an error of tau
    converts the same way (shields_number(tau_err, ...)), leaving out the error of d.
    Raises ValueError unless rho_s > rho_a, g > 0 and d > 0.
    """
    if not (rho_s > rho_a and g > 0 and d > 0):
        raise ValueError(f"need rho_s > rho_a, g > 0, d > 0 (got rho_s={rho_s}, "
                         f"rho_a={rho_a}, g={g}, d={d})")
    theta = np.asarray(tau, dtype=float) / ((rho_s - rho_a) * g * d)
    return float(theta) if theta.ndim == 0 else theta
