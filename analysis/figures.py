"""Figures of a study (PNG and PDF side by side), written atomically."""
from __future__ import annotations

import csv
import os
from pathlib import Path

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _save(fig, out):
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    for path in (out, out.with_suffix(".pdf")):
        tmp = path.with_name(path.stem + ".partial" + path.suffix)
        fig.savefig(tmp, dpi=150, bbox_inches="tight")
        os.replace(tmp, path)
    plt.close(fig)


def read_summary(path) -> list[dict]:
    with open(path) as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k, v in r.items():
            if v in ("True", "False"):
                r[k] = v == "True"
            elif k != "scene":
                r[k] = float(v)
    return rows


def flux_vs_theta(summary_csv, out):
    """Saturated dimensionless flux against the Shields number, one colour per scene."""
    rows = read_summary(summary_csv)
    fig, ax = plt.subplots(figsize=(5.5, 4))
    for scene in sorted({r["scene"] for r in rows}):
        sel = sorted((r for r in rows if r["scene"] == scene), key=lambda r: r["theta"])
        th = np.array([r["theta"] for r in sel])
        q = np.array([r["q_sat"] for r in sel])
        e = np.array([r["q_sat_err"] for r in sel])
        died = np.array([r["settled"] for r in sel], dtype=bool)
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
    runs = sorted(runs, key=lambda p: h5py.File(p, "r").attrs["theta"])
    for i, path in enumerate(runs):
        with h5py.File(path, "r") as h5:
            a = h5.attrs
            t, q = h5["flux/time"][:], h5["flux/q"][:]
            tp = h5["perturbations/time"][:]
            color = cmap(i / max(len(runs) - 1, 1))
            ax.plot(t, q, lw=0.8, color=color,
                    label=f"{a['scene']} θ={a['theta']:.3g} seed {a['seed']}")
            for x in tp:
                ax.axvline(x, color=color, ls=":", lw=0.6)
    ax.set_xlabel("time since wind-on t (s)")
    ax.set_ylabel(r"flux $q/(\rho_s\sqrt{(s-1) g D^3})$")
    ax.set_title("Flux against time (dotted: bed perturbations)")
    ax.legend(fontsize=7)
    _save(fig, out)
