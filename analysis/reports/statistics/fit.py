"""The onset statistics' numbers (numbers.json) from the per-run records: the band's
edges, the lifetime fits, the ignition and decay rates, the hysteresis and divergence
tests with their power, the jump test on the surviving runs (claim 1), the field
comparison and the compute budget.
"""
from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np

from saltation.analysis import survival
from saltation.analysis.survival import models
from saltation.analysis.run.aggregate import jump_test
from saltation.analysis.reports.field import FIELD_THRESHOLDS, field_thresholds, threshold
from saltation.analysis.reports.statistics.read import (ONSET_SUMMARY, _arrays, _decay_sets,
                                                           _groups, _select)


FULL_SEEDS = 60  # the letter's runs per point, for the cost of the full version
# samples of each power simulation (Monte Carlo errors of the power about 0.03): the
# divergence test's at each design below (also its p-value at the design run), the
# hysteresis test's; and of the calibration of the lifetime-model choice
POWER_SIMS = 200
DECAY_SIMS = 100
RATIO_SIMS = 1000  # samples of equal decay rates that calibrate the rate ratio's test
# the designs at which the divergence test's power is simulated besides the one run:
# (cap in s, runs per theta) at the thetas run
POWER_DESIGNS = ((30.0, 20), (100.0, 20), (100.0, 40))
# the hysteresis a design should be able to find, fixed in advance: 0.001 of theta, about
# one and a half logistic widths of the starts from rest (docs/statistics/README.md)
DELTA_FIXED = 0.001
POWER_CACHE = "power_cache.json"  # beside numbers.json: the power simulations made
POWER_CACHE_VERSION = 2  # raise it when survival_models.divergence_power changes


def survivors_jump(table, law, start="rest"):
    """Claim 1: the mean flux of the live runs at the lowest theta where two runs or more
    live to the cap (theta_1), against the most a continuous onset could give there if it
    began at the highest theta below where none lived (analysis.aggregate.jump_test on
    that bracket; a theta between the two, with a single live run, is left out: one run
    gives no error over runs). The margin is the Student t quantile (95 %, two-sided) of
    the live runs at theta_1 times their error."""
    from scipy import stats

    series = [t for t in table if t["law"] == law and t["start"] == start]
    first = next((t for t in series if t["alive"] >= 2), None)
    if first is None:
        return None
    below = [t for t in series if t["theta"] < first["theta"] and t["alive"] == 0]
    points = [{"theta": t["theta"], "sustained": 0.0, "q": 0.0, "q_err": 0.0} for t in below]
    points += [{"theta": t["theta"], "sustained": 1.0, "q": t["q_alive"],
                "q_err": t["q_alive_err"]} for t in series if t["theta"] >= first["theta"]
               and t["alive"] >= 1]
    z = float(stats.t.ppf(0.975, first["alive"] - 1))
    out = jump_test(points, z=z)
    out["live_runs"], out["z"] = first["alive"], z
    return out


def restarts(rows) -> dict:
    """The perturb scene: per (law, theta) the share of perturbations onto a bed at rest
    that restarted transport, and per law theta_t, where half of them do (fit_share on
    the perturbations)."""
    table = survival.restart_table(rows)
    fits = {}
    for law in sorted({t["law"] for t in table if t["kicks"]}):
        # each outcome with its run (the kicks of one run share its bed: resampled whole)
        kicks = [(r["theta"], o["restarted"], i) for i, r in enumerate(rows)
                 if r["law"] == law and r["scene"] == "perturb"
                 for o in (r["perturbations"] or [])]
        fits[law] = survival.fit_share([k[0] for k in kicks], [k[1] for k in kicks],
                                       clusters=[k[2] for k in kicks])
    return {"table": table, "theta_t": fits}


def lift_branch(rows) -> dict:
    """The lift scene (aerodynamic lift on, started from rest like the plain runs): per
    (law, theta) the share of runs alive at the cap (survival.per_theta), and per law
    theta_50, where half of them live (fit_share)."""
    lift = [r for r in rows if r["scene"] == "lift"]
    fits = {}
    for law in sorted({r["law"] for r in lift}):
        sel = [r for r in lift if r["law"] == law]
        fits[law] = survival.fit_share([r["theta"] for r in sel],
                                       [r["outcome"] == "alive" for r in sel])
    return {"table": survival.per_theta(lift), "theta_50": fits}


