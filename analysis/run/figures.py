"""Figures of a study (PNG and PDF side by side), written atomically.

The numbering follows docs/model.md (figures):
  1 snapshot, 2 flux against time, 3 onset (a: flux fit, b: branches, c: settle
  times), 4 momentum transfer and concentration, 5 wind profiles and the Bagnold
  focus, 6 wind with and without feedback at a strong wind.
"""
from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from saltation import datafile  # noqa: E402
from saltation.atomic import atomic_path  # noqa: E402
from saltation.analysis.run.results import read_summary, sustained  # noqa: E402
from saltation.readers import read_profiles, read_result  # noqa: E402


def _save(fig, out, pdf=True):
    """``fig`` to ``out`` (PNG) and, with ``pdf``, beside it as PDF, each written atomically."""
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for path in (out, out.with_suffix(".pdf")) if pdf else (out,):
        with atomic_path(path, keep_suffix=True) as tmp:
            # no creation date in the PDF: a rebuild from the same data is the same file
            fig.savefig(tmp, dpi=150, bbox_inches="tight",
                        metadata={"CreationDate": None} if path.suffix == ".pdf" else None)
    plt.close(fig)


def flux_vs_theta(summary_csv, out):
    """Saturated dimensionless flux against the Shields number, one colour per scene."""
    rows = [r for r in read_summary(summary_csv) if r.get("start", "rest") == "rest"]
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for scene in sorted({r["scene"] for r in rows}):
        sel = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["theta"])
        th = np.array([r["theta"] for r in sel])
        q = np.array([r["q_sat"] for r in sel])
        e = np.array([r["q_sat_err"] for r in sel])
        died = ~np.array([sustained(r) for r in sel], dtype=bool)
        ax.errorbar(th[~died], q[~died], yerr=np.nan_to_num(e[~died]), fmt="o", capsize=3,
                    label=f"{scene}: transport sustained")
        if died.any():
            ax.plot(th[died], q[died], "x", color="k", label=f"{scene}: transport died")
    ax.set_xlabel(r"Shields number $\theta = u_*^2/((s-1) g D)$")
    ax.set_ylabel(r"saturated flux $q_s/(\rho_s\sqrt{(s-1) g D^3})$")
    ax.axhline(0, color="0.7", lw=0.8)
    ax.legend(fontsize=8)
    ax.set_title("Saturated flux across the onset")
    _save(fig, out)


def flux_vs_time(runs, out):
    """Flux against time of every run, perturbations marked."""
    fig, ax = plt.subplots(figsize=(6.5, 4))
    cmap = plt.get_cmap("viridis")
    runs = sorted((read_result(path, ["flux/time", "flux/q", "perturbations/time"],
                               attrs=["scene", "theta", "seed"]) for path in runs),
                  key=lambda h5: float(h5.attrs["theta"]))
    for i, h5 in enumerate(runs):
        a = h5.attrs
        color = cmap(i / max(len(runs) - 1, 1))
        ax.plot(h5["flux/time"], h5["flux/q"], lw=0.8, color=color,
                label=f"{a['scene']} θ={a['theta']:.3g} seed {a['seed']}")
        for x in h5["perturbations/time"]:
            ax.axvline(x, color=color, ls=":", lw=0.6)
    ax.set_xlabel("time since wind-on t (s)")
    ax.set_ylabel(r"flux $q/(\rho_s\sqrt{(s-1) g D^3})$")
    ax.set_title("Flux against time (dotted: bed perturbations)")
    ax.legend(fontsize=7)
    _save(fig, out)


# --- figure 1 --------------------------------------------------------------------------


def grain_discs(ax, x, y, d, diameter, color=None, cmap="inferno", vmax=None):
    """Discs of diameter d (m) at (x, y) (m), drawn at their true size in units of D."""
    from matplotlib.collections import EllipseCollection

    coll = EllipseCollection(d / diameter, d / diameter, 0.0, units="x",
                             offsets=np.column_stack([x, y]) / diameter,
                             offset_transform=ax.transData, edgecolors="none", cmap=cmap)
    if color is None:
        coll.set_facecolor("0.55")
    else:
        coll.set_array(np.asarray(color))
        coll.set_clim(0.0, vmax)
    ax.add_collection(coll)
    return coll


def floor_of(h5_path):
    """(x, y, d) of the floor grains of the bed a run started from (empty if the bed file
    is gone): the dump holds only the mobile grains."""
    bed = Path(str(read_result(h5_path).attrs.get("bed", "")))
    if not bed.is_file():
        return np.zeros(0), np.zeros(0), np.zeros(0)
    a = datafile.read_atoms(bed)
    f = a["type"] == datafile.FLOOR
    return a["x"][f], a["y"][f], a["diameter"][f]


