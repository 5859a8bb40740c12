"""Is the survivors' flux steady by the cap? The mean q~ of a study's runs that lived to
their cap over windows of their run time, per theta, from the study's run files (the
HDF5 results under STUDY/results/: they stay on the machine that ran the study and are not
committed; the records hold only the mean over the second half, q_sat). A flux that still
falls from one window to the next was not steady when q_sat was taken.

    python -m saltation.analysis.reports.flux_windows studies/finite_size/rest_L1000 \\
        --windows 0.5 2 5 7.5 10
    make finite-size-flux   (the finite-size studies near the edge: docs/finite_size_flux.md)
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from saltation.analysis import survival
from saltation.atomic import write_pages
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.readers import read_record, read_result

# where the workflow writes a run's HDF5 file, by the record's start (workflow/rules/
# simulate.smk and analyse.smk; tests/test_flux_windows.py checks the two agree)
RUN_FOLDERS = {"rest": "results/runs", "flux": "results/runs",
               "saltating": "results/lifetime"}


def run_file(study, record_path) -> Path:
    """The HDF5 file of the run whose record is ``record_path``
    (STUDY/records/START/SCENE/thetaT/seedS.json -> STUDY/RUN_FOLDER/SCENE/thetaT/seedS.h5)."""
    rel = Path(record_path).relative_to(Path(study) / "records")
    start, *rest = rel.parts
    if start not in RUN_FOLDERS:
        raise ConfigError(f"{record_path}: a record of start {start!r}, not one of "
                         f"{sorted(RUN_FOLDERS)}")
    return Path(study, RUN_FOLDERS[start], *rest).with_suffix(".h5")


def window_means(t, q, edges) -> list[float]:
    """The mean q~ over each window [edges[i], edges[i+1]) s (NaN where no sample falls)."""
    t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        sel = (t >= a) & (t < b)
        out.append(float(q[sel].mean()) if sel.any() else math.nan)
    return out


def table(study, edges, thetas=None) -> list[dict]:
    """Per (start, theta): the runs alive at their cap that have a run file, and the mean
    over them of each window's mean q~ with its standard error (the scatter between runs).
    Returns [{start, theta, alive, runs, missing (alive without a run file), means,
    errors}]."""
    study = Path(study)
    groups = {}
    for f in survival.record_files([study / "records"]):
        r = read_record(f)
        if thetas and not any(math.isclose(r["theta"], t) for t in thetas):
            continue
        g = groups.setdefault((r["start"], r["theta"]), {"runs": 0, "missing": 0, "q": []})
        g["runs"] += 1
        if r["outcome"] != "alive":
            continue
        h5 = run_file(study, f)
        if not h5.exists():
            g["missing"] += 1
            continue
        data = read_result(h5, ["flux/time", "flux/q"], finite=["flux/time", "flux/q"])
        g["q"].append(window_means(data["flux/time"], data["flux/q"], edges))
    out = []
    for (start, theta), g in sorted(groups.items()):
        q = np.array(g["q"], dtype=float).reshape(len(g["q"]), len(edges) - 1)
        means, errors = [], []
        for column in q.T:  # each window over the runs with a sample in it
            v = column[np.isfinite(column)]
            means.append(float(v.mean()) if v.size else math.nan)
            errors.append(float(v.std(ddof=1) / math.sqrt(v.size)) if v.size > 1 else math.nan)
        out.append({"start": start, "theta": theta, "alive": len(g["q"]) + g["missing"],
                    "runs": g["runs"], "missing": g["missing"],
                    "means": means, "errors": errors})
    return out


def markdown(rows, edges) -> str:
    head = [f"{a:g} - {b:g} s" for a, b in zip(edges[:-1], edges[1:])]
    lines = ["| start | theta | alive / runs | " + " | ".join(head) + " |",
             "|---|---|---|" + "---|" * len(head)]
    for r in rows:
        cells = ["" if not math.isfinite(m) else f"{m:.5f}" + (
            f" +- {e:.5f}" if math.isfinite(e) else "") for m, e in zip(r["means"], r["errors"])]
        alive = f"{r['alive']}/{r['runs']}" + (f" ({r['missing']} without a run file)"
                                                if r["missing"] else "")
        lines.append(f"| {r['start']} | {r['theta']:g} | {alive} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("studies", nargs="+", help="study folders with records/ and results/ "
                                               "(studies/finite_size/rest_L1000)")
    ap.add_argument("--windows", nargs="+", type=float, default=[0.5, 2.0, 5.0, 7.5, 10.0],
                    help="the windows' edges (s, increasing; default 0.5 2 5 7.5 10)")
    ap.add_argument("--theta", nargs="*", type=float, help="only these theta")
    ap.add_argument("--out", help="also write the tables to this markdown file")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write --out even if it has fewer table rows than the page there now")
    args = ap.parse_args(argv)
    edges = args.windows
    if len(edges) < 2 or any(b <= a for a, b in zip(edges[:-1], edges[1:])):
        raise ConfigError(f"--windows {' '.join(map(str, edges))}: give two or more edges in "
                         "increasing order (s), e.g. --windows 0.5 2 5 10")
    if args.out:
        check_writable(Path(args.out), "flux windows' file")
    parts = []
    for study in map(Path, args.studies):  # every study checked before any is read
        if not (study / "records").is_dir():
            raise ConfigError(f"{study} has no records/ folder: give a study folder "
                              "(studies/finite_size/rest_L1000)")
    for study in map(Path, args.studies):
        rows = table(study, edges, args.theta)
        if rows and all(r["missing"] == r["alive"] for r in rows):
            raise ConfigError(f"no run file under {study}/results for any run alive at its "
                              "cap: the flux over time needs the runs' HDF5 files, which stay "
                              "on the machine that ran the study (rerun the study there, or "
                              "copy its results/ folder)")
        parts.append(f"## {study}\n\nThe survivors' mean q~ over windows of their run (+- "
                     "the standard error over the runs; blank: no sample in the window):\n\n"
                     + markdown(rows, edges))
    text = "\n".join(parts)
    print(text)
    if args.out:
        command = " ".join(["python -m saltation.analysis.reports.flux_windows", *args.studies,
                            "--windows", *(f"{e:g}" for e in edges)]
                           + (["--theta", *(f"{t:g}" for t in args.theta)] if args.theta
                              else []))
        write_pages({args.out: "# Is the survivors' flux steady by the cap?\n\nGenerated by `"
                     + command + "` (analysis/reports/flux_windows.py) from the runs' HDF5 files, "
                     "which stay on the machine that ran the studies (the records hold only "
                     "q_sat, the mean over the second half of each run).\n\n" + text},
                    args.allow_shrink)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
