"""The share of runs alive at the cap (issue 12): its Wilson interval, the logistic rise
with theta (maximum likelihood, cluster bootstrap and profile-likelihood interval of
theta_50), the logistic model's goodness-of-fit check, and the gap between two shares.
"""
from __future__ import annotations

import math

import numpy as np
from scipy import stats


def wilson_interval(alive: int, n: int, confidence: float = 0.95) -> tuple[float, float, float]:
    """(share, low, high) of ``alive`` runs out of ``n``: the Wilson score interval."""
    if n <= 0:
        return math.nan, 0.0, 1.0
    z = stats.norm.ppf(0.5 + confidence / 2)
    share = alive / n
    centre = (share + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(share * (1 - share) / n + z * z / (4 * n * n))
    # (the clamps to the share take off round-off: 0 of n has its lower bound at 0 exactly)
    low, high = min(share, max(0.0, centre - half)), max(share, min(1.0, centre + half))
    return share, float(low), float(high)


def _theta_groups(theta, clusters=None) -> list[list[np.ndarray]]:
    """The indices of the outcomes at each theta, split by cluster (default: each outcome
    its own), for the bootstraps: a resample draws whole clusters within each theta."""
    theta = np.asarray(theta, dtype=float)
    if clusters is None:
        return [[np.array([i]) for i in np.flatnonzero(theta == v)] for v in np.unique(theta)]
    clusters = np.asarray(clusters)
    return [[np.flatnonzero((theta == v) & (clusters == c))
             for c in np.unique(clusters[theta == v])] for v in np.unique(theta)]


def _resample(groups, rng) -> np.ndarray:
    """One bootstrap resample of ``_theta_groups``: at each theta as many clusters as it
    has, drawn with replacement; the indices of their outcomes."""
    return np.concatenate([gs[k] for gs in groups for k in rng.integers(0, len(gs), len(gs))])


def logistic_nll(z, n_alive, n_dead, axis=None):
    """-log L of outcomes under P(alive) = 1 / (1 + exp(-z)): ``n_alive`` and ``n_dead``
    counts (or 0/1 per run) at each z, written stably (log(1 + e^-z) by logaddexp); summed
    over ``axis`` (all by default). The one likelihood of every logistic fit here."""
    return np.sum(n_alive * np.logaddexp(0.0, -z) + n_dead * np.logaddexp(0.0, z), axis=axis)


def separated(theta, alive):
    """Whether the outcomes separate completely in theta (every run below some theta died,
    every run above it lived): then no logistic curve fits best (its width goes to 0)."""
    dead, live = theta[~alive], theta[alive]
    return bool(dead.size and live.size and dead.max() < live.min())


def fit_share(theta, alive, clusters=None, bootstrap: int = 200, seed: int = 0):
    """Where the share of runs alive at the cap crosses 1/2: a logistic curve
    P(alive) = 1 / (1 + exp(-(theta - theta_50) / width)) fitted to the outcomes by
    maximum likelihood, with 95 % intervals from ``bootstrap`` resamples, at each theta,
    of the runs (or of the ``clusters`` the outcomes belong to: the runs whose several
    perturbations are outcomes). NaN unless some theta has fewer and some more than half
    of its outcomes alive. Where the outcomes separate completely, the midpoint lies
    anywhere in the gap: theta_50 is its middle, the interval the gap itself, width 0
    (``separated``). Returns {theta_50, width, *_low, *_high, n_outcomes, separated,
    n_boot (resamples that gave a midpoint)}."""
    from scipy import optimize

    theta = np.asarray(theta, dtype=float)
    alive = np.asarray(alive, dtype=bool)
    scale = 0.001  # the grid spacing: width in units of it keeps the fit well scaled

    def fit(th, al):
        if not th.size:
            return math.nan, math.nan
        shares = [al[th == v].mean() for v in np.unique(th)]
        if not (min(shares) < 0.5 < max(shares)):
            return math.nan, math.nan  # the outcomes do not bracket a share of 1/2
        if separated(th, al):
            return 0.5 * (th[~al].max() + th[al].min()), 0.0

        def nll(x):
            z = (th - x[0] * scale) / (math.exp(x[1]) * scale)
            return float(logistic_nll(z, al, ~al))

        x0 = (np.mean(th) / scale, 0.0)
        r = optimize.minimize(nll, x0, method="Nelder-Mead",
                              options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 4000})
        return r.x[0] * scale, math.exp(r.x[1]) * scale

    est = fit(theta, alive)
    out = {"theta_50": est[0], "width": est[1], "n_outcomes": int(theta.size),
           "separated": bool(math.isfinite(est[0]) and separated(theta, alive)),
           "n_boot": 0}
    for name in ("theta_50", "width"):
        out[name + "_low"] = out[name + "_high"] = math.nan
    if not math.isfinite(est[0]):
        return out
    if out["separated"]:
        out.update(theta_50_low=float(theta[~alive].max()),
                   theta_50_high=float(theta[alive].min()), width_low=0.0, width_high=0.0)
        return out
    rng = np.random.default_rng(seed)
    groups = _theta_groups(theta, clusters)  # each cluster resampled whole
    boots = []
    for _ in range(bootstrap):
        idx = _resample(groups, rng)
        boots.append(fit(theta[idx], alive[idx]))
    boots = np.array(boots).reshape(-1, 2)
    ok = np.isfinite(boots[:, 0])
    out["n_boot"] = int(ok.sum())
    for i, name in enumerate(("theta_50", "width")):
        if ok.any():
            lo, hi = np.percentile(boots[ok, i], [2.5, 97.5])
            out[name + "_low"], out[name + "_high"] = float(lo), float(hi)
    return out


