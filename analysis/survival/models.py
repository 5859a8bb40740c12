"""Lifetime models and tests of the onset statistics (issue 23), beside the per-theta
tables of analysis/survival/records.py: ignition and decay apart (a start from rest either ignites
or not; an ignited start and a saltating state then decay), theta_50 against the cap, the
hysteresis as a likelihood-ratio test with a start term, the onset's shape under the flux
of the survivors, and the power of each test by simulation from the fitted law.

Every function is pure (arrays or rows of survival.read_records in, dicts out);
analysis/reports/statistics/ puts them into numbers.json and the page."""
from __future__ import annotations

import math

import numpy as np
from scipy import optimize, special, stats

from saltation.analysis import survival

# A start from rest ignited when its transport outlives this time after wind-on (s): the
# starts' death times fall into two groups, within about half a second (the released
# grains land and the bed stops: transport never took hold) and after about a second or
# more (ignited transport that decayed); any time in the gap between the two sorts every
# run the same (`ignition_gap` says where the gap lies)
IGNITION_TIME = 0.75
CAPS = (1.0, 2.0, 5.0, 10.0)  # the caps at which theta_50 is read, s (and every longer one run)
ALPHA = 0.05  # the level of every test
GRID = 0.001  # the theta grid spacing: the scale of the logistic fits


def ignited(row, t_ign: float = IGNITION_TIME):
    """The ignition outcome of a run (a row of survival.read_records): for a start from rest
    True when its transport was still active after ``t_ign`` s (its lifetime, the settle
    time t_s of docs/model.md, the last time the flux or a grain was moving, exceeds
    ``t_ign``, or it was alive at the cap), else False; None for a saltating state (no
    ignition to judge)."""
    if row["start"] != "rest":
        return None
    return row["outcome"] == "alive" or row["lifetime"] > t_ign


def ignition_edge(rows, t_ign: float = IGNITION_TIME) -> dict:
    """theta_ign,50, where half of the starts from rest of ``rows`` ignite, with its 95 %
    profile-likelihood interval (survival.profile_interval): {"ign_50", "ign_lo",
    "ign_hi"}, NaN where no edge is found or the optimum sits at the scan's end (a bound,
    not an estimate). Unlike a share pooled over the runs it does not depend on where an
    adaptive search put them (near its theta_50)."""
    out = {"ign_50": math.nan, "ign_lo": math.nan, "ign_hi": math.nan}
    rest = [r for r in rows if r["start"] == "rest"]
    if rest:
        ign = survival.profile_interval([r["theta"] for r in rest],
                                        [bool(ignited(r, t_ign)) for r in rest])
        if math.isfinite(ign["theta_50"]) and not ign["at_end"]:
            out = {"ign_50": ign["theta_50"], "ign_lo": ign["low"], "ign_hi": ign["high"]}
    return out


def ignition_gap(rows, t_ign: float = IGNITION_TIME) -> dict:
    """Per law, the gap the ignition rule sits in: the longest death time at or below
    ``t_ign`` and the shortest above it among the starts from rest (s)."""
    out = {}
    for law in sorted({r["law"] for r in rows if r["start"] == "rest"}):
        deaths = np.array([r["lifetime"] for r in rows if r["law"] == law
                           and r["start"] == "rest" and r["outcome"] == "died"])
        below, above = deaths[deaths <= t_ign], deaths[deaths > t_ign]
        out[law] = {"last_failed": float(below.max()) if below.size else math.nan,
                    "first_ignited_death": float(above.min()) if above.size else math.nan,
                    "failed": int(below.size), "ignited_deaths": int(above.size)}
    return out


def ignition_table(rows, t_ign: float = IGNITION_TIME) -> list[dict]:
    """Per (law, theta) of the starts from rest: runs, ignited (share with its Wilson
    interval), the ignited alive at the cap, the failed ignitions (deaths at or before
    ``t_ign``: count and mean time, s) and the deaths of ignited starts (count, mean time
    and its standard error, s)."""
    out = []
    rest = [r for r in rows if r["start"] == "rest"]
    for law, theta in sorted({(r["law"], r["theta"]) for r in rest}):
        g = [r for r in rest if (r["law"], r["theta"]) == (law, theta)]
        ign = [r for r in g if ignited(r, t_ign)]
        failed = [r["lifetime"] for r in g if not ignited(r, t_ign)]
        late = np.array([r["lifetime"] for r in ign if r["outcome"] == "died"])
        share, lo, hi = survival.wilson_interval(len(ign), len(g))
        out.append({"law": law, "theta": theta, "runs": len(g), "ignited": len(ign),
                    "share": share, "share_low": lo, "share_high": hi,
                    "alive": sum(r["outcome"] == "alive" for r in g),
                    "failed": len(failed),
                    "failed_mean": float(np.mean(failed)) if failed else math.nan,
                    "ignited_deaths": int(late.size),
                    "ignited_death_mean": float(late.mean()) if late.size else math.nan,
                    "ignited_death_err": float(late.std(ddof=1) / math.sqrt(late.size))
                    if late.size > 1 else math.nan})
    return out


