"""Saturated flux against wall time when the numerical settings change (issue 4, item 1).

Every variant continues the same saltating states (theta = 0.1, three seeds, after
0.4 s of saltation from rest) for `--duration` s; q_sat is the mean of q~ after the
first 0.2 s, its error from 8 blocks. The reference is the stiffest, finest
setting (contact_time 2e-5 s, dt_fraction 0.02, callback every step, N = 100,
slab 0.25 D). The deviation of a variant is measured against the reference of
the same seed; the seed-to-seed spread of the default setting says how large
a deviation must be to mean something. Results are cached in
results/benchmarks_work/flux/ (a killed benchmark resumes).

    python benchmarks/flux_accuracy.py [--seeds 1 2 3] [--duration 1.2]
"""
from __future__ import annotations

import argparse
import json
import math

import h5py
import numpy as np

from common import DOCS, WORK, median, saltating_state, sh, table, write_doc

from saltation import parameters
from saltation.analysis.results import saturated_flux

REFERENCE = {"contact_time": 2e-5, "dt_fraction": 0.02, "callback_interval": 1,
             "wind_update_interval": 100, "slab_height": 0.25}
# (parameter, values); each variant changes one parameter of the defaults
SWEEPS = [
    ("dt_fraction", [0.02, 0.1]),
    ("contact_time", [2e-5, 5e-5]),
    ("callback_interval", [1, 10, 50]),
    ("wind_update_interval", [100, 2000]),
    ("slab_height", [0.25, 1.0]),
]
# every run names all five settings, so a later change of a default does not mix results
DEFAULTS = {k: parameters.BY_NAME[k].default for k in REFERENCE}


def variants():
    out = [("default", dict(DEFAULTS)), ("reference", dict(REFERENCE))]
    for name, values in SWEEPS:
        for v in values:
            ov = dict(DEFAULTS, **{name: v})
            if name == "callback_interval" and 500 % v:
                ov["wind_update_interval"] = 500 // v * v
            out.append((f"{name} = {v:g}", ov))
    return out


def run_variant(label, overrides, seed, duration):
    key = label.replace(" = ", "_").replace(" ", "_")
    out = WORK / "flux" / f"{key}_seed{seed}.h5"
    if not out.exists():
        state = saltating_state(seed=seed)
        sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
        sh(["run", "--bed", state, "--continue", "--theta", 0.1, "--duration", duration,
            "--seed", seed, "--out", out, "--no-dump", "--quiet",
            "--set", "stop_when_settled=false", *sets])
    with h5py.File(out) as h5:
        t, q = h5["flux/time"][:], h5["flux/q"][:]
        a = dict(h5.attrs)
    keep = (duration - 0.2) / duration
    qs, err, _ = saturated_flux(t, q, steady_fraction=keep)
    return {"q": qs, "err": err, "wall_per_s": a["wall_time"] / a["duration_simulated"],
            "overlap": a["health.max_overlap"]}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--duration", type=float, default=1.2)
    args = ap.parse_args()
    res = {}
    vs = variants()
    for seed in args.seeds:
        for label, ov in vs:
            if seed != args.seeds[0] and label not in ("default", "reference"):
                continue
            print(f"seed {seed}: {label}", flush=True)
            res[(label, seed)] = run_variant(label, ov, seed, args.duration)
    s0 = args.seeds[0]
    ref = res[("reference", s0)]
    d = [res[("default", s)]["q"] for s in args.seeds]
    r = [res[("reference", s)]["q"] for s in args.seeds]
    spread = float(np.std(d, ddof=1)) if len(d) > 1 else math.nan
    rows, points = [], []
    for label, _ in vs:
        x = res[(label, s0)]
        dev = (x["q"] - ref["q"]) / ref["q"]
        dev_err = math.hypot(x["err"], ref["err"]) / ref["q"]
        rows.append([label, f"{x['q']:.4f} +- {x['err']:.4f}", f"{100 * dev:+.1f} +- "
                     f"{100 * dev_err:.1f}", f"{x['wall_per_s']:.0f}", f"{x['overlap']:.3f}"])
        points.append((label, x["wall_per_s"], dev, dev_err))
    body = table(["setting (one change from the defaults)", "q_sat (seed %d)" % s0,
                  "deviation from reference (%)", "wall s per physical s", "max overlap (d)"],
                 rows)
    body += (f"\n\nDefault over seeds {args.seeds}: q_sat = {np.mean(d):.4f}, seed-to-seed "
             f"std {spread:.4f} ({100 * spread / np.mean(d):.1f} %); reference: "
             f"{np.mean(r):.4f} (std {np.std(r, ddof=1) if len(r) > 1 else math.nan:.4f}); "
             f"mean default - reference = {100 * (np.mean(d) - np.mean(r)) / np.mean(r):+.1f} %.\n"
             f"Each run continues the state of its seed for {args.duration} s; q_sat after "
             "the first 0.2 s; errors are block-average standard errors. Wall times come "
             "from runs taken one after another while other work used the second core: read "
             "them to +-20 %; overhead.md has side-by-side per-step costs.\n\n"
             "![flux error against wall time](flux_accuracy.png)\n")
    _plot(points, DOCS / "flux_accuracy.png")
    (WORK / "flux" / "table.json").write_text(json.dumps(
        {f"{k[0]}|{k[1]}": v for k, v in res.items()}, indent=1))
    write_doc("flux_accuracy", "Saturated flux against wall time",
              "python benchmarks/flux_accuracy.py --seeds " + " ".join(map(str, args.seeds))
              + f" --duration {args.duration}", body)


def _plot(points, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, w, dev, err in points:
        ax.errorbar(w, 100 * dev, yerr=100 * err, fmt="o", capsize=3)
        ax.annotate(label, (w, 100 * dev), fontsize=7, xytext=(4, 3), textcoords="offset points")
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xscale("log")
    ax.set_xlabel("wall time per physical second (s, one core)")
    ax.set_ylabel("q_sat deviation from the reference (%)")
    ax.set_title("theta = 0.1: saturated flux error against cost")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
