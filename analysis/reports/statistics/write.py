"""The onset statistics (issue 12) from whatever per-run records exist: the table of
runs (docs/onset_statistics.csv), the numbers (fit.py) as JSON, a generated page with
them and the figures (analysis/survival/figures.py).

    python -m saltation.analysis.reports.statistics studies/statistics/*/records
    python -m saltation.analysis.reports.statistics --status config/statistics/*.yaml
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from saltation.analysis import survival
from saltation.analysis.survival import figures as survival_figures
from saltation.analysis.survival import models
from saltation.analysis.reports.field import FIELD_THRESHOLDS
from saltation.atomic import check_pages, write_text
from saltation.output import strict_json
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.analysis.reports.statistics.read import (CONTROL, CSV_EXTRA, _record_parameters,
                                                           _saltating_design, other_studies, status)
from saltation.analysis.reports.statistics.fit import DELTA_FIXED, POWER_CACHE, numbers


FIGURES = ["share_vs_theta", "survival_curves", "lifetimes_vs_theta", "flux_of_survivors",
           "theta50_vs_cap", "decay_rates"]


def _interval(fit, name, fmt):
    v, lo, hi = fit[name], fit[name + "_low"], fit[name + "_high"]
    if not math.isfinite(v):
        return "-"
    if fit.get("separated") and name == "theta_50":
        return f"between {lo:{fmt}} and {hi:{fmt}} (outcomes separate: all die below)"

    def f(x):
        return format(x, fmt) if math.isfinite(x) else "-"
    return f"{v:{fmt}} ({f(lo)} - {f(hi)})"


def _ci(v, lo, hi, fmt, unit=""):
    """v (lo - hi) with open ends written as such."""
    def f(x):
        if x is None or (isinstance(x, float) and math.isnan(x)):
            return "-"
        return "open" if math.isinf(x) else format(x, fmt)
    return f"{f(v)}{unit} ({f(lo)} - {f(hi)})"


def _p(p: float) -> str:
    """A p-value to two significant digits (0.005, 0.03, 0.41), "< 0.001" below that."""
    return "< 0.001" if p < 0.001 else f"{p:.2g}" if p < 0.1 else f"{p:.2f}"


def _profile(fit, fmt=".4f"):
    """theta_50 of survival.profile_interval with its interval, open ends marked; where
    the outcomes bound it on one side only (``at_end``), the bound."""
    if fit.get("at_end"):
        return (f"below {fit['high']:{fmt}}" if fit["at_end"] == "low"
                else f"above {fit['low']:{fmt}}")
    if not math.isfinite(fit["theta_50"]):
        return "-"
    lo = ("below " if fit["open_low"] else "") + format(fit["low"], fmt)
    hi = format(fit["high"], fmt) + (" or above" if fit["open_high"] else "")
    return f"{fit['theta_50']:{fmt}} ({lo} - {hi})"


def _ignition_page(num) -> list[str]:
    """The page's sections on ignition and decay, the cap, the tests and their power."""
    ig = num["ignition"]
    t_ign = ig["ignition_time"]
    lines = ["## Ignition and decay apart", "",
             f"A start from rest **ignited** when its transport outlives {t_ign:g} s after "
             "wind-on (its lifetime, the settle time t_s of docs/model.md, exceeds it, or it "
             "is alive at the cap; column `ignited` of docs/onset_statistics.csv). The death "
             "times from rest fall into two groups with nothing between: "
             + "; ".join(f"{law} law: {g['failed']} within {g['last_failed']:.2f} s, "
                         f"{g['ignited_deaths']} after {g['first_ignited_death']:.2f} s"
                         for law, g in ig["gap"].items())
             + f" (any ignition time between sorts every run the same).", "",
             "| law | theta | runs | ignited (95 % Wilson) | failed ignitions: mean death "
             "time (s) | ignited, then died: mean death time (s) | alive at the cap |",
             "|---|---|---|---|---|---|---|"]
    for t in ig["table"]:
        failed = "-" if not t["failed"] else f"{t['failed']}: {t['failed_mean']:.2f}"
        late = "-" if not t["ignited_deaths"] else (
            f"{t['ignited_deaths']}: {t['ignited_death_mean']:.2f}"
            + ("" if math.isnan(t["ignited_death_err"]) else f" +- {t['ignited_death_err']:.2f}"))
        lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['ignited']}/{t['runs']}"
                     f" ({t['share_low']:.2f} - {t['share_high']:.2f}) | {failed} | {late} | "
                     f"{t['alive']}/{t['runs']} |")
    lines.append("")
    for law, f in ig["fits"].items():
        salt = num["groups"].get(f"{law}/saltating", {}).get("profile")
        lines.append(
            f"* {law} law: half the starts ignite at theta_ign,50 = {_profile(f['theta_ign_50'])}"
            f" (any ignition time in the gap of the death times, "
            f"{ig['gap'][law]['last_failed']:.2f} - {ig['gap'][law]['first_ignited_death']:.2f}"
            " s, sorts every run the same, so 1 s gives the same number by construction: "
            f"{f['theta_ign_50_at_1s']:.4f}; 0.5 s gives {f['theta_ign_50_at_0.5s']:.4f}); "
            "half of the ignited starts live to the cap at "
            f"{_profile(f['ignited_alive'])}"
            + (f", the saltating state at {_profile(salt)}" if salt else "") + ".")
    lines += ["", "theta_50: logistic maximum-likelihood fit with its profile-likelihood "
              "interval (survival.profile_interval).", "",
              "### The decay: a delay, then a constant hazard", "",
              "For the ignited starts (time from wind-on, each known to live past the "
              "ignition time) and the saltating states (time from the continuation): the "
              "delay d (the first death), the decay rate r after it (the deaths after the "
              "first over the time lived after d, with their 95 % Poisson interval given d) "
              "and the mean lifetime d + 1/r; "
              "beside it the shape k of a Weibull fitted at that theta (k = 1: memoryless).",
              "", "| law | kind | theta | runs | deaths | delay d (s) | decay rate r (1/s, 95 %) "
              "| mean lifetime d + 1/r (s) | Weibull k |", "|---|---|---|---|---|---|---|---|---|"]
    for t in ig["decay"]:
        lines.append(f"| {t['law']} | {t['kind']} | {t['theta']:g} | {t['runs']} | "
                     f"{t['deaths']} | {t['delay']:.2f} | "
                     f"{_ci(t['rate'], t['rate_low'], t['rate_high'], '.3f')} | "
                     + ("-" if not math.isfinite(t["mean"]) else f"{t['mean']:.1f}") + " | "
                     + ("-" if math.isnan(t["weibull_k"]) else f"{t['weibull_k']:.2f}") + " |")
    lines += ["", "Which lifetime model the runs support (thetas with two deaths or more; "
              "delta: -log L of a Weibull per theta minus that of the delay and constant "
              "hazard, both two parameters per theta; p-values from "
              f"{num['design']['decay_sims']} samples of each fitted model, fitted again; "
              "one shape: the likelihood ratio of a Weibull shape per theta against one "
              "common shape):", "",
              "| law / kind | thetas | delta | p (Weibull world) | p (delay world) | common "
              "Weibull k | one shape for all theta: p |", "|---|---|---|---|---|---|---|"]
    for key, c in ig["choice"].items():
        s = c["shape"]
        lines.append(f"| {key} | {c['thetas']} | {c['delta']:.1f} | {c['p_weibull']:.2f} | "
                     f"{c['p_delay']:.2f} | {s['k_common']:.2f} | {s['p_value']:.2g} |")
    lines += ["", "A small p (Weibull world): the delay fits better than a Weibull world gives "
              "by chance; a small p (delay world): the Weibull fits better than a delay world "
              "gives.", ""]
    for law, r in ig["rate_ratio"].items():
        lines.append(f"* {law} law: decay rate of the saltating state over that of the ignited "
                     f"starts, one ratio at theta = {r['thetas_from']:g} - {r['thetas_to']:g}: "
                     f"{_ci(r['ratio'], r['low'], r['high'], '.2f')}, p = "
                     f"{_p(r['p_value_simulated'])} (likelihood ratio against equal rates, "
                     "the deaths per theta binomial given the time lived; the p-value from "
                     f"{r['sims']} samples of equal rates with the delays fitted again, the "
                     f"chi2 law's would be {_p(r['p_value'])}).")
    lines += ["", "## theta_50 against the cap", "",
              "theta_50(T) is where half the runs still carry transport after T s: for a "
              "memoryless decay of mean lifetime tau(theta) after a delay d, where "
              "d + tau ln 2 = T (tau about T / ln 2 for short delays). It tends to a limit as "
              "T grows only if the mean lifetime diverges at a finite theta_c (then to "
              "theta_c); if it grows without diverging, theta_50(T) grows without bound "
              "(for a exp(theta / b), as b ln T). A theta_50 at one cap is a lifetime, not a "
              "threshold.", "",
              "| law / runs | " + " | ".join(f"T = {x['cap']:g} s" for x in
                                              next(iter(num["cap"].values()), [])) + " |",
              "|---|" + "---|" * len(next(iter(num["cap"].values()), []))]
    for key, series in num["cap"].items():
        lines.append(f"| {key} | " + " | ".join(_profile(x) for x in series) + " |")
    lines += ["", "rest: every start from rest; ignited: the starts that ignited; saltating: "
              "the saltating states. 95 % profile-likelihood intervals.", ""]
    lines += _tests_page(num)
    return lines