# --- the decay of transport: a delay, then a constant hazard, or a Weibull per theta --------

def delay_hazard(lifetimes, died, entry: float = 0.0, confidence: float = 0.95) -> dict:
    """Lifetimes (s from the time origin; right-censored where not ``died``; every run known
    to live past ``entry``) under a delay d and then a constant hazard (decay rate) r:
    S(t) = exp(-r (t - d)) for t > d. d by maximum likelihood: the first death (at least
    ``entry``). Given d, the other runs' times after d are exponential (memoryless), so the
    rate is estimated from the deaths after the one that fixed d: r = (deaths - 1) /
    exposure after d, with the interval of a Poisson count over that exposure (chi2
    quantiles of 2 (deaths - 1) and 2 deaths). (deaths / exposure, the joint maximum
    likelihood, is 11 - 23 % too high at 12 - 20 runs.) Where no death fixes d (none, or
    the first at ``entry`` itself) every death counts. ``nll`` is the joint maximum of the
    log-likelihood (the rate deaths / exposure), for comparing lifetime models. Returns
    {runs, deaths, deaths_after_delay, delay, rate (1/s), rate_low, rate_high, exposure (s),
    mean (d + 1/r, s), nll}."""
    t = np.asarray(lifetimes, dtype=float)
    died = np.asarray(died, dtype=bool)
    deaths = int(died.sum())
    first = float(t[died].min()) if deaths else math.nan
    d = max(first, entry) if deaths else float(entry)
    counted = deaths - 1 if deaths and first > entry else deaths
    exposure = float(np.sum(np.maximum(t - d, 0.0)))
    a = 1 - confidence
    rate = counted / exposure if exposure > 0 else math.nan
    out = {"runs": int(t.size), "deaths": deaths, "deaths_after_delay": counted, "delay": d,
           "rate": rate,
           "rate_low": float(stats.chi2.ppf(a / 2, 2 * counted) / (2 * exposure))
           if counted and exposure > 0 else 0.0,
           "rate_high": float(stats.chi2.ppf(1 - a / 2, 2 * counted + 2) / (2 * exposure))
           if exposure > 0 else math.inf,
           "exposure": exposure}
    out["mean"] = d + 1 / rate if counted and exposure > 0 else math.inf
    joint = deaths / exposure if exposure > 0 else math.nan
    out["nll"] = -(deaths * math.log(joint) - joint * exposure) if deaths and exposure > 0 \
        else 0.0
    return out


def decay_of(rows, start: str) -> dict | None:
    """delay_hazard of the runs ``rows`` (one theta) whose decay is transport's: the ignited
    starts from rest (lifetimes from wind-on, entering at the ignition time) or the
    saltating states (entering at 0). None when no run qualifies."""
    sel = [r for r in rows if start != "rest" or ignited(r)]
    if not sel:
        return None
    return delay_hazard([r["lifetime"] for r in sel], [r["outcome"] == "died" for r in sel],
                        IGNITION_TIME if start == "rest" else 0.0)


def _weibull_profile(log_k, t, died, entry):
    """-log L of Weibull lifetimes of shape k = e^log_k (scale at its best given k:
    lambda^k = sum(t^k - entry^k) / deaths), right-censored where not died, known to
    live past entry."""
    k = math.exp(log_k)
    deaths = int(died.sum())
    s = float(np.sum(t**k - entry**k))
    return -deaths * log_k + deaths * math.log(s / deaths) - (k - 1) * float(
        np.sum(np.log(t[died]))) + deaths


def weibull_fit(lifetimes, died, entry: float = 0.0) -> dict:
    """The Weibull lifetimes of one theta by maximum likelihood (shape k in 0.05 - 30; the
    scale given k in closed form), right-censored, known to live past ``entry``.
    Returns {k, scale (s), nll}; k NaN and nll 0 without deaths."""
    t = np.asarray(lifetimes, dtype=float)
    died = np.asarray(died, dtype=bool)
    if not died.any():
        return {"k": math.nan, "scale": math.nan, "nll": 0.0}
    r = optimize.minimize_scalar(_weibull_profile, bounds=(math.log(0.05), math.log(30.0)),
                                 args=(t, died, entry), method="bounded",
                                 options={"xatol": 1e-6})
    k = math.exp(r.x)
    scale = (float(np.sum(t**k - entry**k)) / died.sum()) ** (1 / k)
    return {"k": k, "scale": scale, "nll": float(r.fun)}