# profile_interval's answer where the outcomes do not bound an edge (all alive, all dead, none)
NO_EDGE = {"theta_50": math.nan, "low": math.nan, "high": math.nan, "width": math.nan,
           "width_low": math.nan, "width_high": math.nan,
           "open_low": True, "open_high": True, "at_end": False}


def profile_interval(theta, alive, confidence: float = 0.95, step: float = 2.5e-5) -> dict:
    """theta_50 of the logistic P(alive) = 1 / (1 + exp(-(theta - theta_50) / w)) with
    its profile-likelihood interval: the theta_50 whose best width w leaves -log L within
    chi2_1(confidence) / 2 of its minimum. Unlike the per-theta bootstrap of fit_share it
    stays honest for a few runs per theta and for outcomes that separate completely (the
    likelihood is then flat over the gap and the interval reaches past it). Scanned on a
    grid of ``step`` across the thetas run (plus 0.005 each side), w on a grid from 1e-5
    to 0.05.
    Returns {theta_50, low, high, width (w at the optimum), width_low, width_high (w's own
    profile-likelihood interval, theta_50 free; width_low at the grid's 1e-5 when the
    outcomes separate completely; it covers about 88 % rather than 95 % when the thetas
    run are 3 w apart, tests/test_onset_search.py), open_low, open_high (the interval reaches the scan's
    end: not bounded by the data), at_end ("low" or "high": the optimum itself is at that
    end of the scan, theta_50 is then no estimate, only a bound; False otherwise)}."""
    theta = np.asarray(theta, dtype=float)
    alive = np.asarray(alive, dtype=bool)
    if not (alive.any() and (~alive).any()):
        return dict(NO_EDGE)
    grid = np.round(np.arange(theta.min() - 0.005, theta.max() + 0.005 + step / 2, step), 9)
    widths = np.geomspace(1e-5, 0.05, 120)  # 7 % apart: the profile's minimum to < 0.1 %
    # -log L on the (theta_50, width) grid, the runs of each theta taken together:
    # z[t50, w, theta run]
    levels, where = np.unique(theta, return_inverse=True)
    n_alive = np.bincount(where, weights=alive, minlength=levels.size)
    n_dead = np.bincount(where, weights=~alive, minlength=levels.size)
    z = (levels[None, None, :] - grid[:, None, None]) / widths[None, :, None]
    nll = logistic_nll(z, n_alive, n_dead, axis=2)
    prof = nll.min(axis=1)
    best = int(np.argmin(prof))
    cut = stats.chi2.ppf(confidence, 1) / 2
    inside = np.flatnonzero(prof <= prof[best] + cut)
    prof_w = nll.min(axis=0)  # -log L of each width at its best theta_50
    inside_w = np.flatnonzero(prof_w <= prof_w.min() + cut)
    return {"theta_50": float(grid[best]), "low": float(grid[inside[0]]),
            "high": float(grid[inside[-1]]), "width": float(widths[np.argmin(nll[best])]),
            "width_low": float(widths[inside_w[0]]), "width_high": float(widths[inside_w[-1]]),
            "open_low": bool(inside[0] == 0), "open_high": bool(inside[-1] == grid.size - 1),
            "at_end": "low" if best == 0 else "high" if best == grid.size - 1 else False}


def _logistic_mle(levels, n_alive, n_dead, start):
    """(theta_50, width) of the logistic's maximum likelihood from ``start``, the width
    kept within profile_interval's range (1e-5 - 0.05: separated outcomes reach 1e-5)."""
    from scipy import optimize

    def nll(x):
        return logistic_nll((levels - x[0]) / np.exp(x[1]), n_alive, n_dead)

    lo, hi = math.log(1e-5), math.log(0.05)
    x0 = [start[0], min(max(math.log(start[1]), lo), hi)]
    res = optimize.minimize(nll, x0, method="L-BFGS-B",
                            bounds=[(levels.min() - 0.005, levels.max() + 0.005), (lo, hi)])
    return float(res.x[0]), float(math.exp(res.x[1]))