def _tests_page(num) -> list[str]:
    """The tests with their power: the hysteresis, the divergence, the onset's shape."""
    lines = ["## Each test with its power", "", "**The hysteresis** (theta_50 of the "
             "saltating state minus that of the starts from rest, delta, with a common "
             "logistic width; likelihood ratio against delta = 0):", "",
             "| law | delta (95 %) | p | verdict | power against the estimated delta "
             "(simulated; expected: it restates p) | power against a shift of "
             f"{DELTA_FIXED:g} fixed in advance (expected) | runs per point for 90 % against "
             f"{DELTA_FIXED:g} |", "|---|---|---|---|---|---|---|"]
    tests = num["hysteresis_test"]
    for law, h in tests.items():
        if law == "control":
            continue
        pw = h.get("power")
        lines.append(f"| {law} | {_ci(h['delta'], h['low'], h['high'], '+.4f')} | "
                     f"{h['p_value']:.2f} | "
                     + ("resolved" if h["resolved"] else "unresolved") + " | "
                     + (f"{pw['power']:.2f} +- {pw['power_err']:.2f}; {pw['expected_power']:.2f}"
                        f" | {h['power_fixed']['expected_power']:.2f} | "
                        f"{h['power_fixed']['runs_for_target']}" if pw else "- | - | -") + " |")
    c = tests.get("control")
    lines += ["", "Power against the delta found, by simulation "
              f"({num['design']['power_sims']} samples; +- its Monte Carlo error) and from "
              "the expected data: a function of the observed likelihood ratio, so it says "
              "no more than p. Against a shift fixed in advance, from the expected data (the "
              "noncentrality, which grows with the runs, gives the runs per point for 90 %).",
              ""]
    if c:
        lines += [f"The control: the two laws' deltas differ by {c['shift']:+.4f}, but their "
                  "saltating states were made differently ("
                  + ", ".join(f"{law} law {d['duration']:g} s at {d['from_theta']:g}" for law, d
                              in num["design"]["saltating_made"].items())
                  + "). The normal law's saltating state made as the letter law's "
                  f"({c['duration']:g} s at {c['from_theta']:g}), continued at theta = "
                  f"{c['thetas_from']:g} - {c['thetas_to']:g} ({c['thetas']} theta x "
                  f"{c['seeds']} seeds = {c['runs']} runs, and {c['start_runs']} start runs) "
                  f"costs about {c['cpu_hours']:.1f} core-hours at the CPU time measured per "
                  "run there; against the normal law's own saltating state it would detect a "
                  f"shift of {abs(c['shift']):.4f} with power {c['expected_power']:.2f} "
                  f"(expected data; 90 % at {c['runs_for_90']} runs per theta each).", ""]
        res = c.get("result")
        if not res:
            lines += ["Not run yet (config/sensitivity_saltating/defaults.yaml, `make "
                      "sensitivity`).", ""]
        else:
            pr, own, rest = res["profile"], res.get("vs_own_state"), res.get("vs_rest")
            lines += [f"**The control, run** ({res['runs']} runs at {res['thetas']} theta, "
                      f"placed by the adaptive onset search; {res['cpu_hours']:.1f} core-hours): "
                      f"the normal law's saltating states made as the letter law's live to the "
                      f"cap at theta_50 = {_ci(pr['theta_50'], pr['low'], pr['high'], '.4f')}."]
            if own:
                lines.append(f"Against the normal law's own saltating state (made "
                             f"{num['design']['saltating_made']['normal']['duration']:g} s at "
                             f"{num['design']['saltating_made']['normal']['from_theta']:g}): "
                             f"delta = {_ci(own['delta'], own['low'], own['high'], '+.4f')}, "
                             f"p = {_p(own['p_value'])} ("
                             + ("resolved" if own["resolved"] else "unresolved") + ").")
            if rest:
                letter = tests.get("letter", {})
                lines.append(f"Against its starts from rest, the normal law's hysteresis with "
                             f"the states made as the letter law's: delta = "
                             f"{_ci(rest['delta'], rest['low'], rest['high'], '+.4f')}, p = "
                             f"{_p(rest['p_value'])} ("
                             + ("resolved" if rest["resolved"] else "unresolved")
                             + (f"; the letter law's: {letter['delta']:+.4f}, p = "
                                f"{letter['p_value']:.2f}" if letter else "") + ").")
            lines.append("")
    lines += ["**The divergence of claim 3** (Akaike's delta of the power law over the "
              "exponential growth, against its distribution under the fitted exponential "
              "law; power: the share of samples of the fitted power law beyond that "
              "distribution's 95th percentile):", "",
              "| law | design | power (+- Monte Carlo error) | critical delta (all designs' "
              "null samples) | this design's own: critical delta, power | samples |",
              "|---|---|---|---|---|---|"]
    for key, g in num["groups"].items():
        d = g.get("divergence_power")
        if not d:
            continue
        for x in d["designs"]:
            name = ("as run" if x["design"] == "run" else x["design"])
            lines.append(f"| {key.split('/')[0]} | {name} | {x['power']:.2f} +- "
                         f"{x['power_err']:.2f} | {d['critical']:.1f} ({d['null_samples']}) | "
                         f"{x['critical_own']:.1f}, {x['power_own']:.2f} | {x['sims']} + "
                         f"{x['sims']} |")
    for key, g in num["groups"].items():
        d = g.get("divergence_power")
        if d:
            f = d["for_90"]
            lines.append(f"\n{key}: p = {d['p_value']:.2f} at the design run (the share of "
                         "samples of the exponential law whose delta is at least the "
                         "observed one; not a probability that it diverges); 90 % power "
                         + (f"first at {f['design']}" if f else "at none of the designs "
                            "simulated") + ".")
    lines += ["", "The power's Monte Carlo error is the spread of bootstrap resamples of both "
              "sets of samples (the critical value's own error included). The fits assume one "
              "Weibull shape for all theta, which the lifetime-model table above tests.", ""]
    lines += ["**The onset's shape under the survivors' flux** (claim 1; theta with two live "
              "runs or more; weighted least squares, theta_c free, or held at the highest "
              "theta below where none lived when the fit puts it lower):", "",
              "| law / start | from | linear q = A (theta - theta_c): theta_c, chi2/dof, p | "
              "square root q = A (theta - theta_c)^(1/2): theta_c, chi2/dof, p | a jump "
              "needed? |", "|---|---|---|---|---|"]
    for key, c1 in num["claim1"].items():
        s = c1.get("shape")
        if not s:
            continue

        def form(f):
            if f["held"]:
                return (f"free {f['theta_c']:.4f}; held at {s['theta_below']:g}: "
                        f"{f['chi2_held']:.1f}/{f['dof_held']}, p = {f['p_held']:.2g}")
            return f"{f['theta_c']:.4f}, {f['chi2']:.1f}/{f['dof']}, p = {f['p_value']:.2g}"
        lines.append(f"| {key} | {s['theta_below']:g} | {form(s['linear'])} | "
                     f"{form(s['sqrt'])} | " + ("yes" if s["jump_needed"] else "no") + " |")
    flights = [(k, c1["flight"]) for k, c1 in num["claim1"].items() if c1.get("flight")]
    if flights:
        lines += ["", "The survivors' flux as grains in flight: q~ is (1/A) sum m v_x in units, "
                  "so sum v_x over the grains in flight, in m/s (number of grains times their "
                  "mean horizontal speed):", "",
                  "| law / start | theta (runs alive): q~, sum v_x in m/s |", "|---|---|"]
        for k, fl in flights:
            lines.append(f"| {k} | " + "; ".join(
                f"{x['theta']:g} ({x['alive']}): {x['q']:.4f}, {x['speed_sum']:.1f}"
                for x in fl) + " |")
    lines += ["", "Mean flux over all runs (dead ones as zero, standard error over runs):", "",
              "| law / start | theta: q~ |", "|---|---|"]
    for key in sorted({(t["law"], t["start"]) for t in num["flux_all"]}):
        lines.append(f"| {key[0]}/{key[1]} | " + "; ".join(
            f"{t['theta']:g}: {t['q_all']:.4f}"
            + ("" if math.isnan(t["q_all_err"]) else f" +- {t['q_all_err']:.4f}")
            for t in num["flux_all"] if (t["law"], t["start"]) == key) + " |")
    if num["perturb_benchmark"]:
        lines += ["", "**What a restart of the perturb scene has to do**: live one perturb "
                  "period on its own. Beside each perturb theta, how many of the saltating "
                  "states lived that long:", "",
                  "| law | theta | period (s) | saltating states alive after it | restarts "
                  "(95 % upper bound) |", "|---|---|---|---|---|"]
        for t in num["perturb_benchmark"]:
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['period']:g} | "
                         f"{t['saltating_past_period']}/{t['saltating_runs']} | "
                         + (f"{t['restarted']}/{t['kicks']} ({t['kicks_upper']:.2f})"
                            if t["kicks"] else "no perturbation onto a bed at rest") + " |")
    fc = num["field_comparison"]
    lines += ["", "**Against the field**: the sites' bands theta_ft - theta_it are "
              f"{fc['width_low']:.4f} - {fc['width_high']:.4f} wide; "
              + "; ".join(f"the {law} law's delta is {abs(f['delta']):.4f}, "
                          f"{f['over_width_low']:.2f} - {f['over_width_high']:.2f} of them"
                          for law, f in fc["laws"].items()) + "."]
    if fc.get("edges"):
        lines += ["", "| edge | theta | u* (m/s) | over Bagnold's u*_t - 1 |", "|---|---|---|---|"]
        for name, e in fc["edges"].items():
            lines.append(f"| {name} | {e['theta']:.4f} | {e['u_star']:.3f} | "
                         f"{e['above']:+.2f} (u*_t = {e['u_star_t']:.3f}) |")
    if num.get("claim4"):
        lines += ["", "**Claim 4 with the statistics' edges**: q_s = q_0 + A (theta - theta_c) "
                  "theta^(1/2) fitted to the one-seed study's fluxes from rest "
                  "(docs/onset_summary.csv) with theta_c at an edge of the statistics:", "",
                  "| theta_c from | theta_c | q_0 | A | reduced chi2 | off the curve (%) |",
                  "|---|---|---|---|---|---|"]
        for name, f in num["claim4"].items():
            lines.append(f"| {name} | {f['theta_c']:.4f} | {f['q0']:.4f} +- {f['q0_err']:.4f} | "
                         f"{f['A']:.2f} +- {f['A_err']:.2f} | {f['chi2_red']:.1f} | "
                         + ", ".join(f"{x['theta']:g}: {x['off']:+.1f}" for x in f["points"])
                         + " |")
    lines.append("")
    return lines