def weibull_shape_test(samples) -> dict:
    """Does one Weibull shape k hold at every theta? ``samples``: [(lifetimes, died,
    entry)] per theta (each with two deaths at least). The likelihood ratio of a shape per
    theta against one common shape (the scales per theta either way) against chi2 with
    (thetas - 1) degrees of freedom. Returns {k_common, lr, dof, p_value}."""
    samples = [(np.asarray(t, float), np.asarray(d, bool), e) for t, d, e in samples]
    if len(samples) < 2:
        return {"k_common": math.nan, "lr": math.nan, "dof": 0, "p_value": math.nan}
    apart = sum(weibull_fit(t, d, e)["nll"] for t, d, e in samples)
    r = optimize.minimize_scalar(
        lambda lk: sum(_weibull_profile(lk, t, d, e) for t, d, e in samples),
        bounds=(math.log(0.05), math.log(30.0)), method="bounded", options={"xatol": 1e-6})
    lr = max(2 * (float(r.fun) - apart), 0.0)
    dof = len(samples) - 1
    return {"k_common": math.exp(r.x), "lr": lr, "dof": dof,
            "p_value": float(stats.chi2.sf(lr, dof))}


def _draw_delay(fit, n, entry, rng):
    """n lifetimes of delay_hazard's law (inf where it has no deaths)."""
    if not fit["deaths"] or not fit["rate"] > 0:
        return np.full(n, np.inf)
    return fit["delay"] + rng.exponential(1 / fit["rate"], n)


def _draw_weibull(fit, n, entry, rng):
    """n lifetimes of weibull_fit's law, known to live past entry."""
    if not math.isfinite(fit["k"]):
        return np.full(n, np.inf)
    k, lam = fit["k"], fit["scale"]
    return lam * ((entry / lam) ** k + rng.exponential(1.0, n)) ** (1 / k)


def decay_model_choice(samples, sims: int = 100, seed: int = 0) -> dict:
    """Which lifetime model do the runs of one (law, start) support, a delay then a constant
    hazard (delay_hazard) or a Weibull per theta (weibull_fit)? Both have two parameters
    per theta; delta = sum over theta of -log L (Weibull) - (-log L (delay)): > 0 favours
    the delay. The delay's maximum-likelihood value sits on the first death, which favours
    it by chance, so delta is calibrated by simulation: ``sims`` samples drawn from each
    fitted model (same runs, caps and entries) and fitted again with both. p_weibull: the
    share of Weibull samples with a delta at least as large (small: the data favour the
    delay more than a Weibull world does by chance); p_delay: the share of delay samples
    with a delta at most as large (small: they favour the Weibull).
    ``samples``: [(lifetimes, died, caps, entry)] per theta. Returns {delta, p_weibull,
    p_delay, sims, thetas, shape (weibull_shape_test)}."""
    samples = [tuple(np.asarray(x, float) for x in s[:3]) + (float(s[3]),) for s in samples]
    samples = [(t, d.astype(bool), c, e) for t, d, c, e in samples]

    def delta(data):
        return sum(weibull_fit(t, d, e)["nll"] - delay_hazard(t, d, e)["nll"]
                   for t, d, e in data)

    observed = delta([(t, d, e) for t, d, _, e in samples])
    rng = np.random.default_rng(seed)
    null = {}
    for name, fitter, draw in (("weibull", weibull_fit, _draw_weibull),
                               ("delay", delay_hazard, _draw_delay)):
        fits = [fitter(t, d, e) for t, d, _, e in samples]
        values = []
        for _ in range(sims):
            data = []
            for f, (t, _, c, e) in zip(fits, samples):
                life = draw(f, t.size, e, rng)
                data.append((np.minimum(life, c), life < c, e))
            values.append(delta(data))
        null[name] = np.array(values)
    return {"delta": float(observed), "sims": sims, "thetas": len(samples),
            "p_weibull": float((1 + np.sum(null["weibull"] >= observed)) / (sims + 1)),
            "p_delay": float((1 + np.sum(null["delay"] <= observed)) / (sims + 1)),
            "shape": weibull_shape_test([(t, d, e) for t, d, _, e in samples
                                         if d.sum() >= 2])}


