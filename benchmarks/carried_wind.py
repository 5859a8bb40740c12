"""Does a saltating state carried to a lower theta clip the wind? (issue 23)

The statistics studies make their saltating states 2 s from rest at a higher theta (0.02 for
the normal law, 0.03 for the letter's) and continue them at lower theta with the grains'
velocities and the wind's relaxed grain stress. The grain stress of the higher theta can
exceed rho_a u*^2 of the lower one: the slabs where it does have their wind cut to zero
(clipped) until the profile relaxes. Each row: the state of a seed made at `from`, continued
at `theta` for `--duration` s; the wind diagnostics of the records (analysis/survival/records.py,
wind_summary) over the first second and the rest: the share of clipped slabs, the grain
stress at the bed over rho_a u*^2 and the wind 5 D above the bed.

    python benchmarks/carried_wind.py [--seeds 1 2 3 4] [--theta 0.015] [--duration 3]
"""
from __future__ import annotations

import argparse
import sys

import h5py

from common import WORK, bed, median, sh, table, write_doc
from saltation.analysis.survival import wind_summary

# (law, theta the state is made at): the statistics studies' two, and the control of
# config/sensitivity_saltating/defaults.yaml (the normal law made where the letter's is)
STARTS = (("normal", 0.02), ("normal", 0.03), ("letter", 0.03))


def state(law: str, theta: float, seed: int):
    """The saturated state after 2 s from rest (made once, reused)."""
    stem = WORK / f"carried_{law}_from{theta}_seed{seed}"
    out = stem.parent / (stem.name + ".data")
    if not out.exists():
        sh(["run", "--bed", bed(seed), "--theta", theta, "--duration", 2.0, "--seed", seed,
            "--out", stem.parent / (stem.name + ".h5"), "--no-dump", "--final-state", out,
            "--set", f"contact_model={law}", "--quiet"])
    return out


def _f(x, fmt):
    """x formatted, or '-' where it is undefined (a run dead within the first second)."""
    return "-" if x != x else format(x, fmt)


def measure(law: str, start: float, theta: float, seed: int, duration: float) -> dict:
    result = WORK / f"carried_{law}_from{start}_to{theta}_seed{seed}_{duration}s.h5"
    if not result.exists():
        sh(["run", "--bed", state(law, start, seed), "--continue", "--theta", theta,
            "--duration", duration, "--seed", seed, "--out", result, "--no-dump",
            "--set", f"contact_model={law}", "--quiet"])
    with h5py.File(result) as f:
        w = f["wind"]
        s = wind_summary(w["time"][:], w["clipped_fraction"][:], w["tau_bed_ratio"][:],
                         w["u_5D"][:])
        s["u_star"] = float(f.attrs["u_star"])
        s["alive"] = not bool(f.attrs["settled"])
        s["died"] = float(f.attrs["settle_time"]) if f.attrs["settled"] else None
    return s


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, nargs="+", default=[1, 2, 3, 4])
    ap.add_argument("--theta", type=float, default=0.015)
    ap.add_argument("--duration", type=float, default=3.0, help="s of the continuation")
    ap.add_argument("--doc", default="carried_wind")
    a = ap.parse_args(argv)
    rows, summary = [], []
    for law, start in STARTS:
        ms = []
        for seed in a.seeds:
            m = measure(law, start, a.theta, seed, a.duration)
            ms.append(m)
            rows.append([law, start, seed,
                         _f(100 * m['clipped_fraction_first'], ".1f"),
                         _f(100 * m['clipped_fraction_rest'], ".1f"),
                         _f(m['tau_bed_ratio_first'], ".2f"), _f(m['tau_bed_ratio_rest'], ".2f"),
                         _f(m['u_5D_first'] / m['u_star'], ".2f"),
                         _f(m['u_5D_rest'] / m['u_star'], ".2f"),
                         "alive" if m["alive"] else f"died at {m['died']:.2f} s"])
            print(*rows[-1], file=sys.stderr)
        def med(key, scale=1.0):
            xs = [scale * m[key] / (m["u_star"] if key.startswith("u_") else 1.0) for m in ms]
            xs = [x for x in xs if x == x]
            return median(xs) if xs else float("nan")

        summary.append([law, start, _f(med("clipped_fraction_first", 100), ".1f"),
                        _f(med("clipped_fraction_rest", 100), ".1f"),
                        _f(med("u_5D_first"), ".2f"), _f(med("u_5D_rest"), ".2f"),
                        f"{sum(m['alive'] for m in ms)}/{len(ms)}"])
    head = ["law", "state made at theta", "seed", "clipped slabs, first 1 s (%)",
            "clipped slabs, after (%)", "tau_g(bed) / rho_a u*^2, first 1 s", "after",
            "u(5 D) / u*, first 1 s", "after", f"at {a.duration:g} s"]
    body = (f"Saltating states made 2 s from rest at the theta given, continued at theta = "
            f"{a.theta} for {a.duration:g} s (seeds {', '.join(map(str, a.seeds))}). "
            "Shares of clipped slabs are means over the wind updates of all slabs above the "
            "bed; '-' where the run died within the first second.\n\n" + table(head, rows) + "\n\nMedians over the seeds:\n\n"
            + table(["law", "made at", "clipped, first 1 s (%)", "clipped, after (%)",
                     "u(5 D) / u*, first 1 s", "after", "alive"], summary) + "\n")
    write_doc(a.doc, f"A saltating state carried to theta = {a.theta}: does it clip the wind?",
              "python benchmarks/carried_wind.py", body)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
