"""The finite-size report's figure (docs/figures/finite_size.png): theta_50 and its
width, the decay rates and the survivors' flux against the box width.
"""
from __future__ import annotations

import math
import textwrap

import numpy as np

from saltation.statistics import Z95
from saltation.analysis.reports.finite_size.read import FIXED_THETAS


Q_PANEL_TOP = 0.02  # the q~(theta) panel's right end: the widths overlap up to here


def figure(points, rates, out, sc=None, cost=(), longs=()) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.run.figures import _save

    fig, axes = plt.subplots(3, 3, figsize=(14, 11))
    (a, b, c), (d, e, f), (q, h, g) = axes
    widths = sorted({p["L"] for p in points})
    span = [r["theta"] for r in rates] or [0.0]

    rate_norm = matplotlib.colors.Normalize(min(span), max(span) if max(span) > min(span)
                                            else min(span) + 1e-3)

    def rate_colours(theta):  # one colour per theta in the decay panel (its colour bar)
        return plt.cm.viridis(rate_norm(theta))
    for start, marker in (("rest", "o"), ("saltating", "s")):
        # an edge the outcomes do not yet bound on both sides (a search's first runs) is
        # left out of the panels; the table lists it
        ps = [p for p in points if p["start"] == start and math.isfinite(p["theta_50"])
              and p.get("bounded", True)]
        if not ps:
            continue
        L = [p["L"] for p in ps]
        ta = a.errorbar(L, [p["theta_50"] for p in ps],
                   yerr=[[p["theta_50"] - p["lo"] for p in ps],
                         [p["hi"] - p["theta_50"] for p in ps]],
                   marker=marker, capsize=3, label=f"from {start}" if start == "rest"
                   else "saltating state")
        wb = b.errorbar(L, [p["w"] for p in ps], yerr=[[p["w"] - p["w_lo"] for p in ps],
                                                        [p["w_hi"] - p["w"] for p in ps]],
                        marker=marker, capsize=3, label=start)
        running = [p for p in ps if not p.get("finished", True)]
        if running:  # open markers: a search short of its precision or max_runs, a fixed
            # design short of its planned runs
            for ax, key, drawn in ((a, "theta_50", ta), (b, "w", wb)):
                ax.plot([p["L"] for p in running], [p[key] for p in running], marker,
                        ls="none", mfc="white", color=drawn.lines[0].get_color(), zorder=3,
                        label=f"{start}: still running" if ax is a else None)
        for theta in sorted({r["theta"] for r in rates if r["start"] == start}):
            rs = [r for r in rates if r["start"] == start and r["theta"] == theta
                  and math.isfinite(r["rate"]) and r["rate"] > 0]
            # no death after the delay: the rate's 95 % upper bound, a downward triangle
            zero = [r for r in rates if r["start"] == start and r["theta"] == theta
                    and r.get("counted", 1) == 0 and math.isfinite(r.get("rate_hi", math.nan))]
            if len(rs) > 1 or (rs and zero):  # 95 % intervals; rest solid, saltating dashed
                colour = rate_colours(theta)
                c.errorbar([r["L"] for r in rs], [r["rate"] for r in rs],
                           yerr=[[r["rate"] - r["rate_lo"] for r in rs],
                                 [r["rate_hi"] - r["rate"] for r in rs]],
                           marker=marker, capsize=2, ms=4, lw=0.9, color=colour,
                           ls="-" if start == "rest" else "--")
                if zero:
                    c.plot([r["L"] for r in zero], [r["rate_hi"] for r in zero], "v",
                           ls="none", mfc="white", color=colour)
    for start, marker in (("rest", "o"), ("saltating", "s")):
        ps = sorted((p for p in points if p["start"] == start), key=lambda p: p["L"])
        if not ps:
            continue
        L = [p["L"] for p in ps]
        if start == "rest":  # where the starts ignite, beside where they live to the cap
            ign = [p for p in ps if math.isfinite(p.get("ign_50", math.nan))
                   and p.get("bounded", True)]
            d.errorbar([p["L"] for p in ign], [p["ign_50"] for p in ign],
                       yerr=[[p["ign_50"] - p["ign_lo"] for p in ign],
                             [p["ign_hi"] - p["ign_50"] for p in ign]],
                       marker=marker, capsize=3, label="theta_ign,50 (half ignite)")
            live = [p for p in ps if math.isfinite(p["theta_50"]) and p.get("bounded", True)]
            d.plot([p["L"] for p in live], [p["theta_50"] for p in live], marker=marker,
                   ls=":", color="grey", label="theta_50 (half live to the cap)")
        for t in FIXED_THETAS:
            # not run at t: left out; run, with more than half alive at the cap: drawn at 10
            m = [p[f"median_{t:g}"][0] if f"median_{t:g}" in p else None for p in ps]
            e.plot(L, [math.nan if x is None else x if math.isfinite(x) else 10.0 for x in m],
                   marker=marker, label=f"{start}, theta {t:g} (10: more than half alive)")
        fq = [p for p in ps if p.get("bounded", True)]  # a step above a bounded edge
        f.errorbar([p["L"] for p in fq], [p["q_above"] for p in fq],
                   yerr=[p["q_above_err"] for p in fq], marker=marker, capsize=3, label=start)
    colour_of = {L: f"C{k}" for k, L in enumerate(widths)}  # one colour per box width
    for start, marker in (("rest", "o"), ("saltating", "s")):  # the flux at fixed theta
        for p in sorted((p for p in points if p["start"] == start), key=lambda p: p["L"]):
            qs = sorted((t, v) for t, v in p.get("q_by_theta", {}).items() if v[2] > 0)
            if qs:
                q.errorbar([t for t, _ in qs], [v[0] for _, v in qs],
                           yerr=[v[1] if math.isfinite(v[1]) else 0 for _, v in qs],
                           marker=marker, capsize=2, ms=4, lw=0.8, color=colour_of[p["L"]],
                           mfc="white" if start == "saltating" else colour_of[p["L"]])
    for group in longs:  # the long caps' survivors (the second half of their cap)
        qs = [t for t in group["table"] if t["alive"] and math.isfinite(t["q"])]
        if qs:
            q.errorbar([t["theta"] for t in qs], [t["q"] for t in qs],
                       yerr=[t["q_err"] if math.isfinite(t["q_err"]) else 0 for t in qs],
                       marker="D", ms=6, mfc="none", ls="none", capsize=2,
                       color=colour_of.get(group["L"], "k"))
    for start, ls in (("rest", "-"), ("saltating", "--")):  # the line near the edge, to
        edge = (sc or {}).get(start, {}).get("q_edge")  # the infinite box's threshold
        inf = (sc or {}).get(start, {}).get("theta_inf")
        if edge and inf and math.isfinite(edge["theta_0"]):
            lo, hi = inf["a"] - Z95 * inf["a_se"], inf["a"] + Z95 * inf["a_se"]
            q.axvspan(lo, hi, color="grey", alpha=0.12 if start == "rest" else 0.06, lw=0)
            xs = np.array([edge["theta_0"], max(edge["thetas"])])  # from where it is 0
            slope = (edge["q"] / (inf["a"] - edge["theta_0"]) if inf["a"] != edge["theta_0"]
                     else 0.0)
            q.plot(xs, slope * (xs - edge["theta_0"]), "k", ls=ls, lw=0.8)
    for state, marker in (("rest", "o"), ("saltating", "s")):  # side by side (box_cost)
        rs = sorted((r for r in cost if r["state"] == state), key=lambda r: r["n_grains"])
        if rs:
            h.plot([r["n_grains"] for r in rs], [r["cpu_s_per_s"] for r in rs], marker=marker,
                   label=f"{state}, side by side (~ grains^{rs[0]['exponent']:.2f})")
    if cost:
        g0 = min(r["n_grains"] for r in cost)
        ref = min(r["cpu_s_per_s"] for r in cost if r["n_grains"] == g0)
        gs = np.array(sorted({r["n_grains"] for r in cost}))
        h.plot(gs, ref * gs / g0, "k:", lw=1, label="linear")
    g.axis("off")
    if sc is not None:  # the verdict where people look
        text = []
        for start in ("rest", "saltating"):
            res = sc[start]
            text.append(f"from {start}: {res['verdict']}")
            # the decay rates in one line (each theta's is in docs/finite_size.md)
            rates = res["rates"]
            summary = []
            for side in ("below", "above"):
                at = [r for r in rates if r["side"] == side]
                if at:
                    summary.append(f"decay rate with L: falls at {sum(r['b_hi'] < 0 for r in at)} "
                                   f"of {len(at)} theta {side} the threshold")
            lines = [w for w in res["why"] if not w.startswith("decay rate at theta")]
            text += [line for w in lines[:1] + ["; ".join(summary)] * bool(summary) + lines[1:]
                     for line in textwrap.wrap(w, 90, initial_indent="  ",
                                               subsequent_indent="    ")]
        g.text(-0.08, 1.0, "\n".join(text), va="top", ha="left", fontsize=5.8,
               transform=g.transAxes).set_in_layout(False)  # the panels keep their size
    from matplotlib.ticker import MaxNLocator, NullFormatter, ScalarFormatter

    grains = sorted({r["n_grains"] for r in cost}) or [250]
    for ax, ticks in ((a, widths), (b, widths), (c, widths), (d, widths), (e, widths),
                      (f, widths), (h, grains)):
        ax.set_xscale("log")  # ticks at the boxes measured, in plain numbers
        ax.set_xticks(ticks)
        ax.xaxis.set_major_formatter(ScalarFormatter())
        ax.xaxis.set_minor_formatter(NullFormatter())
    for ax in (a, b, c, d, e, f):
        ax.set_xlabel("box width L (D)")
    a.set_ylabel("theta_50 (10 s cap)")
    b.set_ylabel("logistic width w (95 %)")
    b.set_yscale("log")
    c.set_ylabel("decay rate after the delay (1/s)", labelpad=1)
    c.set_yscale("log")
    d.set_ylabel("theta (from rest)")
    e.set_ylabel("median lifetime (s, Kaplan-Meier)")
    f.set_ylabel("survivors' q~ at theta_50 + 0.002")
    q.xaxis.set_major_locator(MaxNLocator(5))
    shown = [(t, v[0]) for p in points for t, v in p.get("q_by_theta", {}).items() if v[2] > 0]
    if shown and max(t for t, _ in shown) > Q_PANEL_TOP:  # the edge's neighbourhood, where
        q.set_xlim(right=Q_PANEL_TOP)                      # the widths meet
        q.set_ylim(0, 1.1 * max((x for t, x in shown if t <= Q_PANEL_TOP and math.isfinite(x)),
                                default=0.01))
    q.set_xlabel(f"theta (up to {Q_PANEL_TOP:g}: the table has the rest)")
    q.set_ylabel("survivors' q~ (runs alive at the cap)")
    h.set_yscale("log")
    h.set_xlabel("grains")
    h.set_ylabel("CPU s per simulated s (benchmarks/box_cost.py)")
    for ax in (a, b, d, e, f, h):  # (q has its own, below)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    from matplotlib.lines import Line2D

    # one legend entry per width (colour), start (marker) and kind: the curves rise from
    # lower left to upper right, the legend sits in the empty upper left
    keys = [Line2D([], [], color=colour_of[L], lw=2) for L in widths] + [
        Line2D([], [], color="k", marker="o", ls="none"),
        Line2D([], [], color="k", marker="s", mfc="white", ls="none"),
        Line2D([], [], color="k", marker="D", mfc="none", ls="none"),
        Line2D([], [], color="k", lw=0.8)]
    q.legend(keys, [f"L = {L:g} D" for L in widths] + [
        "from rest, alive at 10 s", "saltating, alive at 10 s",
        "alive at a long cap (second half)",
        "line near the edge (saltating dashed); grey: theta_50(L = inf)"],
        fontsize=5.5, loc="upper left")
    if rates:  # theta by colour (a bar), the start by line and marker
        fig.colorbar(plt.cm.ScalarMappable(norm=rate_norm, cmap="viridis"), ax=c,
                     label="theta", pad=0.01)
        c.legend([Line2D([], [], color="k", marker="o", ls="-"),
                  Line2D([], [], color="k", marker="s", ls="--"),
                  Line2D([], [], color="k", marker="v", mfc="white", ls="none")],
                 ["from rest", "saltating state", "no death after the delay (95 % bound)"],
                 fontsize=6, loc="lower left")
    fig.suptitle("The onset against the box width")
    fig.tight_layout()
    _save(fig, out)