def rate_ratio(a, b, confidence: float = 0.95) -> dict:
    """The decay rate of sample ``b`` over that of sample ``a``, one ratio rho common to
    every theta (the rates per theta free): [(deaths, exposure)] per theta of each, paired.
    Conditional on the deaths at a theta, those of b are binomial with probability
    rho E_b / (rho E_b + E_a); rho by maximum likelihood, its profile-likelihood interval,
    and the likelihood-ratio test of rho = 1 (chi2, 1 degree of freedom). Returns {ratio,
    low, high, p_value, thetas}."""
    pairs = [(da, ea, db, eb) for (da, ea), (db, eb) in zip(a, b)
             if da + db > 0 and ea > 0 and eb > 0]
    if not pairs:
        return {"ratio": math.nan, "low": math.nan, "high": math.nan, "p_value": math.nan,
                "lr": math.nan, "thetas": 0}

    def nll(log_rho):
        v = 0.0
        for da, ea, db, eb in pairs:
            pb = 1 / (1 + ea / (math.exp(log_rho) * eb))
            v -= db * math.log(pb) + da * math.log1p(-pb)
        return v

    r = optimize.minimize_scalar(nll, bounds=(-8, 8), method="bounded",
                                 options={"xatol": 1e-8})
    level = stats.chi2.ppf(confidence, 1) / 2

    def edge(lo, hi):
        f = lambda x: nll(x) - r.fun - level  # noqa: E731
        return math.exp(optimize.brentq(f, lo, hi)) if f(lo) * f(hi) < 0 else (
            0.0 if lo < r.x else math.inf)
    lr = max(2 * (nll(0.0) - r.fun), 0.0)
    return {"ratio": math.exp(r.x), "low": edge(-8, r.x), "high": edge(r.x, 8),
            "p_value": float(stats.chi2.sf(lr, 1)), "lr": float(lr), "thetas": len(pairs)}


def rate_ratio_calibrated(a, b, sims: int = 1000, seed: int = 0) -> dict:
    """rate_ratio's likelihood-ratio test of rho = 1 with its p-value by simulation instead
    of the chi2 law (the delay is fitted from the same runs, which the chi2 law ignores):
    ``a``, ``b``: per theta, paired, (lifetimes, died, caps, entry) of each kind. Under the
    null each theta's two kinds share one rate (their pooled deaths after the delays over
    their pooled exposures) and keep their own delays; lifetimes d + Exp(r) censored at each
    run's cap are drawn, both kinds refitted (delay_hazard) and the ratio's likelihood
    ratio recomputed. Returns rate_ratio's numbers and p_value_simulated, sims."""
    def pairs(xa, xb):
        fa = [delay_hazard(t, d, e) for t, d, _, e in xa]
        fb = [delay_hazard(t, d, e) for t, d, _, e in xb]
        return fa, fb, rate_ratio([(f["deaths_after_delay"], f["exposure"]) for f in fa],
                                  [(f["deaths_after_delay"], f["exposure"]) for f in fb])

    fa, fb, observed = pairs(a, b)
    rng = np.random.default_rng(seed)
    rates = [(x["deaths_after_delay"] + y["deaths_after_delay"]) / (x["exposure"] + y["exposure"])
             if x["exposure"] + y["exposure"] > 0 else 0.0 for x, y in zip(fa, fb)]

    def draw(samples, fits):
        out = []
        for (t, _, caps, e), f, r in zip(samples, fits, rates):
            life = f["delay"] + (rng.exponential(1 / r, len(t)) if r > 0 else np.inf)
            out.append((np.minimum(life, caps), life < caps, caps, e))
        return out

    hits = done = 0
    for _ in range(sims):
        sim = pairs(draw(a, fa), draw(b, fb))[2]
        if not math.isfinite(sim["lr"]):
            continue
        done += 1
        hits += sim["lr"] >= observed["lr"] - 1e-12
    return observed | {"p_value_simulated": (1 + hits) / (done + 1), "sims": done}


# --- theta_50 against the cap -------------------------------------------------------------

def caps_to_read(caps) -> list[float]:
    """CAPS and every longer cap that runs were made with, up to the longest."""
    longest = max(caps)
    return sorted({c for c in CAPS if c <= longest} | {float(c) for c in caps if c > 10})


def theta50_vs_cap(theta, lifetimes, caps, at=None) -> list[dict]:
    """Where half the runs still carry transport after T s, for each T of ``at`` (default
    caps_to_read): the runs whose cap is T or longer, alive at T when their lifetime
    reaches T; the logistic midpoint with its profile-likelihood interval
    (survival.profile_interval). Where the fit's optimum lies at the end of its scan (the
    outcomes bound theta_50 on one side only) theta_50 is NaN and low, high say the bound.
    Returns [{cap, runs, theta_50, low, high, open_low, open_high, at_end}]."""
    theta, life, caps = (np.asarray(x, dtype=float) for x in (theta, lifetimes, caps))
    out = []
    for T in (caps_to_read(caps) if at is None else at):
        sel = caps >= T - 1e-9
        fit = survival.profile_interval(theta[sel], life[sel] >= T - 1e-9)
        if fit["at_end"]:
            fit["theta_50"] = math.nan
        out.append({"cap": float(T), "runs": int(sel.sum()), **fit})
    return out


