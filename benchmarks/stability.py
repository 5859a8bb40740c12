"""Numerical stability stress test (issue 4, item 4).

1. The largest stable time step per contact duration: short runs (0.05 s) continuing a
   saltating state (theta = 0.1) at growing dt_fraction; an unstable one must stop with
   exit code 3 and a message naming step, grains and cause (the abort path).
2. An undriven bed: the saltating state with the wind switched off (u* = 1e-6 m/s);
   the mechanical energy (kinetic + gravitational) must decay, never grow; then a
   resting bed for 1 s must stay at rest (no drift).
3. Overlaps at the strongest wind of the study (u* = 1.4 m/s) with the default
   stiffness: the distribution of the largest overlap, sampled every 20 steps.
4. A long run (60 s at theta = 0.1): no NaN, no lost grain, the momentum balance held.

    python benchmarks/stability.py
"""
from __future__ import annotations

import math
import subprocess

import h5py
import numpy as np

from common import CLI, WORK, bed, saltating_state, sh, table, write_doc

from saltation import datafile, parameters, physics
from saltation.simulation import check_run, open_system
from saltation.system import mobile_views

LONG = WORK / "stability" / "long_theta0.1.h5"


def continued_run(state, out, *sets):
    """0.1 s at theta = 0.1 continued from a saltating state, with --set overrides; the
    finished process (its return code and stderr are the result when it aborts)."""
    sets = [a for kv in sets for a in ("--set", kv)]
    return subprocess.run([*CLI, "run", "--bed", str(state), "--continue", "--theta", "0.1",
                           "--duration", "0.1", "--seed", "1", "--out", str(out), "--no-dump",
                           "--quiet", *sets], capture_output=True, text=True)


def stable_steps():
    state = saltating_state()
    rows, message = [], None
    for tc in (2e-5, 3e-5, 5e-5):
        largest = None
        for f in (0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0):
            out = WORK / "stability" / f"dt_tc{tc:g}_f{f}.h5"
            # the integrator's own limit: the restitution correction exists only up to
            # omega_0 dt = 1.2 (dt_fraction about 0.3) and is off here
            r = continued_run(state, out, f"contact_time={tc}", f"dt_fraction={f}",
                              "stop_when_settled=false", "restitution_correction=false")
            if r.returncode == 0:
                with h5py.File(out) as h5:
                    ov = float(h5.attrs["health.max_overlap"])
                largest = (f, ov)
                print(f"t_c {tc:g} s, dt_fraction {f}: stable, max overlap {ov:.3f} d", flush=True)
            else:
                if r.returncode == 3:
                    message = message or r.stderr.strip()
                else:  # a crash instead of the clean abort: record it, it is a finding
                    message = message or (f"exit code {r.returncode} instead of 3 (a crash): "
                                          f"{r.stderr.strip()[-300:]}")
                print(f"t_c {tc:g} s, dt_fraction {f}: stopped ({r.stderr.strip()[:120]})",
                      flush=True)
                rows.append([f"{tc:g}", f"{largest[0]}" if largest else "< 0.1",
                             f"{largest[1]:.3f}" if largest else "-", f"{f}"])
                break
        else:
            rows.append([f"{tc:g}", f"{largest[0]}", f"{largest[1]:.3f}", "> 2"])
    # the other abort path: contacts far too soft for the grains' weight (as in the tests)
    soft = continued_run(state, WORK / "stability" / "soft.h5", "contact_time=0.01")
    soft_msg = f"exit code {soft.returncode}: {soft.stderr.strip()}"
    return rows, message, soft_msg


def energy(lmp, g):
    a = mobile_views(lmp)
    mob = a["type"] == datafile.MOBILE
    m, v, y = a["mass"][mob], a["v"][mob], a["x"][mob, 1]
    return float(0.5 * np.sum(m * (v[:, 0] ** 2 + v[:, 1] ** 2))), float(np.sum(m * g * y))