def page(rows, num) -> str:
    """docs/statistics/README.md: what has been run so far and what it gives."""
    lines = ["# Onset statistics (generated)", "",
             "Made by `make statistics-report` (workflow/statistics.smk) from the per-run "
             "records in `studies/statistics/*/records/`, whatever has finished so far. "
             "docs/results.md discusses it. " + survival_figures.footer(rows) + ".", "",
             "## Per theta", "", survival.markdown(num["table"]),
             "Alive at the cap: 95 % Wilson interval. Median lifetime: Kaplan-Meier "
             "(scipy.stats.ecdf, right-censored at the cap), 95 % interval from the "
             "pointwise band; '> cap' where more than half the runs outlive the cap, 'open' "
             "where the band's upper edge never falls to 1/2 (the median may lie beyond the "
             "longest time seen). Where every run died, the mean death time is the mean "
             "lifetime.", "",
             "## Per contact law and start", "",
             "| law / start | runs | theta | theta_50: half alive at the cap (95 %, "
             "bootstrap) | the same, 95 % profile likelihood | "
             "logistic width | lifetime fit: theta_c (95 %) | p (95 %) | t0 (s, 95 %) | "
             "Weibull shape k (95 %) | CPU (h) | the same at 60 seeds (h) |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for key, g in num["groups"].items():
        s, f = g["share_fit"], g["lifetime_fit"]
        fit = ("(" + f["error"] + ")", "-", "-", "-") if "error" in f else (
            _interval(f, "theta_c", ".4g"), _interval(f, "p", ".3g"), _interval(f, "t0", ".3g"),
            _interval(f, "k", ".2f"))
        lines.append(f"| {key} | {g['runs']} | {g['thetas']} | {_interval(s, 'theta_50', '.4f')}"
                     f" | {_profile(g['profile'])} | {_interval(s, 'width', '.4f')} | {fit[0]} | "
                     f"{fit[1]} | {fit[2]} | "
                     f"{fit[3]} | "
                     f"{g['cpu_hours']:.2f} ({g['runs_timed']} runs timed) | "
                     + (f"{g['cpu_hours_full']:.1f} ({g['thetas_timed']} theta)"
                        if math.isfinite(g["cpu_hours_full"]) else "-") + " |")
    lines += ["", "theta_50: a logistic curve fitted to the outcomes (alive at the cap or not) "
              "by maximum likelihood, 95 % interval from 200 bootstrap resamples of the runs "
              "per theta, and beside it the profile-likelihood interval "
              "(survival.profile_interval, honest for few runs per theta; the one "
              "docs/results.md quotes). Lifetime fit: t_s = t0 [theta/(theta_c - theta)]^p is the mean "
              "lifetime; the lifetimes at each theta are Weibull of one shape k (k = 1: "
              "exponential, memoryless), censored at the cap; maximum likelihood, intervals "
              "from 200 bootstrap resamples of the runs per theta. The cost at 60 seeds: 60 "
              "runs at each theta that has timed runs, at their mean CPU time (the 2-s start "
              "runs of the saltating states not counted).", ""]
    for key, g in num["groups"].items():
        f = g["lifetime_fit"]
        if "error" in f:
            continue
        lines += [f"How the fit ({key}) meets the data: the Kaplan-Meier median against the "
                  "fitted law's median per theta.", "",
                  "| theta | runs | median lifetime (s, Kaplan-Meier) | fitted law's median (s) |",
                  "|---|---|---|---|"]
        law, start = key.split("/")
        for t in num["table"]:
            if (t["law"], t["start"]) == (law, start):
                model = float(survival.weibull_median(t["theta"], f))
                km = t["median_lifetime"]
                lines.append(f"| {t['theta']:g} | {t['runs']} | "
                             + ("> cap" if km == math.inf else f"{km:.2f}") + " | "
                             + ("inf" if not math.isfinite(model) else f"{model:.2f}") + " |")
        lines.append("")
        d, e = g["divergence_test"], f["exponential"]
        lines += [f"Does it diverge ({key})? The same lifetimes under a mean that grows "
                  f"without diverging, a exp(theta / b): a = {e['a']:.3g} s, b = {e['b']:.5f}, "
                  f"k = {e['k']:.2f}. Akaike's criterion, exponential minus power law: "
                  f"{d['delta_aic']:.1f} (> 0 favours the divergence); in {d['sims']} samples "
                  "drawn from the exponential law and fitted again it exceeds "
                  f"{d['null_delta_aic_95']:.1f} in 5 %: p = {d['p_value']:.2f} "
                  + ("(the data favour a divergence)." if d["p_value"] < 0.05 else
                     "(no evidence of a divergence over growth without one)."), ""]
    for law, h in num["hysteresis"].items():
        lines += [f"Hysteresis ({law} law): theta_50 from rest minus theta_50 of the saltating "
                  f"state = {h['gap']:.4f} (95 %: {h['low']:.4f} - {h['high']:.4f}; runs of "
                  "both resampled at each theta): the band where the saltating state lives "
                  "to the cap more often than a resting bed ignites (significant or not: "
                  "see the likelihood-ratio test with its power below).", ""]
    jumps = [(k, g["jump"]) for k, g in num["groups"].items() if g.get("jump")]
    if jumps:
        lines += ["## Claim 1: the flux of the first surviving runs", "",
                  "| law / start | lowest theta with two runs alive or more | q~ of its live runs | "
                  "the most a continuous onset gives there | verdict |", "|---|---|---|---|---|"]
        for k, j in jumps:
            if not math.isfinite(j["theta_1"]):
                lines.append(f"| {k} | - | - | - | not yet: runs alive at two theta at least "
                             "above one where none lived are needed |")
                continue
            lines.append(f"| {k} | {j['theta_1']:g} ({j['live_runs']} live) | "
                         f"{j['q_1']:.4f} +- {j['q_1_err']:.4f} | {j['q_allowed']:.4f} | "
                         f"{j['verdict']} |")
        lines += ["", "A continuous onset that grows no faster than linearly from the highest "
                  "theta below where no run survived, with the steepest chord of the points above "
                  "gives at most the fourth column; 'jump' when q~ exceeds it by the Student t "
                  "quantile (95 %) of its live runs times its error (the larger of their "
                  "scatter and their mean error within a run).", ""]
    if num["restarts"]["table"]:
        lines += ["## Perturbations that restart transport (perturb scene)", "",
                  "| law | theta | runs | perturbations onto a bed at rest | restarted (95 % "
                  "Wilson) |", "|---|---|---|---|---|"]
        for t in num["restarts"]["table"]:
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['kicks']} | "
                         f"{t['restarted']}/{t['kicks']} ({t['share_low']:.2f} - "
                         f"{t['share_high']:.2f}) |")
        for law, f in num["restarts"]["theta_t"].items():
            top = max(t["theta"] for t in num["restarts"]["table"] if t["law"] == law)
            none = not any(t["restarted"] for t in num["restarts"]["table"] if t["law"] == law)
            where = (f"above {top:g}, the grid's top (no perturbation restarted transport)"
                     if none else _interval(f, "theta_50", ".4f"))
            lines.append(f"\ntheta_t ({law} law), where half the perturbations restart "
                         f"transport: {where}.")
        lines += ["", "A perturbation (perturb_probability of the surface grains lifted by "
                  "perturb_height) onto a bed at rest restarted transport when the bed is "
                  "not at rest one perturb_period later (analysis/survival/records.py, "
                  "perturbation_outcomes).", ""]
    if num["lift"]["table"]:
        lines += ["## Ignition with aerodynamic lift (lift scene)", "",
                  "| law | theta | runs | alive at the cap (95 % Wilson) | median lifetime (s) |",
                  "|---|---|---|---|---|"]
        for t in num["lift"]["table"]:
            med = t["median_lifetime"]
            lines.append(f"| {t['law']} | {t['theta']:g} | {t['runs']} | {t['alive']}/"
                         f"{t['runs']} ({t['share_low']:.2f} - {t['share_high']:.2f}) | "
                         + ("> cap" if med == math.inf else f"{med:.2f}") + " |")
        for law, f in num["lift"]["theta_50"].items():
            lines.append(f"\ntheta_50 with lift ({law} law), where half the starts from rest "
                         f"live to the cap: {_interval(f, 'theta_50', '.4f')}.")
        lines += ["", "Started from rest as the plain runs (same beds and released grains), "
                  "with the lift force on (lift_ratio C_d; docs/model.md).", ""]
    lines += _ignition_page(num)
    lines += ["## Field thresholds (data/field_thresholds.csv)", "",
              "| site | d50 (mm) | theta_it (impact, cessation) | theta_ft (fluid, initiation) "
              "| theta_it / theta_ft |", "|---|---|---|---|---|"]
    for f in num["field"]:
        lines.append(f"| {f['site']} | {f['d50_mm']:.3f} | {f['theta_it']:.4f} +- "
                     f"{f['theta_it_err']:.4f} | {f['theta_ft']:.4f} +- {f['theta_ft_err']:.4f}"
                     f" | {f['ratio']:.3f} +- {f['ratio_err']:.3f} |")
    lines += ["", "theta = tau / ((rho_grain - rho_air) g d50), g = 9.81 m/s^2; errors from the "
              "stress fits and the spread of the samples' d50.", "", "## Figures", ""]
    lines += [f"![{n}]({n}.png)" for n in FIGURES]
    return "\n".join(lines) + "\n"