def theta_at_median(T, law: str, fit) -> float:
    """theta_50(T) of a fitted lifetime law: the theta where its median lifetime is T s
    (``law`` "power": t0 [theta/(theta_c - theta)]^p, which tends to theta_c as T grows;
    "exponential": a exp(theta/b), which grows as b ln T without bound)."""
    if law == "exponential":
        e = fit["exponential"]
        return float(e["b"] * math.log(T / survival.median_of_weibull(e["a"], e["k"])))
    lo, hi = 1e-6, fit["theta_c"] * (1 - 1e-12)
    f = lambda th: float(survival.weibull_median(th, fit)) - T  # noqa: E731
    return float(optimize.brentq(f, lo, hi)) if f(lo) < 0 < f(hi) else math.nan


# --- the hysteresis: a logistic with a start term -----------------------------------------

def _counts(theta, alive, start):
    """Outcomes grouped by (theta, start): levels (theta, start) and alive, dead counts."""
    theta, alive, start = (np.asarray(x) for x in (theta, alive, start))
    keys = sorted({(float(a), int(b)) for a, b in zip(theta, start)})
    th = np.array([k[0] for k in keys])
    st = np.array([k[1] for k in keys], dtype=float)
    n_alive = np.array([np.sum(alive[(theta == a) & (start == b)]) for a, b in keys], float)
    n = np.array([np.sum((theta == a) & (start == b)) for a, b in keys], dtype=float)
    return th, st, n_alive, n - n_alive


def _start_nll(x, th, st, n_alive, n_dead, delta=None):
    """-log L of P(alive) = 1 / (1 + exp(-(theta - theta_50 - delta s) / w)), s = 1 for the
    second start; x = (theta_50 / GRID, ln(w / GRID)[, delta / GRID])."""
    d = x[2] if delta is None else delta / GRID
    z = (th / GRID - x[0] - d * st) / math.exp(x[1])
    return float(survival.logistic_nll(z, n_alive, n_dead))


def _fit_start(th, st, n_alive, n_dead, delta=None, x0=None):
    """The start-term logistic by maximum likelihood: delta free (None) or fixed."""
    if x0 is None:
        x0 = [float(np.mean(th)) / GRID, 0.0] + ([0.0] if delta is None else [])
    return optimize.minimize(_start_nll, x0, args=(th, st, n_alive, n_dead, delta),
                             method="Nelder-Mead",
                             options={"xatol": 1e-6, "fatol": 1e-9, "maxiter": 4000})


def start_term_test(theta, alive, start, confidence: float = 0.95) -> dict:
    """The hysteresis as a test: one logistic P(alive) for two starts (``start`` 0 and 1,
    say from rest and the saltating state) with a common width w, the second shifted by
    delta: theta_50 of start 1 = theta_50 of start 0 + delta. The likelihood ratio of delta
    free against delta = 0 (chi2, 1 degree of freedom), and delta's profile-likelihood
    interval. Returns {delta, low, high, theta_50 (start 0), width, lr, p_value}."""
    th, st, na, nd = _counts(theta, alive, start)
    null = _fit_start(th, st, na, nd, delta=0.0)
    free = _fit_start(th, st, na, nd, x0=list(null.x) + [0.0])
    lr = max(2 * (null.fun - free.fun), 0.0)
    delta = free.x[2] * GRID
    level = stats.chi2.ppf(confidence, 1) / 2

    def excess(dv):
        return _fit_start(th, st, na, nd, delta=dv, x0=free.x[:2]).fun - free.fun - level

    def edge(far):
        return float(optimize.brentq(excess, delta, far, xtol=1e-7)) if excess(far) > 0 else (
            math.copysign(math.inf, far - delta))
    return {"delta": float(delta), "low": edge(delta - 0.01), "high": edge(delta + 0.01),
            "theta_50": float(free.x[0] * GRID), "width": float(math.exp(free.x[1]) * GRID),
            "lr": float(lr), "p_value": float(stats.chi2.sf(lr, 1))}


def _noncentrality_for(power: float, level: float = ALPHA, dof: int = 1) -> float:
    """The noncentrality at which a chi2 test of ``dof`` degrees of freedom at ``level``
    has ``power``."""
    crit = stats.chi2.ppf(1 - level, dof)
    return float(optimize.brentq(lambda lam: stats.ncx2.sf(crit, dof, lam) - power, 1e-6, 500))


