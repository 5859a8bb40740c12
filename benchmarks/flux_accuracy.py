"""Saturated flux against wall time when the numerical settings change (issue 10, item 5).

Every setting continues the same saltating states (theta = 0.1 after 0.4 s of
saltation from rest, one per seed) at theta = 0.1 and at theta = 0.02 for
`--duration` s; q_sat is the mean of q~ after the first `--cut` s, its error from 8
blocks. The reference is the stiffest, finest setting affordable here (contact_time
2e-5 s, dt_fraction 0.05 with the restitution correction: 34 steps per contact of the
shortest pair). A setting's deviation is the ratio of its mean q_sat to the reference's,
minus one. Each mean has the larger of two standard errors: its runs' scatter over
sqrt(runs), and their block errors combined (the block errors of the intermittent flux
at theta = 0.02 came out 1.5 times too small). The two means are independent (runs of two
settings from one state part by chaos; the tables print their correlation as a check),
so a cheap setting can have more seeds than the expensive reference: for a given error
of the difference, seeds go as scatter / sqrt(cost).
Every run names all its numerical settings, so a later change of a default does not mix
results. A finished run leaves a small record (q_sat, its error, cost, settings,
versions) in studies/flux_accuracy/records/, committed: the benchmark never reruns a
run that has one, on any machine, so a long plan (1 % at theta = 0.02: `make
bench-flux-0.02`) grows across sessions; runs go `--jobs` at a time, `--only` runs some
settings, and `--max-runs N` stops after N new runs. The tables use every record of the
given theta, duration and cut, whichever command made it.

    python benchmarks/flux_accuracy.py [--thetas 0.1 0.02] [--seeds 1 2 3 4]
                                       [--duration 4.5] [--cut 0.5] [--jobs 2] [--max-runs N]
                                       [--only LABEL ...] [--doc NAME]
"""
from __future__ import annotations

import argparse
import hashlib
import json
import math
from concurrent.futures import ThreadPoolExecutor

import h5py
import numpy as np

from common import DOCS, ROOT, WORK, saltating_state, sh, table, write_doc

from saltation.atomic import atomic_path
from saltation.provenance import MODEL_VERSION, versions
from saltation.statistics import Z95, saturated_flux, weighted_line

RECORDS = ROOT / "studies" / "flux_accuracy" / "records"
BIN = 0.5  # s: the width of the binned flux series a record keeps

BASE = {"contact_time": 3e-5, "dt_fraction": 0.15, "callback_interval": 20,
        "wind_update_interval": 500, "slab_height": 0.5, "restitution_correction": True,
        "pair_backend": "plugin"}
REFERENCE = dict(BASE, contact_time=2e-5, dt_fraction=0.05)
# label: overrides of BASE (the settings compared, cheapest last)
SETTINGS = {
    "reference (t_c 2e-5 s, dt_fraction 0.05)": REFERENCE,
    "t_c 3e-5 s, dt_fraction 0.05": dict(BASE, dt_fraction=0.05),
    "t_c 3e-5 s, dt_fraction 0.1": dict(BASE, dt_fraction=0.1),
    "t_c 3e-5 s, dt_fraction 0.15": dict(BASE),
    "t_c 3e-5 s, dt_fraction 0.2": dict(BASE, dt_fraction=0.2),
    "t_c 3e-5 s, dt_fraction 0.15, uncorrected e": dict(BASE, restitution_correction=False),
    "t_c 3e-5 s, dt_fraction 0.15, callback every 40 steps": dict(
        BASE, callback_interval=40, wind_update_interval=520),
    "t_c 4e-5 s, dt_fraction 0.15": dict(BASE, contact_time=4e-5),
    "t_c 2e-5 s, dt_fraction 0.15": dict(BASE, contact_time=2e-5),
    "t_c 1e-5 s, dt_fraction 0.15": dict(BASE, contact_time=1e-5),
    "t_c 3e-5 s, dt_fraction 0.05, pair granular (the old defaults)": dict(
        BASE, dt_fraction=0.05, restitution_correction=False, pair_backend="granular"),
}
# which settings run at which theta (theta = 0.02 is the expensive one: fewer settings)
# (at 0.02, t_c 2e-5 s at the default step splits the defaults' deviation into the part of
# the contact time and the part of the step; 1e-5 s adds a third contact time at that step,
# for the flux's rigid limit t_c -> 0)
AT = {0.1: [k for k in SETTINGS if k not in ("t_c 2e-5 s, dt_fraction 0.15",
                                              "t_c 1e-5 s, dt_fraction 0.15")],
      0.02: ["reference (t_c 2e-5 s, dt_fraction 0.05)", "t_c 3e-5 s, dt_fraction 0.1",
             "t_c 3e-5 s, dt_fraction 0.15", "t_c 3e-5 s, dt_fraction 0.2",
             "t_c 2e-5 s, dt_fraction 0.15", "t_c 1e-5 s, dt_fraction 0.15"]}
