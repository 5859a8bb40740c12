"""What the finite-size report reads (issue 25): per box width L (in D) and start, the
onset searches' records (config/finite_size/*.yaml, studies/finite_size/NAME/records/)
and the 250 D references, turned into one point each (theta_50 with its 95 %
profile-likelihood interval and the logistic width w, from rest theta_ign,50 and the share
ignited at fixed theta) and the decay rates of transport after its delay at every theta.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from saltation.analysis.survival import onset_search
from saltation.analysis import survival
from saltation.analysis.survival import models as survival_models


REFERENCES = {"rest": Path("studies/statistics/normal_rest/records"),
              "saltating": Path("studies/sensitivity_saltating/defaults/records")}
DEFAULT_WIDTH = 250.0  # D, the defaults' box_width


def width_of(config: dict) -> float:
    """The box width (D) a config runs (the defaults' where it sets none)."""
    return float(config.get("parameters", {}).get("box_width", DEFAULT_WIDTH))


def thickness_of(config: dict) -> float:
    """The system thickness T (D) a config runs (the defaults' 1 D where it sets none)."""
    return float(config.get("parameters", {}).get("system_thickness", 1.0))


# theta around the 250 D box's theta_50 at which the median lifetime is compared across L
FIXED_THETAS = (0.014, 0.015, 0.016)
ABOVE = 0.002  # the survivors' flux is taken this far above theta_50 (as in sensitivity)
SEARCH_CAP = 10.0  # s, the searches' cap: a fixed design with a longer one is a long cap


def cap_of(config: dict) -> float:
    """The cap (s) of a config's lifetimes: its lifetime block's for the saltating state,
    its runs' duration from rest (onset_search.start_of)."""
    if onset_search.start_of(config) == "saltating":
        return float(config["lifetime"]["duration"])
    return float(config.get("duration", 0.0))


def is_long_cap(config: dict) -> bool:
    """A fixed design (no ``search``) of lifetimes capped beyond the searches' 10 s: the
    saltating state's long caps of the divergence test (long_L*.yaml) and the starts from
    rest capped longer (long_rest_L*.yaml); the 10 s fixed designs (below_L*.yaml) only add
    decay rates."""
    return "search" not in config and cap_of(config) > SEARCH_CAP


def read_at_cap(rows: list[dict], cap: float = SEARCH_CAP) -> list[dict]:
    """Runs with a longer cap read as if capped at ``cap``: alive at ``cap`` if they lived
    that long (the same trajectory up to then: a longer cap does not change it), with no
    survivors' flux (q_sat NaN: their records hold the flux at their own end); runs that
    died before ``cap`` as they are."""
    out = []
    for r in rows:
        if r["cap"] > cap and r["lifetime"] >= cap:
            r = r | {"outcome": "alive", "lifetime": cap, "cap": cap, "q_sat": math.nan,
                     "q_sat_err": math.nan}
        elif r["cap"] > cap:
            r = r | {"cap": cap}
        out.append(r)
    return out


def point(rows: list[dict], width: float, start: str, at_cap: list[dict] = ()) -> dict:
    """theta_50, its interval and the logistic width of one box width and start (from
    ``rows`` and the fixed designs' runs ``at_cap``, read at the 10 s cap: read_at_cap, no
    (theta, seed) in both); from rest
    theta_ign,50 (half ignite) and the share ignited at FIXED_THETAS where run; the
    survivors' flux at theta_50 + ABOVE and at every theta run (q_by_theta); the
    Kaplan-Meier median lifetime (s, with its interval) at FIXED_THETAS where run; the CPU
    time per simulated second of its records (the median over the runs that lived past
    2 s, in which transport ran most of the time) and the grains."""
    edge, fit = survival.edge_of_records(list(rows) + list(at_cap), start)
    rows = [r for r in rows if r["start"] == start and r.get("scene", "plain") == "plain"]
    out = {"L": width, "start": start, "runs": len(edge), "theta_50": fit["theta_50"],
           "lo": fit["low"], "hi": fit["high"], "w": fit["width"],
           "w_lo": fit["width_low"], "w_hi": fit["width_high"],
           "bounded": not (fit["open_low"] or fit["open_high"]),
           "cpu_h": sum(r["wall_time"] for r in rows
                        if math.isfinite(r.get("wall_time", math.nan))) / 3600,
           "n_grains": next((r.get("n_grains") for r in edge), None),
           "from_fixed": len(edge) - len(rows)}
    if start == "rest":
        out |= survival_models.ignition_edge(rows)
        for theta in FIXED_THETAS:  # the share ignited at the theta compared across L
            sel = [r for r in rows if math.isclose(r["theta"], theta)]
            if sel:
                out[f"ignited_{theta:g}"] = (sum(bool(survival_models.ignited(r)) for r in sel),
                                             len(sel))
    above = survival.survivors_flux_above(rows, fit["theta_50"], ABOVE)
    out |= {"q_above": above["q"], "q_above_err": above["q_err"],
            "q_above_theta": above["theta"]}
    # the survivors' flux at every theta run (the letter: "systems with different number
    # of particles display similar flux"): {theta: (q~, its standard error, alive, runs)}
    out["q_by_theta"] = {}
    for theta in sorted({r["theta"] for r in rows}):
        at = survival.survivors_flux_above(rows, theta, 0.0)
        out["q_by_theta"][theta] = (at["q"], at["q_err"], at["alive"],
                                    sum(r["theta"] == theta for r in rows))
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
                    "rate_hi": fit["rate_high"], "counted": fit["deaths_after_delay"],
                    "exposure": fit["exposure"]})
    return out