def start_term_power(theta_50, width, delta, design, sims: int = 200, seed: int = 0,
                     target: float = 0.9) -> dict:
    """The power of start_term_test against a true shift ``delta`` (the logistic of
    theta_50, width for start 0): ``design`` [(theta, start, runs)]. By simulation (``sims``
    samples, outcomes binomial at each point; its Monte Carlo error sqrt(P (1 - P) /
    sims)), and by the expected data (the likelihood ratio of the exact expected counts is
    the test's noncentrality, which grows in proportion to the runs): the runs per point at
    which the power reaches ``target``. Returns {power, power_err, sims, expected_power,
    noncentrality, runs_for_target (the factor on the design's runs times its largest
    count), factor_for_target}."""
    th = np.array([d[0] for d in design], float)
    st = np.array([d[1] for d in design], float)
    n = np.array([d[2] for d in design], float)
    p = special.expit((th - theta_50 - delta * st) / width)
    rng = np.random.default_rng(seed)
    crit = stats.chi2.ppf(1 - ALPHA, 1)
    hits = 0
    for _ in range(sims):  # (sims = 0: the expected data only)
        na = rng.binomial(n.astype(int), p).astype(float)
        null = _fit_start(th, st, na, n - na, delta=0.0)
        free = _fit_start(th, st, na, n - na, x0=list(null.x) + [0.0])
        hits += 2 * (null.fun - free.fun) > crit
    power = hits / sims if sims else math.nan
    # the expected data: -log L at the truth is the minimum of the free fit
    na, nd = n * p, n * (1 - p)
    x_true = [theta_50 / GRID, math.log(width / GRID), delta / GRID]
    lam = max(2 * (_fit_start(th, st, na, nd, delta=0.0).fun
                   - _start_nll(x_true, th, st, na, nd)), 1e-12)
    factor = _noncentrality_for(target) / lam
    return {"power": power,
            "power_err": math.sqrt(power * (1 - power) / sims) if sims else math.nan, "sims": sims,
            "expected_power": float(stats.ncx2.sf(crit, 1, lam)), "noncentrality": lam,
            "factor_for_target": factor, "runs_for_target": int(math.ceil(factor * n.max())),
            "target": target}


# --- the divergence of claim 3: its power ---------------------------------------------------

class _Sample:
    """One sample of lifetimes with what the Weibull likelihood of survival.fit_divergence
    needs precomputed (the theta levels, log t, the deaths per level): its -log L and the
    gradient for a mean lifetime per level, for the power simulations."""

    def __init__(self, theta, t, died):
        self.levels, self.index = np.unique(np.asarray(theta, float), return_inverse=True)
        died = np.asarray(died, bool)
        self.log_t = np.log(np.asarray(t, float))
        self.deaths = np.bincount(self.index, weights=died, minlength=self.levels.size)
        self.n_deaths = float(died.sum())
        self.sum_log_t_died = float(np.sum(self.log_t[died]))
        self.floor = float(self.levels[self.deaths > 0].max())

    def nll(self, log_mean, k, d_log_mean):
        """-log L of Weibull lifetimes of shape k whose log mean at each level is
        ``log_mean`` (inf: no run dies there), right-censored where not died, and its
        gradient in (the parameters whose derivatives of log_mean are the rows of
        ``d_log_mean``, ln k). (Call it under np.errstate(all="ignore").)"""
        bad = (math.inf, np.zeros(len(d_log_mean) + 1))
        if not 0.01 < k < 100:
            return bad
        g = math.lgamma(1 + 1 / k)
        log_s = log_mean - g  # the Weibull scale per level
        finite = np.isfinite(log_s)
        if not finite[self.deaths > 0].all():
            return bad  # a death where the law says no run dies
        tk = np.exp(k * self.log_t)
        sum_tk = np.bincount(self.index, weights=tk, minlength=self.levels.size)[finite]
        sum_tk_log = np.bincount(self.index, weights=tk * self.log_t,
                                 minlength=self.levels.size)[finite]
        ls, deaths = log_s[finite], self.deaths[finite]
        u = sum_tk * np.exp(-k * ls)  # the cumulative hazard of each level's runs
        value = (-self.n_deaths * math.log(k) + k * float(deaths @ ls)
                 - (k - 1) * self.sum_log_t_died + float(u.sum()))
        if not math.isfinite(value):
            return bad
        dls_dk = float(special.digamma(1 + 1 / k)) / k**2
        d_k = (-self.n_deaths / k + float(deaths @ ls) + k * dls_dk * self.n_deaths
               - self.sum_log_t_died + float(sum_tk_log @ np.exp(-k * ls))
               - float(u @ (ls + k * dls_dk)))
        d_lm = k * (deaths - u)  # d value / d log_mean, per level
        grad = [float(d_lm @ row[finite]) for row in d_log_mean] + [k * d_k]
        return value, np.array(grad)

    def power_nll(self, x):
        """nll and gradient of the power law, x as survival._neg_log_likelihood's
        (theta_c above the highest theta with deaths)."""
        if np.any(np.abs(x) > 30):
            return math.inf, np.zeros(4)
        t0, theta_c, p = math.exp(x[0]), self.floor + math.exp(x[1]), math.exp(x[2])
        th = self.levels
        log_mean = np.full(th.size, np.inf)
        below = th < theta_c
        shape = np.zeros(th.size)
        shape[below] = np.log(th[below]) - np.log(theta_c - th[below])
        log_mean[below] = math.log(t0) + p * shape[below]
        gap = np.where(below, theta_c - th, np.inf)
        rows = (np.ones(th.size), -p * math.exp(x[1]) / gap, p * shape)
        return self.nll(log_mean, math.exp(x[3]), rows)

    def exponential_nll(self, x):
        """nll and gradient of the exponential law, x as survival._exponential_nll's."""
        if np.any(np.abs(x) > 30):
            return math.inf, np.zeros(3)
        b = 0.001 * math.exp(x[1])
        log_mean = x[0] + self.levels / b
        return self.nll(log_mean, math.exp(x[2]), (np.ones(self.levels.size),
                                                     -self.levels / b))


