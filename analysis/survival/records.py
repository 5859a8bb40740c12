"""The per-run records (issue 12) and how a study reads them: one small JSON per run
(``record``, ``write_record``), read back with the study and its parameters
(``read_records``), an outcome as the studies count it (``sustained``), the edge of a
set of records (``edge_of_records``), and the table of every run that the study's claims
are built from (``csv_text``, ``markdown``).

    python -m saltation.analysis.survival.records studies/statistics/*/records \\
        --out docs/onset_statistics.csv --table docs/statistics/table.md
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np

from saltation.atomic import write_pages, write_text
from saltation.stopping import flux_threshold
from saltation.parameters import (ADDED_LATER, ConfigError, check_writable, defaults,
                                  exits_on_bad_input)
from saltation.readers import read_record
from saltation.analysis.survival.lifetimes import per_theta
from saltation.analysis.survival.share import NO_EDGE, profile_interval


COLUMNS = ("law", "start", "theta", "seed", "outcome", "lifetime", "cap", "q_sat", "q_sat_err")
BOX_COLUMNS = ("box_width", "n_grains")  # D and grains (finite-size scaling, issue 25)


def record(h5_path, start: str, start_h5=None) -> dict:
    """The per-run record of a run's HDF5 file (a row of docs/onset_statistics.csv and
    what it was made with): ``start`` is "rest" (a run from rest), "saltating" (a
    lifetime run, whose saturated start state is the final state of the run ``start_h5``:
    that run must have been alive at its end) or "flux" (a run from rest as a sample of
    the saturated flux: it may have stopped once its flux was known to flux_precision). A run died (lifetime = its settle time, the
    last time transport was active) or was alive at the cap (lifetime = the cap, the
    requested duration)."""
    import h5py

    from saltation.analysis.run.profiles import bed_series, record_profiles
    from saltation.analysis.run.results import summarise

    if start_h5 is not None:
        first = summarise(start_h5)
        if not first["sustained"]:
            raise ValueError(
                f"{h5_path} continues no saltating state: transport in its start run "
                f"{start_h5} (theta {first['theta']:g}, seed {first['seed']}) died (last "
                f"active at {first['settle_time']:.2f} s). Raise the config's lifetime/from_theta or "
                "its duration, or drop that seed")
    row = summarise(h5_path)
    with h5py.File(h5_path, "r") as h5:
        a = h5.attrs
        config = json.loads(a["config"])
        versions = json.loads(a["versions"])
        cap = float(a["duration_requested"])
        wall = float(a["wall_time"])
        ranks = int(a.get("ranks", 1))  # MPI ranks (saltation run --ranks; 1 before it)
        wind = wind_summary(h5["wind/time"][:], h5["wind/clipped_fraction"][:],
                            h5["wind/tau_bed_ratio"][:], h5["wind/u_5D"][:])
        bed = None
        if start == "flux":
            bed = bed_series(h5["wind/time"][:], h5["wind/h_grain"][:], h5["wind/h0"][:],
                             float(a["diameter"]))
        kicks = None
        if row["scene"] == "perturb":
            kicks = perturbation_outcomes(
                h5["flux/time"][:], h5["flux/q"][:], h5["perturbations/time"][:],
                config["perturb_period"], flux_threshold(config), row["duration"],
                bool(row["settled"]))
    died = bool(row["settled"])
    # a flux sample (start "flux") may stop once its flux is known to flux_precision; a
    # lifetime sample must reach its cap
    if start != "flux" and not died and row["duration"] < 0.99 * cap:  # (whole callbacks)
        raise ValueError(f"{h5_path} stopped at {row['duration']:.3f} s with transport alive, "
                         f"before its cap of {cap:g} s: it is no sample of a lifetime (run the "
                         "statistics studies with flux_precision = 0, the default)")
    return {"law": config["contact_model"], "start": start, "theta": row["theta"],
            "seed": row["seed"], "outcome": "died" if died else "alive",
            # a flux sample stopped early lived at least as long as it ran
            "lifetime": row["settle_time"] if died else (row["duration"] if start == "flux"
                                                         else cap), "cap": cap,
            "q_sat": row["q_sat"], "q_sat_err": row["q_sat_err"], "scene": row["scene"],
            "duration_simulated": row["duration"], "wall_time": wall,
            "parameters": config, "versions": versions, "wind": wind,
            **({"perturbations": kicks} if kicks is not None else {}),
            # a run on several MPI ranks says so (a one-rank record is as it always was)
            **({"ranks": ranks} if ranks > 1 else {}),
            # a flux sample keeps its steady-state profiles and its bed against time
            **({"profiles": record_profiles(h5_path), "bed": bed} if bed is not None else {})}


def wind_summary(t, clipped, tau_bed, u_5d, first: float = 1.0) -> dict:
    """The wind diagnostics a record keeps (pure; a run's wind series): the mean share of
    clipped slabs (the grain stress at or above rho_a u*^2, where the wind is cut to zero),
    the grain stress at the bed over rho_a u*^2 and the wind 5 D above the bed (m/s), over
    the ``first`` s after the start and over the rest of the run. Whether a state carried
    over from a higher theta clips the wind at a lower one shows in the first second."""
    t = np.asarray(t, dtype=float)
    out = {"first_s": first}
    for name, series in (("clipped_fraction", clipped), ("tau_bed_ratio", tau_bed),
                         ("u_5D", u_5d)):
        x = np.asarray(series, dtype=float)
        early, late = x[t < t[0] + first] if t.size else x, x[t >= t[0] + first] if t.size else x
        out[name + "_first"] = float(early.mean()) if early.size else math.nan
        out[name + "_rest"] = float(late.mean()) if late.size else math.nan
    return out


def perturbation_outcomes(t, q, kicks, period: float, threshold: float, t_end: float,
                          settled: bool, window: float = 0.1) -> list[dict]:
    """What each bed perturbation of the perturb scene did (pure; arrays of a run's flux
    record). The bed was at rest at a time T when q~ stayed below ``threshold`` over the
    ``window`` (s) before T. A perturbation at t_k onto a bed at rest restarted transport
    when the bed is not at rest one ``period`` later, at the next perturbation: transport
    lived a full period on its own. Perturbations onto a moving bed are left out, and so
    are those whose next period outlasts the run's record (``t_end``, s) unless the run
    stopped because transport died (``settled``: it stops once transport has stayed dead
    for settle_hold plus one period, so such a kick failed). Returns [{time, restarted}]."""
    t, q = np.asarray(t, dtype=float), np.asarray(q, dtype=float)

    def at_rest(when):
        sel = (t >= when - window) & (t < when)
        return bool(sel.any()) and bool(np.all(q[sel] < threshold))

    out = []
    for tk in np.asarray(kicks, dtype=float):
        if not at_rest(tk):
            continue
        later = tk + period
        if later > t_end + 1e-9:
            # the record ends before the next perturbation: the kick failed if the run
            # stopped because transport died; at the cap its outcome is unknown
            if settled:
                out.append({"time": float(tk), "restarted": False})
            continue
        out.append({"time": float(tk), "restarted": not at_rest(later)})
    return out


def write_record(h5_path, start: str, out, start_h5=None) -> None:
    """``record`` as JSON at ``out`` (atomically)."""
    write_text(out, json.dumps(record(h5_path, start, start_h5), indent=1, sort_keys=True)
               + "\n")


def study_of(path) -> str:
    """The study a record file belongs to, from its path: the two folders before its
    ``records`` folder (studies/statistics/normal_rest/records/... -> "statistics/
    normal_rest"), or its own folder's name where the path has no ``records``."""
    parts = Path(path).parts
    if "records" not in parts:
        return Path(path).parent.name
    at = len(parts) - 1 - parts[::-1].index("records")
    return "/".join(p for p in parts[max(0, at - 2):at] if p != "studies")


def record_files(paths) -> list[Path]:
    """The record files at ``paths``: JSON files, or folders searched for them. A path that
    does not exist is refused (a typo would otherwise read as a study without records)."""
    files = []
    for p in map(Path, paths):
        if not p.exists():
            raise ConfigError(f"{p} does not exist: give per-run records (JSON) or folders "
                              "holding them, such as studies/statistics/normal_rest/records")
        files += sorted(p.rglob("*.json")) if p.is_dir() else [p]
    return files


def read_records(paths, pool_models: bool = False) -> list[dict]:
    """The rows (COLUMNS, wall_time, scene, perturbations, model, study) of the records at
    ``paths`` (JSON files, or folders searched for them), sorted by law, start, theta,
    seed. Records of one contact law made with different parameters are refused: they are
    not one sample. So are records of different model versions (``versions.model``,
    saltation.provenance.MODEL_VERSION: the code computed something else), unless
    ``pool_models`` says to pool them anyway. Each record is checked against the schema
    (saltation.readers.read_record)."""
    rows, made_with, seen = [], {}, {}
    for f in record_files(paths):
        r = read_record(f)
        run = (r["law"], r["start"], r.get("scene", "plain"), r["theta"], r["seed"])
        if run in seen:
            raise ConfigError(f"{seen[run]} and {f} are records of the same run (law, start, "
                             f"scene, theta, seed = {run}): give each study's records once")
        seen[run] = f
        model = r["versions"].get("model")
        if model is None:
            raise ConfigError(f"{f} says no model version (versions.model): it predates the "
                             "stamp (docs/model.md, \"Model versions\"); redo its run "
                             "(delete the record)")
        key = json.dumps(ADDED_LATER | r["parameters"], sort_keys=True)
        first = made_with.setdefault(r["law"], (key, f, model))
        if key != first[0]:
            raise ConfigError(f"the records {first[1]} and {f} of the contact law {r['law']!r} "
                             "were made with different parameters: keep one set (delete "
                             "the others' records to redo those runs)")
        if model != first[2] and not pool_models:
            raise ConfigError(f"the records {first[1]} (model version {first[2]}) and {f} "
                             f"(model version {model}) of the contact law {r['law']!r} were "
                             "made by different models (docs/model.md, \"Model versions\"): "
                             "redo the older runs (delete their records), or pool them "
                             "anyway with --pool-models (make statistics-report "
                             "POOL_MODELS=1)")
        made = ADDED_LATER | r["parameters"]
        rows.append({c: r[c] for c in COLUMNS} | {"wall_time": r["wall_time"],
                                                  "scene": r.get("scene", "plain"),
                                                  "perturbations": r.get("perturbations"),
                                                  "model": model,
                                                  "study": study_of(f),
                                                  "box_width": made.get("box_width"),
                                                  "n_grains": made.get("n_grains"),
                                                  "flux_threshold": flux_threshold(
                                                      defaults() | made)})
    return sorted(rows, key=lambda r: (r["law"], r["start"], r["theta"], r["seed"]))


def survivors_flux_above(rows: list[dict], theta_50: float, above: float) -> dict:
    """The survivors' flux a step above an edge: at the theta run nearest theta_50 +
    ``above``, the mean q~ of the runs alive at the cap and its standard error (NaN where
    fewer than two live). Returns {theta, q, q_err, alive}."""
    out = {"theta": math.nan, "q": math.nan, "q_err": math.nan, "alive": 0}
    if not (rows and math.isfinite(theta_50)):
        return out
    levels = np.unique([r["theta"] for r in rows])
    out["theta"] = float(levels[np.argmin(np.abs(levels - (theta_50 + above)))])
    qs = np.array([r["q_sat"] for r in rows if r["theta"] == out["theta"]
                   and r["outcome"] == "alive"])
    if qs.size:
        out.update(q=float(qs.mean()), alive=int(qs.size),
                   q_err=float(qs.std(ddof=1) / math.sqrt(qs.size)) if qs.size > 1
                   else math.nan)
    return out


def sustained(record: dict) -> bool:
    """Whether a record's run kept transport going to its cap. In the perturb scene a run
    never "dies" by the settle rule (every perturbation lifts grains faster than
    settle_speed, once a period), so there it is alive only with a saturated flux above
    the flux threshold over the second half of the run: the letter's theta_t is where the
    perturbations restart and sustain transport, not where they merely keep kicking."""
    if record["outcome"] != "alive":
        return False
    if record.get("scene", "plain") != "perturb":
        return True
    q = record.get("q_sat", math.nan)
    threshold = record["flux_threshold"] if "flux_threshold" in record else \
        flux_threshold(record["parameters"])  # (a row of read_records, or a record)
    return bool(math.isfinite(q) and q > threshold)


def edge_of_records(rows: list[dict], start: str, scene: str = "plain") \
        -> tuple[list[dict], dict]:
    """The records of ``start`` in ``scene`` and profile_interval of their outcomes (all
    NaN where there are none): the theta_50 of one study's records. The rows come back
    with their outcome as ``sustained`` reads it (in the perturb scene: with a flux)."""
    rows = [r | {"outcome": "alive" if sustained(r) else "died"} for r in rows
            if r["start"] == start and r.get("scene", "plain") == scene]
    if not rows:
        return rows, dict(NO_EDGE)
    theta = np.array([r["theta"] for r in rows], dtype=float)
    alive = np.array([r["outcome"] == "alive" for r in rows], dtype=bool)
    return rows, profile_interval(theta, alive)


def csv_text(rows: list[dict], extra: tuple = ()) -> str:
    """docs/onset_statistics.csv: one line per run, COLUMNS, the box (box_width in D,
    n_grains), the model version and the ``extra`` columns of the rows (such as
    ``ignited``: a flag is written 1 or 0, a value None as an empty field)."""
    cols = COLUMNS + BOX_COLUMNS + ("model",) + tuple(extra)

    def cell(v):
        if v is None:
            return ""
        if isinstance(v, (bool, np.bool_)):
            return str(int(v))
        return format(v, ".6g") if isinstance(v, float) else str(v)
    lines = [",".join(cols)]
    lines += [",".join(cell(r.get(c) if c in BOX_COLUMNS else r[c]) for c in cols)
              for r in rows]
    return "\n".join(lines) + "\n"


def markdown(table: list[dict]) -> str:
    """The per-theta table with units."""
    def s(x, fmt, upper=False):
        if x == math.inf:
            return "open" if upper else "> cap"
        return "-" if math.isnan(x) else format(x, fmt)

    lines = ["| law | start | theta | runs | alive at the cap (95 % Wilson) | median lifetime "
             "(s, 95 %) | mean death time of the runs that died (s) | cap (s) | "
             "q~ of the live runs | CPU (min) |", "|---|---|---|---|---|---|---|---|---|---|"]
    for t in table:
        death = ("-" if t["died"] == 0 else f"{t['mean_death']:.2f}"
                 + ("" if math.isnan(t["mean_death_err"]) else f" +- {t['mean_death_err']:.2f}")
                 + f" ({t['died']})")
        lines.append(f"| {t['law']} | {t['start']} | {t['theta']:g} | {t['runs']} | "
                     f"{t['alive']}/{t['runs']} ({t['share_low']:.2f} - {t['share_high']:.2f}) | "
                     f"{s(t['median_lifetime'], '.2f')} ({s(t['median_low'], '.2f')} - "
                     f"{s(t['median_high'], '.2f', upper=True)}) | {death} | {t['cap']:g} | "
                     f"{s(t['q_alive'], '.4f')}"
                     + ("" if math.isnan(t["q_alive_err"]) else f" +- {t['q_alive_err']:.4f}")
                     + f" | {t['cpu_time'] / 60:.1f} |")
    return "\n".join(lines) + "\n"


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("records", nargs="+", metavar="RECORDS",
                    help="per-run records (JSON) or folders holding them, e.g. "
                         "studies/statistics/normal_rest/records")
    ap.add_argument("--out", required=True, help="CSV of every run (docs/onset_statistics.csv)")
    ap.add_argument("--table", help="also write the per-theta table (markdown) here")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write even if a page has fewer rows than the one there now")
    args = ap.parse_args(argv)
    for path, what in ((args.out, "table of runs"), (args.table, "per-theta table")):
        if path:
            check_writable(path, what)
    from saltation.analysis.survival.models import ignited

    rows = [r | {"ignited": ignited(r)} for r in read_records(args.records)
            if r["scene"] == "plain"]
    if not rows:
        raise ConfigError(f"no record of a plain run in {' '.join(args.records)}: give the "
                          "records of a study (studies/statistics/normal_rest/records)")
    table = markdown(per_theta(rows))
    pages = {args.out: csv_text(rows, extra=("ignited", "study"))}
    if args.table:
        pages[args.table] = table
    write_pages(pages, args.allow_shrink)
    print(table, end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
