"""What the flux-law report reads (issue 26): the flux records of the flux-law studies
(studies/flux_law/NAME/records/, config/flux_law/) and of the field-site study
(studies/field_site/), per theta the mean q~ of the seeds alive at their end with its
standard error from the seeds' scatter and the share alive; the bed a theta's law points
come from (bed depletion: the flux of beds of 1000 and 2000 grains over that of the default
500 at the same theta); the onset statistics' edge; the field site's simulated impact
threshold (the saltating state's theta_50 at that grain size).
"""
from __future__ import annotations

import json
import math
from collections import defaultdict
from pathlib import Path

import numpy as np

from saltation.analysis import survival
from saltation.readers import read_record
from saltation.analysis.reports.flux_law.profiles import _surface


SATURATED = Path("studies/flux_law/saturated/records")
DEPLETION = {1000: Path("studies/flux_law/depletion_N1000/records"),
             2000: Path("studies/flux_law/depletion_N2000/records")}
SCALED = Path("studies/flux_law/scaled_d0.4/records")  # claim 7: grains of 0.4 mm, same numbers
FIELD = Path("studies/field_site/oceano/records")
FIELD_SALTATING = Path("studies/field_site/oceano_saltating/records")
FIELD_SITE = "Oceano"
DEFAULT_GRAINS = 500  # n_grains of the saturated study (the default bed)


def read_flux_records(folder) -> list[dict]:
    """The flux records under ``folder`` (validated as one sample by survival.read_records:
    one model version, one set of parameters), each with its profiles, bed series and
    parameters. [] if there is none."""
    folder = Path(folder)
    if not folder.exists():
        return []
    survival.read_records([folder])  # refuses mixed models or parameters, in one line
    out = []
    for f in sorted(folder.rglob("*.json")):
        r = read_record(f)
        if r["start"] == "flux":
            out.append(r)
    return sorted(out, key=lambda r: (r["theta"], r["seed"]))


def per_theta(records: list[dict]) -> list[dict]:
    """Per theta: runs, alive, the mean q~ of the live runs and its standard error over them
    (their block error where only one lives), the share alive."""
    groups = defaultdict(list)
    for r in records:
        groups[float(r["theta"])].append(r)
    out = []
    for theta, rs in sorted(groups.items()):
        live = [r for r in rs if r["outcome"] == "alive"]
        q = np.array([r["q_sat"] for r in live], dtype=float)
        if q.size > 1:
            err = float(q.std(ddof=1) / math.sqrt(q.size))
        elif q.size == 1:
            err = float(live[0]["q_sat_err"])
        else:
            err = math.nan
        every = np.array([r["q_sat"] if r["outcome"] == "alive" else 0.0 for r in rs])
        out.append({"theta": theta, "runs": len(rs), "alive": len(live),
                    "q": float(q.mean()) if q.size else math.nan, "q_err": err,
                    "q_seeds": q.tolist(), "cpu_h": sum(r["wall_time"] for r in rs) / 3600,
                    # the mean over every run, the dead ones as no flux (near the onset
                    # the survivors' mean alone builds a finite flux into the data)
                    "q_all": float(every.mean()),
                    "q_all_err": float(every.std(ddof=1) / math.sqrt(every.size))
                    if every.size > 1 else math.nan})
    return out


def pooled_errors(points: list[dict]) -> list[dict]:
    """The points with ``q_err_fit``: the standard error of each theta's mean from the seeds'
    relative scatter pooled over every theta with two live seeds or more (a scatter from two
    or three seeds alone is too rough to weight a fit by), s q / sqrt(live seeds)."""
    rel = [np.std(p["q_seeds"], ddof=1) / p["q"] for p in points
           if p["alive"] >= 2 and p["q"] > 0]
    s = float(np.sqrt(np.mean(np.square(rel)))) if rel else math.nan
    return [p | {"q_err_fit": s * p["q"] / math.sqrt(p["alive"]) if p["alive"] else math.nan,
                 "relative_scatter": s} for p in points]


# where the statistics' edge from rest (theta_50 of the normal law's starts) is read
STATISTICS_NUMBERS = Path("docs/statistics/numbers.json")