def _fast_delta_aic(theta, t, died, fit):
    """delta_aic of survival.fit_divergence (exponential minus power law) of one simulated
    sample, fitted by L-BFGS-B on _Sample's likelihood from three starts for the power
    law (the laws of ``fit``, a fit_divergence: its power law; one that grows like its
    exponential law, theta_c far off; fit_divergence's first start) and one for the
    exponential law (``fit``'s): survival.fit_divergence's statistic, quicker, for the power
    simulations."""
    s = _Sample(theta, t, died)
    floor, e = s.floor, fit["exponential"]
    tc = max(fit["theta_c"], floor + 2e-4)
    starts = [(math.log(fit["t0"]), math.log(tc - floor), math.log(fit["p"]),
               math.log(fit["k"]))]
    # a power law that grows like a exp(theta/b) around the middle theta: theta_c far
    # above, slope d ln(mean)/d theta = p (1/theta + 1/(theta_c - theta)) = 1/b there
    mid, far = float(np.median(theta)), floor + 0.05
    p = 1 / (e["b"] * (1 / mid + 1 / (far - mid)))
    t0 = e["a"] * math.exp(mid / e["b"]) / (mid / (far - mid)) ** p
    starts.append((math.log(t0), math.log(far - floor), math.log(p), math.log(e["k"])))
    starts.append((0.0, math.log(0.002), 0.0, 0.0))
    with np.errstate(all="ignore"):
        best = min(optimize.minimize(s.power_nll, x, jac=True, method="L-BFGS-B").fun
                   for x in starts)
        x_exp = (math.log(e["a"]), math.log(e["b"] / 0.001), math.log(e["k"]))
        ex = optimize.minimize(s.exponential_nll, x_exp, jac=True, method="L-BFGS-B").fun
    return 2 * (float(ex) - float(best)) - 2


def _lifetimes(law, fit, theta, rng):
    """Weibull lifetimes of the fitted power law (``law`` "power") or of its exponential
    law at theta."""
    if law == "power":
        mean, k = survival.divergence_model(theta, fit["t0"], fit["theta_c"], fit["p"]), fit["k"]
    else:
        e = fit["exponential"]
        mean, k = survival.exponential_model(theta, e["a"], e["b"]), e["k"]
    return survival.weibull_scale(mean, k) * rng.weibull(k, theta.size)


def design(thetas, runs: int, cap: float) -> tuple[np.ndarray, np.ndarray]:
    """A study design for divergence_power: ``runs`` runs at each of ``thetas`` with a cap
    of ``cap`` s, as (theta per run, cap per run)."""
    theta = np.repeat(np.asarray(thetas, dtype=float), runs)
    return theta, np.full(theta.size, float(cap))


def divergence_power(fit, theta, caps, sims: int = 200, seed: int = 0,
                     observed: float | None = None) -> dict:
    """The power of the divergence test (delta_aic of survival.fit_divergence, against its
    distribution under the fitted exponential law) at a design (``theta``, ``caps``: one
    per run, see ``design``), by simulation: ``sims`` samples of the fitted exponential
    law give the critical value (their 95th percentile), ``sims`` of the fitted power law
    (``fit``) the share beyond it, the power. Samples with deaths at fewer than 3 theta
    cannot be fitted: left out of the null (its percentile and the p-value), counted as not
    rejecting under the alternative. ``observed``: a delta_aic to give the
    p-value of against the same null samples (the divergence test at the design that was
    run). Returns {cap (the longest), runs (per theta, the most), power, critical, sims,
    p_value, null, alt (the deltas of the samples; pooled_power takes several designs'
    null samples together)}."""
    theta, caps = np.asarray(theta, float), np.asarray(caps, float)
    rng = np.random.default_rng(seed)
    values = {}
    for law in ("exponential", "power"):
        v = []
        for _ in range(sims):
            life = _lifetimes(law, fit, theta, rng)
            died = life < caps
            v.append(_fast_delta_aic(theta, np.minimum(life, caps), died, fit)
                     if np.unique(theta[died]).size >= 3 else -math.inf)
        values[law] = np.array(v)
    null, alt = values["exponential"], values["power"]
    null = null[np.isfinite(null)]
    crit = float(np.percentile(null, 95)) if null.size else math.nan
    _, per_theta = np.unique(theta, return_counts=True)
    out = {"cap": float(caps.max()), "runs": int(per_theta.max()),
           "power": float(np.mean(alt > crit)), "critical": crit, "sims": int(null.size),
           "null": null.tolist(), "alt": alt.tolist()}
    if observed is not None:
        out["p_value"] = float((1 + np.sum(null >= observed)) / (null.size + 1))
    return out


