"""The finite-size scaling's fits (issue 25): how theta_50, the width w and the decay rate
above the threshold move with L, the threshold of the infinite box, the survivors' flux
there (does a jump survive the limit?), the long caps' medians against the 10 s cap's
prediction, and the measured cost of a box (docs/benchmarks/box_cost.csv).

What scaling tells: a sharp transition has a theta_50 that converges and a w that shrinks
as L grows, and above it a decay rate that falls with L (roughly exponentially for a
stable saltating phase); below it the rate does not depend on L. A jump survives the
limit if the survivors' flux, which at a given theta does not depend on L, stays above 0
at the infinite box's threshold.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy import stats

from saltation.analysis.survival import onset_search
from saltation.analysis import survival
from saltation.analysis.survival import models as survival_models
from saltation.statistics import Z95, weighted_line
from saltation.analysis.reports.finite_size.read import (ABOVE, DEFAULT_WIDTH, REFERENCES,
                                                            is_long_cap, read_at_cap, width_of,
                                                            with_long_caps)


RATE_SLOPES = np.linspace(-0.03, 0.03, 2401)  # 1/D: e^(-0.03 x 875 D) = 4e-12 end to end


def rate_slope(rows: list[dict], confidence: float = 0.95) -> dict | None:
    """How the decay rate at one theta changes with the box width: the counted deaths of
    each width (decay_rates' ``counted`` over its ``exposure``, s) as Poisson counts of a
    rate r0 exp(b L). b (1/D) by maximum likelihood with its profile-likelihood interval
    (r0 profiled out: -log L(b) = C log(sum_i E_i e^(b L_i)) - b sum_i c_i L_i + const), on
    RATE_SLOPES; widths without deaths count (a rate that falls to no death at the largest
    box pulls b down, bounded by the scan). Returns {theta, widths, deaths, b, b_lo, b_hi,
    open_lo, open_hi} or None where fewer than two widths have exposure or no death was
    counted."""
    rows = [r for r in rows if r.get("exposure", 0) > 0]
    if len({r["L"] for r in rows}) < 2 or sum(r["counted"] for r in rows) == 0:
        return None
    L = np.array([r["L"] for r in rows], dtype=float)
    c = np.array([r["counted"] for r in rows], dtype=float)
    E = np.array([r["exposure"] for r in rows], dtype=float)
    b = RATE_SLOPES
    expo = b[:, None] * L[None, :]
    shift = expo.max(axis=1, keepdims=True)  # log-sum-exp
    nll = c.sum() * (np.log(np.sum(E * np.exp(expo - shift), axis=1)) + shift[:, 0]) \
        - b * float(np.sum(c * L))
    best = int(np.argmin(nll))
    inside = np.flatnonzero(nll <= nll[best] + stats.chi2.ppf(confidence, 1) / 2)
    return {"theta": rows[0]["theta"], "widths": sorted({float(x) for x in L}),
            "deaths": int(c.sum()), "b": float(b[best]), "b_lo": float(b[inside[0]]),
            "b_hi": float(b[inside[-1]]), "open_lo": bool(inside[0] == 0),
            "open_hi": bool(inside[-1] == b.size - 1)}


MIN_WIDTHS = 3  # a verdict needs theta_50 at this many box widths at least
EDGE_WINDOW = 0.003  # theta above the lowest theta with survivors: the flux's line near the edge


def steady_flux(longs, start: str = "saltating") -> dict:
    """The long caps' survivors' flux (long_caps' table: q~ of the runs alive at their own
    cap, the mean over its second half, 15 - 30 s at a 30 s cap, closer to steady than the
    10 s survivors' 5 - 10 s) where two or more live: {(L, theta): (q~, its standard error,
    alive, runs)}, the form of a point's q_by_theta; where long caps of both starts have
    survivors at one (L, theta), those of ``start``."""
    out = {}
    for g in sorted(longs, key=lambda g: g.get("start", "saltating") == start):
        out |= {(g["L"], t["theta"]): (t["q"], t["q_err"], t["alive"], t["runs"])
                for t in g["table"]
                if t.get("alive", 0) >= 2 and math.isfinite(t.get("q_err", math.nan))}
    return out


def flux_at_threshold(points, start: str, theta_inf: dict | None,
                      steady: dict | None = None, skip_lowest: bool = False) -> dict | None:
    """The survivors' flux of an infinite box at its threshold: a weighted line q~ = a + b
    theta through the survivors' mean flux at every width (q~ at a given theta does not
    depend on L, docs/finite_size.md) at the theta within EDGE_WINDOW of the lowest theta
    where two runs or more live, read at theta_inf (the line in 1/L through theta_50) and at
    the ends of its 95 % interval, the line's own 95 % error added (so the interval covers
    both). A continuous onset has q~ reach 0 at the threshold; a jump keeps it above 0 over
    the whole interval. Beside it, claim 1's test on the same points
    (survival_models.onset_shape): does a continuous onset, linear or square root, starting
    at or above the lower end of theta_inf's interval fit them? Returns {q, q_lo, q_hi,
    theta_0 (where the line reaches 0), thetas, n, chi2, dof, shape} or None below two
    theta or without theta_inf. ``steady`` (steady_flux): the long caps' survivors' flux in
    place of the 10 s survivors' at the same (L, theta), whichever start (a sustained state's
    flux should not depend on how it started once steady, and where both starts have long
    caps there, this start's are used: steady_flux; ``replaced`` lists them). How much the
    reading rests on the lowest survivors: ``without_lowest``, the same without the theta
    where the window starts (``skip_lowest``), and ``lowest``, that theta."""
    found = {(p["L"], t): v for p in points if p["start"] == start
             for t, v in p.get("q_by_theta", {}).items()}
    widths = {p["L"] for p in points if p["start"] == start}
    replaced = sorted(k for k in (steady or {}) if k[0] in widths)  # this start's widths
    found |= {k: (steady or {})[k] for k in replaced}
    pts = [(t, v[0], v[1]) for (_, t), v in sorted(found.items())
           if v[2] >= 2 and math.isfinite(v[1]) and v[1] > 0]
    if pts and skip_lowest:
        pts = [x for x in pts if x[0] > min(t for t, _, _ in pts)]
    if not pts or theta_inf is None or not math.isfinite(theta_inf.get("a_se", math.nan)):
        return None
    low = min(t for t, _, _ in pts)
    near = [x for x in pts if x[0] <= low + EDGE_WINDOW + 1e-12]
    line = weighted_line([x[0] for x in near], [x[1] for x in near], [x[2] for x in near])
    if line is None:
        return None

    def q(theta):
        se = math.sqrt(line["a_se"] ** 2 + theta ** 2 * line["b_se"] ** 2
                       + 2 * theta * line["cov_ab"])
        return line["a"] + line["b"] * theta, se
    t0, t_se = theta_inf["a"], theta_inf["a_se"]
    ends = [q(t) for t in (t0 - Z95 * t_se, t0 + Z95 * t_se)]
    shape = (survival_models.onset_shape([x[0] for x in near], [x[1] for x in near],
                                         [x[2] for x in near], t0 - Z95 * t_se)
             if len(near) > 2 else None)
    return {"q": q(t0)[0], "q_lo": min(v - Z95 * e for v, e in ends),
            "q_hi": max(v + Z95 * e for v, e in ends),
            "theta_0": -line["a"] / line["b"] if line["b"] else math.nan,
            "thetas": sorted({x[0] for x in near}), "n": line["n"], "chi2": line["chi2"],
            "dof": line["dof"], "shape": shape, "replaced": replaced, "lowest": low,
            "without_lowest": None if skip_lowest else flux_at_threshold(
                points, start, theta_inf, steady, skip_lowest=True)}


def _interval(fit, z=Z95):
    return (fit["b"] - z * fit["b_se"], fit["b"] + z * fit["b_se"])


def scaling(points, rates, longs=()) -> dict:
    """The finite-size verdict from the points and decay rates (collect): per start,
    theta_50 against 1/L (a straight line; its intercept is the infinite box's theta_50),
    the logistic width w against L (log-log slope: a sharp transition has w shrinking, < 0),
    the survivors' flux at theta_50 + 0.002 against L (log-log slope), the survivors' flux
    at the infinite box's threshold (flux_at_threshold; ``q_edge_steady``: the same with the
    long caps' survivors (``longs``, collect_long; steady_flux) in place of the 10 s
    survivors at their width and theta, None without them), and at every theta run at two
    widths or more the rate slope b
    (rate_slope), each theta marked above the threshold (above the 95 % interval of the
    infinite box's theta_50; with one width, above its interval), below it, or between.
    The rule (docs/finite_size.md, "Verdict"): w shrinks, the decay above the threshold
    falls with L and none below it falls: a sharp transition, with a jump if the
    survivors' flux at the infinite box's threshold is above 0 (its whole interval; with
    the long caps' flux in place of the 10 s flux too, where they have survivors),
    without one if not; w shrinks and the decay
    falls below the threshold as well (no theta separates a phase whose decay falls from
    one whose decay does not), or does not fall above it: a crossover that sharpens with
    L; neither: no sign of a sharp transition in these boxes. Intervals are 95 %;
    "shrinks", "falls" mean the whole interval below 0. Points of searches still running
    are left out of theta_50's line (their survivors' flux counts). Returns {start: {...}}."""
    out = {}
    for start in ("rest", "saltating"):
        ps = sorted((p for p in points if p["start"] == start and p.get("finished", True)
                     and math.isfinite(p["theta_50"])), key=lambda p: p["L"])
        L = np.array([p["L"] for p in ps], dtype=float)
        res = {"widths": [float(x) for x in L],
               "theta_inf": weighted_line(1 / L, [p["theta_50"] for p in ps],
                                          [(p["hi"] - p["lo"]) / (2 * Z95) for p in ps]),
               "w_slope": weighted_line(np.log(L), [math.log(p["w"]) for p in ps],
                                        [(math.log(p["w_hi"]) - math.log(p["w_lo"]))
                                         / (2 * Z95) for p in ps]),
               "q_slope": weighted_line(
                   np.log(L), [math.log(p["q_above"]) if p["q_above"] > 0 else math.nan
                               for p in ps],
                   [p["q_above_err"] / p["q_above"] if p["q_above"] > 0 else math.nan
                    for p in ps])}
        t = res["theta_inf"]
        if t is not None and math.isfinite(t.get("a_se", math.nan)):
            # above or below the infinite box's threshold: an edge that moves with L leaves
            # few theta above every width's edge, and a real threshold lies at L -> inf
            top, bottom = t["a"] + Z95 * t["a_se"], t["a"] - Z95 * t["a_se"]
        else:  # one width: its own edge
            top = max((p["hi"] for p in ps), default=math.nan)
            bottom = min((p["lo"] for p in ps), default=math.nan)
        res["q_edge"] = flux_at_threshold(points, start, t)
        steady = steady_flux(longs, start)
        res["q_edge_steady"] = flux_at_threshold(points, start, t, steady) if steady else None
        res["rates"] = []
        for theta in sorted({r["theta"] for r in rates if r["start"] == start}):
            fit = rate_slope([r for r in rates if r["start"] == start and r["theta"] == theta])
            if fit is not None:
                fit["side"] = ("above" if theta > top else "below" if theta < bottom
                               else "between")
                res["rates"].append(fit)
        res["verdict"], res["why"] = _verdict(res)
        out[start] = res
    return out


COST_BENCHMARK = Path("docs/benchmarks/box_cost.csv")  # benchmarks/box_cost.py writes it


def measured_cost(path=COST_BENCHMARK) -> list[dict]:
    """The cost against the box width measured side by side (benchmarks/box_cost.py): its
    rows (state, box_width, n_grains, cpu_s_per_s, ratio to 250 D's and range, the state's
    exponent in the grains and its range over the rounds), [] where not measured. The
    records' own CPU times are not compared across widths: they come from other sessions
    under other loads (3 - 15 CPU s per simulated s at one box)."""
    path = Path(path)
    if not path.exists():
        return []
    head, *body = [line.split(",") for line in path.read_text().splitlines() if line]
    return [{k: (v if k == "state" else float(v)) for k, v in zip(head, row)} for row in body]


def _verdict(res) -> tuple[str, list[str]]:
    n = len(res["widths"])
    if n < MIN_WIDTHS:
        return "undecided", [f"theta_50 at {n} box width(s); the verdict needs {MIN_WIDTHS}"]
    why = []
    w = res["w_slope"]
    lo, hi = _interval(w)
    w_shrinks = hi < 0
    why.append(f"w ~ L^{w['b']:.2f} ({lo:.2f} to {hi:.2f}): "
               + ("shrinks" if w_shrinks else "grows" if lo > 0 else "no trend resolved"))
    above = [r for r in res["rates"] if r["side"] == "above"]
    below = [r for r in res["rates"] if r["side"] == "below"]
    falls = bool(above) and any(r["b_hi"] < 0 for r in above) and not any(
        r["b_lo"] > 0 for r in above)
    below_falls = any(r["b_hi"] < 0 for r in below)
    for r in below + above:
        # an interval that reaches the scan's end (RATE_SLOPES) is a bound there
        lo_mark, hi_mark = ("<= " if r["open_lo"] else ""), (">= " if r["open_hi"] else "")
        best_mark = "<= " if r["b"] == RATE_SLOPES[0] else ""
        why.append(f"decay rate at theta {r['theta']:g} ({r['side']} the threshold, "
                   f"{r['deaths']} deaths at L = {', '.join(f'{x:g}' for x in r['widths'])} "
                   f"D): x {best_mark}{math.exp(100 * r['b']):.2g} per 100 D ({lo_mark}"
                   f"{math.exp(100 * r['b_lo']):.2g} to {hi_mark}"
                   f"{math.exp(100 * r['b_hi']):.2g})"
                   + (": falls" if r["side"] == "below" and r["b_hi"] < 0 else ""))
    if not above:
        why.append("no decay rate above the threshold at two widths or more")
    if not below:
        why.append("no decay rate below the threshold at two widths or more")
    q = res["q_slope"]
    if q is not None:  # it falls as theta_50 does (q~(theta) does not depend on L)
        qlo, qhi = _interval(q)
        why.append(f"survivors' q~ at theta_50 + {ABOVE:g} ~ L^{q['b']:.2f} ({qlo:.2f} to "
                   f"{qhi:.2f}): " + ("falls" if qhi < 0 else "does not fall"))
    e = res.get("q_edge")
    jump = e is not None and e["q_lo"] > 0
    if e is None:
        why.append("survivors' q~ at the infinite box's threshold: needs its theta_50 and "
                   "two theta with survivors")
    else:
        why.append(f"survivors' q~ at the infinite box's threshold: {_q(e['q'])} "
                   f"({_q(e['q_lo'])} to {_q(e['q_hi'])}; a line through q~ at theta "
                   f"{', '.join(f'{x:g}' for x in e['thetas'])}, every width, reaching 0 at "
                   f"{e['theta_0']:.4f}; chi2 {e['chi2']:.1f} for {e['dof']}): "
                   + ("a jump" if jump else "no jump resolved") + _without_lowest(e))
        st = res.get("q_edge_steady")
        if st is not None and st["replaced"]:  # the flux closer to steady (the long caps)
            jump = jump and st["q_lo"] > 0
            why.append(f"the same with the long caps' survivors' q~ (the second half of "
                       "their cap) in place of the 10 s survivors' at (L, theta) = "
                       + ", ".join(f"({L:g} D, {t:g})" for L, t in st["replaced"])
                       + f": {_q(st['q'])} ({_q(st['q_lo'])} to {_q(st['q_hi'])}; reaching 0 "
                       f"at {st['theta_0']:.4f}; chi2 {st['chi2']:.1f} for {st['dof']}): "
                       + ("a jump" if st["q_lo"] > 0 else "no jump resolved")
                       + _without_lowest(st))
        for edge, which in ((e, "the 10 s survivors' points"), (st, "the long caps' points")):
            sh = edge.get("shape") if edge is not None and (edge is e or edge["replaced"]) \
                else None
            if sh:  # claim 1's test with the infinite box's threshold as where transport dies
                why.append(f"a continuous onset from theta >= {sh['theta_below']:.4f} (the "
                           f"threshold's lower end) through {which}: linear p = "
                           f"{_p_of(sh['linear']):.2g}, square root p = "
                           f"{_p_of(sh['sqrt']):.2g}: "
                           + ("a jump needed" if sh["jump_needed"] else "no jump needed"))
    if w_shrinks and falls and not below_falls:
        return ("a sharp transition with a jump" if jump else
                "a sharp transition without a jump"), why
    if w_shrinks:
        return "a crossover that sharpens with L", why
    if above and not falls:
        return "no sign of a sharp transition in these boxes", why
    return "undecided", why


def _p_of(fit) -> float:
    """The p-value of an onset_shape fit (where its onset was held at the bound, that one)."""
    return fit["p_held"] if fit["held"] else fit["p_value"]


def _q(x) -> str:
    """A flux for the verdict's lines: four decimals, or two digits below 1e-4 (no -0.0000)."""
    return f"{x:.2g}" if x and abs(x) < 1e-4 else f"{x:.4f}"


def _without_lowest(e) -> str:
    """How the flux at the threshold reads without its lowest survivors (flux_at_threshold's
    ``without_lowest``): a clause for the verdict's lines."""
    w = e.get("without_lowest")
    if not w:
        return ""
    return (f"; without the survivors at theta {e['lowest']:g}: {w['q']:.2g} ({w['q_lo']:.2g} "
            f"to {w['q_hi']:.2g})")


def predicted_medians(fit: dict, thetas) -> dict:
    """The median lifetime (s) that a divergence fit (survival.fit_divergence) and its
    exponential rival give at each theta: {theta: (power law's, exponential law's)}."""
    out = {}
    e = fit["exponential"]
    for theta in thetas:
        power = float(survival.divergence_model(theta, fit["t0"], fit["theta_c"], fit["p"]))
        out[theta] = (survival.median_of_weibull(power, fit["k"]),
                      survival.median_of_weibull(
                          float(survival.exponential_model(theta, e["a"], e["b"])), e["k"]))
    return out


def long_caps(rows: list[dict], shorter: list[dict], width: float, sims: int = 200) -> dict:
    """The long caps of one width (``rows``: lifetimes of one start with a long cap at a
    few theta) with the same width's 10 s records of states made the same way
    (``shorter``): per theta of the long caps the Kaplan-Meier median and the restricted
    mean lifetime, deaths and runs, and the survivors' flux at the cap (q, q_err, alive:
    the mean q~ over the second half of the runs alive at their cap); for the saltating
    state (claim 3's settle time; starts from rest get the table only, their lifetimes
    count the ignition too), over both together the divergence fit of claim 3
    (survival.fit_divergence: power law against exponential growth of the mean lifetime,
    runs right-censored at their own caps) and its p-value by simulation from the fitted
    exponential law at this design (survival_models.divergence_power); and what the same
    runs read at the 10 s cap (read_at_cap) predict: the medians of their divergence fit
    and of its exponential rival at the long caps' theta (``predicted``: {theta: (power,
    exponential)}, or an error), to set beside the medians the long caps measured.
    Returns {L, start, table, fit (or error), runs_in_fit, p_value, sims, power (at the
    fitted power law), predicted}."""
    table = []
    for theta in sorted({r["theta"] for r in rows}):
        sel = [r for r in rows if r["theta"] == theta]
        life = [r["lifetime"] for r in sel]
        died = [r["outcome"] == "died" for r in sel]
        alive = survival.survivors_flux_above(sel, theta, 0.0)  # at their own cap
        table.append({"theta": theta, "runs": len(sel), "deaths": int(sum(died)),
                      "q": alive["q"], "q_err": alive["q_err"], "alive": alive["alive"],
                      "cap": max(r["cap"] for r in sel),
                      "longest_death": max((t for t, d in zip(life, died) if d),
                                           default=math.nan),
                      "median": survival.median_lifetime(life, died),
                      "restricted_mean": survival.restricted_mean(life, died)})
    start = rows[0]["start"] if rows else "saltating"
    out = {"L": width, "start": start, "table": table, "p_value": math.nan, "sims": 0}
    if start != "saltating":
        out |= {"fit": {"error": "starts from rest: the table only"}, "runs_in_fit": 0,
                "predicted": {}}
        return out
    both = with_long_caps(shorter, rows)
    out["runs_in_fit"] = len(both)
    short = read_at_cap(both)
    try:
        short_fit = survival.fit_divergence([r["theta"] for r in short],
                                            [r["lifetime"] for r in short],
                                            [r["outcome"] == "died" for r in short],
                                            bootstrap=0)
        out["predicted"] = predicted_medians(short_fit, [t["theta"] for t in table])
        out["short_fit"] = short_fit
    except ValueError as exc:
        out["predicted"] = {"error": str(exc)}
    theta = [r["theta"] for r in both]
    life = [r["lifetime"] for r in both]
    died = [r["outcome"] == "died" for r in both]
    try:
        fit = survival.fit_divergence(theta, life, died, bootstrap=0)
    except ValueError as exc:
        out["fit"] = {"error": str(exc)}
        return out
    out["fit"] = fit
    power = survival_models.divergence_power(fit, theta, [r["cap"] for r in both], sims=sims,
                                             observed=fit["delta_aic"])
    out |= {"p_value": power["p_value"], "sims": power["sims"], "power": power["power"]}
    return out


def collect_long(configs, references=REFERENCES, sims: int = 200) -> list[dict]:
    """long_caps of every long-cap config (is_long_cap) whose study has records,
    with the 10 s records of its width and start (the 250 D reference for the default
    box)."""
    from saltation.study_config import load_and_validate

    out = []
    loaded = {path: load_and_validate(path) for path in configs}  # each config read once
    for path, config in loaded.items():
        folder = onset_search.study_folder(path) / "records"
        if not is_long_cap(config) or not folder.is_dir():
            continue
        width, start = width_of(config), onset_search.start_of(config)
        short = references.get(start) if width == DEFAULT_WIDTH else None
        for other, c in loaded.items():  # the same width's search of its start, with records
            if "search" in c and width_of(c) == width and onset_search.start_of(c) == \
                    start and (onset_search.study_folder(other) / "records").is_dir():
                short = onset_search.study_folder(other) / "records"
        shorter = survival.read_records([short]) if short and Path(short).exists() else []
        out.append(long_caps(survival.read_records([folder]), shorter, width, sims) |
                   {"config": Path(path).stem})
    return out
