"""Finite-size scaling of the onset (issue 25): docs/finite_size.md, docs/finite_size.csv,
docs/finite_size.json and docs/figures/finite_size.png from the onset searches at other box
widths (read.py), their scaling (fit.py) and its verdict: a sharp transition with or
without a jump, a crossover that sharpens with L, or no sign of either.

    python -m saltation.analysis.reports.finite_size config/finite_size/*.yaml
    make finite-size-report
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from scipy import stats

from saltation.atomic import write_pages
from saltation.output import strict_json
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.statistics import Z95
from saltation.analysis.reports.finite_size.read import FIXED_THETAS, collect, thickness_of
from saltation.analysis.reports.finite_size.plot import figure
from saltation.analysis.reports.finite_size.fit import (MIN_WIDTHS, collect_long, measured_cost,
                                                        scaling)


def _scaling_markdown(sc) -> list[str]:
    lines = ["", "## Verdict", "",
             "The rule (analysis/reports/finite_size/, `scaling`): the logistic width w shrinks "
             "with L, the decay rate above the threshold (at a theta above the 95 % "
             "interval of the infinite box's theta_50) falls with L and none below it "
             "(under that interval) falls: a sharp transition, with a jump if the survivors' "
             "flux at the infinite box's threshold (a line through q~(theta) near the edge, "
             "every width, read at that theta_50) is above 0 over its whole interval, also "
             "with the long caps' survivors' flux in place of the 10 s survivors' where they "
             "have survivors, without one if not; w shrinks but the decay above does not "
             "fall, or it falls below the threshold too: a crossover that sharpens with L. It "
             "needs theta_50 at "
             f"{MIN_WIDTHS} widths or more; every interval 95 %.", ""]
    for start in ("rest", "saltating"):
        res = sc[start]
        t = res["theta_inf"]
        inf = (f"theta_50 in an infinite box (a line in 1/L): {t['a']:.4f} "
               f"({t['a'] - Z95 * t['a_se']:.4f} - {t['a'] + Z95 * t['a_se']:.4f})"
               + (f"; the line's chi2 {t['chi2']:.1f} for {t['dof']} degree(s) of freedom "
                  f"(p = {stats.chi2.sf(t['chi2'], t['dof']):.2g}: does 1/L describe the "
                  "edges?)" if t["dof"] > 0 else "")
               if t else "theta_50 in an infinite box: needs two widths")
        lines += [f"From {start if start == 'rest' else 'the saltating state'} (L = "
                  f"{', '.join(f'{x:g}' for x in res['widths']) or 'none'} D): "
                  f"**{res['verdict']}**. {inf}.", ""]
        lines += [f"- {w}" for w in res["why"]] + [""]
    return lines


def _cost_markdown(cost) -> list[str]:
    """The cost paragraph from the side-by-side measurement (measured_cost)."""
    if not cost:
        return ["Cost against the grains: not measured yet (`python benchmarks/box_cost.py`)."]
    parts = []
    for state in dict.fromkeys(r["state"] for r in cost):
        rs = sorted((r for r in cost if r["state"] == state), key=lambda r: r["n_grains"])
        lo, hi = rs[0]["exponent_lo"], rs[0]["exponent_hi"]
        reading = ("linear" if lo <= 1 <= hi else "steeper than linear" if lo > 1
                   else "less than linear")
        parts.append(f"{state}: ~ grains^{rs[0]['exponent']:.2f} (rounds {lo:.2f} - {hi:.2f}), "
                     f"{reading}; " + ", ".join(f"{r['cpu_s_per_s']:.1f}" for r in rs)
                     + " CPU s per simulated s at " + ", ".join(f"{r['n_grains']:.0f}" for r in rs)
                     + " grains")
    return ["Cost against the grains (measured side by side, "
            "[benchmarks/box_cost.md](benchmarks/box_cost.md); 1 is linear): "
            + "; ".join(parts) + "."]


def _q_cell(q) -> str:
    """q~ +- its standard error (alive / runs) of a q_by_theta entry or a long cap's row."""
    value, err, alive, runs = q
    if not alive or not math.isfinite(value):
        return f"({alive}/{runs})"
    return f"{_f(value)}{' +- ' + _f(err) if math.isfinite(err) else ''} ({alive}/{runs})"