def ignition_and_decay(rows) -> dict:
    """Ignition and decay apart (issue 23): the ignition outcome of every start from rest
    (survival_models.ignited), its share per theta and where half the starts ignite (the
    logistic theta_ign,50 with its profile-likelihood interval; also for two other
    ignition times, how much the rule moves it); where half of the ignited starts live to
    the cap; the decay of the ignited starts and of the saltating states per theta (a
    delay, then a constant hazard, with a Weibull shape beside), which of the two lifetime
    models the runs support, and the ratio of the two decay rates per law."""
    out = {"ignition_time": models.IGNITION_TIME, "gap": models.ignition_gap(rows),
           "table": models.ignition_table(rows), "fits": {}, "decay": [], "choice": {},
           "rate_ratio": {}}
    for law in sorted({r["law"] for r in rows if r["start"] == "rest"}):
        rest = _select(rows, law, "rest")
        theta = np.array([r["theta"] for r in rest])
        f = {"theta_ign_50": survival.profile_interval(
            theta, [models.ignited(r) for r in rest])}
        for t_ign in (0.5, 1.0):
            f[f"theta_ign_50_at_{t_ign:g}s"] = survival.profile_interval(
                theta, [models.ignited(r, t_ign) for r in rest])["theta_50"]
        ign = [r for r in rest if models.ignited(r)]
        f["ignited_alive"] = survival.profile_interval([r["theta"] for r in ign],
                                                       [r["outcome"] == "alive" for r in ign])
        out["fits"][law] = f
    for law in sorted({r["law"] for r in rows}):
        per = {}
        for kind, (sel, entry) in _decay_sets(rows, law).items():
            samples = []
            for theta in sorted({r["theta"] for r in sel}):
                _, t, died, caps = _arrays([r for r in sel if r["theta"] == theta])
                row = {"law": law, "kind": kind, "theta": theta,
                       **models.delay_hazard(t, died, entry),
                       "weibull_k": models.weibull_fit(t, died, entry)["k"]
                       if died.sum() >= 2 else math.nan}
                out["decay"].append(row)
                per.setdefault(kind, {})[theta] = row
                if died.sum() >= 2:
                    samples.append((t, died, caps, entry))
            if len(samples) >= 2:
                out["choice"][f"{law}/{kind}"] = models.decay_model_choice(
                    samples, sims=DECAY_SIMS)
        shared = sorted(set(per.get("ignited", {})) & set(per.get("saltating", {})))
        if shared:
            sets = _decay_sets(rows, law)

            def sample(kind, v):
                sel, entry = sets[kind]
                _, t, died, caps = _arrays([r for r in sel if r["theta"] == v])
                return t, died, caps, entry
            out["rate_ratio"][law] = models.rate_ratio_calibrated(
                [sample("ignited", v) for v in shared], [sample("saltating", v) for v in shared],
                sims=RATIO_SIMS) | {"thetas_from": shared[0], "thetas_to": shared[-1]}
    return out


def cap_dependence(rows) -> dict:
    """theta_50 against the cap: per (law, start), and for the ignited starts, where half
    the runs still carry transport after T s (survival_models.theta50_vs_cap)."""
    out = {}
    for law, start in _groups(rows):
        sel = _select(rows, law, start)
        groups = {start: sel}
        if start == "rest":
            groups["ignited"] = [r for r in sel if models.ignited(r)]
        for name, g in groups.items():
            theta, life, _, caps = _arrays(g)
            out[f"{law}/{name}"] = models.theta50_vs_cap(theta, life, caps)
    return out


def alive_at_common_cap(sel) -> list[bool]:
    """Whether each run carried transport at T, the shortest cap among ``sel``: the rule of
    survival_models.theta50_vs_cap, so that samples made with different caps compare."""
    T = min(r["cap"] for r in sel)
    return [r["lifetime"] >= T - 1e-9 for r in sel]