def statistics_edge(path=STATISTICS_NUMBERS) -> float:
    """theta_50 of the normal law's starts from rest (docs/statistics/numbers.json); NaN
    where the report has not been made."""
    try:
        return float(json.loads(Path(path).read_text())["groups"]["normal/rest"]["profile"]
                     ["theta_50"])
    except (OSError, KeyError, ValueError):
        return math.nan


LAW_SEEDS = 8  # a bed serves the law at a theta with at least this many runs (the 8)


def law_records(reference: list[dict], deeper: dict[int, list[dict]],
                min_runs: int = LAW_SEEDS) -> tuple[list[dict], dict[float, int]]:
    """The records the law is fitted to: at each theta those of the deepest bed with at
    least ``min_runs`` runs there (the default bed's otherwise), since a strong wind
    empties a shallow bed and the flux it gives is then the floor's, not the bed's
    (docs/flux_law.md, bed depletion). A theta that only deeper beds ran, none of them
    ``min_runs`` times, is left out; where the default bed ran, its runs serve when no
    deeper bed has ``min_runs`` (however few the default's). Theta are matched to within
    rounding (math.isclose). Returns the records and, per theta, the bed's n_grains."""
    beds = {DEFAULT_GRAINS: reference, **deeper}
    thetas = sorted({float(r["theta"]) for rs in beds.values() for r in rs})
    chosen, grains = [], {}
    for theta in thetas:
        for n in sorted(beds, reverse=True):
            rs = [r for r in beds[n] if math.isclose(r["theta"], theta)]
            if len(rs) >= min_runs or (n == DEFAULT_GRAINS and rs):
                chosen += rs
                grains[theta] = n
                break
    return chosen, grains


def depletion_table(reference: list[dict], deeper: dict[int, list[dict]], thetas) -> list[dict]:
    """Per theta and bed size: the mean flux of the live runs with its error, its ratio to
    the default bed's (errors in quadrature), and the grain surface (in D) at the start and
    its lowest seed mean over the run."""
    out = []
    beds = {DEFAULT_GRAINS: reference, **deeper}
    ref = {p["theta"]: p for p in per_theta(reference)}
    for theta in thetas:
        for n, records in sorted(beds.items()):
            rs = [r for r in records if math.isclose(r["theta"], theta)]
            if not rs:
                continue
            (p,) = per_theta(rs)
            r0 = ref.get(theta)
            ratio = ratio_err = math.nan
            if r0 and r0["q"] > 0 and p["q"] > 0:
                ratio = p["q"] / r0["q"]
                ratio_err = ratio * math.hypot(p["q_err"] / p["q"], r0["q_err"] / r0["q"])
            start, lowest = _surface(rs)
            out.append({"theta": theta, "n_grains": n, "runs": p["runs"], "alive": p["alive"],
                        "q": p["q"], "q_err": p["q_err"], "ratio": ratio,
                        "ratio_err": ratio_err, "surface_start_D": start,
                        "surface_lowest_D": lowest})
    return out


DEPLETION_THETAS = (0.1, 0.15, 0.2, 0.3, 0.45)


def parameters_of(record) -> dict:
    """The full parameter set a record was made with (its stored parameters over the
    defaults; keys that are no parameter, such as the run's own bookkeeping, left out)."""
    from saltation import parameters

    names = parameters.defaults()
    return parameters.resolve({k: v for k, v in record["parameters"].items() if k in names})


def _u_star_of(record) -> float:
    from saltation import physics

    return physics.u_star_from_theta(record["theta"], parameters_of(record))


def _field_threshold(folder) -> dict:
    """The saltating state's theta_50 at the field site's grain size and its tau (Pa)."""
    folder = Path(folder)
    rows = survival.read_records([folder]) if folder.exists() else []
    _, fit = survival.edge_of_records(rows, "saltating")
    out = dict(fit) | {"runs": len(rows), "cpu_h": sum(r["wall_time"] for r in rows) / 3600}
    if rows and math.isfinite(fit["theta_50"]):
        par = parameters_of(read_record(next(folder.rglob("*.json"))))
        from saltation.analysis.reports.field import shields_number

        to_tau = 1.0 / shields_number(1.0, par["grain_density"], par["air_density"],
                                      par["gravity"], par["diameter"])  # Pa per unit theta
        out |= {"tau_Pa": fit["theta_50"] * to_tau, "tau_low_Pa": fit["low"] * to_tau,
                "tau_high_Pa": fit["high"] * to_tau}
    return out