# the flux's rigid limit: the settings at 0.02 that differ from BASE in the contact time only
RIGID_SERIES = [label for label in AT[0.02]
                if SETTINGS[label] == dict(BASE, contact_time=SETTINGS[label]["contact_time"])]


def key_of(overrides):
    return "_".join(f"{k}{v}" for k, v in sorted(overrides.items()))


def setting_dir(overrides, theta):
    """The folder of one setting's committed records at theta: a hash of the settings."""
    h = hashlib.sha1(json.dumps(overrides, sort_keys=True).encode()).hexdigest()[:10]
    return RECORDS / f"theta{theta}" / h


def h5_path(overrides, theta, seed, duration):
    """The run's own output (not committed; gone on another machine)."""
    return WORK / "flux" / f"theta{theta}_{key_of(overrides)}_seed{seed}_{duration}s.h5"


def record_path(overrides, theta, seed, duration, cut):
    """The committed record of one run: by theta, settings, seed, length."""
    return setting_dir(overrides, theta) / f"seed{seed}_{duration}s_cut{cut}s.json"


def run_setting(label, overrides, theta, seed, duration, cut):
    """The record of one run, running it first if it has none."""
    rec = record_path(overrides, theta, seed, duration, cut)
    if rec.exists():
        return json.loads(rec.read_text())
    out = h5_path(overrides, theta, seed, duration)
    if not out.exists():
        state = saltating_state(seed=seed)
        sets = [a for k, v in overrides.items() for a in ("--set", f"{k}={v}")]
        sh(["run", "--bed", state, "--continue", "--theta", theta, "--duration", duration,
            "--seed", seed, "--out", out, "--no-dump", "--quiet",
            "--set", "stop_when_settled=false", *sets])
    r = measure(out, cut)
    r.update(setting=label, overrides=overrides, theta=theta, seed=seed, duration=duration,
             cut=cut, versions=versions())
    _write_record(rec, r)
    print(f"recorded {rec.relative_to(ROOT)}", flush=True)
    return r


def _write_record(rec, r):
    rec.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(rec) as tmp:
        tmp.write_text(json.dumps(r, indent=1) + "\n")