def snapshot(dump_path, dt, out, diameter, frame=-1, title="", zoom=(0.0, 60.0, 15.0)):
    """Grains of one dump frame at their true size coloured by speed, on the grey floor:
    the whole box, and below it a zoom (x from zoom[0] to zoom[1], y up to zoom[2], in D)
    where single grains can be told apart."""
    from saltation.analysis.run.dump import open_dump

    u = open_dump(dump_path, dt)
    ts = u.trajectory[frame]
    xy = ts.positions[:, :2].astype(float)
    d = np.asarray(ts.data["diameter"], dtype=float)
    speed = np.hypot(ts.velocities[:, 0], ts.velocities[:, 1])
    width = float(ts.dimensions[0])
    top = max(float(xy[:, 1].max() + d.max()), 12 * diameter)
    x0, x1, ztop = zoom
    h_box, h_zoom = 10 * top / width, 10 * ztop / (x1 - x0)
    fig, axes = plt.subplots(2, 1, figsize=(10, h_box + h_zoom + 1.6),
                             gridspec_kw={"height_ratios": (h_box, h_zoom)})
    fx, fy, fd = floor_of(Path(dump_path).with_suffix(".h5"))
    vmax = max(float(speed.max()), 1e-3)
    for ax, (xa, xb, ya) in zip(axes, ((0.0, width / diameter, top / diameter),
                                       (x0, x1, ztop))):
        if fd.size:
            grain_discs(ax, fx, fy, fd, diameter)
        coll = grain_discs(ax, xy[:, 0], xy[:, 1], d, diameter, color=speed, vmax=vmax)
        ax.set_xlim(xa, xb)
        ax.set_ylim(0, ya)
        ax.set_aspect("equal")
        ax.set_ylabel("y / D")
    axes[1].set_xlabel("x / D")
    axes[1].set_title(f"zoom: x = {x0:g}-{x1:g} D (grains at true size; grey: the floor)",
                      fontsize=9)
    fig.colorbar(coll, ax=axes, label="speed (m/s)", fraction=0.02, pad=0.01)
    axes[0].set_title(title or f"t = {ts.time:.3f} s")
    _save(fig, out)


# --- figure 3 --------------------------------------------------------------------------


def onset(points_by_branch, study, out):
    """(a) flux against theta with the fit; (b) the branches; (c) settle times with the fit.

    points_by_branch: {label: output of aggregate.by_theta}; study: the numbers of
    aggregate (keys "onset", "flux_fit", "settle_fit" may be missing or NaN).
    """
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    plain = points_by_branch.get("plain from rest", [])
    ax = axes[0]
    th = np.array([p["theta"] for p in plain])
    q = np.array([p["q"] for p in plain])
    e = np.array([p["q_err"] for p in plain])
    ax.errorbar(th, q, yerr=e, fmt="o", capsize=3, label="plain, from rest")
    fit = study.get("flux_fit") or {}
    if fit.get("q0") is not None and np.isfinite(fit.get("q0", np.nan)):
        tc = fit["theta_c"]
        x = np.linspace(tc, th.max() * 1.05, 200)
        ax.plot(x, fit["q0"] + fit["A"] * (x - tc) * np.sqrt(x), "k-", lw=1,
                label=(rf"$q_0 + A(\theta-\theta_c)\theta^{{1/2}}$: $q_0$ = {fit['q0']:.4f}"
                       rf" $\pm$ {fit['q0_err']:.4f}, A = {fit['A']:.2f} $\pm$ {fit['A_err']:.2f}"))
    _flux_axes(ax, study, "(a) saturated flux")
    ax = axes[1]
    for i, (label, pts) in enumerate(points_by_branch.items()):
        if not pts:
            continue
        th = np.array([p["theta"] for p in pts])
        q = np.array([p["q"] for p in pts])
        e = np.array([p["q_err"] for p in pts])
        ax.errorbar(th * (1 + 0.01 * i), q, yerr=e, fmt="os^vD"[i % 5] + "-", ms=4,
                    capsize=2, lw=0.8, label=label)
    _flux_axes(ax, study, "(b) branches: where transport survives")
    ax = axes[2]
    st = [p for p in plain if np.isfinite(p["t_s"])]
    if st:
        ax.errorbar([p["theta"] for p in st], [p["t_s"] for p in st],
                    yerr=[0 if not np.isfinite(p["t_s_err"]) else p["t_s_err"] for p in st],
                    fmt="o", capsize=3, label="plain, mean over seeds")
    sf = study.get("settle_fit") or {}
    oc = (study.get("onset") or {}).get("plain from rest", {})
    if sf.get("t0") is not None and st:
        tc = sf["theta_c"]
        x = np.linspace(min(p["theta"] for p in st) * 0.95, tc * 0.995, 200)
        ax.plot(x, sf["t0"] * (x / (tc - x)) ** sf["p"], "k-", lw=1,
                label=rf"$t_0[\theta/(\theta_c-\theta)]^p$: $t_0$ = {sf['t0']:.3f} s, "
                      rf"p = {sf['p']:.2f} $\pm$ {sf['p_err']:.2f}")
    if np.isfinite(oc.get("theta", np.nan)):
        ax.axvline(oc["theta"], color="0.5", ls="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xlabel(r"$\theta$")
    ax.set_ylabel("settle time $t_s$ (s)")
    ax.set_title("(c) transient time below the onset")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, out)


