"""The flux law with statistics (issue 26, claims 4-7): docs/flux_law.md, docs/flux_law.csv,
docs/flux_law.json and the figures docs/figures/flux_law*.png from the flux records
(read.py), the laws fitted to them (fit.py) and the profiles' numbers (profiles.py).

    python -m saltation.analysis.reports.flux_law
    make flux-law-report
"""
from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from saltation.atomic import write_pages
from saltation.output import strict_json
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.analysis.reports.flux_law.read import (DEFAULT_GRAINS, DEPLETION,
                                                         DEPLETION_THETAS, FIELD, FIELD_SALTATING,
                                                         FIELD_SITE, LAW_SEEDS, SATURATED, SCALED,
                                                         _field_threshold, _u_star_of,
                                                         depletion_table, law_records,
                                                         parameters_of, per_theta, pooled_errors,
                                                         read_flux_records, statistics_edge)
from saltation.analysis.reports.flux_law.plot import figures
from saltation.analysis.reports.flux_law.fit import (FORMULAS, RANGES, against_laws,
                                                     bootstrap_fits, compare_laws,
                                                     field_linear_fit, field_points,
                                                     invariance_table, letter_at_onset,
                                                     site_fit_over, with_edge)
from saltation.analysis.reports.flux_law.profiles import focus, profile_numbers


CSV_COLUMNS = ("study", "theta", "n_grains", "runs", "alive", "q", "q_err", "tau_Pa", "Q_g_m_s",
               "Q_err_g_m_s", "cpu_h")


def _fmt(x, digits=4):
    return "-" if x is None or (isinstance(x, float) and not math.isfinite(x)) \
        else f"{x:.{digits}g}"


def collect(saturated=SATURATED, depletion=None, field=FIELD,
            field_saltating=FIELD_SALTATING, scaled=SCALED) -> dict:
    """Everything the report says, from the records present (empty parts where a study has
    no records yet)."""
    depletion = DEPLETION if depletion is None else depletion
    sat = read_flux_records(saturated)
    deep = {n: read_flux_records(f) for n, f in depletion.items()}
    law, grains = law_records(sat, deep)
    out = {"records": len(sat), "cpu_h": {},
           "points": [p | {"n_grains": grains[p["theta"]]} for p in per_theta(law)]}
    points = [p for p in out["points"] if p["alive"] > 0]
    out["cpu_h"]["saturated"] = sum(r["wall_time"] for r in sat) / 3600
    # a point's error is its seeds' scatter: a theta with one live seed has only that run's
    # block error, far smaller, which would pin the fit to it
    usable = pooled_errors([p for p in points if p["alive"] >= 2])
    out["edge"] = statistics_edge()
    laws = with_edge(out["edge"])
    out["laws"] = laws
    out["comparison"] = compare_laws(usable, RANGES, laws) if len(usable) >= 4 else []
    out["bootstrap"] = ({name: bootstrap_fits(usable, name, laws=laws) for name in laws}
                        if len(usable) >= 4 else {})
    out["letter_at_onset"] = letter_at_onset(out["comparison"], out["edge"], laws)
    for n, rs in deep.items():
        out["cpu_h"][f"depletion_N{n}"] = sum(r["wall_time"] for r in rs) / 3600
    out["depletion"] = depletion_table(sat, deep, DEPLETION_THETAS)
    out["depletion_records"] = {DEFAULT_GRAINS: [r for r in sat if r["theta"] in
                                                 DEPLETION_THETAS], **deep}
    # f and the wind from the law's records (the deepest bed), ln c from the saturated
    # study's dumps (the deeper beds' studies write none)
    out["profiles"] = profile_numbers(law, sat)
    onset = min((p["theta"] for p in points), default=math.nan)
    out["focus"] = (focus(law, onset, sat[0]["parameters"]["diameter"], _u_star_of)
                    if sat else {"height_mm": math.nan, "n_pairs": 0})
    out["saturated_records"] = sat
    out["law_records"] = law
    fr = read_flux_records(field)
    scaled_records = read_flux_records(scaled)
    out["invariance"] = invariance_table(sat, scaled_records)
    if scaled_records:
        out["cpu_h"]["scaled_d0.4"] = sum(r["wall_time"] for r in scaled_records) / 3600
    out["against_laws"] = against_laws(points, parameters_of(sat[0])) if sat else []
    out["field"] = field_points(fr) if fr else []
    out["field_fit"] = field_linear_fit(out["field"])
    out["site_fit_same_range"] = site_fit_over(out["field_fit"].get("tau_range_Pa"))
    out["cpu_h"]["field_site"] = sum(r["wall_time"] for r in fr) / 3600
    out["field_threshold"] = _field_threshold(field_saltating)
    out["cpu_h"]["field_site_saltating"] = out["field_threshold"]["cpu_h"]
    return out