def control_result(rows, control_rows, made) -> dict:
    """The hysteresis control's outcome (``control_rows``: the records of the normal law's
    saltating states made as the letter law's, ``made`` = {from_theta, duration}): its
    theta_50 at the cap; the start-term test against the normal law's own saltating state
    (delta: what making the state at the higher theta moves) and against its starts from
    rest (the normal law's hysteresis with its states made as the letter law's, to set
    beside the letter law's)."""
    ctrl = [r for r in control_rows if r["start"] == "saltating" and r["scene"] == "plain"]
    if not ctrl:
        return {}
    models_used = {r.get("model") for r in ctrl} | {r.get("model") for r in rows
                                                    if r["law"] == "normal"}
    if len(models_used) > 1:
        raise ValueError(f"the hysteresis control's records and the statistics' were made by "
                         f"model versions {sorted(map(str, models_used))}: redo the older runs")
    theta = [r["theta"] for r in ctrl]
    alive = [r["outcome"] == "alive" for r in ctrl]
    out = {"made": made, "runs": len(ctrl), "thetas": len(set(theta)),
           "profile": survival.profile_interval(theta, alive),
           "cpu_hours": sum(r["wall_time"] for r in ctrl
                            if math.isfinite(r["wall_time"])) / 3600}
    for name, start in (("vs_own_state", "saltating"), ("vs_rest", "rest")):
        base = _select(rows, "normal", start)
        if base:
            out[name] = models.start_term_test(
                [r["theta"] for r in base] + theta, alive_at_common_cap(base + ctrl),
                [0] * len(base) + [1] * len(ctrl))
            out[name]["resolved"] = out[name]["p_value"] < models.ALPHA
    return out


def hysteresis_tests(rows, design=None) -> dict:
    """The hysteresis as a likelihood-ratio test with a start term (survival_models.
    start_term_test: theta_50 of the saltating state minus that from rest, delta), its
    power at the design run against the delta found (by simulation and by the expected
    data) and the runs per theta it needs for 90 %; and the control that takes the
    difference between the laws apart from how their saltating states were made (the
    normal law's saltating state made as the letter law's, at the same theta): the runs it
    needs, their cost and its power against the difference of the two laws' deltas."""
    out = {}
    for law in sorted({r["law"] for r in rows}):
        sel = _select(rows, law, "rest") + _select(rows, law, "saltating")
        starts = {r["start"] for r in sel}
        if starts != {"rest", "saltating"}:
            continue
        theta = [r["theta"] for r in sel]
        test = models.start_term_test(theta, alive_at_common_cap(sel),
                                      [r["start"] == "saltating" for r in sel])
        points = sorted({(r["theta"], r["start"] == "saltating") for r in sel})
        plan = [(v, s, sum(1 for r in sel if (r["theta"], r["start"] == "saltating")
                           == (v, s))) for v, s in points]
        if math.isfinite(test["width"]) and test["width"] > 1e-5:
            # at the estimate, the power only restates the p-value; against a shift fixed
            # in advance it says what the design can find
            test["power"] = models.start_term_power(test["theta_50"], test["width"],
                                                    test["delta"], plan, sims=POWER_SIMS)
            test["power_fixed"] = models.start_term_power(
                test["theta_50"], test["width"], DELTA_FIXED, plan, sims=0) | {
                    "delta": DELTA_FIXED}
        test["resolved"] = test["p_value"] < models.ALPHA
        out[law] = test
    if {"normal", "letter"} <= set(out) and design:
        out["control"] = _hysteresis_control(rows, out, design)
    return out


