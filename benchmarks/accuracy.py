"""Single-grain and collision errors against the numerical settings (issue 4, item 1).

* Flight of one grain through the logarithmic wind (u* = 0.5 m/s, 0.05 s, the case of
  tests/test_single_grain.py) against the scipy reference: largest error in height
  (um) and in v_x (m/s) along the trajectory.
* Head-on collisions (two mean grains, two 0.7 D grains, a 0.7 D grain on the wall)
  against the closed-form restitution.
Cost: LAMMPS steps per physical second relative to the defaults (the wall time of a
saltating system follows it; docs/benchmarks/flux_accuracy.md has measured times).

    python benchmarks/accuracy.py
"""
from __future__ import annotations

import tempfile
import time

import h5py
import numpy as np

from common import DOCS, table, write_doc

from saltation import parameters, physics
from saltation.analysis.dump import read_dump
from saltation.checks import collide, flight_reference, single_grain_run

DEFAULTS = parameters.resolve()
D = DEFAULTS["diameter"]


def flight_error(overrides):
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        out, spec = single_grain_run(tmp, (D, 10 * D, 20 * D, 0.0, 0.3), 0.05,
                                     {"wind_mode": "log", **overrides}, u_star=0.5)
        wall = time.perf_counter() - t0
        with h5py.File(out) as h5:
            origin = float(np.mean(h5["wind/h_grain"][:]))
            dt = h5.attrs["dt"]
        fr = read_dump(spec.out.with_suffix(".dump"), dt)
    p = parameters.resolve(overrides)
    sol = flight_reference(p, 0.5, origin, (20 * D, 0.0, 0.3), 0.05)(fr.time)
    return (float(np.max(np.abs(fr.y[:, 0] - sol[0]))), float(np.max(np.abs(fr.vx[:, 0] - sol[1]))),
            wall)


def collision_errors(overrides):
    p = parameters.resolve({"gravity": 0.0, **overrides})
    with tempfile.TemporaryDirectory() as tmp:
        v = 1.0
        out = []
        for d in (1.0, 0.7):
            d *= D
            e, _, _ = collide(tmp, [(d, 5 * D, 30 * D, v / 2, 0), (d, 5 * D + d + 1e-7, 30 * D,
                                                               -v / 2, 0)], [1, 1], v, 0, p)
            out.append(e / p["restitution"] - 1)
        e, _, _ = collide(tmp, [(0.7 * D, 5 * D, 0.35 * D + 1e-7, 0, -1.0)], [1], 1.0, 1, p)
        out.append(e / p["restitution_wall"] - 1)
    return out


def cost(overrides):
    p = parameters.resolve(overrides)
    return physics.contact_coefficients(DEFAULTS).dt / physics.contact_coefficients(p).dt


def main():
    flight_rows, coll_rows, pts = [], [], []
    settings = [("defaults", {})]
    settings += [(f"callback_interval = {n}", {"callback_interval": n,
                                               "wind_update_interval": 500 // n * n})
                 for n in (1, 5, 20, 50)]
    settings += [(f"dt_fraction = {f}", {"dt_fraction": f}) for f in (0.02, 0.1)]
    settings += [(f"contact_time = {t:g} s", {"contact_time": t}) for t in (2e-5, 5e-5)]
    for label, ov in settings:
        ey, ev, wall = flight_error(ov)
        flight_rows.append([label, f"{ey * 1e6:.3f}", f"{ey / D:.2e}", f"{ev:.2e}",
                            f"{cost(ov):.2f}"])
        pts.append(("flight", label, cost(ov), ey / D))
        print(label, ey, ev, flush=True)
    for f in (0.01, 0.02, 0.05, 0.1):
        errs = collision_errors({"dt_fraction": f})
        coll_rows.append([f"{f}", *[f"{100 * x:+.2f}" for x in errs],
                          f"{cost({'dt_fraction': f}):.2f}"])
        pts.append(("collision", f"dt_fraction = {f}", cost({"dt_fraction": f}),
                    max(abs(x) for x in errs)))
        print(f, errs, flush=True)
    body = ("## Flight through the logarithmic wind\n\n" + table(
        ["setting", "max height error (um)", "(in D)", "max v_x error (m/s)",
         "steps per physical s (x defaults)"], flight_rows)
        + "\n\nThe force is computed from the half-step velocity every callback_interval steps "
        "and held in between: the error grows linearly with that hold time, callback_interval "
        "x dt (dt_fraction and contact_time enter only through dt). Even the largest is a few "
        "hundredths of a diameter after a 0.05 s flight.\n\n"
        "## Restitution of head-on collisions (relative error, %)\n\n" + table(
            ["dt_fraction", "1 D + 1 D", "0.7 D + 0.7 D", "0.7 D on the wall",
             "steps per physical s (x defaults)"], coll_rows)
        + "\n\nThe dashpot acts on the half-step velocity, and the contact ends on a whole "
        "step: grain-grain errors grow with dt_fraction (fewer steps per contact); the wall "
        "(e = 0.12, strongest damping) is the worst case and not monotonic in dt_fraction "
        "(where the last step of a contact falls)."
        "\n\n![errors against cost](accuracy.png)\n")
    _plot(pts, DOCS / "accuracy.png")
    write_doc("accuracy", "Single-grain and collision errors against the settings",
              "python benchmarks/accuracy.py", body)


def _plot(pts, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for ax, kind, ylabel in ((axes[0], "flight", "max height error / D"),
                             (axes[1], "collision", "max |relative restitution error|")):
        for _, label, c, err in (p for p in pts if p[0] == kind):
            ax.plot(c, err, "o")
            ax.annotate(label, (c, err), fontsize=7, xytext=(3, 3), textcoords="offset points")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel("steps per physical second (relative to the defaults)")
        ax.set_ylabel(ylabel)
        ax.set_title(kind)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
