"""Lifetimes right-censored at the cap (issue 12): the Kaplan-Meier survival curve
(scipy.stats.ecdf on CensoredData) and its median with an interval, the per-theta table,
and the fits of the median lifetime against theta (the letter's divergence
t_0 [theta / (theta_c - theta)]^p with Weibull lifetimes, and an exponential).
"""
from __future__ import annotations

import math
import warnings

import numpy as np
from scipy import stats

from saltation.analysis.survival.share import _resample, _theta_groups, wilson_interval


def survival_curve(lifetimes, died):
    """The Kaplan-Meier estimate S(t) (scipy's EmpiricalDistributionFunction of the
    survival function): ``lifetimes`` (s) are death times where ``died``, else the cap
    at which the run was still alive (right-censored)."""
    lifetimes = np.asarray(lifetimes, dtype=float)
    died = np.asarray(died, dtype=bool)
    data = stats.CensoredData(uncensored=lifetimes[died], right=lifetimes[~died])
    return stats.ecdf(data).sf


def median_lifetime(lifetimes, died, confidence: float = 0.95) -> tuple[float, float, float]:
    """(median, low, high) of the lifetime (s): where S(t) and its pointwise confidence
    band fall to 1/2; inf where they stay above it up to the last time (for the median:
    more than half of the runs outlive it). Where the band is undefined (after the last
    death, S = 0: Greenwood's variance vanishes) it does not cross: the upper limit is
    then open (inf), beyond the longest time observed."""
    if not np.any(died):
        return math.inf, math.inf, math.inf
    sf = survival_curve(lifetimes, died)
    with warnings.catch_warnings():
        # where every run at risk dies (or S = 1) the Greenwood band is undefined (NaN)
        warnings.simplefilter("ignore", RuntimeWarning)
        band = sf.confidence_interval(confidence_level=confidence)
    times = sf.quantiles

    def crossing(curve):
        values = curve.evaluate(times)
        below = np.flatnonzero(values <= 0.5)  # (NaN, where undefined, is never below)
        return float(times[below[0]]) if below.size else math.inf

    return crossing(sf), crossing(band.low), crossing(band.high)


def restricted_mean(lifetimes, died) -> float:
    """The mean lifetime (s) restricted to the cap: the area under S(t) up to the longest
    time. It is the mean lifetime where every run died, a lower bound of it otherwise."""
    sf = survival_curve(lifetimes, died)
    t = np.r_[0.0, sf.quantiles]
    s = np.r_[1.0, sf.probabilities]
    t_end = float(np.max(lifetimes))
    return float(np.sum(s * np.diff(np.r_[t, t_end])))


def per_theta(rows: list[dict]) -> list[dict]:
    """Per (law, start, theta): runs, share alive at the cap with its Wilson interval,
    median lifetime with its interval, the mean lifetime (where every run died; NaN
    otherwise) and the mean death time of the runs that died with its standard error,
    mean saturated flux of the live runs with its standard error, CPU time (s)."""
    out = []
    keys = sorted({(r["law"], r["start"], r["theta"]) for r in rows})
    for law, start, theta in keys:
        group = [r for r in rows if (r["law"], r["start"], r["theta"]) == (law, start, theta)]
        alive = [r for r in group if r["outcome"] == "alive"]
        died = [r["outcome"] == "died" for r in group]
        life = [r["lifetime"] for r in group]
        share, lo, hi = wilson_interval(len(alive), len(group))
        med = median_lifetime(life, died)
        deaths = np.array([r["lifetime"] for r in group if r["outcome"] == "died"])
        q = [r["q_sat"] for r in alive]
        out.append({"law": law, "start": start, "theta": theta, "runs": len(group),
                    "alive": len(alive), "share": share, "share_low": lo, "share_high": hi,
                    "median_lifetime": med[0], "median_low": med[1], "median_high": med[2],
                    "mean_lifetime": float(np.mean(life)) if all(died) else math.nan,
                    "restricted_mean": restricted_mean(life, died),
                    "died": int(deaths.size),
                    "mean_death": float(deaths.mean()) if deaths.size else math.nan,
                    "mean_death_err": float(deaths.std(ddof=1) / math.sqrt(deaths.size))
                    if deaths.size > 1 else math.nan,
                    "cap": max(r["cap"] for r in group),
                    "q_alive": float(np.mean(q)) if q else math.nan,
                    # the larger of the scatter over the live runs (standard error) and
                    # their mean error within a run; of one live run, its own error
                    "q_alive_err": max(float(np.std(q, ddof=1) / math.sqrt(len(q))),
                                       float(np.mean([r["q_sat_err"] for r in alive])))
                    if len(q) > 1 else (alive[0]["q_sat_err"] if alive else math.nan),
                    "cpu_time": float(np.nansum([r["wall_time"] for r in group]))})
    return out