def _hysteresis_control(rows, tests, design) -> dict:
    """The normal law's saltating state made as the letter law's (its from_theta and
    duration), continued at the thetas where the normal law's saltating states have mixed
    outcomes, one run per seed; its cost at the CPU time per run measured there (and the
    start runs at the CPU time per simulated second of the normal law's live runs at its
    highest theta from rest, a lower bound at the higher theta); its power to tell the
    two saltating states apart if they differ by the difference of the two laws' deltas
    (expected data, survival_models.start_term_power)."""
    made = design.get("letter")
    salt = _select(rows, "normal", "saltating")
    seeds = len({r["seed"] for r in salt})
    mixed = _mixed([t for t in survival.per_theta(salt)])
    if made is None or not mixed:
        return {}
    thetas = sorted({r["theta"] for r in salt if mixed[0] <= r["theta"] <= mixed[1]})
    per_run = [np.mean([r["wall_time"] for r in salt if r["theta"] == v
                        and math.isfinite(r["wall_time"])]) for v in thetas]
    rest = [r for r in _select(rows, "normal", "rest") if r["outcome"] == "alive"
            and math.isfinite(r["wall_time"])]
    top = max(r["theta"] for r in rest) if rest else math.nan
    per_second = (np.mean([r["wall_time"] / r["lifetime"] for r in rest if r["theta"] == top])
                  if rest else math.nan)
    shift = tests["letter"]["delta"] - tests["normal"]["delta"]
    n = tests["normal"]
    power = models.start_term_power(n["theta_50"] + n["delta"], n["width"], shift,
                                    [(v, s, seeds) for v in thetas for s in (0, 1)], sims=0)
    return {"from_theta": made["from_theta"], "duration": made["duration"],
            "thetas_from": thetas[0], "thetas_to": thetas[-1], "thetas": len(thetas),
            "seeds": seeds, "runs": len(thetas) * seeds, "start_runs": seeds,
            "cpu_hours": (sum(per_run) * seeds + seeds * made["duration"] * per_second) / 3600,
            "shift": shift, "expected_power": power["expected_power"],
            "runs_for_90": power["runs_for_target"]}


def _mixed(table) -> list:
    """[lowest, highest] theta of a per-theta table where some runs lived to the cap and
    some did not (or [] if none)."""
    v = [t["theta"] for t in table if 0 < t["alive"] < t["runs"]]
    return [min(v), max(v)] if v else []


def claim4(edges, path=None) -> dict:
    """Claim 4's q_s = q_0 + A (theta - theta_c) theta^(1/2) refitted to the one-seed
    study's saturated fluxes from rest (docs/onset_summary.csv, a copy of
    studies/onset/results/summary.csv) with theta_c at each of the statistics' edges
    (``edges``: {name: theta}) instead of the one-seed bracket's middle; with each point's
    deviation from the curve (%). {} without that table."""
    from saltation.analysis.run.aggregate import fit_flux
    from saltation.analysis.run.results import read_summary

    path = Path(path or ONSET_SUMMARY)
    if not path.exists():
        return {}
    runs = [r for r in read_summary(path) if r["scene"] == "plain" and r["start"] == "rest"
            and r["sustained"]]
    theta = np.array([r["theta"] for r in runs])
    q = np.array([r["q_sat"] for r in runs])
    out = {}
    for name, tc in edges.items():
        f = fit_flux(theta, q, [r["q_sat_err"] for r in runs], tc)
        model = f["q0"] + f["A"] * (theta - tc) * np.sqrt(theta)
        out[name] = f | {"points": [{"theta": float(t), "q": float(v),
                                     "off": float(100 * (v / m - 1))}
                                    for t, v, m in zip(theta, q, model)]}
    return out


def _power_key(fit, theta, caps, observed) -> str:
    """What a divergence-power result depends on: the fitted laws, the design, the samples
    (the cache's key; the same key gives the same numbers, the seeds are fixed)."""
    laws = {k: fit[k] for k in ("t0", "theta_c", "p", "k")} | {"exponential": {
        k: fit["exponential"][k] for k in ("a", "b", "k")}}
    text = json.dumps({"laws": laws, "theta": np.round(theta, 9).tolist(),
                       "caps": np.round(caps, 6).tolist(), "sims": POWER_SIMS,
                       "observed": observed, "version": POWER_CACHE_VERSION}, sort_keys=True)
    return hashlib.sha1(text.encode()).hexdigest()


