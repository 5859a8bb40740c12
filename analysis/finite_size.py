"""Finite-size scaling of the onset (issue 25): docs/finite_size.md, docs/finite_size.csv and
docs/figures/finite_size.png from the onset searches at other box widths
(config/finite_size/*.yaml, studies/finite_size/NAME/records/) and the 250 D references
(from rest: the statistics study studies/statistics/normal_rest; the saltating state:
config/sensitivity_saltating/defaults.yaml).

Per box width L (in D) and start: theta_50 with its 95 % profile-likelihood interval and
the logistic width w (survival.profile_interval), the share ignited (starts from rest,
survival_models.ignited), and at every theta run the decay rate r of transport after its
delay (survival_models.delay_hazard, ignited starts and saltating states; 1/s, 95 %
interval). What scaling tells: a sharp transition has a theta_50 that converges and a w
that shrinks as L grows, and above it a decay rate that falls with L (roughly
exponentially for a stable saltating phase); below it the rate does not depend on L.

    python -m saltation.analysis.finite_size config/finite_size/*.yaml
    make finite-size-report
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from saltation.analysis import onset_search, survival, survival_models
from saltation.atomic import write_text
from saltation.parameters import check_writable, exits_on_bad_input

REFERENCES = {"rest": Path("studies/statistics/normal_rest"),
              "saltating": Path("studies/sensitivity_saltating/defaults/records")}
DEFAULT_WIDTH = 250.0  # D, the defaults' box_width


def width_of(config: dict) -> float:
    """The box width (D) a config runs (the defaults' where it sets none)."""
    return float(config.get("parameters", {}).get("box_width", DEFAULT_WIDTH))


# theta around the 250 D box's theta_50 at which the median lifetime is compared across L
FIXED_THETAS = (0.014, 0.015, 0.016)
ABOVE = 0.002  # the survivors' flux is taken this far above theta_50 (as in sensitivity)


def point(rows: list[dict], width: float, start: str) -> dict:
    """theta_50, its interval and the logistic width of one box width and start; the
    survivors' flux at theta_50 + ABOVE; the Kaplan-Meier median lifetime (s, with its
    interval) at FIXED_THETAS where run; the CPU time per simulated second (the median over
    the runs that lived past 2 s, in which transport ran most of the time) and the grains."""
    rows, fit = survival.edge_of_records(rows, start)
    out = {"L": width, "start": start, "runs": len(rows), "theta_50": fit["theta_50"],
           "lo": fit["low"], "hi": fit["high"], "w": fit["width"],
           "cpu_h": sum(r["wall_time"] for r in rows
                        if math.isfinite(r.get("wall_time", math.nan))) / 3600,
           "n_grains": next((r.get("n_grains") for r in rows), None)}
    if start == "rest" and rows:
        ign = np.array([bool(survival_models.ignited(r)) for r in rows])
        out["share_ignited"] = float(ign.mean())
    above = survival.survivors_flux_above(rows, fit["theta_50"], ABOVE)
    out |= {"q_above": above["q"], "q_above_err": above["q_err"],
            "q_above_theta": above["theta"]}
    for theta in FIXED_THETAS:
        sel = [r for r in rows if math.isclose(r["theta"], theta)]
        if sel:
            out[f"median_{theta:g}"] = survival.median_lifetime(
                [r["lifetime"] for r in sel], [r["outcome"] == "died" for r in sel]) + (
                    len(sel),)
    cost = [r["wall_time"] / r["lifetime"] for r in rows if r["lifetime"] > 2.0
            and math.isfinite(r.get("wall_time", math.nan))]
    out["cpu_s_per_s"] = float(np.median(cost)) if cost else math.nan
    return out


def decay_rates(rows: list[dict], width: float, start: str) -> list[dict]:
    """The decay rate after the delay at every theta run, of the ignited starts from rest
    (their lifetimes counted from wind-on, entering at the ignition time) or of the
    saltating states."""
    out = []
    rows = [r for r in rows if r["start"] == start and r.get("scene", "plain") == "plain"]
    for theta in sorted({r["theta"] for r in rows}):
        fit = survival_models.decay_of([r for r in rows if r["theta"] == theta], start)
        if fit is None:
            continue
        out.append({"L": width, "start": start, "theta": theta, "runs": fit["runs"],
                    "deaths": fit["deaths"], "rate": fit["rate"], "rate_lo": fit["rate_low"],
                    "rate_hi": fit["rate_high"]})
    return out


def collect(configs, references=REFERENCES) -> tuple[list[dict], list[dict]]:
    """(points, decay rows) of every config whose study has records, and the references."""
    from saltation.study_config import load_and_validate

    sources = [(DEFAULT_WIDTH, start, folder) for start, folder in references.items()
               if folder.exists()]
    for path in configs:
        config = load_and_validate(path)
        if "search" not in config:
            continue  # the long caps' fixed designs (long_L*.yaml): lifetimes, not an edge
        folder = onset_search.study_folder(path) / "records"
        if folder.is_dir():
            sources.append((width_of(config), onset_search.start_of(config), folder))
    points, rates = [], []
    for width, start, folder in sorted(sources, key=lambda s: (s[1], s[0])):
        rows = survival.read_records([folder])
        points.append(point(rows, width, start))
        rates += decay_rates(rows, width, start)
    return points, rates


def long_caps(rows: list[dict], shorter: list[dict], width: float, sims: int = 200) -> dict:
    """The long caps of one width (``rows``: lifetimes of the saltating state with a long
    cap at a few theta) with the same width's 10 s records of states made the same way
    (``shorter``): per theta of the long caps the Kaplan-Meier median and the restricted
    mean lifetime, deaths and runs; over both together the divergence fit of claim 3
    (survival.fit_divergence: power law against exponential growth of the mean lifetime,
    runs right-censored at their own caps) and its p-value by simulation from the fitted
    exponential law at this design (survival_models.divergence_power). Returns {L, table,
    fit (or error), runs_in_fit, p_value, sims, power (at the fitted power law)}."""
    table = []
    for theta in sorted({r["theta"] for r in rows}):
        sel = [r for r in rows if r["theta"] == theta]
        life = [r["lifetime"] for r in sel]
        died = [r["outcome"] == "died" for r in sel]
        table.append({"theta": theta, "runs": len(sel), "deaths": int(sum(died)),
                      "cap": max(r["cap"] for r in sel),
                      "median": survival.median_lifetime(life, died),
                      "restricted_mean": survival.restricted_mean(life, died)})
    out = {"L": width, "table": table, "p_value": math.nan, "sims": 0}
    # a 10 s run of a (theta, seed) that a long run also has started from the same state:
    # it is the same trajectory cut earlier, not another sample
    covered = {(r["theta"], r["seed"]) for r in rows}
    both = rows + [r for r in shorter if r["start"] == "saltating"
                   and (r["theta"], r["seed"]) not in covered]
    out["runs_in_fit"] = len(both)
    theta = [r["theta"] for r in both]
    life = [r["lifetime"] for r in both]
    died = [r["outcome"] == "died" for r in both]
    try:
        fit = survival.fit_divergence(theta, life, died, bootstrap=0)
    except ValueError as exc:
        out["fit"] = {"error": str(exc)}
        return out
    out["fit"] = fit
    power = survival_models.divergence_power(fit, theta, [r["cap"] for r in both], sims=sims,
                                             observed=fit["delta_aic"])
    out |= {"p_value": power["p_value"], "sims": power["sims"], "power": power["power"]}
    return out


def collect_long(configs, references=REFERENCES, sims: int = 200) -> list[dict]:
    """long_caps of every fixed long-cap config (no ``search``) whose study has records,
    with the 10 s records of its width (the 250 D reference for the default box)."""
    from saltation.study_config import load_and_validate

    out = []
    for path in configs:
        config = load_and_validate(path)
        folder = onset_search.study_folder(path) / "records"
        if "search" in config or not folder.is_dir():
            continue
        width = width_of(config)
        short = references["saltating"] if width == DEFAULT_WIDTH else None
        for other in configs:  # the same width's saltating search, if it has records
            c = load_and_validate(other)
            if "search" in c and width_of(c) == width and onset_search.start_of(c) == \
                    "saltating" and (onset_search.study_folder(other) / "records").is_dir():
                short = onset_search.study_folder(other) / "records"
        shorter = survival.read_records([short]) if short and Path(short).exists() else []
        out.append(long_caps(survival.read_records([folder]), shorter, width, sims) |
                   {"config": Path(path).stem})
    return out


def _long_markdown(longs) -> list[str]:
    if not longs:
        return ["", "Long caps (config/finite_size/long_L*.yaml, `make finite-size-long`): no "
                "records yet.", ""]
    lines = ["", "Long caps of the saltating state (with the same width's 10 s records for the "
             "divergence fit):", "",
             "| config | L (D) | theta | runs | deaths | cap (s) | median lifetime (s, 95 %) | "
             "restricted mean (s) |", "|---|---|---|---|---|---|---|---|"]
    for g in longs:
        for t in g["table"]:
            m = t["median"]
            lines.append(f"| {g['config']} | {g['L']:g} | {t['theta']:g} | {t['runs']} | "
                         f"{t['deaths']} | {t['cap']:g} | {_f(m[0], '.1f') or 'inf'} "
                         f"({_f(m[1], '.1f') or 'inf'} - {_f(m[2], '.1f') or 'inf'}) | "
                         f"{_f(t['restricted_mean'], '.1f')} |")
    for g in longs:
        f = g["fit"]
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
             "Generated by `make finite-size-report` (analysis/finite_size.py) from the "
             "records of `make finite-size` (config/finite_size/) and the 250 D references. "
             "theta_50: half of the starts alive at the 10 s cap, with its 95 % "
             "profile-likelihood interval and the logistic width w; the decay rate r "
             "(1/s) of transport after its delay, with its 95 % interval (Poisson, given the delay).", "",
             "| start | L (D) | runs | theta_50 | 95 % interval | w | share ignited | CPU h |",
             "|---|---|---|---|---|---|---|---|"]
    for p in points:
        lines.append(f"| {p['start']} | {p['L']:g} | {p['runs']} | {_f(p['theta_50'])} | "
                     f"{_f(p['lo'])} - {_f(p['hi'])} | {_f(p['w'], '.5f')} | "
                     f"{_f(p.get('share_ignited', math.nan), '.2f')} | {p['cpu_h']:.1f} |")
    lines += ["", "The survivors' flux a step above the edge, the median lifetime (Kaplan-Meier, "
              "s; inf: more than half alive at the cap) at fixed theta, and the cost:", "",
              "| start | L (D) | grains | q~ at theta_50 + 0.002 (theta) | "
              + " | ".join(f"median lifetime at {t:g} (runs)" for t in FIXED_THETAS)
              + " | CPU s per simulated s |", "|---|---|---|---|" + "---|" * len(FIXED_THETAS)
              + "---|"]
    for p in points:
        med = []
        for t in FIXED_THETAS:
            m = p.get(f"median_{t:g}")
            med.append("" if m is None else f"{_f(m[0], '.2f') or 'inf'} ({_f(m[1], '.2f')} - "
                       f"{_f(m[2], '.2f') or 'inf'}; {m[3]})")
        lines.append(f"| {p['start']} | {p['L']:g} | {p.get('n_grains') or ''} | "
                     f"{_f(p['q_above'])} +- {_f(p['q_above_err'])} ({_f(p['q_above_theta'], 'g')})"
                     f" | " + " | ".join(med) + f" | {_f(p['cpu_s_per_s'], '.1f')} |")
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
            cells = [f"{_f(at[w]['rate'], '.3g')} ({_f(at[w]['rate_lo'], '.2g')} - "
                     f"{_f(at[w]['rate_hi'], '.2g')}; {at[w]['runs']})" if w in at else ""
                     for w in widths]
            lines.append(f"| {start} | {theta:g} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def csv_text(points) -> str:
    cols = ("start", "L", "runs", "theta_50", "lo", "hi", "w", "share_ignited", "cpu_h")
    lines = [",".join(cols)]
    for p in points:
        lines.append(",".join(str(p.get(c, "")) if not isinstance(p.get(c), float)
                              else _f(p[c], ".6g") for c in cols))
    return "\n".join(lines) + "\n"


def figure(points, rates, out) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.figures import _save

    fig, axes = plt.subplots(2, 4, figsize=(16, 7.2))
    (a, b, c, g), (d, e, f, h) = axes
    for start, marker in (("rest", "o"), ("saltating", "s")):
        ps = [p for p in points if p["start"] == start and math.isfinite(p["theta_50"])]
        if not ps:
            continue
        L = [p["L"] for p in ps]
        a.errorbar(L, [p["theta_50"] for p in ps],
                   yerr=[[p["theta_50"] - p["lo"] for p in ps],
                         [p["hi"] - p["theta_50"] for p in ps]],
                   marker=marker, capsize=3, label=f"from {start}" if start == "rest"
                   else "saltating state")
        b.plot(L, [p["w"] for p in ps], marker=marker, label=start)
        for theta in sorted({r["theta"] for r in rates if r["start"] == start}):
            rs = [r for r in rates if r["start"] == start and r["theta"] == theta
                  and math.isfinite(r["rate"]) and r["rate"] > 0]
            if len(rs) > 1:
                c.plot([r["L"] for r in rs], [r["rate"] for r in rs], marker=marker,
                       label=f"{start}, theta {theta:g}")
    for start, marker in (("rest", "o"), ("saltating", "s")):
        ps = sorted((p for p in points if p["start"] == start), key=lambda p: p["L"])
        if not ps:
            continue
        L = [p["L"] for p in ps]
        if start == "rest":
            d.plot(L, [p.get("share_ignited", math.nan) for p in ps], marker=marker,
                   label="starts from rest")
        for t in FIXED_THETAS:
            m = [p.get(f"median_{t:g}", (math.nan,))[0] for p in ps]
            e.plot(L, [x if math.isfinite(x) else 10.0 for x in m], marker=marker,
                   label=f"{start}, theta {t:g} (10: more than half alive)")
        f.errorbar(L, [p["q_above"] for p in ps], yerr=[p["q_above_err"] for p in ps],
                   marker=marker, capsize=3, label=start)
        h.plot([p.get("n_grains") or math.nan for p in ps], [p["cpu_s_per_s"] for p in ps],
               marker=marker, label=start)
    g.axis("off")
    for ax in (a, b, c, d, e, f):
        ax.set_xscale("log")
        ax.set_xlabel("box width L (D)")
    a.set_ylabel("theta_50 (10 s cap)")
    b.set_ylabel("logistic width w")
    c.set_ylabel("decay rate after the delay (1/s)")
    c.set_yscale("log")
    d.set_ylabel("share ignited")
    e.set_ylabel("median lifetime (s, Kaplan-Meier)")
    f.set_ylabel("survivors' q~ at theta_50 + 0.002")
    h.set_xscale("log")
    h.set_yscale("log")
    h.set_xlabel("grains")
    h.set_ylabel("CPU s per simulated s")
    for ax in (a, b, c, d, e, f, h):
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7)
    fig.suptitle("The onset against the box width")
    fig.tight_layout()
    _save(fig, out)


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="*", help="config/finite_size/*.yaml")
    ap.add_argument("--docs", default="docs")
    args = ap.parse_args(argv)
    docs = Path(args.docs)
    outs = (docs / "finite_size.md", docs / "finite_size.csv",
            docs / "figures" / "finite_size.png")
    for path in outs:
        check_writable(path, "finite-size report's file")
    points, rates = collect(args.configs)
    longs = collect_long(args.configs)
    write_text(outs[0], markdown(points, rates) + "\n".join(_long_markdown(longs)))
    write_text(outs[1], csv_text(points))
    figure(points, rates, outs[2])
    print(outs[0].read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