def _flux_axes(ax, study, title):
    """Onset bracket, labels, title and legend of a flux-against-theta panel."""
    oc = (study.get("onset") or {}).get("plain from rest", {})
    if np.isfinite(oc.get("theta", np.nan)):
        ax.axvspan(oc["below"], oc["above"], color="0.85", zorder=0,
                   label=r"$\theta_c$ bracket (plain)")
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel(r"$\theta$")
    ax.set_ylabel(r"$q_s/(\rho_s\sqrt{(s-1)gD^3})$")
    ax.set_title(title)
    ax.legend(fontsize=7)


# --- figures 4 and 5 -----------------------------------------------------------------------


def _profile_files(paths):
    return sorted((read_profiles(path) for path in paths), key=lambda r: float(r["theta"]))


def momentum_transfer(profile_paths, out, diameter):
    """Momentum transfer per volume f(y) against height for several theta; concentration inset."""
    rows = _profile_files(profile_paths)
    fig, ax = plt.subplots(figsize=(6, 4.5))
    ins = ax.inset_axes([0.6, 0.45, 0.36, 0.5])
    cmap = plt.get_cmap("viridis")
    for i, r in enumerate(rows):
        c = cmap(i / max(len(rows) - 1, 1))
        rho = float(r["rho_a_u_star2"])
        ax.plot(r["f"] * diameter / rho, r["f_heights"] / diameter, color=c, lw=1,
                label=rf"$\theta$ = {float(r['theta']):.3g}")
        sel = r["concentration"] > 0
        ins.plot(r["concentration"][sel], r["grain_heights"][sel] / diameter, color=c, lw=0.8)
    ax.set_xlabel(r"momentum transfer $f D/(\rho_a u_*^2)$")
    ax.set_ylabel("height above the bed y / D")
    ax.set_ylim(-2, 30)
    ax.axvline(0, color="0.6", lw=0.6)
    # two columns, between the bed's peak of f (bottom) and the inset (top right): one
    # column of ten theta reached into the inset
    ax.legend(fontsize=7, loc="lower right", ncol=2, bbox_to_anchor=(1.0, 0.09))
    ins.set_xscale("log")
    ins.set_xlabel("concentration", fontsize=7)
    ins.set_ylabel("y / D", fontsize=7)
    ins.set_ylim(-2, 30)
    ins.tick_params(labelsize=6)
    ax.set_title("Momentum transfer from wind to grains")
    _save(fig, out)


def wind_focus(profile_paths, focus, out, diameter):
    """Modified wind profiles (seed means) for theta above the onset and their crossing."""
    from saltation.analysis.run.aggregate import focus_grid, mean_profiles

    rows = _profile_files(profile_paths)
    grid = focus_grid(diameter)
    means = mean_profiles(rows, "u", "wind_heights", grid)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    cmap = plt.get_cmap("plasma")
    for i, (theta, u) in enumerate(means.items()):
        ax.plot(u, grid * 1e3, color=cmap(i / max(len(means), 1)), lw=1,
                label=rf"$\theta$ = {theta:.3g}")
    if np.isfinite(focus.get("height", np.nan)):
        ax.axhspan((focus["height"] - focus["spread"]) * 1e3,
                   (focus["height"] + focus["spread"]) * 1e3, color="0.85", zorder=0)
        ax.axhline(focus["height"] * 1e3, color="k", ls="--", lw=0.8,
                   label=f"focus {focus['height'] * 1e3:.2f} +- {focus['spread'] * 1e3:.2f} mm")
    ax.set_yscale("log")
    ax.set_ylim(0.2 * diameter * 1e3, 60 * diameter * 1e3)
    ax.set_xlabel("wind speed u (m/s)")
    ax.set_ylabel("height above the bed (mm)")
    ax.legend(fontsize=7)
    ax.set_title("Modified wind profiles and the Bagnold focus")
    _save(fig, out)


def feedback(profile_path, out, p):
    """Mean wind with feedback at a strong wind against the undisturbed log law."""
    r = _profile_files([profile_path])[0]
    D = p["diameter"]
    u_star = float(r["u_star"])
    y = r["wind_heights"]
    # the log law starts at the grain surface, which lies below h0 by this much
    shift = float(r["h0_mean"]) - float(r["origin_mean"])
    z = np.linspace(1.01 * p["roughness"] * D, y.max() + shift, 400)
    fig, ax = plt.subplots(figsize=(5.5, 4.5))
    ax.plot(r["u"], y / D, "C0-", label="with feedback (time mean)")
    ax.plot(u_star / p["von_karman"] * np.log(z / (p["roughness"] * D)), (z - shift) / D,
            "k--", label="without feedback: log law")
    ax.set_yscale("log")
    ax.set_ylim(0.05, y.max() / D)
    ax.set_xlabel("wind speed u (m/s)")
    ax.set_ylabel("height above the bed y / D")
    ax.set_title(f"u* = {u_star:.2f} m/s (theta = {float(r['theta']):.3f})")
    ax.legend(fontsize=8)
    _save(fig, out)
