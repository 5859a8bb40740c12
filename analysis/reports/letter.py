"""The letter's headline numbers beside ours at the thickness that gives its onset
(T_letter = 0.2 D): docs/letter.md and docs/letter.csv.

The letter's 2D slice has a thickness it never states; the system thickness T moves the
onset more than any other choice (docs/sensitivity.md), and at T = 0.2 D the plain start
from rest gives the letter's theta_c = 0.048 within its interval. Every number is read
from the records of the studies that measure it at that T, each with its 95 % interval:

* theta_c and theta_t (perturb, lift) and the saltating state's theta_50: the adaptive
  onset searches config/sensitivity_thickness/{rest,perturb,lift,saltating}_T0.2.yaml;
* q~_0 and A of q~_s = q~_0 + A (theta - theta_c) theta^(1/2), theta_c held at ours: the
  flux records of config/letter/flux_T0.2.yaml (weighted least squares, a bootstrap over
  the seeds; analysis/reports/flux_law/);
* t_0 and p of t_s = t_0 [theta / (theta_c - theta)]^p: the Kaplan-Meier median lifetimes
  per theta below theta_c of config/letter/settle_T0.2.yaml and of the search from rest;
* the Bagnold focus: the crossings of the flux records' seed-mean wind profiles.

A quantity not measured yet has an empty row that says which study gives it.

    python -m saltation.analysis.reports.letter        (make letter-report)
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

from saltation.analysis.reports import flux_law
from saltation.analysis.survival import onset_search
from saltation.analysis.reports import sensitivity as sensitivity_report
from saltation.analysis import survival
from saltation.atomic import write_pages
from saltation.parameters import check_writable, exits_on_bad_input

T_LETTER = 0.2  # D: where theta_50 from rest is the letter's 0.048 within its interval
SEARCHES = {start: Path(f"config/sensitivity_thickness/{start}_T0.2.yaml")
            for start in ("rest", "perturb", "lift", "saltating")}
FLUX = Path("studies/letter/flux_T0.2/records")
SETTLE = Path("studies/letter/settle_T0.2/records")
# the letter's numbers (its Fig. 3 and text; q~_0 and A are not quoted in this project)
LETTER = {"theta_c": 0.048, "theta_t_perturb": 0.037, "theta_t_lift": 0.036,
          "band_perturb": 0.037 / 0.048, "band_lift": 0.036 / 0.048, "t_0": 0.524,
          "p": 1.5, "focus_mm": 5.0}
COLUMNS = ("quantity", "letter", "ours", "lo", "hi", "verdict", "source")


def _row(quantity, key, ours=math.nan, lo=math.nan, hi=math.nan, source="", runs=None,
         final=True):
    """One row; ``final`` False: the study behind it is still running (the verdict is
    marked preliminary)."""
    letter = LETTER.get(key, math.nan)
    if not math.isfinite(ours):
        verdict = "not measured yet"
    elif not math.isfinite(letter):
        verdict = "no number of the letter's here"
    elif math.isfinite(lo) and math.isfinite(hi):
        verdict = "agrees" if lo <= letter <= hi else "differs"
    else:
        verdict = "no interval"
    if not final and math.isfinite(ours):
        verdict = f"preliminary: {verdict}"
    return {"quantity": quantity, "letter": letter, "ours": ours, "lo": lo, "hi": hi,
            "verdict": verdict, "source": source + (f" ({runs} runs)" if runs else "")}


def onsets() -> dict:
    """{start: the sensitivity report's row} of the searches at T_letter that have records."""
    from saltation.study_config import load_and_validate

    out = {}
    for start, path in SEARCHES.items():
        folder = onset_search.study_folder(path)
        if not (path.is_file() and (folder / "records").is_dir()):
            continue
        config = load_and_validate(path)
        rows = survival.read_records([folder / "records"])
        if rows:
            left, _ = onset_search.next_runs(config, onset_search.outcomes_of(config, folder))
            out[start] = sensitivity_report.summarise(
                rows, "system_thickness", str(T_LETTER), "", onset_search.start_of(config),
                onset_search.scene_of(config)) | {"finished": not left}
    return out


def _running(records) -> bool:
    """Whether a fixed-design study (config/letter/NAME.yaml) still lacks records."""
    from saltation.analysis.reports.finite_size import missing_runs
    from saltation.study_config import load_and_validate

    config = Path("config/letter") / f"{Path(records).parent.name}.yaml"
    return config.is_file() and missing_runs(load_and_validate(config),
                                             Path(records).parent) > 0


def flux_rows(theta_c: float, final: bool = True) -> list[dict]:
    """q~_0 and A with theta_c held at ours, from the flux records at T_letter."""
    records = flux_law.read_flux_records(FLUX)
    points = flux_law.pooled_errors(flux_law.per_theta(records)) if records else []
    points = [p for p in points if p["theta"] > theta_c] if math.isfinite(theta_c) else []
    source = f"{FLUX}, theta_c held at ours"
    if len(points) < 3:
        return [_row("q~_0 (the jump at theta_c)", "q_0", source=source),
                _row("A", "A", source=source)]
    laws = flux_law.with_edge(theta_c)
    fit = flux_law.fit_law("letter_at_edge", [p["theta"] for p in points],
                           [p["q"] for p in points],
                           [p.get("q_err_fit", p["q_err"]) for p in points], laws)
    ci = flux_law.bootstrap_fits(points, "letter_at_edge", laws=laws)
    runs = len(records)
    final = final and not _running(FLUX)
    return [_row("q~_0 (the jump at theta_c)", "q_0", fit["params"]["q_0"], *ci["q_0"],
                 source, runs, final),
            _row("A", "A", fit["params"]["A"], *ci["A"], source, runs, final)]


def settle_rows(theta_c: float, final: bool = True) -> list[dict]:
    """t_0 and p from the Kaplan-Meier median lifetimes per theta below theta_c."""
    from saltation.analysis.run.aggregate import fit_settle_times

    folders = [f for f in (SETTLE, onset_search.study_folder(SEARCHES["rest"]) / "records")
               if f.is_dir()]
    rows, seen = [], set()
    for folder in folders:  # one folder at a time: a run in both is counted once
        for r in survival.read_records([folder]):
            key = (r["law"], r["theta"], r["seed"])
            if r["start"] == "rest" and r["scene"] == "plain" and key not in seen:
                seen.add(key)
                rows.append(r)
    table = [t for t in survival.per_theta(rows) if math.isfinite(theta_c)
             and t["theta"] < theta_c and math.isfinite(t["median_lifetime"])]
    source = f"{SETTLE} and the search from rest: Kaplan-Meier medians below theta_c"
    try:
        fit = fit_settle_times([t["theta"] for t in table],
                               [t["median_lifetime"] for t in table], theta_c)
    except ValueError:
        return [_row("t_0 (s)", "t_0", source=source), _row("p", "p", source=source)]
    runs = sum(t["runs"] for t in table)
    # before the settle study, only the search's few runs below theta_c; theta_c itself
    # final only once its search is (``final``)
    final = final and SETTLE.is_dir() and not _running(SETTLE)
    return [_row("t_0 (s)", "t_0", fit["t0"], fit["t0"] - 1.96 * fit["t0_err"],
                 fit["t0"] + 1.96 * fit["t0_err"], source, runs, final),
            _row("p", "p", fit["p"], fit["p"] - 1.96 * fit["p_err"],
                 fit["p"] + 1.96 * fit["p_err"], source, runs, final)]


def focus_row(theta_c: float) -> dict:
    records = flux_law.read_flux_records(FLUX)
    source = f"{FLUX}: crossings of the seed-mean wind profiles above theta_c"
    if not records or not math.isfinite(theta_c):
        return _row("Bagnold focus (mm above the bed)", "focus_mm", source=source)
    par = flux_law.parameters_of(records[0])
    f = flux_law.focus(records, theta_c, par["diameter"], flux_law._u_star_of)
    return _row("Bagnold focus (mm above the bed)", "focus_mm", f["height_mm"], f["low_mm"],
                f["high_mm"], source, len(records))


def table() -> list[dict]:
    found = onsets()
    rest = found.get("rest")
    theta_c = rest["theta_50"] if rest else math.nan
    rows = []
    names = {"rest": ("theta_c (plain, from rest)", "theta_c"),
             "perturb": ("theta_t (perturb, c = 0.2)", "theta_t_perturb"),
             "lift": ("theta_t (lift)", "theta_t_lift"),
             "saltating": ("theta_50 of the saltating state", "theta_saltating")}
    for start, (label, key) in names.items():
        r = found.get(start)
        src = str(SEARCHES[start]) + ("" if r is None or r.get("finished", True) else
                                      ", running")
        rows.append(_row(label, key, *(r["theta_50"], r["lo"], r["hi"]) if r else (),
                         source=src, runs=r["runs"] if r else None,
                         final=r is None or r.get("finished", True)))
    for start in ("perturb", "lift", "saltating"):
        r = found.get(start)
        if r and rest and math.isfinite(r["theta_50"]) and math.isfinite(theta_c):
            b = sensitivity_report.band(r, rest)
            rows.append(_row(f"band: {start} over plain from rest", f"band_{start}",
                             b["ratio"], b["lo"], b["hi"], "the two searches above",
                             final=r.get("finished", True) and rest.get("finished", True)))
        else:
            rows.append(_row(f"band: {start} over plain from rest", f"band_{start}",
                             source="the two searches above"))
    done = rest is not None and rest.get("finished", True)  # theta_c held at a final value
    return rows + flux_rows(theta_c, done) + settle_rows(theta_c, done) + [focus_row(theta_c)]


def _fmt(x) -> str:
    return "" if not (isinstance(x, float) and math.isfinite(x)) else f"{x:.4g}"


def csv_text(rows) -> str:
    lines = [",".join(COLUMNS)]
    for r in rows:
        cells = [_fmt(r[c]) if c in ("letter", "ours", "lo", "hi") else str(r[c])
                 for c in COLUMNS]
        lines.append(",".join(f'"{c}"' if "," in c else c for c in cells))
    return "\n".join(lines) + "\n"


def markdown(rows) -> str:
    done = sum(r["verdict"] != "not measured yet" for r in rows)
    lines = ["# The letter's numbers at T = 0.2 D", "",
             "Generated by `make letter-report` (analysis/reports/letter.py). The letter (Carneiro, "
             "Pähtz and Herrmann, Phys. Rev. Lett. 107, 098001, 2011) does not state the "
             "thickness T of its 2D slice, which sets the onset (docs/sensitivity.md); at "
             f"T = {T_LETTER:g} D the plain start from rest gives its theta_c = 0.048 within "
             "the interval. Each of our numbers with its 95 % interval and the study it "
             "comes from; a verdict says whether the letter's number lies inside that "
             f"interval. Measured so far: {done} of {len(rows)}.", "",
             "| quantity | the letter | ours | 95 % interval | verdict | source |",
             "|---|---|---|---|---|---|"]
    for r in rows:
        span = (f"{_fmt(r['lo'])} - {_fmt(r['hi'])}" if math.isfinite(r["lo"]) else "")
        lines.append(f"| {r['quantity']} | {_fmt(r['letter'])} | {_fmt(r['ours'])} | {span} "
                     f"| {r['verdict']} | {r['source']} |")
    return "\n".join(lines) + "\n"


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", default="docs", help="where letter.md and letter.csv go")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the pages even where they would have fewer rows than now")
    args = ap.parse_args(argv)
    docs = Path(args.docs)
    for name in ("letter.md", "letter.csv"):
        check_writable(docs / name, "letter report's file")
    rows = table()
    write_pages({docs / "letter.md": markdown(rows), docs / "letter.csv": csv_text(rows)},
                args.allow_shrink)
    print(markdown(rows), end="")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
