"""The onset's sensitivity to each model choice (issue 24): docs/sensitivity.csv,
docs/sensitivity.md and docs/figures/sensitivity_tornado.png from the records of the
adaptive onset searches (studies/sensitivity/NAME/records/, config/sensitivity/NAME.yaml)
and, for the defaults, of the statistics study from rest (studies/statistics/normal_rest).

Per setting: theta_50 from rest with its 95 % profile-likelihood interval
(survival.profile_interval), the runs and their CPU time, and the survivors' flux q~ at the
theta run nearest theta_50 + 0.002 (the mean of the runs alive at the cap, with its
standard error). The shift of theta_50 from the defaults gets an interval from the two
intervals' half-widths on each side added in quadrature (independent samples).

    python -m saltation.analysis.reports.sensitivity config/sensitivity*/*.yaml
    make sensitivity-report
"""
from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from saltation.analysis.survival import onset_search
from saltation.analysis import survival
from saltation.atomic import write_pages
from saltation.parameters import ConfigError, check_writable, exits_on_bad_input
from saltation.statistics import Z95, weighted_line

DEFAULTS_FOLDER = Path("studies/statistics/normal_rest/records")
# the defaults of the other scenes from rest: the statistics study's fixed grids (T = D)
SCENE_DEFAULTS = {"perturb": Path("studies/statistics/normal_perturb/records"),
                  "lift": Path("studies/statistics/normal_lift/records")}
STARTS = ("rest", "saltating", "perturb", "lift")  # the rows' starts, in the table's order
GRID = "fixed grid (the statistics study)"  # the search column of the statistics' rows
COMBINATIONS = "sensitivity_combination"  # config/<this>/: several factors changed at once
COLUMNS = ("factor", "value", "start", "theta_50", "lo", "hi", "runs", "q_above",
           "q_above_err", "q_above_theta", "q_above_per_layer", "cpu_h", "ign_50", "ign_lo",
           "ign_hi",
           "decay_theta", "decay_rate", "decay_lo", "decay_hi", "decay_runs", "gof_p",
           "runs_below", "alive_below", "runs_above", "dead_above", "caps", "search")
ABOVE = 0.002  # the survivors' flux is taken this far above theta_50 (issue 24)


def _value(v) -> str:
    return f"{v:g}" if isinstance(v, float) else str(v)


def factor_of(config: dict, combination: bool = False) -> tuple[str, str]:
    """(factor, value) of a one-factor config: its one parameter besides contact_model;
    of a ``combination`` (config/sensitivity_combination/): ("combination", "name value,
    ...") of all its parameters."""
    params = {k: v for k, v in config.get("parameters", {}).items() if k != "contact_model"}
    if combination:
        if len(params) < 2:
            raise ValueError(f"a combination changes two parameters or more from the "
                             f"defaults, this one {sorted(params) or 'none'}")
        return "combination", ", ".join(f"{k} {_value(v)}" for k, v in params.items())
    if not params:
        return "defaults", "-"
    if len(params) != 1:
        raise ValueError(f"a sensitivity config changes one parameter from the defaults, "
                         f"this one {sorted(params) or 'none'}: a run of several belongs "
                         "in config/sensitivity_combination/")
    (name, value), = params.items()
    return name, _value(value)


def row_start(start: str, scene: str) -> str:
    """The row's start: rest or saltating in the plain scene, else the scene (perturb,
    lift: from rest)."""
    return start if scene == "plain" else scene


def summarise(rows: list[dict], factor: str, value: str, search: str = "",
              start: str = "rest", scene: str = "plain") -> dict:
    """The row of docs/sensitivity.csv for the runs from ``start`` in ``scene`` of
    ``rows``, with the check of the logistic that gives its interval
    (survival.logistic_fit_check)."""
    rows, fit = survival.edge_of_records(rows, start, scene)
    above = survival.survivors_flux_above(rows, fit["theta_50"], ABOVE)
    q, q_err, q_theta = above["q"], above["q_err"], above["theta"]
    cpu = sum(r["wall_time"] for r in rows if math.isfinite(r.get("wall_time", math.nan)))
    check = survival.logistic_fit_check([r["theta"] for r in rows],
                                        [r["outcome"] == "alive" for r in rows], fit)
    levels = sorted({r["theta"] for r in rows})
    shares = [(t, sum(r["theta"] == t for r in rows),
               sum(r["theta"] == t and r["outcome"] == "alive" for r in rows)) for t in levels]
    out = {"factor": factor, "value": value, "start": row_start(start, scene),
           "theta_50": fit["theta_50"],
           "lo": fit["low"], "hi": fit["high"], "runs": len(rows), "q_above": q,
           "q_above_err": q_err, "q_above_theta": q_theta, "cpu_h": cpu / 3600,
           "search": search} | {k: check[k] for k in ("gof_p", "runs_below", "alive_below",
                                                      "runs_above", "dead_above")}
    # q~ is over A = L_x T: per grain layer (T = D) it is q~ T / D, the scale on which
    # thicknesses compare with each other and with the field
    out["q_above_per_layer"] = q * (float(value) if factor == "system_thickness" else 1.0)
    # for the figure of the share alive (not a column): (theta, runs, alive), the fit
    out["shares"], out["width"] = shares, fit["width"]
    out["caps"] = sorted({float(r["cap"]) for r in rows})  # s: a band compares equal caps
    return out | ignition_and_decay(rows, start, fit["theta_50"])