def divergence_powers(theta, caps, fit, cache=None) -> dict:
    """The divergence test of claim 3 with its power (survival_models.divergence_power):
    at the design run (which also gives the test's p-value, from that design's null
    samples) and at POWER_DESIGNS, each power against the one critical value of all the
    designs' null samples together (survival_models.pooled_power; each design's own is
    kept beside it); the first design with a power of 90 % or more (None if none).
    ``cache``: a dict of simulations already made (by _power_key), filled in."""
    cache = {} if cache is None else cache
    thetas = sorted(set(np.asarray(theta).tolist()))
    designs = [("run", np.asarray(theta, float), np.asarray(caps, float), fit["delta_aic"])]
    designs += [(f"{cap:g} s, {runs} runs", *models.design(thetas, runs, cap), None)
                for cap, runs in POWER_DESIGNS]
    made = []
    for name, th, cp, observed in designs:
        key = _power_key(fit, th, cp, observed)
        if key not in cache:
            cache[key] = models.divergence_power(fit, th, cp, sims=POWER_SIMS,
                                                 observed=observed)
        made.append((name, cache[key]))
    pooled = models.pooled_power([v for _, d in made for v in d["null"]],
                                 [d["alt"] for _, d in made])
    out = {"designs": [], "critical": pooled["critical"],
           "null_samples": pooled["null_samples"]}
    for (name, d), p in zip(made, pooled["powers"]):
        out["designs"].append({"design": name, "cap": d["cap"], "runs": d["runs"],
                               "sims": d["sims"], "power": p["power"],
                               "power_err": p["power_err"], "power_own": d["power"],
                               "critical_own": d["critical"]}
                              | ({"p_value": d["p_value"]} if "p_value" in d else {}))
    out["p_value"] = out["designs"][0]["p_value"]
    out["for_90"] = next((d for d in out["designs"] if d["power"] >= 0.9), None)
    return out


def claim1(table, params=None) -> dict:
    """Claim 1 read from the survivors' flux: per (law, start) the continuous onsets that fit
    it (survival_models.onset_shape, on the theta with two live runs or more, from the
    highest theta below them where none lived), the survivors' flux as grains in flight
    times their speed (m/s), and the flux over all runs at each theta (dead ones as
    zero) with its standard error."""
    out = {}
    for law, start in sorted({(t["law"], t["start"]) for t in table}):
        series = [t for t in table if (t["law"], t["start"]) == (law, start)]
        live = [t for t in series if t["alive"] >= 2]
        g = {}
        if len(live) >= 3:
            below = [t["theta"] for t in series if t["theta"] < live[0]["theta"]
                     and t["alive"] == 0]
            g["shape"] = models.onset_shape([t["theta"] for t in live],
                                            [t["q_alive"] for t in live],
                                            [t["q_alive_err"] for t in live],
                                            max(below) if below else live[0]["theta"] - models.GRID)
        if params:
            g["flight"] = [{"theta": t["theta"], "alive": t["alive"], "q": t["q_alive"],
                            "speed_sum": models.flight_speed_sum(t["q_alive"], params[law])}
                           for t in series if t["alive"] > 0]
        out[f"{law}/{start}"] = g
    return out


def mean_flux_all(rows) -> list[dict]:
    """Per (law, start, theta): the mean saturated flux over every run, the runs that died
    counted as zero, with its standard error over runs."""
    out = []
    for key in sorted({(r["law"], r["start"], r["theta"]) for r in rows}):
        q = np.array([r["q_sat"] if r["outcome"] == "alive" else 0.0 for r in rows
                      if (r["law"], r["start"], r["theta"]) == key])
        out.append({"law": key[0], "start": key[1], "theta": key[2], "runs": int(q.size),
                    "q_all": float(q.mean()),
                    "q_all_err": float(q.std(ddof=1) / math.sqrt(q.size)) if q.size > 1
                    else math.nan})
    return out


def perturb_benchmark(rows, kicked, params=None) -> list[dict]:
    """What a restart of the perturb scene has to do, beside what the saltating state does:
    a restart counts once transport lives one perturb period on its own; per theta of the
    perturb scene, the share of saltating states of the same law that live that long."""
    out = []
    for t in kicked["table"]:
        period = (params or {}).get(t["law"], {}).get("perturb_period", 1.0)
        salt = [r for r in _select(rows, t["law"], "saltating") if r["theta"] == t["theta"]
                and r["scene"] == "plain"]
        if salt:
            n = sum(r["lifetime"] > period for r in salt)
            out.append({"law": t["law"], "theta": t["theta"], "period": period,
                        "saltating_runs": len(salt), "saltating_past_period": n,
                        "kicks": t["kicks"], "restarted": t["restarted"],
                        "kicks_upper": t["share_high"]})
    return out