def measure(path, cut):
    with h5py.File(path) as h5:
        t, q = h5["flux/time"][:], h5["flux/q"][:]
        a = dict(h5.attrs)
    keep = 1.0 - cut / float(t[-1])
    qs, err, _ = saturated_flux(t, q, steady_fraction=keep)
    # the whole series in BIN s means (the cut included), for the ensemble figure, over the
    # duration asked: the last sample lies up to half a callback step before or after it
    # (4.500028 s of 4.5 with the callback every 40 steps), which must not open a bin
    n = max(1, int(np.ceil(float(a["duration_requested"]) / BIN - 1e-6)))
    bins = [float(q[(t >= b * BIN) & (t < (b + 1) * BIN)].mean()) for b in range(n)]
    return {"q": float(qs), "err": float(err),
            "wall_per_s": float(a["wall_time"] / a["duration_simulated"]),
            "overlap": float(a["health.max_overlap"]), "q_bins": bins}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--thetas", type=float, nargs="+", default=[0.1, 0.02])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--duration", type=float, default=4.5)
    ap.add_argument("--cut", type=float, default=0.5, help="transient cut (s)")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--doc", default=None,
                    help="name of the page in docs/benchmarks/ (and of its figure); by default "
                         "flux_accuracy for a plan with theta = 0.1, else "
                         "flux_accuracy_theta<thetas> (so a theta = 0.02 plan does not "
                         "overwrite the theta = 0.1 page)")
    ap.add_argument("--max-runs", type=int, default=None,
                    help="stop after this many new runs (the tables use what exists)")
    ap.add_argument("--only", nargs="+", default=None, metavar="LABEL",
                    help="run only these settings (labels as in the tables); the tables "
                         "still show every setting of the plan")
    args = ap.parse_args()
    unknown = [o for o in args.only or [] if o not in SETTINGS]
    if unknown:
        ap.error(f"--only: no setting named {unknown}; the settings are: "
                 + "; ".join(repr(k) for k in SETTINGS))
    if args.doc is None:
        args.doc = ("flux_accuracy" if 0.1 in args.thetas else
                    "flux_accuracy_theta" + "_".join(str(t) for t in args.thetas))
    # seed by seed, so that a partial plan has whole seeds: every setting of a theta
    jobs = [(label, theta, seed) for theta in args.thetas for seed in args.seeds
            for label in AT.get(theta, SETTINGS)]

    def record_of(job):
        label, theta, seed = job
        return record_path(SETTINGS[label], theta, seed, args.duration, args.cut)

    todo = [j for j in jobs if not record_of(j).exists()
            and (args.only is None or j[0] in args.only)]
    print(f"{len(jobs) - len(todo)} of {len(jobs)} runs recorded; running "
          f"{len(todo[:args.max_runs])}", flush=True)
    todo = todo[:args.max_runs]
    for s in sorted({j[2] for j in todo}):  # the states first (one run each, shared)
        saltating_state(seed=s)
    with ThreadPoolExecutor(args.jobs) as pool:
        list(pool.map(lambda j: run_setting(j[0], SETTINGS[j[0]], j[1], j[2], args.duration,
                                            args.cut), todo))
    body, points, recs_of = "", [], {}
    ref = "reference (t_c 2e-5 s, dt_fraction 0.05)"
    for theta in args.thetas:
        recs = recs_of[theta] = {label: _records(SETTINGS[label], theta, args.duration, args.cut)
                                 for label in AT.get(theta, SETTINGS)}
        if not recs[ref]:
            body += f"## theta = {theta}\n\nNo reference run yet.\n\n"
            continue
        rows = []
        for label, by_seed in recs.items():
            if not by_seed:
                rows.append([label, "not run yet", "", "", "", "", "", ""])
                continue
            rs = list(by_seed.values())
            q, q_err = _mean_flux(rs)
            dev, dev_err = _deviation(rs, list(recs[ref].values()))
            common = sorted(set(by_seed) & set(recs[ref]))
            r = (np.corrcoef([by_seed[s]["q"] for s in common],
                             [recs[ref][s]["q"] for s in common])[0, 1]
                 if label != ref and len(common) > 2 else float("nan"))
            wall = float(np.median([x["wall_per_s"] for x in rs]))
            scatter = float(np.std([x["q"] for x in rs], ddof=1) / q) if len(rs) > 1 else 0.0
            rows.append([label, str(len(rs)), f"{q:.5f} +- {q_err:.5f}",
                         f"{100 * scatter:.1f}",
                         f"0 (itself: +- {100 * q_err / q:.2f})" if label == ref else
                         f"{100 * dev:+.2f} +- {100 * dev_err:.2f}",
                         "" if label == ref else f"{r:+.2f} ({len(common)})",
                         f"{wall:.1f}", f"{max(x['overlap'] for x in rs):.3f}"])
            points.append((theta, label, wall, dev, q_err / q if label == ref else dev_err))
        body += (f"## theta = {theta}\n\n" + table(
            ["setting", "runs (seeds)", "q_sat (mean over its runs +- standard error)",
             "scatter of one run's q_sat (%)",
             "deviation from the reference (%, ratio of the means - 1, +- standard error)",
             "correlation with the reference's runs of the same seeds (seeds)",
             "wall s per physical s (median, runs 2 at a time)", "max overlap (d)"], rows)
            + "\n\n" + _contact_time_part(recs))
    body += (f"Each run continues the theta = 0.1 state of its seed (0.4 s from rest) for "
             f"{args.duration} s at the given theta; q_sat is its mean after the first "
             f"{args.cut} s. The tables use every committed record of this length "
             "(studies/flux_accuracy/records/), whichever command made it. A setting's mean "
             "has the larger of two standard errors: its runs' scatter over the square root "
             "of their number, and the runs' block errors combined. The deviation is the "
             "ratio of a setting's mean to the reference's minus one, its error the two "
             "means' errors combined as independent: runs of two settings from one state "
             "part by chaos within a fraction of a second, and the correlation column checks "
             "that their fluxes are unrelated (|r| below about 2/sqrt(seeds) is no "
             "correlation). So the cheap settings can have more seeds than the reference. "
             f"Wall times come from runs taken two at a time on the 2 cores: read them to "
             "+-20 %; overhead.md has side-by-side per-step costs.\n\n"
             f"![flux error against wall time]({args.doc}.png)\n")
    if points:
        _plot(points, DOCS / f"{args.doc}.png")
    series = {(theta, label): [r["q_bins"] for r in recs_of[theta][label].values()
                               if "q_bins" in r]
              for theta in recs_of for label in recs_of[theta]}
    series = {k: v for k, v in series.items() if len(v) >= 5}
    if series:
        _plot_series(series, args.cut, DOCS / f"{args.doc}_series.png")
        body += (f"\n![the mean flux series of each setting]({args.doc}_series.png)\n\n"
                 f"The mean of q~ over each setting's runs in {BIN} s bins, the transient cut "
                 "included, with its standard error (records made from 2026-12-17 on keep "
                 "the binned series): whether the cut leaves the transient from theta = 0.1 "
                 "out, and whether the flux drifts within a run.\n")
    write_doc(args.doc, "Saturated flux against wall time",
              "python benchmarks/flux_accuracy.py --thetas " + " ".join(map(str, args.thetas))
              + " --seeds " + _ranges(args.seeds)
              + f" --duration {args.duration} --cut {args.cut} --jobs {args.jobs}"
              + (f" --only {' '.join(repr(o) for o in args.only)}" if args.only else "")
              + f" --doc {args.doc}", body)