def pooled_power(null, alts, seed: int = 0, resamples: int = 1000) -> dict:
    """The power of a test at several designs with one critical value, the 95th percentile
    of the null samples of all of them together (``null``: the deltas; its tail hardly
    depends on the design, and a tail percentile of one design's samples alone is noisy),
    ``alts``: each design's deltas under the alternative. The Monte Carlo error of each
    power is the spread over ``resamples`` bootstrap resamples of the null samples and of
    that design's alternative samples (the critical value's error included). Returns
    {critical, null_samples, powers: [{power, power_err}]}."""
    null = np.asarray(null, float)
    null = null[np.isfinite(null)]
    crit = float(np.percentile(null, 95))
    rng = np.random.default_rng(seed)
    crits = [np.percentile(rng.choice(null, null.size), 95) for _ in range(resamples)]
    powers = []
    for alt in alts:
        alt = np.asarray(alt, float)
        spread = [np.mean(rng.choice(alt, alt.size) > c) for c in crits]
        powers.append({"power": float(np.mean(alt > crit)), "power_err": float(np.std(spread))})
    return {"critical": crit, "null_samples": int(null.size), "powers": powers}


# --- claim 1: the shape of the onset under the survivors' flux ------------------------------

def onset_shape(theta, q, q_err, theta_below: float) -> dict:
    """Continuous onsets q = A (theta - theta_c)^beta (beta = 1: linear; 1/2: square root)
    fitted to the survivors' mean fluxes by weighted least squares, theta_c free (below the
    first point); and again with theta_c held at ``theta_below`` (the highest theta below
    them where no run lived: a continuous onset cannot start lower) when the free fit puts
    it below. The flux needs a jump only if no continuous form fits with theta_c at or above
    theta_below (p of chi2 < ALPHA). Returns {linear, sqrt: {A, theta_c, chi2, dof, p_value,
    held, ...}, jump_needed}."""
    theta, q, q_err = (np.asarray(x, float) for x in (theta, q, q_err))
    out = {}
    for name, beta in (("linear", 1.0), ("sqrt", 0.5)):
        w = 1 / q_err**2

        def at(tc):  # the best A for theta_c = tc (linear in A), and chi2
            x = np.clip(theta - tc, 0.0, None) ** beta
            A = float(np.sum(w * x * q) / np.sum(w * x * x))
            return A, float(np.sum(w * (q - A * x) ** 2))

        top = float(theta.min()) - 1e-7
        r = optimize.minimize_scalar(lambda tc: at(tc)[1], bounds=(top - 0.05, top),
                                     method="bounded", options={"xatol": 1e-8})
        A, chi2 = at(r.x)
        f = {"A": A, "theta_c": float(r.x), "chi2": chi2, "dof": int(theta.size - 2),
             "p_value": float(stats.chi2.sf(chi2, theta.size - 2)) if theta.size > 2
             else math.nan, "held": False}
        if f["theta_c"] < theta_below:
            A, chi2 = at(theta_below)
            f.update(held=True, A_held=A, chi2_held=chi2, dof_held=int(theta.size - 1),
                     p_held=float(stats.chi2.sf(chi2, theta.size - 1)))
        f["fits_from_below"] = bool((f["p_held"] if f["held"] else f["p_value"]) >= ALPHA)
        out[name] = f
    out["jump_needed"] = not any(out[n]["fits_from_below"] for n in ("linear", "sqrt"))
    out["theta_below"] = float(theta_below)
    return out


def flight_speed_sum(q_tilde, p) -> float:
    """The flux q~ as grains in flight times their mean horizontal speed (m/s): q = (1/A)
    sum m v_x over A = L_x T (docs/model.md), so sum v_x / m-grain = q~ rho_s sqrt((s-1)
    g D^3) L_x T D / m with m = rho_s pi D^3 / 6 (``p``: the run's parameters)."""
    s = p["grain_density"] / p["air_density"]
    D = p["diameter"]
    from saltation.parameters import depth_in_d

    return float(q_tilde * 6 * p["box_width"] * depth_in_d(p)
                 * math.sqrt((s - 1) * p["gravity"] * D) / math.pi)