def build(records, field_csv, csv_out, readme_out, numbers_out, figures: dict,
          pool_models: bool = False, control=CONTROL, others=(), allow_shrink=False) -> dict:
    """The CSV, the page, numbers.json and the figures from the records (``pool_models``:
    pool records of different model versions, survival.read_records; ``control``: the
    folder of the hysteresis control's records, control_result; ``others``: records of
    other studies that join the CSV only, other_studies). The divergence
    test's power simulations (about a minute) are kept in power_cache.json beside
    numbers.json, keyed by the fitted laws and the design, and made again only when those
    change (the same key gives the same numbers: the seeds are fixed)."""
    every = survival.read_records(records, pool_models=pool_models)
    if not every:
        raise ConfigError(f"no per-run records in {', '.join(map(str, records))}: nothing "
                          "written; run a statistics study first (make statistics) or check "
                          "the paths")
    rows = [r for r in every if r["scene"] == "plain"]
    for r in rows:
        r["ignited"] = models.ignited(r)
    more = other_studies(others, pool_models=pool_models)
    for r in more:
        r["ignited"] = models.ignited(r)
    csv = survival.csv_text(rows + more, extra=CSV_EXTRA)
    check_pages({csv_out: csv}, allow_shrink)  # before the minute of the power simulations
    cache_path = Path(numbers_out).with_name(POWER_CACHE)
    try:
        cache = json.loads(cache_path.read_text())
    except (OSError, ValueError):
        cache = {}
    used = {}
    control = [] if control is None or not Path(control).exists() else \
        survival.read_records([control], pool_models=pool_models)
    num = numbers(every, field_csv, params=_record_parameters(records),
                  design=_saltating_design(), cache=_Recorder(cache, used),
                  control_rows=control)
    pages = {csv_out: csv, numbers_out: json.dumps(strict_json(num), indent=1) + "\n",
             readme_out: page(rows, num)}
    check_pages(pages, allow_shrink)
    write_text(cache_path, json.dumps(strict_json(used), indent=1, sort_keys=True) + "\n")
    for path, text in pages.items():
        write_text(path, text)
    shares = {tuple(k.split("/")): g["share_fit"] for k, g in num["groups"].items()}
    fits = {tuple(k.split("/")): g["lifetime_fit"] for k, g in num["groups"].items()
            if "error" not in g["lifetime_fit"]}
    survival_figures.share_vs_theta(rows, figures["share_vs_theta"], num["field"], shares,
                                    num["restarts"]["table"], num["lift"]["table"],
                                    num["ignition"])
    survival_figures.survival_curves(rows, figures["survival_curves"])
    survival_figures.lifetimes_vs_theta(rows, figures["lifetimes_vs_theta"], fits)
    survival_figures.flux_of_survivors(rows, figures["flux_of_survivors"], num["claim1"],
                                       num["flux_all"])
    survival_figures.theta50_vs_cap(num["cap"], figures["theta50_vs_cap"], fits, rows)
    survival_figures.decay_rates(num["ignition"]["decay"], figures["decay_rates"], rows)
    return num