def _deviance(levels, n, k, theta_50, width) -> float:
    """G = 2 sum [k ln(k / n p) + (n - k) ln((n - k) / n (1 - p))] of the counts ``k`` alive
    of ``n`` at each theta against the logistic's p (0 ln 0 = 0)."""
    from scipy.special import expit  # (no overflow where the curve is steep)

    p = np.clip(expit((levels - theta_50) / width), 1e-12, 1 - 1e-12)
    with np.errstate(divide="ignore", invalid="ignore"):
        a = np.where(k > 0, k * np.log(k / (n * p)), 0.0)
        b = np.where(n - k > 0, (n - k) * np.log((n - k) / (n * (1 - p))), 0.0)
    return float(2 * np.sum(a + b))


def logistic_fit_check(theta, alive, fit: dict, bootstrap: int = 200, seed: int = 0) -> dict:
    """Does the logistic rise of the share alive fit a search's outcomes? The deviance G
    of the per-theta counts against the fitted curve, and its p-value by a parametric
    bootstrap (outcomes drawn from the fitted curve at the same thetas and runs, refitted:
    the chi-square law of G is poor for a few runs per theta). A small p (< 0.05) says the
    share alive does not rise as one logistic (a lottery over a wide range of theta, a
    floor or a ceiling). Also the runs below and above the fit's interval, and how many of
    them go against it (alive below, dead above). ``fit``: profile_interval's."""
    theta = np.asarray(theta, dtype=float)
    alive = np.asarray(alive, dtype=bool)
    out = {"gof_G": math.nan, "gof_dof": 0, "gof_p": math.nan,
           "runs_below": int(np.sum(theta < fit["low"])) if math.isfinite(fit["low"]) else 0,
           "alive_below": int(np.sum(alive & (theta < fit["low"])))
           if math.isfinite(fit["low"]) else 0,
           "runs_above": int(np.sum(theta > fit["high"])) if math.isfinite(fit["high"]) else 0,
           "dead_above": int(np.sum(~alive & (theta > fit["high"])))
           if math.isfinite(fit["high"]) else 0}
    levels, where = np.unique(theta, return_inverse=True)
    if not math.isfinite(fit["theta_50"]) or levels.size < 3:
        return out
    n = np.bincount(where, minlength=levels.size).astype(float)
    k = np.bincount(where, weights=alive, minlength=levels.size)
    t50, w = _logistic_mle(levels, k, n - k, (fit["theta_50"], fit["width"]))
    g = _deviance(levels, n, k, t50, w)
    from scipy.special import expit

    p_fit = expit((levels - t50) / w)
    rng = np.random.default_rng(seed)
    worse = 0
    for _ in range(bootstrap):
        kb = rng.binomial(n.astype(int), p_fit).astype(float)
        tb, wb = _logistic_mle(levels, kb, n - kb, (t50, w))
        worse += _deviance(levels, n, kb, tb, wb) >= g - 1e-9
    return out | {"gof_G": g, "gof_dof": int(levels.size - 2),
                  "gof_p": (1 + worse) / (1 + bootstrap)}


def share_gap(a, b, bootstrap: int = 200, seed: int = 0):
    """theta_50 of sample ``a`` minus that of sample ``b`` (each (theta, alive), as for
    fit_share), with a 95 % interval from resampling the runs of both at each theta
    independently (they are independent samples). For the hysteresis: the starts from
    rest against the saltating states. Returns {gap, low, high, n_boot}."""
    rng = np.random.default_rng(seed)

    def resample(theta, alive):
        theta, alive = np.asarray(theta, float), np.asarray(alive, bool)
        idx = _resample(_theta_groups(theta), rng)
        return theta[idx], alive[idx]

    gap = fit_share(*a, bootstrap=0)["theta_50"] - fit_share(*b, bootstrap=0)["theta_50"]
    boots = [fit_share(*resample(*a), bootstrap=0)["theta_50"]
             - fit_share(*resample(*b), bootstrap=0)["theta_50"] for _ in range(bootstrap)]
    boots = np.array([x for x in boots if math.isfinite(x)])
    lo, hi = np.percentile(boots, [2.5, 97.5]) if boots.size else (math.nan, math.nan)
    return {"gap": float(gap), "low": float(lo), "high": float(hi), "n_boot": int(boots.size)}
