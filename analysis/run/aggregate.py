"""Study-level numbers from the table of runs: onset, fits and the Bagnold focus.

All functions take plain arrays or rows of ``results/summary.csv`` (see
``analysis.results.summarise``) and return dicts of numbers with uncertainties.
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from saltation.analysis.run.results import sustained
from saltation.statistics import weighted_line


def by_theta(rows, scene, start="rest"):
    """Per theta of one scene: seeds, mean q_sat and its error, share sustained, settle times.

    The error of the mean flux combines the seed-to-seed spread (standard error of
    the mean) and the block errors of the single runs, whichever is larger. ``t_s`` is
    the mean over the seeds in which transport died; seeds still saltating at the end
    are not in it (``n_settled`` says how many are), which biases t_s low near the onset.
    """
    groups = defaultdict(list)
    for r in rows:
        if r["scene"] == scene and r.get("start", "rest") == start:
            groups[float(r["theta"])].append(r)
    out = []
    for theta in sorted(groups):
        g = groups[theta]
        q = np.array([r["q_sat"] for r in g], dtype=float)
        err = np.array([r["q_sat_err"] for r in g], dtype=float)
        settled = np.array([bool(r["settled"]) for r in g])
        alive = np.array([sustained(r) for r in g])
        ts = np.array([r["settle_time"] for r in g if r["settled"]], dtype=float)
        sem = q.std(ddof=1) / math.sqrt(q.size) if q.size > 1 else 0.0
        block = math.sqrt(np.nansum(err**2)) / q.size
        out.append({"theta": theta, "n": len(g), "q": float(q.mean()),
                    "q_err": float(max(sem, block)), "sustained": float(np.mean(alive)),
                    "n_settled": int(settled.sum()),
                    "t_s": float(ts.mean()) if ts.size else math.nan,
                    "t_s_err": float(ts.std(ddof=1) / math.sqrt(ts.size)) if ts.size > 1
                    else math.nan})
    return out


# a theta counts as sustained when transport lived in more than this share of its seeds;
# the onset bracket, the jump test and the study numbers all use it through onset()
SUSTAINED_MAJORITY = 0.5


def onset(points):
    """Bracket of the onset in theta: the largest theta where transport died in most
    seeds below the smallest theta above which it was sustained in most seeds (more than
    SUSTAINED_MAJORITY of them).

    Returns {"theta": midpoint, "err": half-width, "below", "above", "monotone"}; NaN
    where the sweep does not bracket the onset. ``monotone`` is False when transport
    died at some theta above one where it was sustained (the bracket is then the lowest
    sustained theta and the highest death below it).
    """
    order = np.argsort([p["theta"] for p in points])
    th = np.array([points[i]["theta"] for i in order])
    ok = np.array([points[i]["sustained"] > SUSTAINED_MAJORITY for i in order])
    monotone = bool(np.all(np.diff(ok.astype(int)) >= 0))
    if ok.all() or not ok.any():
        return {"theta": math.nan, "err": math.nan, "below": math.nan, "above": math.nan,
                "monotone": monotone}
    above = th[ok].min()
    lower = th[~ok & (th < above)]
    below = lower.max() if lower.size else math.nan
    return {"theta": 0.5 * (below + above), "err": 0.5 * (above - below), "below": float(below),
            "above": float(above), "monotone": monotone}


def jump_test(points, z=2.0):
    """Is the flux at the lowest sustained theta too large for a continuous onset?

    A continuous onset inside the bracket (below, theta_1] that grows no faster than
    linearly gives at most q_allowed = s (theta_1 - below) at theta_1, with s the
    steepest chord from theta_1 to any higher sustained theta (the most lenient slope:
    single-seed fluxes need not rise from one point to the next). "jump" if the measured
    q_1 exceeds q_allowed by z of its errors; "undecided" otherwise. ``spacing_needed``
    is the bracket width below theta_1 at which the same q_1 would decide it,
    (q_1 - z err_1) / s. (A continuous onset steeper than linear near theta_c, such as
    a square root, is not excluded by this test.)
    """
    o = onset(points)
    up = sorted((p for p in points if p["sustained"] > 0.5 and p["theta"] >= o["above"]),
                key=lambda p: p["theta"])
    out = {"verdict": "undecided", "theta_1": math.nan, "q_1": math.nan, "q_1_err": math.nan,
           "q_allowed": math.nan, "spacing": o["above"] - o["below"], "spacing_needed": math.nan}
    if not math.isfinite(o["theta"]) or len(up) < 2:
        return out
    p1 = up[0]
    slope = max(max((p["q"] - p1["q"]) / (p["theta"] - p1["theta"]) for p in up[1:]), 0.0)
    allowed = slope * (p1["theta"] - o["below"])
    margin = p1["q"] - z * p1["q_err"]
    out.update(theta_1=p1["theta"], q_1=p1["q"], q_1_err=p1["q_err"], q_allowed=allowed,
               spacing_needed=margin / slope if slope > 0 else math.inf,
               verdict="jump" if margin > allowed else "undecided")
    return out


def fit_flux(theta, q, q_err, theta_c):
    """Weighted least squares of q_s = q_0 + A (theta - theta_c) theta^(1/2), theta_c fixed.

    The model is linear in (q_0, A); the covariance comes from the errors of q, scaled
    by the reduced chi^2 when that exceeds 1. Returns q0, A, their errors, chi2_red.
    """
    theta, q, q_err = (np.asarray(a, dtype=float) for a in (theta, q, q_err))
    if theta.size < 3:
        raise ValueError(f"the flux fit needs at least 3 sustained points, got {theta.size}")
    fit = weighted_line((theta - theta_c) * np.sqrt(theta), q,
                        np.maximum(q_err, 1e-3 * np.abs(q).max() + 1e-12))
    return {"q0": fit["a"], "q0_err": fit["a_se"], "A": fit["b"], "A_err": fit["b_se"],
            "chi2_red": fit["chi2"] / fit["dof"], "theta_c": theta_c,
            "n_points": int(theta.size)}


def fit_settle_times(theta, t_s, theta_c):
    """t_s = t0 [theta/(theta_c - theta)]^p by least squares on the logarithms, theta_c fixed.

    Returns t0 (s), p, their errors (from the residual scatter) and the points used.
    """
    theta, t_s = np.asarray(theta, float), np.asarray(t_s, float)
    ok = (theta < theta_c) & np.isfinite(t_s) & (t_s > 0)
    if ok.sum() < 3:
        raise ValueError(f"the settle-time fit needs at least 3 points below theta_c = "
                         f"{theta_c:.4g} with transport dying, got {int(ok.sum())}")
    x = np.log(theta[ok] / (theta_c - theta[ok]))
    y = np.log(t_s[ok])
    X = np.c_[np.ones_like(x), x]
    beta, res, *_ = np.linalg.lstsq(X, y, rcond=None)
    dof = max(x.size - 2, 1)
    s2 = float(np.sum((y - X @ beta) ** 2) / dof)
    cov = s2 * np.linalg.inv(X.T @ X)
    t0 = math.exp(beta[0])
    return {"t0": t0, "t0_err": t0 * math.sqrt(cov[0, 0]), "p": float(beta[1]),
            "p_err": float(math.sqrt(cov[1, 1])), "n_points": int(ok.sum())}


def crossings(y, profiles, y_min=0.0):
    """Heights where pairs of profiles cross (sign change of their difference above y_min).

    profiles: list of arrays on the heights y. Per pair the lowest crossing above
    y_min is taken (linear interpolation). Returns the list of crossing heights.
    """
    y = np.asarray(y, float)
    out = []
    for i in range(len(profiles)):
        for j in range(i + 1, len(profiles)):
            d = np.asarray(profiles[i], float) - np.asarray(profiles[j], float)
            sel = y > y_min
            yy, dd = y[sel], d[sel]
            s = np.flatnonzero((dd[:-1] == 0) | (np.sign(dd[:-1]) * np.sign(dd[1:]) < 0))
            if s.size:
                k = s[0]
                if dd[k] == 0:
                    out.append(float(yy[k]))
                else:
                    out.append(float(yy[k] - dd[k] * (yy[k + 1] - yy[k]) / (dd[k + 1] - dd[k])))
    return out


def bagnold_focus(y, profiles, y_min=0.0):
    """Mean and spread (std) of the pairwise crossings of the wind profiles (m)."""
    c = crossings(y, profiles, y_min)
    if not c:
        return {"height": math.nan, "spread": math.nan, "n_pairs": 0, "crossings": []}
    return {"height": float(np.mean(c)), "spread": float(np.std(c, ddof=1)) if len(c) > 1
            else 0.0, "n_pairs": len(c), "crossings": c}


def branches(rows):
    """The branches of figure 3b: each scene from rest, and the continued runs."""
    out = {}
    for scene in ("plain", "perturb", "lift"):
        pts = by_theta(rows, scene, "rest")
        if pts:
            out[f"{scene} from rest"] = pts
    for scene in ("plain", "perturb", "lift"):
        pts = by_theta(rows, scene, "continued")
        if pts:
            out[f"{scene} stepped down"] = pts
    return out


def focus_grid(diameter):
    """Heights (m above h0) on which wind profiles are averaged and crossed: 0-40 D."""
    return np.linspace(0.0, 40.0 * diameter, 801)


def mean_profiles(profile_rows, key, heights_key, grid):
    """Per theta, the seed mean of one profile interpolated onto ``grid`` (m)."""
    groups = defaultdict(list)
    for r in profile_rows:
        groups[float(r["theta"])].append(np.interp(grid, r[heights_key], r[key]))
    return {th: np.mean(v, axis=0) for th, v in sorted(groups.items())}


def study_numbers(rows, profile_rows, diameter, focus_from=1.0):
    """Everything of figure 3 and 5 as numbers: onsets, fits, focus (heights in m).

    focus_from: the lowest height above the bed (in D) where wind-profile crossings
    count (all profiles start from zero at the bed).
    """
    br = branches(rows)
    result = {"onset": {k: onset(v) for k, v in br.items()}, "branches": br}
    tc = result["onset"].get("plain from rest", {}).get("theta", math.nan)
    result["theta_c"] = tc
    result["theta_t"] = {s: result["onset"][f"{s} from rest"]["theta"]
                         for s in ("perturb", "lift") if f"{s} from rest" in br}
    plain = br.get("plain from rest", [])
    result["jump"] = jump_test(plain)
    sus = [p for p in plain if p["sustained"] > 0.5 and p["theta"] > tc]
    try:
        result["flux_fit"] = fit_flux([p["theta"] for p in sus], [p["q"] for p in sus],
                                      [p["q_err"] for p in sus], tc) if math.isfinite(tc) \
            else None
    except ValueError as exc:
        result["flux_fit"] = {"error": str(exc)}
    died = [p for p in plain if math.isfinite(p["t_s"])]
    try:
        fit = fit_settle_times([p["theta"] for p in died], [p["t_s"] for p in died], tc) \
            if math.isfinite(tc) else None
        if fit:
            fit["theta_c"] = tc
        result["settle_fit"] = fit
    except ValueError as exc:
        result["settle_fit"] = {"error": str(exc)}
    above = [r for r in profile_rows if r["scene"] == "plain" and math.isfinite(tc)
             and float(r["theta"]) > tc]
    if above:
        grid = focus_grid(diameter)
        prof = mean_profiles(above, "u", "wind_heights", grid)
        result["focus"] = bagnold_focus(grid, list(prof.values()), focus_from * diameter)
        result["focus"]["thetas"] = list(prof)
    else:
        result["focus"] = {"height": math.nan, "spread": math.nan, "n_pairs": 0}
    return result