def undriven(duration, start, sample=0.005):
    spec = check_run(start, "plain", duration, 1, WORK / "stability" / "undriven.h5",
                     u_star=1e-6, dump=False, release=False)
    p = spec.p
    dt = physics.contact_coefficients(p).dt
    n = max(int(sample / dt) // p["callback_interval"], 1) * p["callback_interval"]
    lmp, fix = open_system(spec, flux_every=10**9)
    lmp.command("run 0 post no")
    ke, pe = [], []
    for k in range(int(duration / (n * dt))):
        lmp.command(f"run {n} pre no post no")
        e = energy(lmp, p["gravity"])
        ke.append(e[0])
        pe.append(e[1])
    if fix.error:
        raise RuntimeError(fix.error)
    lmp.command(f"write_data {WORK / 'stability' / 'rest.data'} nocoeff")
    lmp.close()
    return np.array(ke), np.array(pe), n * dt


def overlap_distribution(u_star=1.4, duration=0.3, every=20):
    state = saltating_state()
    spec = check_run(state, "plain", duration, 1, WORK / "stability" / "strong.h5",
                     u_star=u_star, dump=False, release=False)
    p = spec.p
    dt = physics.contact_coefficients(p).dt
    lmp, fix = open_system(spec, flux_every=10**9)
    lmp.command("run 0 post no")  # the set-up callback prepares the fix's work arrays
    samples = []
    for k in range(int(duration / (every * dt))):
        lmp.command(f"run {every} pre no post no")
        a = mobile_views(lmp)
        samples.append(fix.largest_overlap(a["x"], a["radius"], a["x"].shape[0])[0])
    err = fix.error
    lmp.close()
    if err:
        raise RuntimeError(err)
    return np.array(samples), dt * every


def main():
    (WORK / "stability").mkdir(parents=True, exist_ok=True)
    body = "## 1. Largest stable time step\n\n"
    rows, message, soft_msg = stable_steps()
    body += table(["contact_time (s)", "largest stable dt_fraction (0.1 s at theta = 0.1)",
                   "its max overlap (d)", "first unstable"], rows)
    body += ("\n\nVelocity Verlet on a linear spring is stable for dt < 2/omega, i.e. "
             "dt_fraction < 2/pi = 0.64 for an undamped contact (dt_fraction is taken "
             "against the shortest contact, so most contacts are resolved more finely). "
             "The abort path of the first unstable setting (exit code 3):\n\n"
             f"```\n{message}\n```\n" if message else "\n\nNo setting up to 2 was unstable.\n")
    body += ("\nContacts 300 times too soft (contact_time = 0.01 s), the other way a run goes "
             f"wrong:\n\n```\n{soft_msg}\n```\n")
    ke, pe, ds = undriven(0.5, saltating_state())
    e = ke + pe
    rise = np.max(np.diff(e)) if e.size > 1 else math.nan
    body += ("\n## 2. Undriven bed\n\nThe saltating state (theta = 0.1) with the wind off "
             f"(u* = 1e-6 m/s), energies sampled every {ds * 1e3:.1f} ms for 0.5 s:\n\n")
    body += table(["quantity", "value"], [
        ["kinetic energy at the start", f"{ke[0]:.3e} J"],
        ["kinetic energy after 0.5 s", f"{ke[-1]:.3e} J"],
        ["mechanical energy lost", f"{e[0] - e[-1]:.3e} J"],
        ["largest rise of the mechanical energy between samples",
         f"{rise:.3e} J ({100 * rise / (e[0] - e[-1]):.2f} % of the loss)"],
    ])
    ke2, _, _ = undriven(1.0, WORK / "stability" / "rest.data")
    body += ("\n\nThen the bed left by that decay, at rest, for 1 s more: kinetic energy "
             f"{ke2[0]:.2e} J at the start, {ke2.max():.2e} J at most, {ke2[-1]:.2e} J at the "
             "end (no drift: it may only fall).\n")
    ov, ds = overlap_distribution()
    body += (f"\n## 3. Overlaps at u* = 1.4 m/s (theta = "
             f"{physics.theta_from_u_star(1.4, parameters.resolve()):.3f})\n\n"
             f"The largest overlap in the box, every {ds * 1e6:.0f} us for 0.3 s, starting "
             "from the saltating state of theta = 0.1 (default stiffness, contact_time "
             "3e-5 s):\n\n")
    body += table(["percentile", "largest overlap (d)"],
                  [[f"{q}", f"{np.percentile(ov, q):.3f}"] for q in (50, 90, 99, 100)])
    body += f"\n\nSamples above 0.2 d: {np.mean(ov > 0.2) * 100:.2f} %; above the abort "
    body += f"threshold 0.5 d: {np.mean(ov > 0.5) * 100:.2f} %.\n"
    body += "\n## 4. Long run\n\n"
    if LONG.exists():
        with h5py.File(LONG) as h5:
            a = dict(h5.attrs)
            q = h5["flux/q"][:]
            t = h5["flux/time"][:]
            tau_bed = h5["wind/tau_bed_ratio"][:]
        windows = [f"{np.mean(q[(t >= s) & (t < s + 10)]):.4f}" for s in range(0, 60, 10)]
        # momentum: the wind's stress at the bed is carried by the grains in the steady
        # state (tau_g(h0) -> rho_a u*^2 at saturation); the fluid share there is the rest
        body += table(["quantity", "value"], [
            ["simulated", f"{a['duration_simulated']:.2f} s at theta = 0.1 "
                          f"({a['wall_time'] / 60:.0f} min wall)"],
            ["non-finite values in the flux series", f"{int(np.sum(~np.isfinite(q)))}"],
            ["grains lost", "0 (the run checks the atom count every check_interval)"],
            ["mean q~ in 10 s windows", ", ".join(windows)],
            ["grain stress at the bed tau_g(h0) / rho_a u*^2 (time mean, and its range)",
             f"{np.mean(tau_bed):.3f} ({tau_bed.min():.3f} - {tau_bed.max():.3f})"],
            ["slabs clipped (grain stress above rho_a u*^2), mean share",
             f"{a['health.clipped_fraction_mean']:.4f}"],
            ["largest overlap", f"{a['health.max_overlap']:.3f} d"],
            ["lid contact share", f"{a['health.lid_contact_share']:.3f}"],
        ])
        body += ("\n\nProduced by `saltation run --bed results/benchmarks_work/bed_seed1.data "
                 "--theta 0.1 --duration 60 --seed 1 --out "
                 "results/benchmarks_work/stability/long_theta0.1.h5 --no-dump --set "
                 "stop_when_settled=false` (the script runs it when the file is missing).\n")
    write_doc("stability", "Numerical stability stress test", "python benchmarks/stability.py",
              body)


def long_run():
    if not LONG.exists():
        sh(["run", "--bed", bed(1), "--theta", 0.1, "--duration", 60, "--seed", 1, "--out", LONG,
            "--no-dump", "--quiet", "--set", "stop_when_settled=false"])


if __name__ == "__main__":
    (WORK / "stability").mkdir(parents=True, exist_ok=True)
    long_run()
    main()