def field_comparison(field, hysteresis, edges, params=None) -> dict:
    """The field's thresholds beside the simulated edges: the width of each site's band
    (theta_ft - theta_it), the simulated start term (hysteresis) over those widths, and the
    shear velocity of each simulated edge (``edges``: {name: theta}) over Bagnold's impact
    threshold u*_t = 0.082 sqrt((s-1) g D)."""
    widths = [f["theta_ft"] - f["theta_it"] for f in field]
    out = {"width_low": min(widths), "width_high": max(widths), "laws": {}}
    for law, h in hysteresis.items():
        if law == "control":
            continue
        gap = [abs(h["delta"])] + [abs(x) for x in (h["low"], h["high"]) if math.isfinite(x)]
        out["laws"][law] = {"delta": h["delta"], "over_width_low": abs(h["delta"]) / max(widths),
                            "over_width_high": abs(h["delta"]) / min(widths),
                            "upper_over_width_high": max(gap) / min(widths)}
    if params:
        out["edges"] = {}
        for name, (law, theta) in edges.items():
            p = params[law]
            ut = threshold(p)
            u = math.sqrt(theta * (p["grain_density"] / p["air_density"] - 1)
                          * p["gravity"] * p["diameter"])
            out["edges"][name] = {"theta": theta, "u_star": u, "u_star_t": ut,
                                  "above": u / ut - 1}
    return out