def _records(overrides, theta, duration, cut):
    """Every committed record of one setting at theta and this length: seed -> record
    (a record made before records kept the binned series gets it, if its run's HDF5 file
    is still here). Records of another model version than the code's are refused: the
    comparison is of one model's settings (delete them to redo their runs)."""
    out = {}
    for f in setting_dir(overrides, theta).glob(f"seed*_{duration}s_cut{cut}s.json"):
        r = json.loads(f.read_text())
        model = r.get("versions", {}).get("model")
        if model != MODEL_VERSION:
            raise SystemExit(f"{f} was made by model version {model}, this code is version "
                             f"{MODEL_VERSION} (docs/model.md, \"Model versions\"): delete "
                             "the setting's old records to redo its runs")
        h5 = h5_path(overrides, theta, r["seed"], duration)
        if "q_bins" not in r and h5.exists():  # a record older than the binned series
            r["q_bins"] = measure(h5, cut)["q_bins"]
            _write_record(f, r)
        out[r["seed"]] = r
    return dict(sorted(out.items()))


def _mean_flux(recs):
    """A setting's mean q_sat over its runs and the standard error of that mean: the larger
    of the runs' scatter over sqrt(n) (each run is one draw) and their block errors combined
    (the block errors of the intermittent flux at theta = 0.02 came out 1.5 times smaller
    than the scatter: the flux is correlated longer than a block)."""
    q = np.array([r["q"] for r in recs])
    n = len(q)
    from_blocks = math.sqrt(sum(r["err"] ** 2 for r in recs)) / n
    if n < 2:
        return float(q.mean()), from_blocks
    return float(q.mean()), max(float(q.std(ddof=1)) / math.sqrt(n), from_blocks)


def _deviation(recs, ref_recs):
    """mean(q) / mean(q_ref) - 1 and its standard error, the two means taken as independent
    (the runs of two settings from one state part by chaos: their fluxes are uncorrelated,
    which the tables check). Independent means need not share seeds, so a cheap setting
    can be given more seeds than the reference; the error of the difference is then set
    by sqrt(se_a^2 + se_ref^2)."""
    (qa, sa), (qr, sr) = _mean_flux(recs), _mean_flux(ref_recs)
    ratio = qa / qr
    return ratio - 1.0, ratio * math.hypot(sa / qa, sr / qr)