def restart_table(rows: list[dict]) -> list[dict]:
    """Per (law, theta) of the perturb scene's runs: perturbations onto a bed at rest, how
    many restarted transport (perturbation_outcomes), the share with its Wilson interval."""
    out = []
    kicked = [r for r in rows if r["scene"] == "perturb" and r["perturbations"] is not None]
    for law, theta in sorted({(r["law"], r["theta"]) for r in kicked}):
        k = [o["restarted"] for r in kicked if (r["law"], r["theta"]) == (law, theta)
             for o in r["perturbations"]]
        share, lo, hi = wilson_interval(sum(k), len(k))
        out.append({"law": law, "theta": theta, "runs": sum(
            1 for r in kicked if (r["law"], r["theta"]) == (law, theta)), "kicks": len(k),
            "restarted": int(sum(k)), "share": share, "share_low": lo, "share_high": hi})
    return out


def divergence_model(theta, t0, theta_c, p):
    """The letter's settle time t_s = t0 [theta/(theta_c - theta)]^p (s); inf at and
    above theta_c."""
    theta = np.asarray(theta, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = t0 * (theta / (theta_c - theta)) ** p
    return np.where(theta < theta_c, t, np.inf)


def exponential_model(theta, a, b):
    """A mean lifetime that grows without diverging, a exp(theta / b) (s)."""
    with np.errstate(over="ignore"):
        return a * np.exp(np.asarray(theta, dtype=float) / b)


def weibull_scale(mean, k):
    """The scale (s) of Weibull lifetimes of shape k with the given mean (s)."""
    from scipy.special import gamma

    return mean / gamma(1 + 1 / k)


def median_of_weibull(mean, k):
    """The median of Weibull lifetimes of shape k with the given mean (s)."""
    return weibull_scale(mean, k) * math.log(2) ** (1 / k)


def _weibull_nll(mean, t, died, k) -> float:
    """-log L of Weibull lifetimes t of shape k and the given means (s), right-censored at
    t where not died."""
    if np.any(died & ~np.isfinite(mean)):
        return math.inf  # a death where the law says no run dies
    scale = weibull_scale(mean, k)
    with np.errstate(divide="ignore", over="ignore", invalid="ignore"):
        z = np.where(np.isfinite(scale), t / scale, 0.0)
        log_s = -(z**k)
        log_f = math.log(k) - np.log(scale[died]) + (k - 1) * np.log(z[died]) + log_s[died]
    value = -float(np.sum(log_f) + np.sum(log_s[~died]))
    return value if math.isfinite(value) else math.inf


def _neg_log_likelihood(x, theta, t, died, theta_floor):
    """-log L of Weibull lifetimes of shape k whose mean is divergence_model(theta),
    right-censored at t where not died. x = (ln t0, ln(theta_c - theta_floor), ln p,
    ln k)."""
    if np.any(np.abs(x) > 30):  # far outside any lifetime of a run (e^30 s)
        return math.inf
    t0, theta_c, p, k = (math.exp(x[0]), theta_floor + math.exp(x[1]), math.exp(x[2]),
                         math.exp(x[3]))
    return _weibull_nll(divergence_model(theta, t0, theta_c, p), t, died, k)


def _exponential_nll(x, theta, t, died):
    """-log L as _neg_log_likelihood, with the mean a exp(theta / b): a growth that never
    diverges. x = (ln a, ln(b / 0.001), ln k)."""
    if np.any(np.abs(x) > 30):
        return math.inf
    a, b, k = math.exp(x[0]), 0.001 * math.exp(x[1]), math.exp(x[2])
    return _weibull_nll(exponential_model(theta, a, b), t, died, k)


def weibull_median(theta, fit):
    """The median lifetime (s) of the fitted law (fit_divergence) at theta."""
    return median_of_weibull(divergence_model(theta, fit["t0"], fit["theta_c"], fit["p"]),
                             fit["k"])


def fit_divergence(theta, lifetimes, died, bootstrap: int = 200, seed: int = 0):
    """Fit the letter's t_s = t0 [theta/(theta_c - theta)]^p, the mean lifetime, to
    lifetimes by maximum likelihood: at each theta the lifetimes are Weibull of one shape
    k for all theta (k = 1: memoryless decay, exponential; k > 1: lifetimes that scatter
    less than that about a typical time) with mean t_s(theta); runs alive at the cap are
    right-censored there, so runs that outlive the cap count, and theta_c lies above every
    theta at which a run died. The 95 % intervals come from ``bootstrap`` resamples of
    the runs at each theta (``n_boot``: those with deaths at 3 theta, which are fitted).

    Returns {t0 (s), theta_c, p, k, *_low, *_high, n_runs, n_thetas, n_boot}."""
    from scipy import optimize

    theta, t, died = (np.asarray(a) for a in (theta, lifetimes, died))
    theta, t, died = theta.astype(float), t.astype(float), died.astype(bool)
    if np.unique(theta[died]).size < 3:
        raise ValueError("the lifetime fit needs runs that died at 3 theta at least, got "
                         f"{np.unique(theta[died]).size}")
    names = ("t0", "theta_c", "p", "k")

    def fit(th, tt, dd, starts):
        floor = float(th[dd].max())
        best = None
        for guess in starts:
            r = optimize.minimize(_neg_log_likelihood, guess, args=(th, tt, dd, floor),
                                  method="Nelder-Mead",
                                  options={"xatol": 1e-6, "fatol": 1e-8, "maxiter": 6000})
            if best is None or r.fun < best.fun:
                best = r
        x = best.x
        return math.exp(x[0]), floor + math.exp(x[1]), math.exp(x[2]), math.exp(x[3])

    starts = [(a, math.log(b), c, d) for a, b, c in ((0.0, 0.002, 0.0), (-1.0, 0.0005, 0.5),
                                                     (1.0, 0.005, -1.0)) for d in (0.0, 0.7)]
    est = fit(theta, t, died, starts)
    floor = float(theta[died].max())
    x_est = (math.log(est[0]), math.log(est[1] - floor),
             math.log(est[2]), math.log(est[3]))
    rng = np.random.default_rng(seed)
    groups = _theta_groups(theta)
    boots = []
    for _ in range(bootstrap):
        idx = _resample(groups, rng)
        if np.unique(theta[idx][died[idx]]).size >= 3:
            # a resample starts from the estimate (its theta_c offset kept above the
            # resample's own highest death)
            boots.append(fit(theta[idx], t[idx], died[idx], (x_est,)))
    boots = np.array(boots)
    out = dict(zip(names, est)) | {"n_runs": int(theta.size), "n_thetas": len(groups),
                                   "n_boot": len(boots)}
    out["neg_log_likelihood"] = _neg_log_likelihood(x_est, theta, t, died, floor)
    # does it diverge? the same lifetimes under a law that grows without diverging
    out["exponential"] = fit_exponential(theta, t, died)
    # Akaike's criterion, exponential minus power law (3 against 4 parameters): > 0 favours
    # the divergence; within about 2 of 0 the data do not tell them apart
    out["delta_aic"] = 2 * (out["exponential"]["neg_log_likelihood"]
                            - out["neg_log_likelihood"]) - 2
    for i, name in enumerate(names):
        lo, hi = np.percentile(boots[:, i], [2.5, 97.5]) if len(boots) else (math.nan,) * 2
        out[name + "_low"], out[name + "_high"] = float(lo), float(hi)
    return out


def fit_exponential(theta, lifetimes, died) -> dict:
    """The lifetimes of fit_divergence under a mean lifetime that grows without diverging,
    a exp(theta / b) (Weibull of one shape k, censored at the cap; maximum likelihood).
    Returns {a (s), b, k, neg_log_likelihood}."""
    from scipy import optimize

    theta, t, died = (np.asarray(v) for v in (theta, lifetimes, died))
    theta, t, died = theta.astype(float), t.astype(float), died.astype(bool)
    best = None
    for guess in ((-3.0, 0.0, 0.0), (-6.0, -1.0, 0.3), (0.0, 1.0, 0.0)):
        r = optimize.minimize(_exponential_nll, guess, args=(theta, t, died),
                              method="Nelder-Mead",
                              options={"xatol": 1e-7, "fatol": 1e-9, "maxiter": 6000})
        if best is None or r.fun < best.fun:
            best = r
    x = best.x
    return {"a": math.exp(x[0]), "b": 0.001 * math.exp(x[1]), "k": math.exp(x[2]),
            "neg_log_likelihood": float(best.fun)}
