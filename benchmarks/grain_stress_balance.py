"""The momentum balance at a bed at rest under the two grain-stress rules (issue 24, item 2).

A steady wind carries the stress rho_a u*^2 down to the bed; the drag on the grains at rest
can take at most that. Each run starts from rest at a theta where transport dies under both
rules, runs until it has died (the run's own stop), and its final grains and its last wind
profile are read back. Printed per rule and seed:

* the grain stress at the bed over rho_a u*^2 the run recorded (tau_bed_ratio);
* the drag the run's last wind puts on the resting grains, summed over the grains and
  divided by the area L_x T and rho_a u*^2 (the wind linearly interpolated between the
  profile's heights, from the grains' centres; the drag law and diameters of the run):
  under `all` it is the recorded ratio again up to that interpolation, under `moving` it
  is what the wind pushes into a bed that the rule does not let push back;
* the same drag under the undisturbed log law from the run's grain surface;
* the wind 5 D above the surface in u*.

    python benchmarks/grain_stress_balance.py [--seeds 1 2 3] [--thetas 0.002 0.004]
"""
from __future__ import annotations

import argparse
import math
import sys

import h5py
import numpy as np

from common import WORK, bed, median, sh, table, write_doc
from saltation import datafile, parameters, physics
from saltation.fluid_forces import DRAG_LAWS, drag_force

RULES = ("all", "moving")


def resting_drag_ratio(y, d, wind, p) -> float:
    """Drag (sum over the grains at heights y (m), diameters d (m), at rest) of the wind
    u = wind(y) (m/s), over the area L_x T and rho_a u*^2 (u* from p['u_star'])."""
    D = p["diameter"]
    rho_a = p["air_density"]
    visc = p["air_viscosity"] / (rho_a * D)
    law = DRAG_LAWS[p["drag_law"]]
    total = 0.0
    for yi, di in zip(y, d):
        u = wind(yi)
        if u > 0.0:
            total += drag_force(-u, 0.0, di, rho_a, visc, law)[0]  # air at u past a grain at rest
    area = p["box_width"] * D * p["system_thickness"] * D
    return total / area / (rho_a * p["u_star"] ** 2)


def measure(rule: str, theta: float, seed: int) -> dict:
    stem = f"grain_stress_{rule}_theta{theta}_seed{seed}"  # (theta has a dot: no with_suffix)
    result, state = WORK / f"{stem}.h5", WORK / f"{stem}.data"
    if not state.exists():
        sh(["run", "--bed", bed(seed), "--theta", theta, "--duration", 3.0, "--seed", seed,
            "--out", result, "--no-dump", "--final-state", state,
            "--set", f"grain_stress={rule}", "--quiet"])
    p = parameters.resolve({"grain_stress": rule})
    p["u_star"] = physics.u_star_from_theta(theta, p)
    D, kappa, y0 = p["diameter"], p["von_karman"], p["roughness"] * p["diameter"]
    with h5py.File(result) as f:
        w = f["wind"]
        h_g = float(w["h_grain"][-1])
        heights, u_last = w["heights"][:], w["u"][-1]
        recorded = float(w["tau_bed_ratio"][-1])
        died = float(f.attrs["settle_time"])
    grains = datafile.read_atoms(state)
    mobile = grains["type"] == 1
    y, d = grains["y"][mobile], grains["diameter"][mobile]

    def run_wind(yi):
        return float(np.interp(yi, heights, u_last))

    def log_law(yi):
        z = yi - h_g
        return p["u_star"] / kappa * math.log(z / y0) if z > y0 else 0.0

    return {"recorded": recorded, "run": resting_drag_ratio(y, d, run_wind, p),
            "log": resting_drag_ratio(y, d, log_law, p),
            "u5": run_wind(h_g + 5 * D) / p["u_star"], "died": died,
            "in_wind": int(np.sum([run_wind(yi) > 0 for yi in y]))}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3])
    ap.add_argument("--thetas", type=float, nargs="+", default=[0.002, 0.004])
    ap.add_argument("--doc", default="grain_stress_balance")
    a = ap.parse_args(argv)
    rows, by_rule = [], {r: [] for r in RULES}
    for theta in a.thetas:
        for rule in RULES:
            for seed in a.seeds:
                m = measure(rule, theta, seed)
                by_rule[rule].append(m)
                rows.append([theta, f"`{rule}`", seed, f"{m['died']:.2f}", f"{m['recorded']:.3f}", f"{m['run']:.2f}",
                             f"{m['log']:.2f}", m["in_wind"], f"{m['u5']:.2f}"])
                print(*rows[-1], file=sys.stderr)
    summary = table(
        ["rule", "recorded tau_g(bed) / rho_a u*^2 (median)",
         "drag of the run's wind on the resting grains / rho_a u*^2 (median, range)"],
        [[f"`{r}`", f"{median([m['recorded'] for m in ms]):.3f}",
          f"{median([m['run'] for m in ms]):.2f} ({min(m['run'] for m in ms):.2f} - "
          f"{max(m['run'] for m in ms):.2f})"] for r, ms in by_rule.items()])
    body = (
        "Every run from rest (10 grains released onto the seed's bed) until transport died "
        "(the run's own stop, 0.2 s after), at theta where it dies under both rules; then the "
        "drag on the grains at rest, from their final positions and the last wind profile, "
        "over the stress rho_a u*^2 that the wind carries down. A steady wind cannot give a "
        "bed more than that.\n\n"
        + table(["theta", "rule", "seed", "transport died at (s)", "recorded tau_g(bed) / rho_a u*^2",
                 "drag of the run's last wind / rho_a u*^2",
                 "drag of the undisturbed log law / rho_a u*^2", "grains in the wind",
                 "u(h_g + 5 D) / u*"], rows)
        + "\n\n" + summary + "\n\n"
        "Under `all` the resting grains take the wind's stress and no more (the run's wind "
        "reproduces the recorded ratio up to the linear interpolation of the profile between "
        "its heights D/2 apart). Under `moving` the wind stays the log law, and the drag it "
        "puts on the grains at rest is several times rho_a u*^2: momentum the wind does not "
        "carry. docs/model.md (grain stress) draws the consequence for the default.")
    write_doc(a.doc, "Momentum balance at a bed at rest: the two grain-stress rules",
              "python benchmarks/grain_stress_balance.py", body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
