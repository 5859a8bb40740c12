"""The figures of the onset statistics (issue 12; analysis/survival/records.py has the numbers):
the share of runs alive at the cap against theta, the survival curves S(t), the
lifetimes against theta with the fit of the letter's divergence, and the flux of the
runs that survive. Each is written as PNG and PDF; a footer says what it is made of."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from saltation.analysis import survival
from saltation.analysis.survival import models as survival_models  # noqa: E402
from saltation.analysis.run.figures import _save  # noqa: E402

# one colour per contact law, one marker per start
COLOURS = {"normal": "tab:blue", "letter": "tab:orange"}
MARKERS = {"rest": ("o", "from rest"), "saltating": ("s", "from the saltating state")}


def footer(rows) -> str:
    """What a figure is made of: runs, seeds per point, caps and CPU time."""
    if not rows:
        return "no runs yet"
    groups = {}
    for r in rows:
        groups.setdefault((r["law"], r["start"], r["theta"]), []).append(r)
    n = [len(g) for g in groups.values()]
    caps = sorted({r["cap"] for r in rows})
    cpu = [r["wall_time"] for r in rows if math.isfinite(r["wall_time"])]
    return (f"{len(rows)} runs, {min(n)}-{max(n)} seeds per point, cap "
            f"{', '.join(f'{c:g}' for c in caps)} s; CPU {sum(cpu) / 3600:.1f} h "
            f"({len(cpu)} runs timed)")


def _series(table, law, start):
    return [t for t in table if t["law"] == law and t["start"] == start]


def _caption(fig, rows):
    fig.text(0.01, -0.02, footer(rows), fontsize=7, ha="left", va="top", color="0.3")


def share_vs_theta(rows, out, field=None, shares=None, restarts=None, lift=None,
                   ignition=None):
    """Share of runs alive at the cap (95 % Wilson intervals) against theta, per law and
    start; the logistic midpoints of ``shares`` ({(law, start): fit_share}) as horizontal
    bars at 1/2; the share of perturbations that restart transport (``restarts``:
    survival.restart_table) as triangles; the share of starts from rest with lift alive
    at the cap (``lift``: survival.per_theta of the lift scene) as diamonds; the share of
    starts from rest that ignite (``ignition``: reports.statistics.ignition_and_decay) as
    downward triangles in a panel above, with its midpoint theta_ign,50; the field sites'
    impact and fluid thresholds (``field``) as a band."""
    table = survival.per_theta(rows)
    if ignition:
        fig, (top, ax) = plt.subplots(2, 1, figsize=(6.4, 5.8), sharex=True,
                                      gridspec_kw={"height_ratios": [1, 1.6]})
    else:
        fig, ax = plt.subplots(figsize=(6.4, 4.0))
        top = None
    for panel in [p for p in (top, ax) if p is not None]:
        for i, f in enumerate(field or []):
            panel.axvspan(f["theta_it"], f["theta_ft"], color="0.8", alpha=0.25, lw=0,
                          label="field: impact to fluid threshold (3 sites)"
                          if i == 0 and panel is ax else None)
    for law in COLOURS:
        for start, (marker, name) in MARKERS.items():
            s = _series(table, law, start)
            if not s:
                continue
            th = np.array([t["theta"] for t in s])
            sh = np.array([t["share"] for t in s])
            err = np.array([[t["share"] - t["share_low"] for t in s],
                            [t["share_high"] - t["share"] for t in s]])
            ax.errorbar(th, sh, yerr=err, marker=marker, ms=5, capsize=2, color=COLOURS[law],
                        mfc=COLOURS[law] if start == "rest" else "white", lw=1,
                        label=f"{law} law, {name}")
            fit = (shares or {}).get((law, start))
            if fit and math.isfinite(fit["theta_50"]):
                ax.errorbar([fit["theta_50"]], [0.5], xerr=[[fit["theta_50"] - fit["theta_50_low"]],
                            [fit["theta_50_high"] - fit["theta_50"]]], color=COLOURS[law],
                            marker="|", ms=12, capsize=3, lw=2, alpha=0.6)
    for law in COLOURS:
        s = [t for t in (restarts or []) if t["law"] == law]
        if s:
            ax.errorbar([t["theta"] for t in s], [t["share"] for t in s],
                        yerr=[[t["share"] - t["share_low"] for t in s],
                              [t["share_high"] - t["share"] for t in s]], marker="^",
                        color=COLOURS[law], ls=":", lw=1, capsize=2,
                        label=f"{law} law: perturbations that restart transport")
        s = [t for t in (lift or []) if t["law"] == law]
        if s:
            ax.errorbar([t["theta"] for t in s], [t["share"] for t in s],
                        yerr=[[t["share"] - t["share_low"] for t in s],
                              [t["share_high"] - t["share"] for t in s]], marker="D", ms=4,
                        color=COLOURS[law], ls="--", lw=1, capsize=2,
                        label=f"{law} law, from rest with lift")
    for law in COLOURS:
        s = [t for t in (ignition or {}).get("table", []) if t["law"] == law]
        if s:
            top.errorbar([t["theta"] for t in s], [t["share"] for t in s],
                         yerr=[[t["share"] - t["share_low"] for t in s],
                               [t["share_high"] - t["share"] for t in s]], marker="v", ms=5,
                         color=COLOURS[law], lw=1, capsize=2,
                         label=f"{law} law, from rest")
            fit = ignition["fits"][law]["theta_ign_50"]
            if math.isfinite(fit["theta_50"]):
                top.errorbar([fit["theta_50"]], [0.5], xerr=[[fit["theta_50"] - fit["low"]],
                             [fit["high"] - fit["theta_50"]]], color=COLOURS[law], marker="|",
                             ms=12, capsize=3, lw=2, alpha=0.6)
    if top is not None:
        top.set_ylabel(f"ignited: alive after\n{ignition['ignition_time']:g} s", fontsize=9)
        top.set_ylim(-0.03, 1.03)
        top.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
        top.set_title("Ignition from rest (above), transport alive at the cap (below)",
                      fontsize=10)
    ax.set_xlabel(r"Shields number $\theta$")
    ax.set_ylabel("share of runs alive at the cap")
    ax.set_ylim(-0.03, 1.03)
    # beside the axes: the curves fill the whole width near the onset
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
    if top is None:
        ax.set_title("Ignition from rest and survival of the saltating state", fontsize=10)
    _caption(fig, rows)
    _save(fig, out)


def survival_curves(rows, out):
    """Kaplan-Meier S(t) per theta, one panel per (law, start)."""
    keys = [(law, start) for law in COLOURS for start in MARKERS
            if any(r["law"] == law and r["start"] == start for r in rows)]
    fig, axes = plt.subplots(1, max(len(keys), 1), figsize=(4.2 * max(len(keys), 1), 3.6),
                             sharey=True, squeeze=False)
    cmap = plt.get_cmap("viridis")
    for ax, (law, start) in zip(axes[0], keys):
        sel = [r for r in rows if r["law"] == law and r["start"] == start]
        thetas = sorted({r["theta"] for r in sel})
        for i, theta in enumerate(thetas):
            g = [r for r in sel if r["theta"] == theta]
            life = np.array([r["lifetime"] for r in g])
            died = np.array([r["outcome"] == "died" for r in g])
            colour = cmap(i / max(len(thetas) - 1, 1))
            if died.any():
                sf = survival.survival_curve(life, died)
                t = np.r_[0.0, sf.quantiles, life.max()]
                s = np.r_[1.0, sf.probabilities, sf.probabilities[-1]]
            else:
                t, s = np.array([0.0, life.max()]), np.array([1.0, 1.0])
            ax.step(t, s, where="post", color=colour, lw=1.3, label=f"{theta:g} ({len(g)})")
        ax.set_xlabel("time t (s)")
        ax.set_title(f"{law} law, {MARKERS[start][1]}", fontsize=9)
        ax.legend(title=r"$\theta$ (runs)", fontsize=6, title_fontsize=7, ncol=2)
    axes[0][0].set_ylabel("S(t): share of runs with transport alive")
    _caption(fig, rows)
    _save(fig, out)


def lifetimes_vs_theta(rows, out, fits=None):
    """The median lifetime (95 % interval) of each (law, start) against theta, the mean
    death time of the runs from rest that died, and the fits of t_s = t0 [theta /
    (theta_c - theta)]^p (``fits``: {(law, start): fit_divergence}) drawn as the median
    of its Weibull lifetimes."""
    table = survival.per_theta(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    cap = max((r["cap"] for r in rows), default=10.0)
    for law in COLOURS:
        for start, (marker, name) in MARKERS.items():
            s = _series(table, law, start)
            if not s:
                continue
            c = COLOURS[law]
            fin = [t for t in s if math.isfinite(t["median_lifetime"])]
            if fin:
                th = np.array([t["theta"] for t in fin])
                med = np.array([t["median_lifetime"] for t in fin])
                lo = np.array([t["median_low"] for t in fin])
                # an open upper limit (beyond the longest time seen) is drawn up to that
                # time, with an arrow
                longest = np.array([max(r["lifetime"] for r in rows if (r["law"], r["start"],
                                    r["theta"]) == (law, start, t["theta"])) for t in fin])
                open_ = np.array([not math.isfinite(t["median_high"]) for t in fin])
                hi = np.where(open_, longest, [t["median_high"] for t in fin])
                ax.errorbar(th, med, yerr=[med - lo, hi - med], marker=marker, color=c,
                            mfc=c if start == "rest" else "white", capsize=2, lw=0,
                            elinewidth=1, label=f"{law}, {name}: median lifetime")
                if open_.any():
                    ax.scatter(th[open_], hi[open_], marker=2, color=c, s=30)
            beyond = [t["theta"] for t in s if not math.isfinite(t["median_lifetime"])]
            if beyond:
                ax.scatter(beyond, [cap * 1.25] * len(beyond), marker="^", color=c,
                           facecolor=c if start == "rest" else "white", s=25)
            if start == "rest":
                d = [t for t in s if t["died"] > 0]
                if d:
                    ax.errorbar([t["theta"] for t in d], [t["mean_death"] for t in d],
                                yerr=[np.nan_to_num(t["mean_death_err"]) for t in d],
                                marker="x", color=c, lw=0, elinewidth=1, capsize=2,
                                label=f"{law}, from rest: mean death time of the runs that died")
            fit = (fits or {}).get((law, start))
            if fit:
                # up to theta_c, or a little beyond the data where theta_c lies far off
                # (an unconstrained fit must not stretch the axis)
                top = max(r["theta"] for r in rows) + 0.002
                th = np.linspace(min(t["theta"] for t in s), min(fit["theta_c"] * 0.9995, top),
                                 200)
                ax.plot(th, survival.weibull_median(th, fit), color=c, lw=1,
                    ls="-" if start == "saltating" else ":",
                    label=rf"fit, {law}, {name}: $\theta_c$ = {fit['theta_c']:.4f}, p = {fit['p']:.2f}")
                if fit["theta_c"] <= top:
                    ax.axvline(fit["theta_c"], color=c, lw=0.6, ls="--")
                e = fit.get("exponential")
                if e:  # the growth without divergence it is tested against, as a median
                    th = np.linspace(min(t["theta"] for t in s), max(t["theta"] for t in s),
                                     100)
                    ax.plot(th, survival.median_of_weibull(
                                survival.exponential_model(th, e["a"], e["b"]), e["k"]),
                            color=c, lw=1, ls="-.", alpha=0.7,
                            label=rf"no divergence, {law}, {name}: a exp($\theta$/b), "
                                  f"b = {e['b']:.5f}")
    ax.axhline(cap, color="0.5", lw=0.8, ls="--")
    ax.text(ax.get_xlim()[0], cap * 1.08, f"cap {cap:g} s (triangles: median beyond it; "
            "ticks: an upper limit open beyond the longest lifetime seen)", fontsize=6,
            color="0.4")
    ax.set_yscale("log")
    ax.set_ylim(0.03, cap * 2.5)
    ax.set_xlabel(r"Shields number $\theta$")
    ax.set_ylabel("lifetime of transport (s)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    _caption(fig, rows)
    _save(fig, out)


def flux_of_survivors(rows, out, claim1=None, flux_all=None):
    """Mean saturated flux q~ of the runs alive at the cap (standard error over runs)
    against theta, per law and start, with the continuous onsets fitted to them
    (``claim1``: reports.statistics.claim1, linear dashed, square root dotted, from the
    rest and saltating starts); the mean flux over all runs, dead ones as zero
    (``flux_all``: reports.statistics.mean_flux_all), as faint lines; on the right axis the
    same flux as the grains in flight times their mean speed (m/s)."""
    table = survival.per_theta(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    for law in COLOURS:
        for start, (marker, name) in MARKERS.items():
            s = [t for t in _series(table, law, start) if t["alive"] > 0]
            if not s:
                continue
            c = COLOURS[law]
            ax.errorbar([t["theta"] for t in s], [t["q_alive"] for t in s],
                        yerr=[np.nan_to_num(t["q_alive_err"]) for t in s], marker=marker,
                        color=c, mfc=c if start == "rest" else "white", capsize=2, lw=1,
                        label=f"{law} law, {name}")
            for t in s:
                ax.annotate(str(t["alive"]), (t["theta"], t["q_alive"]), fontsize=6,
                            xytext=(3, 3), textcoords="offset points", color=c)
            shape = ((claim1 or {}).get(f"{law}/{start}") or {}).get("shape")
            if shape and start == "rest":
                top = max(t["theta"] for t in s)
                for form, beta, ls in (("linear", 1.0, "--"), ("sqrt", 0.5, ":")):
                    f = shape[form]
                    tc, A = ((shape["theta_below"], f["A_held"]) if f["held"]
                             else (f["theta_c"], f["A"]))
                    th = np.linspace(tc, top, 100)
                    ax.plot(th, A * (th - tc) ** beta, color=c, ls=ls, lw=0.9, alpha=0.8,
                            label=f"{law}, from rest: {'linear' if beta == 1 else 'square-root'}"
                                  rf" onset from $\theta_c$ = {tc:.4f}")
            a = [t for t in (flux_all or []) if (t["law"], t["start"]) == (law, start)]
            if a:
                ax.plot([t["theta"] for t in a], [t["q_all"] for t in a], color=c, lw=2.5,
                        alpha=0.15 if start == "rest" else 0.1,
                        label=f"{law} law, {name}: mean over all runs (dead = 0)")
    ax.set_xlabel(r"Shields number $\theta$")
    ax.set_ylabel(r"saturated flux $\tilde q$ of the runs alive at the cap")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.16, 1.0), frameon=False)
    flights = [x for c in (claim1 or {}).values() for x in c.get("flight", [])]
    if flights:
        per_q = flights[0]["speed_sum"] / flights[0]["q"]  # the same factor for every run
        right = ax.secondary_yaxis("right", functions=(lambda q: q * per_q,
                                                       lambda v: v / per_q))
        right.set_ylabel("grains in flight x their speed (m/s)", fontsize=8)
    ax.set_title("Flux of surviving runs (numbers: runs alive)", fontsize=10)
    _caption(fig, rows)
    _save(fig, out)


def theta50_vs_cap(cap, out, fits=None, rows=None):
    """theta_50 (95 % profile-likelihood interval) against the cap T at which the runs are
    read (``cap``: reports.statistics.cap_dependence), per law and runs (from rest, the
    ignited starts, the saltating states); for the saltating states with a lifetime fit
    (``fits``: {(law, start): fit_divergence}) the theta where the fitted power law's and
    exponential law's median lifetimes are T: the first tends to theta_c, the second grows
    as b ln T."""
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    styles = {"rest": ("o", "from rest", 0.0), "ignited": ("v", "ignited starts", 0.03),
              "saltating": ("s", "saltating state", -0.03)}
    for key, series in cap.items():
        law, kind = key.split("/")
        marker, name, shift = styles[kind]
        c = COLOURS.get(law, "k")
        # an interval open at an end is an extrapolation beyond the thetas run: left out
        ok = [x for x in series if math.isfinite(x["theta_50"])
              and not (x["open_low"] or x["open_high"])]
        if not ok:
            continue
        T = np.array([x["cap"] for x in ok]) * 10 ** shift  # apart, to read the bars
        mid = np.array([x["theta_50"] for x in ok])
        ax.errorbar(T, mid, yerr=[mid - [x["low"] for x in ok], [x["high"] for x in ok] - mid],
                    marker=marker, color=c, mfc="white" if kind == "saltating" else c,
                    capsize=2, lw=1, ls="-" if kind != "ignited" else ":",
                    label=f"{law} law, {name}")
    T = np.geomspace(0.5, 1000, 120)
    for (law, start), fit in (fits or {}).items():
        if start != "saltating":
            continue
        c = COLOURS.get(law, "k")
        power = [survival_models.theta_at_median(x, "power", fit) for x in T]
        expo = [survival_models.theta_at_median(x, "exponential", fit) for x in T]
        ax.plot(T, power, color=c, lw=0.8, ls="--", alpha=0.7,
                label=rf"{law}, saltating: fitted power law ($\theta_c$ = "
                      f"{fit['theta_c']:.4f})")
        ax.plot(T, expo, color=c, lw=0.8, ls="-.", alpha=0.7,
                label=f"{law}, saltating: fitted exponential law")
    ax.set_xscale("log")
    ax.set_xlabel("T: the time at which runs are read (the cap), s")
    ax.set_ylabel(r"$\theta_{50}$: half the runs carry transport at T")
    shown = [x for s in cap.values() for x in s if math.isfinite(x["theta_50"])
             and not (x["open_low"] or x["open_high"])]
    top = max((x["high"] for x in shown), default=0.02)
    low = min((x["low"] for x in shown), default=0.01)
    ax.set_ylim(low - 0.001, top + 0.004)
    longest = max((x["cap"] for s in cap.values() for x in s), default=None)
    if longest:
        ax.axvspan(longest * 1.2, 1000, color="0.93", lw=0, label="beyond the longest cap run")
    if ax.get_legend_handles_labels()[0]:  # (a study with no fit yet has nothing to list)
        ax.legend(fontsize=6, loc="upper left", bbox_to_anchor=(1.01, 1.0), frameon=False)
    ax.set_title(r"$\theta_{50}$ depends on the cap: a lifetime, not a threshold", fontsize=10)
    if rows:
        _caption(fig, rows)
    _save(fig, out)


def decay_rates(decay, out, rows=None):
    """The decay rate of transport (the constant hazard after the delay, exact 95 %
    intervals) against theta for the ignited starts and the saltating states of each law
    (``decay``: reports.statistics.ignition_and_decay's rows), and beneath it the delay."""
    fig, (ax, bx) = plt.subplots(2, 1, figsize=(6.4, 5.2), sharex=True,
                                 gridspec_kw={"height_ratios": [2.2, 1]})
    styles = {"ignited": ("v", "ignited starts from rest", -0.00008),
              "saltating": ("s", "saltating state", 0.00008)}
    for law in COLOURS:
        for kind, (marker, name, shift) in styles.items():
            s = [t for t in decay if (t["law"], t["kind"]) == (law, kind) and t["deaths"] > 0]
            if not s:
                continue
            c = COLOURS[law]
            th = np.array([t["theta"] for t in s]) + shift
            r = np.array([t["rate"] for t in s])
            ax.errorbar(th, r, yerr=[r - [t["rate_low"] for t in s],
                                     [t["rate_high"] for t in s] - r], marker=marker, color=c,
                        mfc="white" if kind == "saltating" else c, capsize=2, lw=1,
                        label=f"{law} law, {name}")
            bx.plot(th, [t["delay"] for t in s], marker=marker, color=c, lw=1,
                    mfc="white" if kind == "saltating" else c)
    ax.set_yscale("log")
    ax.set_ylabel("decay rate r after the delay (1/s)")
    if ax.get_legend_handles_labels()[0]:
        ax.legend(fontsize=7)
    ax.set_title("Decay of transport: a delay d, then a constant hazard r", fontsize=10)
    bx.set_ylabel("delay d (s)")
    bx.set_xlabel(r"Shields number $\theta$")
    if rows:
        _caption(fig, rows)
    _save(fig, out)
