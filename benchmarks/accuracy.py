"""Single-grain and collision errors against the numerical settings (issues 4 and 10).

* Flight of one grain through the logarithmic wind (u* = 0.5 m/s, 0.05 s, the case of
  tests/test_single_grain.py) against the scipy reference: largest error in height
  (um) and in v_x (m/s) along the trajectory.
* Head-on collisions (two mean grains, two 0.7 D grains, a 0.7 D grain on a floor grain)
  against the restitution parameter, over 32 contact phases, with and without the
  discrete correction, for both contact laws.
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
from saltation.analysis.run.dump import read_dump
from saltation.checks import flight_reference, restitution_over_phases, single_grain_run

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
    """Mean and range over 32 contact phases of the relative restitution error (%) of two
    mean grains, two 0.7 D grains and a 0.7 D grain on a frozen floor grain."""
    p = parameters.resolve({"gravity": 0.0, **overrides})
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for kind, d1, d2, e in (("pair", 1.0, 1.0, p["restitution"]),
                                ("pair", 0.7, 0.7, p["restitution"]),
                                ("floor", 0.7, 1.0, p["restitution_wall"])):
            r = restitution_over_phases(tmp, p, kind, d1 * D, d2 * D) / e - 1
            out.append((float(r.mean()), float(r.min()), float(r.max())))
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
        pts.append(("flight", label, cost(ov), ey / D, None))
        print(label, ey, ev, flush=True)
    for model in ("normal", "letter"):
        for corrected in (True, False):
            for f in (0.05, 0.1, 0.15, 0.2, 0.25):
                ov = {"dt_fraction": f, "restitution_correction": corrected,
                      "contact_model": model}
                if corrected and physics.largest_omega_dt(parameters.resolve(
                        dict(ov, restitution_correction=False))) >= parameters.OMEGA_LIMIT:
                    continue
                errs = collision_errors(ov)
                coll_rows.append([model, "yes" if corrected else "no", f"{f}",
                                  *[f"{100 * m:+.2f} ({100 * lo:+.0f} .. {100 * hi:+.0f})"
                                    for m, lo, hi in errs], f"{cost(ov):.2f}"])
                pts.append(("collision", f"{model}, {'corrected' if corrected else 'plain'}",
                            cost(ov), max(abs(m) for m, _, _ in errs), f))
                print(model, corrected, f, errs, flush=True)
    body = ("## Flight through the logarithmic wind\n\n" + table(
        ["setting", "max height error (um)", "(in D)", "max v_x error (m/s)",
         "steps per physical s (x defaults)"], flight_rows)
        + "\n\nThe force is computed from the half-step velocity every callback_interval steps "
        "and held in between: the error grows linearly with that hold time, callback_interval "
        "x dt (dt_fraction and contact_time enter only through dt). Even the largest is a few "
        "hundredths of a diameter after a 0.05 s flight.\n\n"
        "## Restitution of head-on collisions (relative error, %)\n\n"
        "Mean over 32 contact phases (the step at which a contact starts), in brackets the "
        "range over the phases; `restitution_correction` on and off, both contact laws.\n\n"
        + table(["contact law", "corrected", "dt_fraction", "1 D + 1 D", "0.7 D + 0.7 D",
                 "0.7 D on a floor grain", "steps per physical s (x defaults)"], coll_rows)
        + "\n\nThe dashpot acts on the half-step velocity, and a contact starts and ends "
        "between steps: uncorrected, the mean restitution falls with dt_fraction, most on the "
        "floor (e = 0.12, the strongest damping). The correction makes the phase mean exact; "
        "the spread over phases remains and grows with the step. The letter law's time step "
        "follows one contact duration (every pair lasts contact_time), so the same "
        "dt_fraction is a longer step than the normal law's."
        "\n\n![errors against cost](accuracy.png)\n")
    _plot(pts, DOCS / "accuracy.png")
    write_doc("accuracy", "Single-grain and collision errors against the settings",
              "python benchmarks/accuracy.py", body)


def _plot(pts, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for _, label, c, err, _ in (p for p in pts if p[0] == "flight"):
        axes[0].plot(c, err, "o")
        axes[0].annotate(label, (c, err), fontsize=7, xytext=(3, 3), textcoords="offset points")
    series = {}
    for _, label, c, err, f in (p for p in pts if p[0] == "collision"):
        series.setdefault(label, []).append((c, err, f))
    for label, xs in series.items():
        c, err, f = zip(*xs)
        line, = axes[1].plot(c, err, "o-", label=label)
        for ci, ei, fi in xs:
            axes[1].annotate(f"{fi:g}", (ci, ei), fontsize=6, xytext=(2, 2),
                             textcoords="offset points", color=line.get_color())
    axes[1].legend(fontsize=7, title="contact law, restitution (labels: dt_fraction)",
                   title_fontsize=7)
    axes[1].axhline(0.01, color="0.5", lw=0.8, ls="--")
    for ax, kind, ylabel in ((axes[0], "flight", "max height error / D"),
                             (axes[1], "collision", "largest |mean restitution error| "
                                                    "of the three contacts")):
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