def numbers(rows, field_path=FIELD_THRESHOLDS, params=None, design=None, cache=None,
            control_rows=None) -> dict:
    """Everything the claims are built from, per (law, start), from the runs of the plain
    scene; the perturb scene's restarts and the lift scene's branch apart. ``params``: the
    runs' parameters per law (for the flux in grains in flight and the shear velocities);
    ``design``: how each law's saltating states were made ({law: {from_theta, duration}},
    _saltating_design); ``cache``: power simulations already made (divergence_powers);
    ``control_rows``: the records of the hysteresis control (control_result)."""
    kicked, lifted = restarts(rows), lift_branch(rows)
    every, rows = rows, [r for r in rows if r["scene"] == "plain"]
    for law, start in _groups(rows):
        caps = sorted({r["cap"] for r in rows if (r["law"], r["start"]) == (law, start)})
        if len(caps) > 1:
            # a share alive at the cap and its edge are of one cap (theta50_vs_cap reads
            # runs of different caps at a common T)
            raise ValueError(f"the {law} law's records from {start} have caps of {caps} s: "
                             "the share alive at the cap would mix them; report each cap's "
                             "studies on their own")
    table = survival.per_theta(rows)
    out = {"groups": {}, "field": field_thresholds(field_path), "table": table,
           "restarts": kicked, "lift": lifted}
    for law, start in _groups(rows):
        sel = [r for r in rows if r["law"] == law and r["start"] == start]
        theta = [r["theta"] for r in sel]
        alive = [r["outcome"] == "alive" for r in sel]
        g = {"runs": len(sel), "thetas": len(set(theta)),
             "share_fit": survival.fit_share(theta, alive),
             "profile": survival.profile_interval(theta, alive),
             "mixed": _mixed([t for t in table if (t["law"], t["start"]) == (law, start)])}
        if start == "saltating":
            try:
                g["lifetime_fit"] = survival.fit_divergence(
                    theta, [r["lifetime"] for r in sel], [not a for a in alive])
                # the test and its power from the same null samples (survival_models'
                # quick fits of survival.fit_divergence's statistic)
                g["divergence_power"] = divergence_powers(
                    theta, [r["cap"] for r in sel], g["lifetime_fit"], cache)
                run = g["divergence_power"]["designs"][0]
                g["divergence_test"] = {"delta_aic": g["lifetime_fit"]["delta_aic"],
                                        "p_value": run["p_value"], "sims": run["sims"],
                                        "null_delta_aic_95": run["critical_own"]}
            except ValueError as e:
                g["lifetime_fit"] = {"error": str(e)}
        else:
            # from rest, most deaths are failed ignitions within the first second, not
            # the decay of a state: their mean time is tabled, not fitted
            g["lifetime_fit"] = {"error": "not fitted: runs from rest"}
        timed = [r["wall_time"] for r in sel if math.isfinite(r["wall_time"])]
        g["cpu_hours"] = sum(timed) / 3600
        g["runs_timed"] = len(timed)
        # the full version: FULL_SEEDS runs at each theta with records, each at the mean
        # CPU time of the timed runs at that theta (the saltating starts' own runs, 2 s
        # each, not included)
        per_theta_cost = []
        for v in sorted(set(theta)):
            w = [r["wall_time"] for r in sel if r["theta"] == v and math.isfinite(r["wall_time"])]
            if w:
                per_theta_cost.append(sum(w) / len(w) * FULL_SEEDS)
        g["cpu_hours_full"] = sum(per_theta_cost) / 3600 if per_theta_cost else math.nan
        g["thetas_timed"] = len(per_theta_cost)
        g["jump"] = survivors_jump(table, law, start)
        out["groups"][f"{law}/{start}"] = g
    # the hysteresis: how much lower the saltating state lives to the cap than a start
    # from rest ignites, per law with both
    out["hysteresis"] = {}
    for law in sorted({r["law"] for r in rows}):
        both = [r for r in rows if r["law"] == law and r["start"] in ("rest", "saltating")]
        alive = alive_at_common_cap(both) if both else []
        samples = [([r["theta"] for r in both if r["start"] == s],
                    [a for r, a in zip(both, alive) if r["start"] == s])
                   for s in ("rest", "saltating")]
        if all(samples[i][0] for i in (0, 1)) and all(
                math.isfinite(out["groups"][f"{law}/{s}"]["share_fit"]["theta_50"])
                for s in ("rest", "saltating")):
            out["hysteresis"][law] = survival.share_gap(*samples)
    out["ignition"] = ignition_and_decay(rows)
    out["cap"] = cap_dependence(rows)
    out["hysteresis_test"] = hysteresis_tests(rows, design)
    if control_rows and "control" in out["hysteresis_test"]:
        c = out["hysteresis_test"]["control"]
        c["result"] = control_result(rows, control_rows, {"from_theta": c["from_theta"],
                                                          "duration": c["duration"]})
    out["claim1"] = claim1(table, params)
    out["flux_all"] = mean_flux_all(rows)
    out["perturb_benchmark"] = perturb_benchmark(rows, kicked, params)
    edges = {f"{law}/{name}": (law, fit["theta_50"])
             for law, f in out["ignition"]["fits"].items()
             for name, fit in (("ignition", f["theta_ign_50"]),
                               ("ignited_alive", f["ignited_alive"]))
             if math.isfinite(fit["theta_50"])}
    edges |= {k: (k.split("/")[0], g["profile"]["theta_50"]) for k, g in out["groups"].items()
              if math.isfinite(g["profile"]["theta_50"])}
    out["field_comparison"] = field_comparison(out["field"], out["hysteresis_test"], edges,
                                               params)
    out["claim4"] = claim4({k: v[1] for k, v in edges.items()
                            if k.startswith("normal/") and k != "normal/rest"})
    out["ignition_mixed"] = {law: _mixed([t | {"alive": t["ignited"]} for t in
                                          out["ignition"]["table"] if t["law"] == law])
                             for law in out["ignition"]["fits"]}
    timed = [r["wall_time"] for r in every if math.isfinite(r["wall_time"])]
    out["totals"] = {"runs": {s: sum(r["scene"] == s for r in every)
                              for s in ("plain", "perturb", "lift")},
                     "cpu_hours_plain": sum(g["cpu_hours"] for g in out["groups"].values()),
                     "cpu_hours_by_law": {law: sum(g["cpu_hours"] for k, g in
                                                   out["groups"].items() if k.startswith(law + "/"))
                                          for law in sorted({r["law"] for r in rows})},
                     "cpu_hours_other_scenes": sum(r["wall_time"] for r in every if r["scene"]
                                                   != "plain" and math.isfinite(r["wall_time"]))
                     / 3600, "runs_timed": len(timed)}
    out["design"] = {"saltating_made": design or {}, "ignition_time": models.IGNITION_TIME,
                     "power_sims": POWER_SIMS, "decay_sims": DECAY_SIMS,
                     "power_designs": [list(d) for d in POWER_DESIGNS], "caps": list(models.CAPS)}
    return out