def ignition_and_decay(rows: list[dict], start: str, theta_50: float) -> dict:
    """The two observables of the statistics (survival_models): for starts from rest the
    theta where half ignite (theta_ign_50, profile-likelihood interval); the decay rate
    (1/s, 95 % interval) after the delay of ignited transport (ignited starts, or the
    saltating states) at the theta run nearest theta_50, with its runs."""
    from saltation.analysis.survival import models

    out = {"decay_theta": math.nan, "decay_rate": math.nan, "decay_lo": math.nan,
           "decay_hi": math.nan, "decay_runs": 0}
    out |= models.ignition_edge(rows if start == "rest" else [])
    if not rows:
        return out
    if math.isfinite(theta_50):
        levels = np.unique([r["theta"] for r in rows])
        theta = float(levels[np.argmin(np.abs(levels - theta_50))])
        d = models.decay_of([r for r in rows if r["theta"] == theta], start)
        if d is not None:
            out |= {"decay_theta": theta, "decay_rate": d["rate"], "decay_lo": d["rate_low"],
                    "decay_hi": d["rate_high"], "decay_runs": d["runs"]}
    return out


def shift(row: dict, ref: dict) -> tuple[float, float, float]:
    """theta_50 of ``row`` minus the defaults' (``ref``), with a 95 % interval."""
    d = row["theta_50"] - ref["theta_50"]
    below = math.hypot(row["theta_50"] - row["lo"], ref["hi"] - ref["theta_50"])
    above = math.hypot(row["hi"] - row["theta_50"], ref["theta_50"] - ref["lo"])
    return d, d - below, d + above


def table(configs, defaults_folder=DEFAULTS_FOLDER) -> list[dict]:
    """The rows of every config whose study has records, each start's defaults first:
    from rest the statistics study (``defaults_folder``), for the saltating state the
    search of config/sensitivity_saltating/defaults.yaml (its states are made as the
    other factors' are, at theta = 0.03)."""
    from saltation.study_config import load_and_validate

    found = []
    for path in configs:  # every config checked before the defaults' records are read
        config = load_and_validate(path)
        folder = onset_search.study_folder(path)
        if not (folder / "records").is_dir():
            continue
        factor, value = factor_of(config, Path(path).parent.name == COMBINATIONS)
        start, scene = onset_search.start_of(config), onset_search.scene_of(config)
        outcomes = onset_search.outcomes_of(config, folder)
        left, why = onset_search.next_runs(config, outcomes)
        found.append(summarise(survival.read_records([folder / "records"]), factor, value,
                               why, start, scene) | {"finished": not left})
    fixed = [summarise(survival.read_records([defaults_folder]), "defaults", "-", GRID)]
    fixed += [summarise(survival.read_records([folder]), "defaults", "-", GRID, "rest", scene)
              for scene, folder in SCENE_DEFAULTS.items() if folder.is_dir()
              and any(r["start"] == scene for r in found)]
    # per start its defaults first (the statistics study's, or the search's), then its
    # factors in the order given; the defaults from rest lead
    out = []
    for start in STARTS:
        mine = [r for r in fixed if r["start"] == start] + [r for r in found
                                                            if r["start"] == start]
        out += sorted(mine, key=lambda r: r["factor"] != "defaults")
    return out