def _long_markdown(longs, points=()) -> list[str]:
    """The long caps' table and fits; beside each theta's survivors' flux at the cap, that of
    the 10 s survivors of the same width and theta (``points``' q_by_theta, each start)."""
    if not longs:
        return ["", "Long caps (config/finite_size/long_L*.yaml, `make finite-size-long`): no "
                "records yet.", ""]
    lines = ["", "Long caps: the saltating state's (with the same width's 10 s records for the "
             "divergence fit) and starts from rest capped longer (lifetimes from wind-on, the "
             "ignition included; no fit):", "",
             "| config | start | L (D) | theta | runs | deaths | cap (s) | latest death (s) | "
             "median lifetime (s, 95 %) | restricted mean (s) | median the runs read at 10 s "
             "predict "
             "(s): diverging, exponential | survivors' q~ at the cap (second half; alive / "
             "runs) | 10 s survivors' q~ at this L and theta |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for g in longs:
        for t in g["table"]:
            m = t["median"]
            pred = g.get("predicted", {}).get(t["theta"])
            tens = "; ".join(f"{p['start']}: {_q_cell(p['q_by_theta'][t['theta']])}"
                             for p in points if p["L"] == g["L"]
                             and t["theta"] in p.get("q_by_theta", {})
                             and math.isfinite(p["q_by_theta"][t["theta"]][0]))
            at_cap = _q_cell((t["q"], t["q_err"], t["alive"], t["runs"]))
            lines.append(f"| {g['config']} | {g.get('start', 'saltating')} | {g['L']:g} | "
                         f"{t['theta']:g} | {t['runs']} | "
                         f"{t['deaths']} | {t['cap']:g} | {_f(t['longest_death'], '.1f')} | "
                         f"{_f(m[0], '.1f') or 'inf'} "
                         f"({_f(m[1], '.1f') or 'inf'} - {_f(m[2], '.1f') or 'inf'}) | "
                         f"{_f(t['restricted_mean'], '.1f')} | "
                         + (f"{_f(pred[0], '.1f') or 'inf'}, {_f(pred[1], '.1f')}"
                            if pred else "") + f" | {at_cap} | {tens} |")
    for g in longs:
        sf = g.get("short_fit")
        if sf:
            lines.append(f"\n{g['config']} read at 10 s (the same runs, read_at_cap): the "
                         f"divergence fit's theta_c = {sf['theta_c']:.4f}, p = {sf['p']:.2f}, "
                         f"t0 = {sf['t0']:.2f} s, k = {sf['k']:.2f}; its median at each theta "
                         "is the table's last column, beside the exponential law's (a = "
                         f"{sf['exponential']['a']:.3g} s, b = {sf['exponential']['b']:.4f}).")
        f = g["fit"]
        if g.get("start", "saltating") != "saltating":
            continue  # the table only
        if "error" in f:
            lines.append(f"\n{g['config']}: no divergence fit yet ({f['error']}).")
        else:
            lines.append(f"\n{g['config']}: the power law's theta_c = {f['theta_c']:.4f}, "
                         f"delta AIC over exponential growth {f['delta_aic']:.1f}, p = "
                         f"{g['p_value']:.2f} against its distribution under the fitted "
                         f"exponential law ({g['sims']} samples; the share at least as "
                         "extreme, not a probability that it diverges), from "
                         f"{g['runs_in_fit']} runs; the power of this design against the "
                         f"fitted power law {g['power']:.2f}.")
    return lines + [""]


def _f(x, spec=".4f"):
    return "" if not (isinstance(x, (int, float)) and math.isfinite(x)) else format(x, spec)


def markdown(points, rates) -> str:
    lines = ["# The onset against the box width (finite-size scaling)", "",
             "Generated by `make finite-size-report` (analysis/reports/finite_size/) from the "
             "records of `make finite-size` (the searches of config/finite_size/), `make "
             "finite-size-long` (its fixed designs: long caps, long_L*.yaml and "
             "long_rest_L*.yaml, and theta below the threshold, below_L*.yaml; they join "
             "their start's decay rates, and read at the 10 s cap its edge) and the 250 D "
             "references. "
             "theta_50: half of the starts alive at the 10 s cap, with its 95 % "
             "profile-likelihood interval and the logistic width w; the decay rate r "
             "(1/s) of transport after its delay, with its 95 % interval (Poisson, given the "
             "delay).", "",
             "| start | L (D) | runs | theta_50 | 95 % interval | w (95 %) | "
             "theta_ign,50 (half ignite, 95 %) | "
             + " | ".join(f"ignited at {t:g}" for t in FIXED_THETAS) + " | CPU h |",
             "|---|---|---|---|---|---|---|---|" + "---|" * len(FIXED_THETAS)]
    for p in points:
        ign = [f"{p[f'ignited_{t:g}'][0]}/{p[f'ignited_{t:g}'][1]}"
               if f"ignited_{t:g}" in p else "" for t in FIXED_THETAS]
        runs = (f"{p['runs']}" + (f" ({p['from_fixed']} of fixed designs, read at 10 s)"
                                  if p.get("from_fixed") else "")
                + ("" if p.get("finished", True) else " (running)"))
        edge = (f"{_f(p['theta_50'])} | {_f(p['lo'])} - {_f(p['hi'])} | {_f(p['w'], '.5f')} "
                f"({_f(p['w_lo'], '.5f')} - {_f(p['w_hi'], '.5f')})"
                if math.isfinite(p["theta_50"]) else "no edge yet (every run died or lived) | | ")
        lines.append(f"| {p['start']} | {p['L']:g} | {runs} | {edge} | "
                     + (f"{_f(p['ign_50'])} ({_f(p['ign_lo'])} - {_f(p['ign_hi'])})"
                        if math.isfinite(p.get("ign_50", math.nan)) else "")
                     + " | " + " | ".join(ign)
                     + f" | {p['cpu_h']:.1f} |")
    lines += ["", "The survivors' flux a step above the edge, the median lifetime (Kaplan-Meier, "
              "s; inf: more than half alive at the cap) at fixed theta, and the cost:", "",
              "| start | L (D) | grains | q~ at theta_50 + 0.002 (theta) | "
              + " | ".join(f"median lifetime at {t:g} (runs)" for t in FIXED_THETAS)
              + " | CPU s per simulated s (its records) |",
              "|---|---|---|---|" + "---|" * len(FIXED_THETAS) + "---|"]
    for p in points:
        med = []
        for t in FIXED_THETAS:
            m = p.get(f"median_{t:g}")
            med.append("" if m is None else f"{_f(m[0], '.2f') or 'inf'} ({_f(m[1], '.2f')} - "
                       f"{_f(m[2], '.2f') or 'inf'}; {m[3]})")
        lines.append(f"| {p['start']} | {p['L']:g} | {p.get('n_grains') or ''} | "
                     + (f"{_f(p['q_above'])} +- {_f(p['q_above_err'])} "
                        f"({_f(p['q_above_theta'], 'g')})" if math.isfinite(p["q_above"]) else "")
                     + " | " + " | ".join(med) + f" | {_f(p['cpu_s_per_s'], '.1f')} |")
    lines += ["", "The survivors' flux at the theta run at more than one width (q~ of the runs "
              "alive at the cap +- its standard error; alive / runs): does the flux at a "
              "given theta depend on the box?", ""]
    widths = sorted({p["L"] for p in points})
    lines += ["| start | theta | " + " | ".join(f"L = {w:g} D" for w in widths) + " |",
              "|---|---|" + "---|" * len(widths)]
    for start in ("rest", "saltating"):
        at = {p["L"]: p.get("q_by_theta", {}) for p in points if p["start"] == start}
        for theta in sorted({t for q in at.values() for t in q}):
            if sum(theta in q and q[theta][2] > 0 for q in at.values()) < 2:
                continue
            cells = ["" if at.get(w, {}).get(theta) is None else _q_cell(at[w][theta])
                     for w in widths]
            lines.append(f"| {start} | {theta:g} | " + " | ".join(cells) + " |")
    lines += ["", "Decay rates at the theta run at more than one width:", "",
              "| start | theta | " + " | ".join(f"L = {w:g} D" for w in
                                                 sorted({r['L'] for r in rates})) + " |",
              "|---|---|" + "---|" * len({r['L'] for r in rates})]
    widths = sorted({r["L"] for r in rates})
    for start in ("rest", "saltating"):
        for theta in sorted({r["theta"] for r in rates if r["start"] == start}):
            at = {r["L"]: r for r in rates if r["start"] == start and r["theta"] == theta}
            if len(at) < 2:
                continue
            cells = ["" if w not in at else f"({at[w]['runs']} run(s): no rate)"
                     if not math.isfinite(at[w]["rate"]) else
                     f"{_f(at[w]['rate'], '.3g')} ({_f(at[w]['rate_lo'], '.2g')} - "
                     f"{_f(at[w]['rate_hi'], '.2g')}; {at[w]['runs']})" for w in widths]
            lines.append(f"| {start} | {theta:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def csv_text(points) -> str:
    cols = ("start", "T", "L", "n_grains", "runs", "theta_50", "lo", "hi", "w", "w_lo", "w_hi",
            "ign_50", "ign_lo", "ign_hi", "q_above", "q_above_err", "cpu_s_per_s", "cpu_h")
    lines = [",".join(cols)]
    for p in points:
        lines.append(",".join(str(p.get(c, "")) if not isinstance(p.get(c), float)
                              else _f(p[c], ".6g") for c in cols))
    return "\n".join(lines) + "\n"


def _thickness_markdown(points) -> list[str]:
    """The section of the boxes at a thickness other than 1 D (issue 38, item 3: does the
    band at T_letter survive a larger box?): theta_50 per width and start, and the band
    (the saltating state's theta_50 over the start from rest's, sensitivity.band) per width
    with where it goes as L grows."""
    from saltation.analysis.reports.sensitivity import band

    lines = []
    for T in sorted({p["T"] for p in points}):
        at = [p for p in points if p["T"] == T]
        lines += ["", f"## At T = {T:g} D: does the band survive a larger box?", "",
                  "theta_50 of each start at each box width L (10 s caps), and the band "
                  "(the saltating state's theta_50 over the start from rest's at the same L, "
                  "open where its interval lies below 1). The 250 D points are the thickness "
                  "searches of config/sensitivity_thickness/.", "",
                  "| L (D) | start | runs | theta_50 | 95 % interval | search |",
                  "|---|---|---|---|---|---|"]
        for p in sorted(at, key=lambda p: (p["L"], p["start"])):
            lines.append(f"| {p['L']:g} | {p['start']} | {p['runs']} | {_f(p['theta_50'])} | "
                         f"{_f(p['lo'])} - {_f(p['hi'])} | "
                         f"{'done' if p['finished'] else 'running'} |")
        bands = []
        for L in sorted({p["L"] for p in at}):
            rest = next((p for p in at if p["L"] == L and p["start"] == "rest"), None)
            salt = next((p for p in at if p["L"] == L and p["start"] == "saltating"), None)
            if rest and salt and math.isfinite(rest["theta_50"]) and \
                    math.isfinite(salt["theta_50"]):
                b = band({k: salt[k] for k in ("theta_50", "lo", "hi")},
                         {k: rest[k] for k in ("theta_50", "lo", "hi")})
                bands.append((L, b))
        lines += [""] + [f"* L = {L:g} D: band {b['ratio']:.2f} ({b['lo']:.2f} - {b['hi']:.2f})"
                         + (", open" if b["hi"] < 1 else ", not resolved") for L, b in bands]
        if len(bands) >= 2:
            (l0, b0), (l1, b1) = bands[0], bands[-1]
            apart = b1["lo"] > b0["hi"] or b1["hi"] < b0["lo"]
            trend = ("closes" if b1["ratio"] > b0["ratio"] else "opens") if apart else \
                "stays within the intervals"
            lines.append(f"* From {l0:g} to {l1:g} D the band {trend}.")
        else:
            lines.append("* The band against L needs both starts at two widths at least "
                         "(`make finite-size-letter`).")
    return lines


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m saltation.analysis.reports.finite_size",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", help="config/finite_size/*.yaml")
    ap.add_argument("--docs", default="docs")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the pages even where they would have fewer rows than now")
    args = ap.parse_args(argv)
    docs = Path(args.docs)
    outs = (docs / "finite_size.md", docs / "finite_size.csv",
            docs / "figures" / "finite_size.png")
    for path in outs:
        check_writable(path, "finite-size report's file")
    from saltation.study_config import load_and_validate

    by_thickness = {}  # T (D): its configs; the scaling is of the default T = 1 D
    for path in args.configs:
        by_thickness.setdefault(thickness_of(load_and_validate(path)), []).append(path)
    base = by_thickness.pop(1.0, [])
    thin = [p for T, paths in sorted(by_thickness.items())
            for p in collect(paths, references={}, thickness=T)[0]]
    points, rates = collect(base)
    if not points:
        raise ConfigError(f"none of the {len(args.configs)} configs given has records (in "
                          "studies/finite_size/<name>/records/): nothing written; run the "
                          "studies first (make finite-size) or check the paths")
    longs = collect_long(base)
    sc = scaling(points, rates, longs)
    cost = measured_cost(docs / "benchmarks" / "box_cost.csv")
    write_pages({outs[0]: markdown(points, rates) + "\n".join(
        _scaling_markdown(sc) + _cost_markdown(cost) + _long_markdown(longs, points)
        + _thickness_markdown(thin)),
        outs[1]: csv_text(points + thin),
        # the scaling's numbers for the pages that quote them (docs/results.md's first
        # table: analysis/reports/claims.py), strict JSON
        docs / "finite_size.json": json.dumps(strict_json({"scaling": sc}), indent=1,
                                              allow_nan=False, default=float) + "\n"},
        args.allow_shrink)
    figure(points, rates, outs[2], sc, cost, longs)
    print(outs[0].read_text())
    return 0