def collect(configs, references=REFERENCES, thickness: float = 1.0) \
        -> tuple[list[dict], list[dict]]:
    """(points, decay rows) of every config whose study has records, and the references;
    each point says whether its search has finished (``finished``; the references have).
    A start's decay rates take in the fixed designs of its width and start (the saltating
    state's long caps, long_L*.yaml, and theta below the threshold, below_L*.yaml; the
    starts from rest capped longer, long_rest_L*.yaml; with_long_caps); theta_50 is read at
    the searches' 10 s cap, its fixed designs' runs too (read_at_cap; their survivors' flux
    is not used), and at a width with fixed designs but no search of their start (the
    saltating state at 1000 D) from those alone, finished when every planned run has its
    record. Every config is of one system thickness, ``thickness`` (D), which the
    points carry as "T" (the references are of the default 1 D)."""
    from saltation.study_config import load_and_validate

    sources = [(DEFAULT_WIDTH, start, folder, True) for start, folder in references.items()
               if folder.exists()]
    longs = {}  # (width, start): its fixed designs' records (long_L*, below_L*, long_rest_L*)
    fixed_done = {}  # (width, start): have its fixed designs every record they plan?
    for path in configs:
        config = load_and_validate(path)
        if thickness_of(config) != thickness:
            raise ValueError(f"{path} runs T = {thickness_of(config):g} D, not {thickness:g} D: "
                             "collect the configs of each thickness apart")
        study = onset_search.study_folder(path)
        key = (width_of(config), onset_search.start_of(config))
        if "search" not in config:
            fixed_done[key] = fixed_done.get(key, True) and not missing_runs(config, study)
        if not (study / "records").is_dir():
            continue
        if "search" not in config:  # fixed designs: lifetimes (decay rates), not an edge
            longs.setdefault(key, []).extend(survival.read_records([study / "records"]))
        else:
            sources.append((width_of(config), onset_search.start_of(config),
                            study / "records", not onset_search.plan(config, study)))
    points, rates = [], []
    for width, start, folder, finished in sorted(sources, key=lambda s: (s[1], s[0])):
        rows = survival.read_records([folder])
        fixed = longs.pop((width, start), [])
        ran = {(r["theta"], r["seed"]) for r in rows if r["start"] == start}
        points.append(point(rows, width, start, read_at_cap(
            [r for r in fixed if (r["theta"], r["seed"]) not in ran])) | {"finished": finished})
        if fixed:  # the decay rate with the fixed designs' runs (their long caps) too
            rows = with_long_caps(rows, fixed)
        rates += decay_rates(rows, width, start)
    for (width, start), rows in sorted(longs.items()):  # fixed designs with no search
        points.append(point([], width, start, read_at_cap(rows))
                      | {"finished": fixed_done.get((width, start), False)})
        rates += decay_rates(rows, width, start)
    points.sort(key=lambda p: (p["start"], p["L"]))
    for p in points:
        p["T"] = thickness
    return points, rates


def missing_runs(config: dict, study) -> int:
    """How many of a (validated) fixed design's planned records
    (saltation.study_config.record_files) are not in its study folder yet."""
    from saltation.study_config import record_files

    return sum(not (Path(study) / f).exists() for f in record_files(config, study))


def with_long_caps(shorter: list[dict], long: list[dict]) -> list[dict]:
    """The fixed designs' runs (``long``) and those of ``shorter`` (the search's, its start
    made the same way) that none of them covers: a 10 s run of a (start, theta, seed) that a
    long run also has is the same trajectory cut earlier (a seed fixes a run), not another
    sample."""
    covered = {(r["start"], r["theta"], r["seed"]) for r in long}
    return long + [r for r in shorter if (r["start"], r["theta"], r["seed"]) not in covered]