def rigid_limit(rows, default_t_c: float = 3e-5) -> dict | None:
    """theta_50 from rest against the contact time t_c (the defaults' row at
    ``default_t_c``, s) of the finished searches, extrapolated to t_c -> 0 by a straight
    line (saltation.statistics.weighted_line, sigma: the interval's half-width / Z95), with the
    extrapolation's 95 % interval. None with fewer than three contact times measured."""
    pts = [(default_t_c if r["factor"] == "defaults" else float(r["value"]), r)
           for r in rows if r["start"] == "rest" and r["factor"] in ("defaults", "contact_time")
           and r.get("finished", True)
           and math.isfinite(r["theta_50"]) and math.isfinite(r["hi"] - r["lo"])]
    if len(pts) < 3:
        return None
    t = [p[0] for p in pts]
    fit = weighted_line(t, [p[1]["theta_50"] for p in pts],
                        [max((p[1]["hi"] - p[1]["lo"]) / 2 / Z95, 1e-6) for p in pts])
    err = Z95 * fit["a_se"]
    return {"theta_50": fit["a"], "lo": fit["a"] - err, "hi": fit["a"] + err,
            "slope": fit["b"], "chi2": fit["chi2"], "dof": fit["dof"],
            "t_c": [float(x) for x in t]}


LETTER_THETA_C = 0.048  # the letter's theta_c (docs/results.md, claim 1)


def thickness_reaching(rows, target: float = LETTER_THETA_C) -> dict | None:
    """The system thickness T (D) at which theta_50 from rest would be ``target``, from
    the finished searches: log theta_50 interpolated linearly in log T between the two
    measured thicknesses (the defaults' row at T = 1 among them) that bracket it, and the T at which the
    interpolations of the intervals' ends reach it (the range). Also the local exponent
    b of theta_50 ~ T^-b between each pair of neighbours. None with fewer than two
    thicknesses, or when none bracket ``target``."""
    pts = sorted((1.0 if r["factor"] == "defaults" else float(r["value"]), r)
                 for r in rows if r["start"] == "rest"
                 and r["factor"] in ("defaults", "system_thickness")
                 and r.get("finished", True)  # a search still running is no point yet
                 and math.isfinite(r["theta_50"]) and r["lo"] > 0 and r["hi"] > 0)
    if len(pts) < 2:
        return None
    slopes = [{"from": a[0], "to": b[0],
               "b": -math.log(b[1]["theta_50"] / a[1]["theta_50"]) / math.log(b[0] / a[0])}
              for a, b in zip(pts, pts[1:])]
    out = {"target": target, "slopes": slopes, "T": math.nan, "T_lo": math.nan,
           "T_hi": math.nan, "between": None}

    def cross(key, a, b):
        ya, yb = math.log(a[1][key]), math.log(b[1][key])
        if (ya - math.log(target)) * (yb - math.log(target)) > 0 or ya == yb:
            return math.nan
        f = (math.log(target) - ya) / (yb - ya)
        return math.exp(math.log(a[0]) + f * (math.log(b[0]) - math.log(a[0])))

    def first_cross(key):  # the first pair of neighbours whose ``key`` brackets target
        return next((t for t in (cross(key, a, b) for a, b in zip(pts, pts[1:]))
                     if math.isfinite(t)), math.nan)

    for a, b in zip(pts, pts[1:]):
        t = cross("theta_50", a, b)
        if math.isfinite(t):
            # each end of the range from the pair its own interpolation brackets
            ends = [first_cross("lo"), first_cross("hi")]
            out |= {"T": t, "between": (a[0], b[0]),
                    "T_lo": min(ends) if all(map(math.isfinite, ends)) else math.nan,
                    "T_hi": max(ends) if all(map(math.isfinite, ends)) else math.nan}
            break
    return out


LETTER_THETA_T = {"perturb": 0.037, "lift": 0.036}  # the letter's theta_t (claim 2)
FIELD_BAND = (0.64, 0.72)  # the field's impact over fluid threshold (docs/results.md)


def by_thickness(rows, estimated: bool = True) -> dict:
    """{T (D): {start: row}} of the rows of the defaults (T = 1) and of the
    system_thickness factor (with ``estimated``, only those with a theta_50)."""
    out: dict = {}
    for r in rows:
        if r["factor"] in ("defaults", "system_thickness") and (
                math.isfinite(r["theta_50"]) or not estimated):
            T = 1.0 if r["factor"] == "defaults" else float(r["value"])
            out.setdefault(T, {})[r["start"]] = r
    return dict(sorted(out.items()))