def _contact_time_part(recs):
    """The part of the defaults' deviation that is the contact time's: the defaults against
    t_c 2e-5 s at the same step fraction (empty if not run)."""
    soft, stiff = "t_c 3e-5 s, dt_fraction 0.15", "t_c 2e-5 s, dt_fraction 0.15"
    if not recs.get(soft) or not recs.get(stiff):
        return ""
    dev, err = _deviation(list(recs[soft].values()), list(recs[stiff].values()))
    out = (f"The contact time's part: the defaults (t_c 3e-5 s, {len(recs[soft])} runs) "
           f"against t_c 2e-5 s at the same dt_fraction 0.15 ({len(recs[stiff])} runs): "
           f"**{100 * dev:+.2f} +- {100 * err:.2f} %**; the rest of the defaults' deviation "
           "from the reference is the step's.\n\n")
    # the rigid limit: q_sat against t_c at dt_fraction 0.15, a weighted line to t_c -> 0
    at = {SETTINGS[label]["contact_time"]: list(recs[label].values())
          for label in RIGID_SERIES if recs.get(label)}
    if len(at) < 3:
        return out + ("The rigid limit of the flux (t_c -> 0): needs t_c 1e-5, 2e-5 and "
                      "3e-5 s at dt_fraction 0.15.\n\n")
    means = {t_c: _mean_flux(r) for t_c, r in at.items()}
    fit = weighted_line(list(means), [m for m, _ in means.values()],
                        [e for _, e in means.values()])
    q0, q0_err = fit["a"], Z95 * fit["a_se"]
    qd = means[3e-5][0]
    return out + (
        "The rigid limit of the flux: a weighted straight line in t_c through q_sat at "
        + ", ".join(f"{t_c:g} s ({m:.5f} +- {e:.5f}, {len(at[t_c])} runs)"
                    for t_c, (m, e) in sorted(means.items()))
        + f" (dt_fraction 0.15; chi2 {fit['chi2']:.1f} for {fit['dof']} degree of freedom) "
        f"gives q_sat = {q0:.5f} ({q0 - q0_err:.5f} - {q0 + q0_err:.5f}) at t_c -> 0: the "
        f"defaults' flux is {100 * (qd / q0 - 1):+.1f} % from it "
        f"({100 * (qd / (q0 + q0_err) - 1):+.1f} to {100 * (qd / (q0 - q0_err) - 1):+.1f} %)."
        "\n\n")


def _ranges(seeds):
    """Seeds as shell words for the page's command: 1 2 3 4 7 8 -> '$(seq 1 4) 7 8'."""
    out, i, s = [], 0, sorted(seeds)
    while i < len(s):
        j = i
        while j + 1 < len(s) and s[j + 1] == s[j] + 1:
            j += 1
        out.append(f"$(seq {s[i]} {s[j]})" if j - i >= 2 else " ".join(map(str, s[i:j + 1])))
        i = j + 1
    return " ".join(out)


def _plot(points, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    thetas = sorted({p[0] for p in points}, reverse=True)
    fig, axes = plt.subplots(1, len(thetas), figsize=(6 * len(thetas), 4.5), squeeze=False)
    for ax, theta in zip(axes[0], thetas):
        for th, label, w, dev, err in points:
            if th != theta:
                continue
            ax.errorbar(w, 100 * dev, yerr=100 * err, fmt="o", capsize=3)
            text = label.replace("t_c 3e-5 s, ", "")
            if label == "t_c 3e-5 s, dt_fraction 0.15":
                text += " (the defaults)"
            ax.annotate(text, (w, 100 * dev), fontsize=7,
                        xytext=(4, 3), textcoords="offset points")
        ax.axhline(0, color="k", lw=0.5)
        ax.axhspan(-1, 1, color="0.9", zorder=0)
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xticks([10, 20, 50, 100, 200])
        ax.set_xlabel("wall time per physical second (s, one core, 2 runs at a time)")
        ax.set_ylabel("q_sat against the reference (%, ratio of the means - 1)")
        ax.set_title(f"theta = {theta}: saturated flux error against cost")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _plot_series(series, cut, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    thetas = sorted({k[0] for k in series}, reverse=True)
    fig, axes = plt.subplots(1, len(thetas), figsize=(7 * len(thetas), 4.5), squeeze=False)
    for ax, theta in zip(axes[0], thetas):
        for (th, label), runs in series.items():
            if th != theta:
                continue
            n = min(len(b) for b in runs)
            qb = np.array([b[:n] for b in runs])
            t = (np.arange(n) + 0.5) * BIN
            m, se = qb.mean(axis=0), qb.std(axis=0, ddof=1) / np.sqrt(len(qb))
            line, = ax.plot(t, m, label=f"{label} ({len(qb)} runs)")
            ax.fill_between(t, m - se, m + se, color=line.get_color(), alpha=0.25, lw=0)
        ax.axvspan(0, cut, color="0.85", zorder=0, label=f"cut ({cut} s)")
        ax.set_xlabel("time since the wind dropped to theta (s)")
        ax.set_ylabel(f"q~, mean over runs in {BIN} s bins (+- standard error)")
        ax.set_title(f"theta = {theta}: the flux series, averaged over runs")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