def markdown(r: dict) -> str:
    from saltation.analysis.reports import field as field_data

    lines = ["# The flux law with statistics (claims 4-7)", "",
             "Generated by `make flux-law-report` (analysis/reports/flux_law/) from the flux "
             "records of `make flux-law` (config/flux_law/) and `make field-site` "
             "(config/field_site/): every run from rest until its saturated flux is known to "
             "3 % (the precision stop) or the cap. q~ is the mean over the seeds alive at "
             "their end, its error the standard error over them.", ""]
    lines += ["## The saturated flux", "",
              f"At each theta from the deepest bed with {LAW_SEEDS} runs or more there (a "
              "strong wind empties the default bed of 500 grains: below, bed depletion); "
              "the laws are fitted to these points.", "",
              "| theta | grains | runs | alive | q~ of the live runs | error | q~ of every run "
              "(dead: 0) | CPU h |", "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {p['theta']:g} | {p['n_grains']} | {p['runs']} | {p['alive']} | "
              f"{_fmt(p['q'])} | {_fmt(p['q_err'], 2)} | {_fmt(p['q_all'])} +- "
              f"{_fmt(p['q_all_err'], 2)} | {p['cpu_h']:.2f} |" for p in r["points"]]
    lines += ["", "## The laws", "",
              "Weighted least squares on the live runs' means above (theta with two live "
              "seeds or more), each weighted by the seeds' relative scatter pooled over the "
              "theta; parameters with 95 % bootstrap intervals (seeds resampled at each "
              "theta, 1000 resamples); AIC = chi^2 + 2 k; "
              "delta AIC against the best law of the same range (below 2: as good; above "
              "10: no support). The letter's law twice: theta_c free, and held at the "
              f"statistics' edge from rest, theta_50 = {_fmt(r.get('edge', math.nan), 3)} "
              "(docs/statistics/numbers.json), as claim 4 reads it.", ""]
    if r["comparison"]:
        lines += ["| theta range | law | points | parameters (95 % bootstrap interval over the "
                  "whole range) | chi^2 / dof | delta AIC | residuals (%) |",
                  "|---|---|---|---|---|---|---|"]
        for f in r["comparison"]:
            boot = r["bootstrap"].get(f["law"], {}) if f["range"] == RANGES[0] else {}
            params = ", ".join(
                f"{k} = {_fmt(v)}" + (f" ({_fmt(boot[k][0])} - {_fmt(boot[k][1])})"
                                      if k in boot else "") for k, v in f["params"].items())
            res = ", ".join(f"{100 * x:+.1f}" for x in f["residuals"])
            lines.append(f"| {f['range'][0]:g} - {min(f['range'][1], max(f['theta'])):g} | "
                         f"{FORMULAS[f['law']]} | {f['n_points']} | {params} | "
                         f"{f['chi2']:.1f} / {f['dof']} | {f['delta_aic']:.1f} | {res} |")
        onset = r.get("letter_at_onset")
        if onset:
            lines += ["", f"The letter's law with theta_c free, over the whole range, at the "
                      f"edge theta_50 = {_fmt(r['edge'], 3)}: q~ = "
                      f"{_fmt(onset['q_at_edge'], 3)}; it crosses zero at theta = "
                      f"{_fmt(onset['zero'], 3)} (its theta_c and q_0 are no threshold and "
                      "no jump: where q~ = 0 is what the curve says of the onset)."]
        lines.append("")
        lines.append("Bootstrap resamples fitted: " + ", ".join(
            f"{name} {b['fitted'][0]} of {b['fitted'][1]}" for name, b in
            r["bootstrap"].items()) + ".")
    else:
        lines.append("Not yet: fewer than four theta with two live seeds or more.")
    lines += ["", "## Bed depletion", "",
              "| theta | grains | runs | alive | q~ | ratio to 500 grains | grain surface at the "
              "start (D) | its lowest, seed mean (D) |", "|---|---|---|---|---|---|---|---|"]
    lines += [f"| {d['theta']:g} | {d['n_grains']} | {d['runs']} | {d['alive']} | "
              f"{_fmt(d['q'])} +- {_fmt(d['q_err'], 2)} | "
              + ("1 (the reference)" if d["n_grains"] == DEFAULT_GRAINS else
                 f"{_fmt(d['ratio'], 3)} +- {_fmt(d['ratio_err'], 2)}")
              + f" | {_fmt(d['surface_start_D'], 3)} | {_fmt(d['surface_lowest_D'], 3)} |"
              for d in r["depletion"]]
    lines += ["", "## Momentum transfer, concentration and the Bagnold focus (claims 5 and 6)",
              "", "f and the wind from the records of the law above (the deepest bed at each "
              "theta), the concentration c from the saturated study's 500-grain runs (the "
              "deeper beds' studies write no dumps).",
              "", "| theta | seeds | f's maximum above 1 D: seeds, median height (D) and range "
              "| inflection of ln c (D; from the seeds with profiles together, - for none "
              "decided) |", "|---|---|---|---|"]
    for p in r["profiles"]:
        lo, hi = p["peak_range_D"]
        lines.append(f"| {p['theta']:g} | {p['seeds']} | {p['peak_seeds']}: {_fmt(p['peak_D'], 3)}"
                     f" ({_fmt(lo, 3)} - {_fmt(hi, 3)}) | {_fmt(p['inflection_D'], 3)} "
                     f"({p['concentration_seeds']} seeds) |")
    fo = r["focus"]
    lines += ["", f"Bagnold focus: {_fmt(fo['height_mm'], 3)} mm above the bed (95 % interval "
              f"{_fmt(fo.get('low_mm'), 3)} - {_fmt(fo.get('high_mm'), 3)} mm, seeds "
              f"resampled; none with one seed at a theta), the mean of {fo['n_pairs']} "
              f"pairwise crossings (of {fo.get('pairs', 0)} pairs; the others do not cross "
              "above 1 D) of the seed-mean wind profiles for theta above the lowest theta "
              "with live runs; the letter: about 5 mm."]
    inv = r.get("invariance") or {}
    lines += ["", "## Claim 7 with seeds: the same flux in other units", "",
              "Grains of 0.4 mm with the defaults' Shields number, density ratio and Galileo "
              "number (config/flux_law/scaled_d0.4.yaml: the viscosity up by 2^(3/2), every "
              "time parameter and speed threshold by 2^(1/2)) against the saturated study's "
              "500-grain runs at the same theta and seeds; the ratio of the dimensionless "
              "fluxes (1 if the flux is invariant).", ""]
    if inv:
        lines += ["| theta | runs (alive), scaled | runs (alive), reference | q~ scaled | "
                  "q~ reference | ratio |", "|---|---|---|---|---|---|"]
        lines += [f"| {x['theta']:g} | {x['runs']} ({x['alive']}) | {x['reference_runs']} "
                  f"({x['reference_alive']}) | {_fmt(x['q'])} +- {_fmt(x['q_err'], 2)} | "
                  f"{_fmt(x['q_reference'])} +- {_fmt(x['q_reference_err'], 2)} | "
                  f"{x['ratio']:.3f} +- {x['ratio_err']:.3f} |" for x in inv["rows"]]
        lines += ["", f"Weighted mean ratio over the theta: {inv['ratio']:.4f} +- "
                  f"{inv['ratio_err']:.4f}."]
    else:
        lines.append("Not yet: no records of config/flux_law/scaled_d0.4.yaml.")
    if r.get("against_laws"):
        names = [k for k in r["against_laws"][0] if k not in
                 ("theta", "u_star", "q_kg_m_s", "q_err_kg_m_s")]
        lines += ["", "## Against the measured-flux laws (figure 7)", "",
                  "Our grains' seed means in kg/(m s) beside the laws of data/flux_laws.csv "
                  "at the same u* (Bagnold's threshold for the laws that have one), and "
                  "their ratio to each law.", "",
                  "| theta | u* (m/s) | simulated q (kg/(m s)) | "
                  + " | ".join(f"{n} (ratio)" for n in names) + " |",
                  "|---|---|---|" + "---|" * len(names)]
        for a in r["against_laws"]:
            lines.append(f"| {a['theta']:g} | {a['u_star']:.3f} | {_fmt(a['q_kg_m_s'], 3)} +- "
                         f"{_fmt(a['q_err_kg_m_s'], 2)} | " + " | ".join(
                             f"{_fmt(a[n], 3)} ({_fmt(a['q_kg_m_s'] / a[n], 3)})"
                             if a[n] > 0 else "0" for n in names) + " |")
    lines += ["", f"## The field site ({FIELD_SITE}, d50 = 0.40 mm)", ""]
    if r["field"]:
        lines += ["| theta | u* (m/s) | tau (Pa) | runs | alive | Q (g/(m s)) |",
                  "|---|---|---|---|---|---|"]
        lines += [f"| {p['theta']:g} | {p['u_star']:.3f} | {p['tau_Pa']:.4f} | {p['runs']} | "
                  f"{p['alive']} | {_fmt(p['Q_g_m_s'], 3)} +- {_fmt(p['Q_err_g_m_s'], 2)} |"
                  for p in r["field"]]
    else:
        lines.append("Not yet: no records of `make field-site`.")
    ft = r["field_threshold"]
    site = field_data.flux_fits()[FIELD_SITE]
    lf = r.get("field_fit") or {}
    if lf:
        lo, hi = lf["tau_range_Pa"]
        lines += ["", f"The linear law Q = C (tau - tau_it) through the simulated points where "
                  f"at least half of the runs live ({lf['n_points']} theta, tau = {lo:.3f} - "
                  f"{hi:.3f} Pa): C = {lf['C']:.0f} +- {lf['C_err']:.0f} "
                  f"g m^-1 s^-1 Pa^-1 and tau_it = {lf['tau_it_Pa']:.3f} +- "
                  f"{lf['tau_it_err_Pa']:.3f} Pa (chi^2 / dof {lf['chi2_dof']:.1f}; tau_it's "
                  f"error by the site's rule, without the intercept's covariance with the "
                  f"slope: +- {lf['tau_it_err_site_rule_Pa']:.3f} Pa); the site's "
                  f"(data/field_flux_fits.csv, its bins of 0.09 Pa up): C = "
                  f"{site['C_lin_g_per_m_s_Pa']:.0f} +- {site['C_lin_err']:.0f} and tau_it = "
                  f"{site['tau_it_lin_Pa']:.3f} +- {site['tau_it_lin_err_Pa']:.3f} Pa."]
        sf = r.get("site_fit_same_range") or {}
        if sf:
            lines.append("")
            lines.append(f"The same law through the site's bins over the model's range of tau "
                         f"({sf['n_points']} bins, {sf['tau_range_Pa'][0]:.3f} - "
                         f"{sf['tau_range_Pa'][1]:.3f} Pa): C = {sf['C']:.0f} +- "
                         f"{sf['C_err']:.0f} g m^-1 s^-1 Pa^-1, tau_it = {sf['tau_it_Pa']:.3f} "
                         f"+- {sf['tau_it_err_Pa']:.3f} Pa (chi^2 / dof {sf['chi2_dof']:.1f}).")
    measured = next(t for t in field_data.field_thresholds() if t["site"] == FIELD_SITE)
    lines += ["", f"Simulated impact threshold (the saltating state's theta_50 at the cap, "
              f"{ft['runs']} runs): theta_50 = {_fmt(ft['theta_50'], 3)} "
              f"({_fmt(ft['low'], 3)} - {_fmt(ft['high'], 3)})"
              + (f", tau = {ft['tau_Pa']:.3f} Pa ({ft['tau_low_Pa']:.3f} - "
                 f"{ft['tau_high_Pa']:.3f})" if "tau_Pa" in ft else "")
              + f"; the site's linear-law intercept tau_it = {site['tau_it_lin_Pa']:.3f} +- "
              f"{site['tau_it_lin_err_Pa']:.3f} Pa and impact threshold theta_it = "
              f"{measured['theta_it']:.4f} +- {measured['theta_it_err']:.4f} "
              "(data/field_flux_fits.csv, data/field_thresholds.csv)."]
    lines += ["", "CPU time of the records: " + ", ".join(
        f"{k} {v:.2f} core-h" for k, v in r["cpu_h"].items()) + ".", ""]
    return "\n".join(lines)