def band(row, rest) -> dict:
    """theta_50 of ``row`` over that of the plain start from rest at the same T (the
    coexistence band's ratio: the letter's theta_t / theta_c = 0.77), with a 95 %
    interval from the two intervals' relative half-widths added in quadrature on each
    side (independent samples). ``opens``: the interval lies below 1."""
    r = row["theta_50"] / rest["theta_50"]
    lo = r * (1 - math.hypot((row["theta_50"] - row["lo"]) / row["theta_50"],
                             (rest["hi"] - rest["theta_50"]) / rest["theta_50"]))
    hi = r * (1 + math.hypot((row["hi"] - row["theta_50"]) / row["theta_50"],
                             (rest["theta_50"] - rest["lo"]) / rest["theta_50"]))
    return {"ratio": r, "lo": lo, "hi": hi, "opens": hi < 1}


def thickness_lines(rows) -> list[str]:
    """The markdown section of theta_50 against T for every start, with the bands."""
    table_ = by_thickness(rows, estimated=False)
    if not any(len(v) > 1 for v in table_.values()):
        return []
    others = [s for s in STARTS if s != "rest"]
    lines = ["", "## The system thickness from every start", "",
             "theta_50 (95 % interval; runs, and \"running\" for a search not finished) of "
             "each start at each thickness T of the 2D system, "
             "and each start's band: its theta_50 over that of the plain start from rest at "
             "the same T (the letter: theta_t / theta_c = 0.77 with perturbations, 0.75 with "
             "lift; the field: 0.64 - 0.72). A band opens where its interval lies below 1. "
             "Figures: docs/figures/sensitivity_thickness.png (theta_50 and the bands against "
             "T) and docs/figures/sensitivity_thickness_shares.png (the share alive against "
             "theta of every search, with its logistic: a lottery over a wide range shows "
             "there).", "",
             "| T (D) | " + " | ".join(STARTS) + " | " + " | ".join(
                 f"{s} / rest" for s in others) + " |",
             "|---|" + "---|" * (len(STARTS) + len(others))]
    opened = []
    for T, starts in table_.items():
        cells = [_onset_cell(starts[s]) if s in starts else "" for s in STARTS]
        rest = starts.get("rest")
        for s in others:
            r = starts.get(s)
            if r is None or rest is None or not math.isfinite(rest["theta_50"]):
                cells.append("")
            elif math.isfinite(r["theta_50"]):
                b = band(r, rest)
                running = "" if r.get("finished", True) else ", running"
                if r.get("caps", [10.0]) != rest.get("caps", [10.0]):
                    running += ", other cap"
                cells.append(f"{b['ratio']:.2f} ({b['lo']:.2f} - {b['hi']:.2f}{running})")
                if b["opens"]:
                    opened.append(f"{s} at T = {T:g} D ({b['ratio']:.2f}{running})")
            elif _all_alive(r):  # a bound: theta_50 lies below the lowest theta run
                ratio = min(t for t, _, _ in r["shares"]) / rest["theta_50"]
                cells.append(f"< {ratio:.2f} (all alive so far)")
                if ratio <= 1:  # a bound above 1 says nothing of a band yet
                    opened.append(f"{s} at T = {T:g} D (below {ratio:.2f}: every run alive "
                                  "so far)")
            else:
                cells.append("")
        lines.append(f"| {T:g} | " + " | ".join(cells) + " |")
    lines += ["", ("A band opens (where a search is still running, not yet final): "
                   + "; ".join(opened) + "." if opened else
                   "No band opens at any thickness measured so far: every start's interval "
                   "reaches a ratio of 1 or above.")]
    return lines


def _all_alive(row) -> bool:
    return bool(row.get("shares")) and all(a == n for _, n, a in row["shares"])


def _onset_cell(r) -> str:
    """theta_50 (interval; runs) of a row, or the bound its outcomes give so far."""
    running = "" if r.get("finished", True) else ", running"
    caps = r.get("caps", [10.0])
    if caps != [10.0]:  # the searches cap at 10 s: another cap is no like-for-like band
        running += f", cap {'/'.join(f'{c:g}' for c in caps)} s"
    if math.isfinite(r["theta_50"]):
        return (f"{r['theta_50']:.4f} ({r['lo']:.4f} - {r['hi']:.4f}; {r['runs']}"
                f"{running})")
    if _all_alive(r):
        return (f"< {min(t for t, _, _ in r['shares']):.4f} (every run alive; "
                f"{r['runs']}{running})")
    if r.get("shares") and not any(a for _, _, a in r["shares"]):
        return (f"> {max(t for t, _, _ in r['shares']):.4f} (every run died; "
                f"{r['runs']}{running})")
    return f"no estimate yet ({r['runs']}{running})"


