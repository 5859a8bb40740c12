"""What skipping saves (issue 4, item 5): early stops, perturbation bookkeeping, bed reuse.

Per-step costs of lift, dumps and the overlap check are measured side by side in
docs/benchmarks/overhead.md; this script times whole runs through the command line:

* settle detection: theta = 0.005 from rest, 1 s asked, with and without the stop;
* precision stop: theta = 0.1 from rest, 2 s asked, flux_precision = 0.03 against the
  full run (and the two q_sat);
* one bed perturbation (perturb scene) against the plain scene's none;
* preparing a bed, which a sweep does once per seed instead of once per run.

    python benchmarks/savings.py
"""
from __future__ import annotations

import h5py
import numpy as np

from common import WORK, Timer, bed, median, saltating_state, sh, table, write_doc

from saltation.statistics import saturated_flux
from saltation.simulation import _perturb, check_run, open_system


def timed_run(name, args):
    out = WORK / "savings" / f"{name}.h5"
    if not out.exists():
        sh(["run", *args, "--out", out, "--no-dump", "--quiet"])
    with h5py.File(out) as h5:
        a = dict(h5.attrs)
        q, err, _ = saturated_flux(h5["flux/time"][:], h5["flux/q"][:])
    return {"wall": float(a["wall_time"]), "sim": float(a["duration_simulated"]), "q": q,
            "err": err}


def perturbation_cost(n=5):
    """Wall time of one perturbation (choose, lift, re-set-up LAMMPS) against none."""
    state = saltating_state()
    spec = check_run(state, "perturb", 1.0, 1, state.with_name("perturb.h5"), theta=0.1,
                     dump=False, release=False)
    lmp, fix = open_system(spec, flux_every=10**9)
    rng = np.random.default_rng(1)
    width = spec.p["box_width"] * spec.p["diameter"]
    lmp.command("run 200 pre yes post no")
    with_p, without = [], []
    for _ in range(n):
        with Timer() as t:
            lmp.command("run 100 pre no post no")
        without.append(t.s)
        with Timer() as t:
            _perturb(lmp, fix, spec.p, rng, width)
            lmp.command("run 100 pre yes post no")
        with_p.append(t.s)
    lmp.close()
    return median(with_p) - median(without)


def with_and_without(name, theta, duration, without, with_skip):
    """The same run from rest on the seed-1 bed without and with a skip (cached)."""
    base = ["--bed", bed(1), "--theta", theta, "--duration", duration, "--seed", 1]
    return (timed_run(f"{name}_full", [*base, *without]),
            timed_run(f"{name}_stop", [*base, *with_skip]))


def main():
    rows = []
    full, stop = with_and_without("settle", 0.005, 1.0, ["--set", "stop_when_settled=false"],
                                  [])
    rows.append(["settle detection (theta = 0.005, 1 s asked)",
                 f"{full['wall']:.1f} s wall, {full['sim']:.2f} s simulated",
                 f"{stop['wall']:.1f} s wall, {stop['sim']:.2f} s simulated",
                 f"{100 * (1 - stop['wall'] / full['wall']):.0f} %"])
    fullq, prec = with_and_without("precision", 0.1, 2.0, [],
                                   ["--set", "flux_precision=0.03"])
    rows.append(["precision stop (theta = 0.1, 2 s asked, flux_precision = 0.03)",
                 f"{fullq['wall']:.1f} s wall; q_sat = {fullq['q']:.4f} +- {fullq['err']:.4f}",
                 f"{prec['wall']:.1f} s wall, {prec['sim']:.2f} s; q_sat = {prec['q']:.4f} +- "
                 f"{prec['err']:.4f}", f"{100 * (1 - prec['wall'] / fullq['wall']):.0f} %"])
    per = perturbation_cost()
    rate = fullq["wall"] / fullq["sim"]
    rows.append(["perturbation bookkeeping (perturb scene only)",
                 f"{per * 1e3:.1f} ms per perturbation", "none in plain and lift scenes",
                 f"{100 * per / rate:.2f} % of a 1 s period"])
    with Timer() as t:
        sh(["bed", "--seed", 99, "--out", WORK / "savings" / "bed_timing.data", "--quiet"])
    n_theta = 7
    rows.append(["bed reuse (one bed per seed, not per run)",
                 f"{t.s:.1f} s per bed x {n_theta} runs", f"{t.s:.1f} s once",
                 f"{(n_theta - 1) * t.s:.0f} s per seed of the quick sweep"])
    body = table(["what is skipped", "without the skip", "with it", "saved"], rows)
    body += ("\n\nLift, dumps and the overlap check cost per step: see overhead.md "
             "(side by side on one saltating state). With lift off the kernel never "
             "evaluates the lift (a branch on lift_ratio = 0).\n")
    write_doc("savings", "What skipping saves", "python benchmarks/savings.py", body)


if __name__ == "__main__":
    (WORK / "savings").mkdir(parents=True, exist_ok=True)
    main()
