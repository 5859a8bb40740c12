"""The flux laws (issue 26, claim 4 and the field): three laws fitted to the per-theta
means (theta with two live seeds or more) by weighted least squares, each with its
parameters' 95 % bootstrap intervals (the seeds resampled at each theta, the fit redone)
and its residuals: the letter's q = q_0 + A (theta - theta_c) theta^(1/2); the linear law
q = C (theta - theta_t) that Martin & Kok found in the field; the three-halves law
q = C theta^(1/2) (theta - theta_t) (Owen's form, the letter's with q_0 = 0). Which
describes the data best is said by the Akaike criterion AIC = chi^2 + 2 k (Gaussian
errors of known size, k parameters), over the whole range and over its two halves.
The field site: the simulated flux in g/(m s) against tau = rho_a u*^2 in Pa beside the
site's binned fluxes (data/field_fluxes.csv); claim 7's invariance under the grain size.
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np
from scipy import optimize

from saltation.statistics import weighted_line
from saltation.analysis.reports.flux_law.read import FIELD_SITE, parameters_of, per_theta


def _letter(theta, q0, a, theta_c):
    return q0 + a * (theta - theta_c) * np.sqrt(theta)


def _linear(theta, c, theta_t):
    return c * (theta - theta_t)


def _three_halves(theta, c, theta_t):
    return c * np.sqrt(theta) * (theta - theta_t)


# name: (function, parameter names, a start for the fit)
LAWS = {"letter": (_letter, ("q_0", "A", "theta_c"), (0.002, 1.5, 0.012)),
        "linear": (_linear, ("C", "theta_t"), (0.2, 0.012)),
        "three_halves": (_three_halves, ("C", "theta_t"), (1.5, 0.012))}
FORMULAS = {"letter": "q_0 + A (theta - theta_c) theta^(1/2)",
            "letter_at_edge": "q_0 + A (theta - theta_c) theta^(1/2), theta_c at the edge",
            "linear": "C (theta - theta_t)",
            "three_halves": "C theta^(1/2) (theta - theta_t)"}


def with_edge(theta_c: float) -> dict:
    """LAWS and the letter's law with theta_c held at ``theta_c`` (the onset the statistics
    measured), as claim 4 states it: q_0 and A free."""
    if not math.isfinite(theta_c):
        return dict(LAWS)
    return LAWS | {"letter_at_edge": (lambda th, q0, a: _letter(th, q0, a, theta_c),
                                      ("q_0", "A"), (0.002, 1.5))}


def fit_law(name: str, theta, q, q_err, laws=LAWS) -> dict:
    """Weighted least squares of one law: parameters, chi^2, AIC = chi^2 + 2 k, the
    residuals (q - fit) / fit. Raises ValueError with fewer points than parameters + 1."""
    f, names, start = laws[name]
    theta, q, q_err = (np.asarray(a, dtype=float) for a in (theta, q, q_err))
    if theta.size < len(names) + 1:
        raise ValueError(f"the {name} law has {len(names)} parameters: it needs at least "
                         f"{len(names) + 1} points, got {theta.size}")
    beta, _ = optimize.curve_fit(f, theta, q, p0=start, sigma=q_err, absolute_sigma=True,
                                 maxfev=20000)
    model = f(theta, *beta)
    chi2 = float(np.sum(((q - model) / q_err) ** 2))
    return {"law": name, "params": dict(zip(names, map(float, beta))), "chi2": chi2,
            "dof": int(theta.size - len(names)), "aic": chi2 + 2 * len(names),
            "residuals": ((q - model) / model).tolist(), "theta": theta.tolist()}


def bootstrap_fits(points: list[dict], name: str, n: int = 1000, seed: int = 0,
                   laws=LAWS) -> dict:
    """95 % percentile intervals of a law's parameters: the live seeds resampled with
    replacement at each theta, the means refitted with the weights of the data (so that a
    resample with repeated seeds does not get a zero error). Points with one live seed keep
    their value."""
    rng = np.random.default_rng(seed)
    theta = np.array([p["theta"] for p in points])
    err = np.array([p.get("q_err_fit", p["q_err"]) for p in points])
    draws = defaultdict(list)
    for _ in range(n):
        q = np.array([np.mean(rng.choice(p["q_seeds"], size=len(p["q_seeds"])))
                      for p in points])
        try:
            fit = fit_law(name, theta, q, err, laws)
        except (RuntimeError, ValueError):
            continue
        for k, v in fit["params"].items():
            draws[k].append(v)
    out = {k: (float(np.percentile(v, 2.5)), float(np.percentile(v, 97.5)))
           for k, v in draws.items()}
    out["fitted"] = (len(next(iter(draws.values()), [])), n)  # resamples that converged
    return out


def compare_laws(points: list[dict], ranges, laws=LAWS) -> list[dict]:
    """Every law fitted over each theta range (lo, hi), with its AIC difference to the best
    law of that range (0 for the best)."""
    out = []
    for lo, hi in ranges:
        sel = [p for p in points if lo <= p["theta"] <= hi]
        theta = [p["theta"] for p in sel]
        q = [p["q"] for p in sel]
        err = [p.get("q_err_fit", p["q_err"]) for p in sel]
        fits = []
        for name in laws:
            try:
                fits.append(fit_law(name, theta, q, err, laws))
            except (RuntimeError, ValueError):
                continue
        best = min((f["aic"] for f in fits), default=math.nan)
        for f in fits:
            out.append(f | {"range": (lo, hi), "n_points": len(sel),
                            "delta_aic": f["aic"] - best})
    return out


def letter_at_onset(comparison: list[dict], edge: float, laws=LAWS) -> dict:
    """The letter's law with theta_c free, fitted over the whole range: q~ at the edge
    (theta_50 from rest) and the theta where it crosses zero (NaN if it is positive from
    theta -> 0 on). {} without that fit or an edge."""
    free = next((f for f in comparison if f["law"] == "letter" and f["range"] == RANGES[0]),
                None)
    if not free or not math.isfinite(edge):
        return {}
    fun, params = laws["letter"][0], tuple(free["params"].values())
    zero = (optimize.brentq(lambda t: fun(t, *params), 1e-6, max(free["theta"]))
            if fun(1e-6, *params) < 0 else math.nan)
    return {"q_at_edge": float(fun(edge, *params)), "zero": float(zero)}


def field_points(records: list[dict]) -> list[dict]:
    """Per theta of the field-site study: tau = rho_a u*^2 (Pa) and the mean flux of the
    live seeds in g/(m s) (q~ times the flux scale rho_s sqrt((s-1) g d^3)) with its error."""
    from saltation import physics

    out = []
    for p in per_theta(records):
        par = parameters_of(next(r for r in records if r["theta"] == p["theta"]))
        u = physics.u_star_from_theta(p["theta"], par)
        scale = physics.flux_scale(par) * 1e3  # g/(m s) per unit q~
        out.append(p | {"tau_Pa": par["air_density"] * u * u, "u_star": u,
                        "n_grains": par["n_grains"],
                        "Q_g_m_s": p["q"] * scale if p["alive"] else 0.0,
                        "Q_err_g_m_s": p["q_err"] * scale if p["alive"] else math.nan})
    return out


def against_laws(points: list[dict], par: dict) -> list[dict]:
    """Per theta with live runs: u* (m/s), the seed mean in kg/(m s) and, at the same u*,
    each measured-flux law of data/flux_laws.csv (kg/(m s); figure 7)."""
    from saltation import physics
    from saltation.analysis.reports import field as field_data

    laws = field_data.read_table()
    out = []
    for p in points:
        u = physics.u_star_from_theta(p["theta"], par)
        row = {"theta": p["theta"], "u_star": u, "q_kg_m_s": p["q"] * physics.flux_scale(par),
               "q_err_kg_m_s": p["q_err"] * physics.flux_scale(par)}
        for law in laws:
            row[law["name"]] = float(field_data.law_flux(law["name"], u, par, law["constant"],
                                                         law["d_ref"] or None))
        out.append(row)
    return out


def invariance_table(reference: list[dict], scaled: list[dict]) -> dict:
    """Claim 7 with seeds: per theta both studies ran with two live seeds or more, the
    dimensionless flux of the scaled grains over the reference's (live runs' means, errors
    in quadrature), and the
    inverse-variance weighted mean ratio over the theta with its error. {} without a
    common theta."""
    ref = {p["theta"]: p for p in per_theta(reference)}
    rows = []
    for p in per_theta(scaled):
        r0 = ref.get(p["theta"])
        # two live seeds on each side: a lone run's block error would pin the mean
        if not r0 or not (p["alive"] >= 2 and r0["alive"] >= 2 and r0["q"] > 0
                          and p["q_err"] > 0 and r0["q_err"] > 0):
            continue
        ratio = p["q"] / r0["q"]
        err = ratio * math.hypot(p["q_err"] / p["q"], r0["q_err"] / r0["q"])
        rows.append({"theta": p["theta"], "runs": p["runs"], "alive": p["alive"],
                     "reference_runs": r0["runs"], "reference_alive": r0["alive"],
                     "q": p["q"], "q_err": p["q_err"], "q_reference": r0["q"],
                     "q_reference_err": r0["q_err"], "ratio": ratio, "ratio_err": err})
    if not rows:
        return {}
    w = np.array([1.0 / r["ratio_err"] ** 2 for r in rows])
    mean = float(np.sum(w * [r["ratio"] for r in rows]) / w.sum())
    return {"rows": rows, "ratio": mean, "ratio_err": float(1.0 / math.sqrt(w.sum()))}


def field_linear_fit(points: list[dict], min_alive: int = 2) -> dict:
    """The field's linear law Q = C (tau - tau_it) fitted to the simulated points where
    at least half of the runs and at least ``min_alive`` live (a lone run's block error
    would pin the fit), their live runs' mean (Q in g/(m s), tau in Pa; weighted by the
    seeds' errors): C (g m^-1 s^-1 Pa^-1) and tau_it (Pa) with 1-sigma errors from the
    fit's covariance, scaled up by sqrt(chi^2 / dof) where that exceeds 1; tau_it's error
    also as the site's fits give it (sigma of the intercept over C, without the
    intercept's covariance with the slope: ``tau_it_err_site_rule_Pa``); chi^2 / dof. Empty
    with fewer than three such points, or where the points give no rising law (C <= 0)."""
    pts = [p for p in points if p["alive"] >= min_alive and 2 * p["alive"] >= p["runs"]
           and math.isfinite(p["Q_err_g_m_s"]) and p["Q_err_g_m_s"] > 0]
    if len(pts) < 3:
        return {}
    tau = np.array([p["tau_Pa"] for p in pts])
    fit = weighted_line(tau, [p["Q_g_m_s"] for p in pts], [p["Q_err_g_m_s"] for p in pts])
    a, b = fit["a"], fit["b"]
    if b <= 0:
        return {}
    tau_it = -a / b
    # tau_it = -a / b: its variance from the covariance of (a, b)
    grad = np.array([-1.0 / b, a / b ** 2])
    cov = np.array([[fit["a_se"] ** 2, fit["cov_ab"]], [fit["cov_ab"], fit["b_se"] ** 2]])
    return {"C": float(b), "C_err": fit["b_se"], "tau_it_Pa": float(tau_it),
            "tau_it_err_Pa": float(math.sqrt(grad @ cov @ grad)),
            "tau_it_err_site_rule_Pa": fit["a_se"] / b, "chi2_dof": fit["chi2"] / fit["dof"],
            "n_points": len(pts), "tau_range_Pa": (float(tau.min()), float(tau.max()))}


def site_fit_over(tau_range) -> dict:
    """The linear law fitted the same way (field_linear_fit) to the site's binned fluxes
    (data/field_fluxes.csv) within ``tau_range`` (Pa): the slope over the tau the model's
    points span, beside the site's own fit over its whole range. {} without a range."""
    from saltation.analysis.reports import field as field_data

    if not tau_range:
        return {}
    bins = field_data.flux_bins()[FIELD_SITE]
    lo, hi = tau_range
    pts = [{"tau_Pa": t, "Q_g_m_s": q, "Q_err_g_m_s": e, "runs": 1, "alive": 1}
           for t, q, e in zip(bins["tau_Pa"], bins["Q_g_m_s"], bins["Q_err_g_m_s"])
           if lo <= t <= hi]
    return field_linear_fit(pts, min_alive=1)


RANGES = ((0.0, 1.0), (0.0, 0.1), (0.05, 1.0))  # theta: all, the letter's range, strong wind
