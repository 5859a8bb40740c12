"""The flux-law report's figures (docs/figures/flux_law*.png): the saturated flux with the
fitted laws and their residuals, bed depletion, the profiles over seeds and the field site.
"""
from __future__ import annotations

import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from saltation.analysis.reports.flux_law.read import (DEFAULT_GRAINS, DEPLETION_THETAS,
                                                         FIELD_SITE, _u_star_of, parameters_of)
from saltation.analysis.reports.flux_law.fit import FORMULAS, LAWS, RANGES
from saltation.analysis.reports.flux_law.profiles import profile_bands


def figures(r: dict, folder: Path) -> list[Path]:
    """flux_law.png (the laws and residuals: figure 3a), flux_law_depletion.png,
    flux_law_profiles.png (claims 5 and 6 with bands: figures 4 and 5), flux_law_laws.png
    (figure 7: the flux in kg/(m s) beside the measured-flux laws) and flux_law_field.png
    (the Oceano site's measured Q against tau beside the model's)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation import physics
    from saltation.analysis.reports import field as field_data

    folder.mkdir(parents=True, exist_ok=True)
    made = []
    pts = [p for p in r["points"] if p["alive"] > 0]
    fig, (ax, axr) = plt.subplots(2, 1, figsize=(6, 6.5), sharex=True,
                                  gridspec_kw={"height_ratios": [3, 1.3]})
    if pts:
        th = np.array([p["theta"] for p in pts])
        for n in sorted({p["n_grains"] for p in pts}):
            mine = [p for p in pts if p["n_grains"] == n]
            ax.errorbar([p["theta"] for p in mine], [p["q"] for p in mine],
                        yerr=[p["q_err"] for p in mine], fmt="o" if n == DEFAULT_GRAINS
                        else "s", color="k", mfc="k" if n == DEFAULT_GRAINS else "w",
                        label=f"seed means (live runs), {n} grains")
        grid = np.linspace(th.min(), th.max(), 200)
        whole = [f for f in r["comparison"] if f["range"] == RANGES[0]]
        for f, colour in zip(whole, ("C0", "C3", "C1", "C2")):
            fun = r.get("laws", LAWS)[f["law"]][0]
            ax.plot(grid, fun(grid, *f["params"].values()), color=colour,
                    label=f"{FORMULAS[f['law']]} (delta AIC {f['delta_aic']:.1f})")
            axr.plot(f["theta"], 100 * np.array(f["residuals"]), "o-", color=colour, ms=3)
    ax.set_ylabel("saturated flux q~")
    ax.legend(fontsize=7)
    ax.set_title("Saturated flux with seeds: the laws")
    axr.axhline(0, color="grey", lw=0.5)
    axr.set_xlabel("theta")
    axr.set_ylabel("residual (%)")
    made.append(_save(fig, folder / "flux_law.png"))

    fig, axes = plt.subplots(1, len(DEPLETION_THETAS), figsize=(3 * len(DEPLETION_THETAS), 3.2),
                             sharey=True)
    for ax, theta in zip(axes, DEPLETION_THETAS):
        for n, records in sorted(r["depletion_records"].items()):
            for k, rec in enumerate([x for x in records if math.isclose(x["theta"], theta)
                                     and x.get("bed")]):
                ax.plot(rec["bed"]["time_s"], rec["bed"]["h_grain_D"],
                        color={500: "C0", 1000: "C1", 2000: "C2"}.get(n, "k"), lw=0.8,
                        label=f"{n} grains" if k == 0 else None)
        ax.set_title(f"theta = {theta:g}")
        ax.set_xlabel("time (s)")
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    axes[0].set_ylabel("grain surface h_g (D)")
    made.append(_save(fig, folder / "flux_law_depletion.png"))

    fig, (axf, axc, axu) = plt.subplots(1, 3, figsize=(14, 4.2))
    sat = r["saturated_records"]
    grid = np.linspace(0.0, 30.0, 301)
    thetas = [p["theta"] for p in r["points"]]
    colour_of = dict(zip(thetas, plt.cm.viridis(np.linspace(0, 1, max(len(thetas), 1)))))
    law = r["law_records"]
    for th, (m, s, n) in profile_bands(law, "f_D_over_stress", "f_heights_D", grid).items():
        colour = colour_of[th]
        axf.plot(m, grid, color=colour, label=f"theta {th:g} ({n} seeds)")
        axf.fill_betweenx(grid, m - s, m + s, color=colour, alpha=0.2)
    for th, (m, s, n) in profile_bands(sat, "concentration", "grain_heights_D", grid).items():
        colour = colour_of[th]
        axc.plot(m, grid, color=colour, label=f"theta {th:g} ({n} seeds)")
        axc.fill_betweenx(grid, np.maximum(m - s, 1e-7), m + s, color=colour, alpha=0.2)
    axf.set_xlabel("momentum transfer f D / (rho_a u*^2)")
    axf.set_ylabel("height above the bed (D)")
    axf.legend(fontsize=6)
    axc.set_xscale("log")
    axc.set_xlabel("solid fraction c")
    axc.set_xlim(1e-5, 1)
    # the wind in m/s (figure 5 of the letter): the profiles for theta with live runs and
    # their focus
    live = [x for x in law if x["outcome"] == "alive" and x.get("profiles")]
    by = defaultdict(list)
    for x in live:
        by[float(x["theta"])].append(np.interp(grid, x["profiles"]["wind_heights_D"],
                                               x["profiles"]["u_over_u_star"]) * _u_star_of(x))
    for th, us in sorted(by.items()):
        colour = colour_of[th]
        m = np.mean(us, axis=0)
        sd = np.std(us, axis=0, ddof=1) if len(us) > 1 else np.zeros_like(m)
        axu.plot(m, grid, color=colour, label=f"theta {th:g}")
        axu.fill_betweenx(grid, m - sd, m + sd, color=colour, alpha=0.2)
    fo = r["focus"]
    if math.isfinite(fo.get("height_mm", math.nan)):
        d_mm = sat[0]["parameters"]["diameter"] * 1e3
        axu.axhline(fo["height_mm"] / d_mm, color="k", ls="--", lw=0.8,
                    label=f"focus {fo['height_mm']:.2f} mm")
        axu.axhspan(fo["low_mm"] / d_mm, fo["high_mm"] / d_mm, color="k", alpha=0.08)
    axu.set_xlabel("wind u (m/s)")
    axu.legend(fontsize=6)
    fig.suptitle("Claims 5 and 6: seed means, bands one standard deviation")
    made.append(_save(fig, folder / "flux_law_profiles.png"))

    # figure 7 of docs/model.md from the seeds: our grains' flux in kg/(m s) beside the
    # measured-flux laws of data/flux_laws.csv
    if pts and sat:
        par = parameters_of(sat[0])
        rows = [{"scene": "plain, seed means", "q_sat": p["q"], "q_sat_err": p["q_err"],
                 "u_star": physics.u_star_from_theta(p["theta"], par)} for p in pts]
        field_data.comparison_figure(rows, par, folder / "flux_law_laws.png")
        made.append(folder / "flux_law_laws.png")

    fig, ax = plt.subplots(figsize=(6, 4.2))
    bins = field_data.flux_bins()[FIELD_SITE]
    ax.errorbar(bins["tau_Pa"], bins["Q_g_m_s"], xerr=bins["tau_err_Pa"],
                yerr=bins["Q_err_g_m_s"], fmt="s", ms=3, color="grey",
                label=f"{FIELD_SITE}: measured (Martin & Kok, 30-min bins)")
    fits = field_data.flux_fits()[FIELD_SITE]
    ax.axvline(fits["tau_it_lin_Pa"], color="grey", ls=":", label="site's tau_it (linear law)")
    if r["field"]:
        ax.errorbar([p["tau_Pa"] for p in r["field"]], [p["Q_g_m_s"] for p in r["field"]],
                    yerr=[0 if not math.isfinite(p["Q_err_g_m_s"]) else p["Q_err_g_m_s"]
                          for p in r["field"]], fmt="o", color="C3",
                    label="model at d = 0.40 mm (seed means)")
    lf = r.get("field_fit") or {}
    if lf:
        grid = np.linspace(lf["tau_it_Pa"], lf["tau_range_Pa"][1], 50)
        ax.plot(grid, lf["C"] * (grid - lf["tau_it_Pa"]), color="C3", lw=0.8,
                label=f"model: C (tau - tau_it), tau_it = {lf['tau_it_Pa']:.3f} Pa")
    if "tau_Pa" in r["field_threshold"]:
        ft = r["field_threshold"]
        ax.axvspan(ft["tau_low_Pa"], ft["tau_high_Pa"], color="C3", alpha=0.15,
                   label="model: saltating state's theta_50")
    ax.set_xlabel("shear stress tau (Pa)")
    ax.set_ylabel("saltation flux Q (g/(m s))")
    ax.legend(fontsize=7)
    ax.set_title(f"{FIELD_SITE}: measured and simulated flux")
    made.append(_save(fig, folder / "flux_law_field.png"))
    return made


def _save(fig, out: Path) -> Path:
    from saltation.analysis.run.figures import _save as save

    fig.tight_layout()
    save(fig, out, pdf=False)
    return out