class _Recorder(dict):
    """The power cache as divergence_powers uses it: the results found or made, each also
    put in ``used`` (what is written back: only what this build needed)."""

    def __init__(self, known, used):
        super().__init__(known)
        self.used = used

    def __contains__(self, key):
        return dict.__contains__(self, key)

    def __getitem__(self, key):
        self.used[key] = dict.__getitem__(self, key)
        return self.used[key]


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m saltation.analysis.reports.statistics",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="*", help="record files or folders holding them")
    ap.add_argument("--docs", default="docs", help="where the CSV and statistics/ go")
    ap.add_argument("--status", nargs="+", metavar="CONFIG",
                    help="only print how many records each study config has of its plan")
    ap.add_argument("--others", nargs="+", default=(), metavar="RECORDS",
                    help="records of other studies for the CSV only, each study read on its "
                         "own (e.g. studies/finite_size)")
    ap.add_argument("--pool-models", action="store_true",
                    help="pool records of different model versions (refused by default)")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the pages even where they would have fewer rows than now")
    args = ap.parse_args(argv)
    if args.status:
        print(status(args.status), end="")
        return 0
    if not args.records:
        ap.error("give the records (files or folders), or --status CONFIG...")
    docs = Path(args.docs)
    for path in (docs / "onset_statistics.csv", docs / "statistics" / "README.md"):
        check_writable(path, "statistics report's file")  # one of each folder, first
    build(args.records, FIELD_THRESHOLDS, docs / "onset_statistics.csv",
          docs / "statistics" / "README.md", docs / "statistics" / "numbers.json",
          {n: docs / "statistics" / f"{n}.png" for n in FIGURES}, pool_models=args.pool_models,
          others=args.others, allow_shrink=args.allow_shrink)
    print((docs / "statistics" / "README.md").read_text())
    return 0