def csv_text(r: dict) -> str:
    rows = [{"study": "saturated", **p} for p in r["points"]] + \
        [{"study": "field_site", **p} for p in r["field"]]
    out = [",".join(CSV_COLUMNS)]
    for p in rows:
        out.append(",".join("" if p.get(c) is None or (isinstance(p.get(c), float)
                                                      and not math.isfinite(p[c]))
                            else (f"{p[c]:.6g}" if isinstance(p[c], float) else str(p[c]))
                            for c in CSV_COLUMNS))
    return "\n".join(out) + "\n"


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m saltation.analysis.reports.flux_law",
                                 description=__doc__.splitlines()[0])
    ap.add_argument("--docs", default="docs")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the pages even where they would have fewer rows than now")
    a = ap.parse_args(argv)
    docs = Path(a.docs)
    outs = (docs / "flux_law.md", docs / "flux_law.csv")
    for path in outs:
        check_writable(path, "flux-law report's file")
    r = collect()
    if not r["records"]:
        raise ConfigError(f"no flux records in {SATURATED}: nothing written; run the flux-law "
                          "studies first (make flux-law)")
    numbers = {k: r[k] for k in ("edge", "comparison", "bootstrap", "letter_at_onset", "focus",
                                 "profiles", "field_fit", "field_threshold")}
    numbers["invariance"] = {k: r["invariance"][k] for k in ("ratio", "ratio_err")} \
        if r.get("invariance") else None
    write_pages({outs[0]: markdown(r), outs[1]: csv_text(r),
                 # the report's numbers for the pages that quote them (analysis/reports/claims.py)
                 docs / "flux_law.json": json.dumps(strict_json(numbers), indent=1,
                                                    allow_nan=False, default=float) + "\n"},
                a.allow_shrink)
    figures(r, docs / "figures")
    print(outs[0].read_text())
    return 0