def thickness_figure(rows, out) -> bool:
    """theta_50 against T for the four starts (log-log, the letter's theta_c and theta_t
    marked) and the bands against T (the letter's ratios and the field's band marked).
    False (nothing drawn) with fewer than two thicknesses of two starts."""
    table_ = by_thickness(rows)
    if sum(len(v) > 1 for v in table_.values()) < 2:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.run.figures import _save

    colours = {"rest": "k", "saltating": "tab:red", "perturb": "tab:blue", "lift": "tab:green"}
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.5))
    for i, s in enumerate(STARTS):
        pts = [(T, v[s]) for T, v in table_.items() if s in v]
        if not pts:
            continue
        x = np.array([T for T, _ in pts]) * (1 + 0.03 * (i - 1.5))  # side by side
        y = np.array([r["theta_50"] for _, r in pts])
        err = [y - [r["lo"] for _, r in pts], [r["hi"] for _, r in pts] - y]
        ax.errorbar(x, y, yerr=err, fmt="o-", color=colours[s], capsize=3, ms=4,
                    label=f"{s} ({sum(r['runs'] for _, r in pts)} runs)")
        if s != "rest":
            bands = [(T, band(v[s], v["rest"])) for T, v in table_.items()
                     if s in v and "rest" in v]
            if bands:
                bxx = np.array([T for T, _ in bands]) * (1 + 0.03 * (i - 1.5))
                by = np.array([b["ratio"] for _, b in bands])
                bx.errorbar(bxx, by, yerr=[by - [b["lo"] for _, b in bands],
                                           [b["hi"] for _, b in bands] - by],
                            fmt="o-", color=colours[s], capsize=3, ms=4, label=s)
    ax.axhline(LETTER_THETA_C, color="k", ls="--", lw=0.8,
               label=f"the letter's theta_c = {LETTER_THETA_C:g}")
    for s, t in LETTER_THETA_T.items():
        ax.axhline(t, color=colours[s], ls=":", lw=0.8, label=f"the letter's theta_t ({s}) "
                   f"= {t:g}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("system thickness T (D)")
    ax.set_ylabel("theta_50 (half the runs alive at the 10 s cap)")
    ax.set_title("The onset against the thickness, every start")
    ax.legend(fontsize=7)
    bx.axhline(1.0, color="k", lw=0.8)
    bx.axhspan(*FIELD_BAND, color="0.85", label="the field: impact / fluid threshold")
    for s, t in LETTER_THETA_T.items():
        bx.axhline(t / LETTER_THETA_C, color=colours[s], ls=":", lw=0.8,
                   label=f"the letter ({s}): {t / LETTER_THETA_C:.2f}")
    bx.set_xscale("log")
    for a in (ax, bx):  # the thicknesses run as the ticks (log ticks would overlap)
        a.set_xticks(list(table_), [f"{T:g}" for T in table_])
        a.minorticks_off()
        a.set_xlim(min(table_) / 1.2, max(table_) * 1.2)
    bx.set_xlabel("system thickness T (D)")
    bx.set_ylabel("band: theta_50 / theta_50 of the plain start from rest")
    bx.set_title("The coexistence band (below 1: open)")
    bx.legend(fontsize=7)
    fig.tight_layout()
    _save(fig, out)
    return True


def shares_figure(rows, out) -> bool:
    """The share alive at the cap against theta of every search of the thickness (a panel
    per thickness and start, with Wilson intervals), the fitted logistic and its check's
    p: where a start dies or ignites as a lottery over a wide range of theta, it shows.
    False (nothing drawn) without such searches."""
    table_ = {T: v for T, v in by_thickness(rows, estimated=False).items() if T != 1.0}
    if not table_:
        return False
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.run.figures import _save

    fig, axes = plt.subplots(len(table_), len(STARTS), figsize=(3.0 * len(STARTS),
                                                                 2.2 * len(table_) + 0.6),
                             squeeze=False, sharey=True)
    for i, (T, starts) in enumerate(table_.items()):
        for j, start in enumerate(STARTS):
            ax = axes[i][j]
            r = starts.get(start)
            if i == 0:
                ax.set_title(start, fontsize=10)
            if j == 0:
                ax.set_ylabel(f"T = {T:g} D\nshare alive")
            if r is None or not r.get("shares"):
                ax.text(0.5, 0.5, "not run yet", ha="center", va="center",
                        transform=ax.transAxes, color="0.5", fontsize=8)
                ax.set_xticks([])
                continue
            th = np.array([t for t, _, _ in r["shares"]])
            est = [survival.wilson_interval(a, n) for _, n, a in r["shares"]]
            share = np.array([e[0] for e in est])
            ax.errorbar(th, share, yerr=[share - [e[1] for e in est],
                                         [e[2] for e in est] - share],
                        fmt="o", ms=3, color="k", capsize=2)
            if math.isfinite(r["theta_50"]):
                grid = np.linspace(th.min(), th.max(), 200)
                from scipy.special import expit

                ax.plot(grid, expit((grid - r["theta_50"]) / r["width"]), color="tab:blue",
                        lw=1)
                ax.axvspan(r["lo"], r["hi"], color="tab:blue", alpha=0.15)
            gof = (f", fit p {r['gof_p']:.2f}" if math.isfinite(r.get("gof_p", math.nan))
                   else ", no estimate yet" if not math.isfinite(r["theta_50"]) else "")
            if not r.get("finished", True):
                gof += ", running"
            ax.text(0.97, 0.06, f"{r['runs']} runs{gof}", transform=ax.transAxes, fontsize=7,
                    ha="right", va="bottom", bbox={"fc": "white", "ec": "none", "alpha": 0.8})
            ax.tick_params(labelsize=7)
    for ax in axes[-1]:
        ax.set_xlabel("theta", fontsize=8)
    fig.suptitle("The share alive at the 10 s cap against theta, each search of the "
                 "thickness (line: the fitted logistic; band: theta_50's 95 % interval)",
                 fontsize=9)
    fig.tight_layout()
    _save(fig, out)
    return True


def reference(rows, row) -> dict | None:
    """The defaults' row of the same start as ``row`` (None: not measured yet)."""
    return next((r for r in rows if r["start"] == row["start"]
                 and r["factor"] == "defaults"), None)


def _fmt(x, spec):
    return "" if isinstance(x, float) and not math.isfinite(x) else format(x, spec)


def csv_text(rows) -> str:
    specs = {"theta_50": ".5f", "lo": ".5f", "hi": ".5f", "q_above": ".5f", "gof_p": ".3f",
             "q_above_err": ".5f", "q_above_theta": "g", "q_above_per_layer": ".5f",
             "cpu_h": ".2f", "ign_50": ".5f",
             "ign_lo": ".5f", "ign_hi": ".5f", "decay_theta": "g", "decay_rate": ".4f",
             "decay_lo": ".4f", "decay_hi": ".4f"}
    lines = [",".join(COLUMNS)]
    for r in rows:
        r = r | {"caps": "/".join(f"{c:g}" for c in r.get("caps", []))}  # s, e.g. 10
        cells = [_fmt(r[c], specs[c]) if c in specs else str(r[c]) for c in COLUMNS]
        lines.append(",".join(c if "," not in c else f'"{c}"' for c in cells))
    return "\n".join(lines) + "\n"


def markdown(rows) -> str:
    lines = ["# The onset's sensitivity to each model choice",
             "",
             "Generated by `make sensitivity-report` (analysis/reports/sensitivity.py) from the "
             "records of `make sensitivity` (config/sensitivity/, one adaptive onset search "
             "per factor value: docs/model.md, \"The adaptive onset search\"). theta_50 is "
             "where half of the starts from rest still transport at the 10 s cap; the "
             "interval is the 95 % profile-likelihood one; the shift's interval adds the two "
             "half-widths in quadrature. q~ above: the survivors' flux at the theta run "
             "nearest theta_50 + 0.002 (q~ is over A = L_x T: at a thickness T other than D "
             "also per grain layer, q~ T / D, the scale on which thicknesses compare); "
             "theta_ign,50 where half of the starts from rest ignite (transport past 0.75 s); "
             "the decay rate of ignited transport after its delay at "
             "the theta run nearest theta_50 (docs/model.md, \"What a run measures\"). A "
             "search still running says what it does next. "
             "A search that stops once its interval is narrow covers the truth less often "
             "than 95 % (88 +- 5 % in synthetic worlds of the normal law's width: "
             "docs/benchmarks/search_coverage.md).",
             "",
             "| start | factor | value | runs | theta_50 | 95 % interval | shift from the "
             "defaults | q~ above (at theta) | theta_ign,50 (half ignite) | decay rate after "
             "the delay, 1/s (at theta; runs) | logistic fit p (runs below / above the "
             "interval: against it) | CPU h | search |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        ref = reference(rows, r)
        same = ref is None or ref is r or not math.isfinite(r["theta_50"])
        d, lo, hi = shift(r, ref) if not same else (0.0, math.nan, math.nan)
        moved = ("" if same or not math.isfinite(lo) else
                 " (moved)" if lo > 0 or hi < 0 else "")
        sh = "" if same else f"{d:+.4f} ({lo:+.4f} to {hi:+.4f}){moved}"
        q = (f"{_fmt(r['q_above'], '.4f')} +- {_fmt(r['q_above_err'], '.4f')} "
             f"({_fmt(r['q_above_theta'], 'g')})" if math.isfinite(r["q_above"]) else "")
        if q and r["factor"] == "system_thickness":
            q += f"; per layer {_fmt(r['q_above_per_layer'], '.4f')}"
        span = (f"{_fmt(r['lo'], '.4f')} - {_fmt(r['hi'], '.4f')}"
                if math.isfinite(r["theta_50"]) else "")
        ign = (f"{_fmt(r['ign_50'], '.4f')} ({_fmt(r['ign_lo'], '.4f')} - "
               f"{_fmt(r['ign_hi'], '.4f')})" if math.isfinite(r.get("ign_50", math.nan))
               else "")
        dec = (f"{_fmt(r['decay_rate'], '.3f')} ({_fmt(r['decay_lo'], '.3f')} - "
               f"{_fmt(r['decay_hi'], '.3f')}; {_fmt(r['decay_theta'], 'g')}; "
               f"{r['decay_runs']})" if math.isfinite(r.get("decay_rate", math.nan)) else "")
        gof = (f"{_fmt(r['gof_p'], '.2f')} ({r['runs_below']}: {r['alive_below']} alive / "
               f"{r['runs_above']}: {r['dead_above']} dead)"
               if math.isfinite(r.get("gof_p", math.nan)) else "")
        lines.append(f"| {r['start']} | {r['factor']} | {r['value']} | {r['runs']} | "
                     f"{_fmt(r['theta_50'], '.4f')} | {span} | {sh} | {q} | {ign} | {dec} | "
                     f"{gof} | {r['cpu_h']:.1f} | {r['search']} |")
    rigid = rigid_limit(rows)
    ref = rows[0]
    if rigid is None:
        lines += ["", "The rigid limit (theta_50 extrapolated to t_c -> 0): needs theta_50 "
                  "at three contact times at least (so far "
                  f"{sum(r['factor'] == 'contact_time' for r in rows) + 1})."]
    else:
        inside = rigid["lo"] <= ref["theta_50"] <= rigid["hi"]
        lines += ["", f"The rigid limit: a straight line in t_c through theta_50 at t_c = "
                  f"{', '.join(f'{x:g}' for x in sorted(rigid['t_c']))} s (weighted; chi2 "
                  f"{rigid['chi2']:.1f} for {rigid['dof']} degrees of freedom) gives "
                  f"theta_50 = {rigid['theta_50']:.4f} ({rigid['lo']:.4f} - "
                  f"{rigid['hi']:.4f}) at t_c -> 0: the defaults' {ref['theta_50']:.4f} lies "
                  + ("inside" if inside else "outside") + " that interval."]
    thick = thickness_reaching(rows)
    if thick is not None:
        b = "; ".join(f"{x['b']:.2f} from {x['from']:g} to {x['to']:g} D"
                      for x in thick["slopes"])
        lines += ["", f"The system thickness: theta_50 from rest falls with T as T^-b, b = {b}"
                  " (local exponents between measured thicknesses). "
                  + (f"The letter's theta_c = {thick['target']:g} lies between the onsets at "
                     f"T = {thick['between'][0]:g} and {thick['between'][1]:g} D: "
                     f"interpolated in log-log at T = {thick['T']:.3f} D"
                     + (f" ({thick['T_lo']:.3f} - {thick['T_hi']:.3f} from the intervals' "
                        "ends)" if math.isfinite(thick["T_lo"]) else "") + "."
                     if thick["between"] else
                     f"No two measured thicknesses bracket the letter's theta_c = "
                     f"{thick['target']:g}.")]
    lines += thickness_lines(rows)
    searches = [r for r in rows if r["search"] != GRID]
    spent = sum(r["cpu_h"] for r in searches)
    lines += ["", f"CPU time of the searches so far: {spent:.1f} core-hours "
              f"({sum(r['runs'] for r in searches)} runs).", ""]
    return "\n".join(lines)


LINEAR = 0.004  # the tornado's linear range of shifts (Shields number)


def tornado(rows, out) -> None:
    """The shift of theta_50 from the defaults per factor value, with its interval."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.run.figures import _save

    items = []
    for r in rows:
        ref = reference(rows, r)
        if ref is None or ref is r or not math.isfinite(r["theta_50"]):
            continue
        tag = {"rest": "", "saltating": ", saltating state"}.get(r["start"], f", {r['start']}")
        running = "" if r.get("finished", True) else ", running"
        items.append((f"{r['factor']} = {r['value']}{tag} ({r['runs']} runs{running})",
                      *shift(r, ref)))
    ref = rows[0]
    items.sort(key=lambda it: abs(it[1]))
    fig, ax = plt.subplots(figsize=(10, 0.45 * max(len(items), 3) + 2.2))
    y = np.arange(len(items))
    for i, (label, d, lo, hi) in enumerate(items):
        ax.barh(i, d, height=0.6, color="tab:blue" if d < 0 else "tab:red", alpha=0.6)
        ax.errorbar(d, i, xerr=[[d - lo], [hi - d]], color="k", capsize=3)
    ax.axvline(0, color="k", lw=0.8)
    ax.axvspan(ref["lo"] - ref["theta_50"], ref["hi"] - ref["theta_50"], color="0.85",
               zorder=0, label="the defaults' 95 % interval (from rest)")
    ax.axvline(LETTER_THETA_C - ref["theta_50"], color="tab:green", ls="--",
               label=f"the letter's theta_c = {LETTER_THETA_C:g}")
    import textwrap  # a long label (the combination) on two lines, not a narrow plot

    ax.set_yticks(y, ["\n".join(textwrap.wrap(it[0], 50)) for it in items])
    label = ("shift of theta_50 from the defaults' of the same start (from rest "
             f"{ref['theta_50']:.4f}; Shields number)")
    # shifts of a few thousandths beside the system thickness's several hundredths: linear
    # within +-LINEAR, logarithmic beyond (the ticks say the shift)
    ends = [v for it in items for v in it[1:] if math.isfinite(v)]  # open intervals: nan
    if ends and max(map(abs, ends)) > LINEAR:
        ax.set_xscale("symlog", linthresh=LINEAR, linscale=1)
        ticks = [-0.03, -0.01, -0.002, 0, 0.002, 0.01, 0.03, 0.1]
        lo_x = min(-2 * LINEAR, 1.5 * min(ends))
        hi_x = max(2 * LINEAR, 1.5 * max(ends), 1.2 * (LETTER_THETA_C - ref["theta_50"]))
        ax.set_xlim(lo_x, hi_x)
        ax.set_xticks([t for t in ticks if lo_x <= t <= hi_x],
                      [f"{t:+g}" if t else "0" for t in ticks if lo_x <= t <= hi_x])
        label += f"\nlinear within +-{LINEAR:g}, logarithmic beyond"
    ax.set_xlabel(label)
    ax.set_title("What moves the onset (10 s cap, 250 D box)")
    # the smallest shifts are at the bottom: their right side is free for the legend
    ax.legend(loc="lower right", fontsize=8)
    fig.tight_layout()
    _save(fig, out)


def build(configs, csv_out, md_out, fig_out, defaults_folder=DEFAULTS_FOLDER,
          allow_shrink: bool = False) -> list[dict]:
    rows = table(configs, defaults_folder)
    if not rows:
        raise ConfigError(f"none of the {len(configs)} configs given has records (in "
                          "studies/<folder>/<name>/records/): nothing written; run the "
                          "searches first (make sensitivity) or check the paths")
    write_pages({csv_out: csv_text(rows), md_out: markdown(rows)}, allow_shrink)
    tornado(rows, fig_out)
    thickness_figure(rows, Path(fig_out).with_name("sensitivity_thickness.png"))
    shares_figure(rows, Path(fig_out).with_name("sensitivity_thickness_shares.png"))
    return rows


@exits_on_bad_input
def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("configs", nargs="+",
                    help="config/sensitivity/*.yaml config/sensitivity_saltating/*.yaml")
    ap.add_argument("--docs", default="docs", help="where sensitivity.csv/.md and "
                    "figures/sensitivity_tornado.png go")
    ap.add_argument("--allow-shrink", action="store_true",
                    help="write the pages even where they would have fewer rows than now")
    args = ap.parse_args(argv)
    docs = Path(args.docs)
    for path in (docs / "sensitivity.md", docs / "figures" / "sensitivity_tornado.png"):
        check_writable(path, "sensitivity report's file")  # before any work
    build(args.configs, docs / "sensitivity.csv", docs / "sensitivity.md",
          docs / "figures" / "sensitivity_tornado.png", allow_shrink=args.allow_shrink)
    print((docs / "sensitivity.md").read_text())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
