"""The figures of the onset statistics (issue 12; analysis/survival.py has the numbers):
the share of runs alive at the cap against theta, the survival curves S(t), the
lifetimes against theta with the fit of the letter's divergence, and the flux of the
runs that survive. Each is written as PNG and PDF; a footer says what it is made of."""
from __future__ import annotations

import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from saltation.analysis import survival  # noqa: E402
from saltation.analysis.figures import _save  # noqa: E402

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


def share_vs_theta(rows, out, field=None, shares=None, restarts=None, lift=None):
    """Share of runs alive at the cap (95 % Wilson intervals) against theta, per law and
    start; the logistic midpoints of ``shares`` ({(law, start): fit_share}) as horizontal
    bars at 1/2; the share of perturbations that restart transport (``restarts``:
    survival.restart_table) as triangles; the share of starts from rest with lift alive
    at the cap (``lift``: survival.per_theta of the lift scene) as diamonds; the field
    sites' impact and fluid thresholds (``field``) as a band."""
    table = survival.per_theta(rows)
    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    if field:
        for i, f in enumerate(field):
            ax.axvspan(f["theta_it"], f["theta_ft"], color="0.8", alpha=0.25, lw=0,
                       label="field: impact to fluid threshold (3 sites)" if i == 0 else None)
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
    ax.set_xlabel(r"Shields number $\theta$")
    ax.set_ylabel("share of runs alive at the cap")
    ax.set_ylim(-0.03, 1.03)
    # beside the axes: the curves fill the whole width near the onset
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.02, 1.0), frameon=False)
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


def flux_of_survivors(rows, out, p_scale=None):
    """Mean saturated flux q~ of the runs alive at the cap (standard error over runs)
    against theta, per law and start."""
    table = survival.per_theta(rows)
    fig, ax = plt.subplots(figsize=(6.0, 3.8))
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
    ax.set_xlabel(r"Shields number $\theta$")
    ax.set_ylabel(r"saturated flux $\tilde q$ of the runs alive at the cap")
    ax.set_ylim(bottom=0)
    ax.legend(fontsize=7)
    ax.set_title("Flux of surviving runs (numbers: runs alive)", fontsize=10)
    _caption(fig, rows)
    _save(fig, out)
