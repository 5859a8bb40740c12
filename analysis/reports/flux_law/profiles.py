"""Claims 5 and 6 over the seeds: the momentum transfer f(y) and the solid fraction c(y)
as seed means with bands; the height of f's maximum above 1 D; the inflection of ln c (the
lowest height above 1 D where the seed mean of its curvature, smoothed over 1.5 D, turns
from one sign decided by two standard errors to the other and keeps it for 2 D, where
every seed's c > 1e-4); the Bagnold focus from the crossings of the seed-mean wind
profiles (u in m/s) for theta above the lowest with live runs, with a bootstrap interval
over seeds (two seeds per theta at least).
"""
from __future__ import annotations

import math
from collections import defaultdict

import numpy as np

from saltation.analysis.run.aggregate import crossings


def _surface(records):
    """The grain surface (D) at the first sample and the lowest of each run, seed means."""
    series = [r["bed"] for r in records if r.get("bed") and r["bed"]["time_s"]]
    if not series:
        return math.nan, math.nan
    # each seed's own lowest surface (a run stopped early by the precision stop must not
    # cut the others' series short)
    return (float(np.mean([s["h_grain_D"][0] for s in series])),
            float(np.mean([min(s["h_grain_D"]) for s in series])))


def _smooth(y, k):
    """Running mean over ``k`` samples (odd), the ends on what there is."""
    k = max(int(k) | 1, 1)
    pad = k // 2
    padded = np.pad(np.asarray(y, dtype=float), pad, mode="edge")
    return np.convolve(padded, np.ones(k) / k, mode="valid")


def _curvature(y, lc):
    """d^2 ln c / dy^2 (per D^2) of ln c on evenly spaced heights y (D), ln c smoothed
    over 3 samples (1.5 D at slabs of D/2) before and after."""
    dy = float(y[1] - y[0])
    return _smooth(np.gradient(np.gradient(_smooth(lc, 3), dy), dy), 3)


def inflection_height(heights_d, concentrations, floor=1e-4, above=1.0, hold=2.0,
                      z: float = 2.0):
    """The inflection of ln c, from the seeds' profiles of one theta (``concentrations``: one
    solid-fraction profile per seed on ``heights_d``, D above the bed; two seeds at least).
    The curvature of ln c per seed (_curvature) on the heights above ``above`` D where every
    seed's c exceeds ``floor``, as one contiguous range; its seed mean counts as convex or
    concave where it is more than ``z`` standard errors of the mean from zero, and
    undecided between. The inflection is the lowest height where a stretch of one decided
    sign held for ``hold`` D follows such a stretch of the other (undecided heights between
    them allowed); NaN if there is none, or with fewer than two seeds. The first and last 2 samples (where the smoothing runs off its ends) are not
    searched."""
    y = np.asarray(heights_d, dtype=float)
    c = np.array([np.asarray(x, dtype=float) for x in concentrations])
    if c.ndim != 2 or c.shape[0] < 2:
        return math.nan
    ok = (y > above) & np.all(c > floor, axis=0)
    first = int(np.argmax(ok)) if ok.any() else 0
    run = first
    while run < y.size and ok[run]:
        run += 1  # the contiguous range from the lowest height that qualifies
    if run - first < 10:
        return math.nan
    yy = y[first:run]
    curv = np.array([_curvature(yy, np.log(seed[first:run])) for seed in c])
    mean = curv.mean(axis=0)
    sem = curv.std(axis=0, ddof=1) / math.sqrt(curv.shape[0])
    sign = np.where(mean > z * sem, 1, np.where(mean < -z * sem, -1, 0))
    dy = float(yy[1] - yy[0])
    need = max(int(round(hold / dy)), 1)
    # stretches of one decided sign held for ``hold`` D at least (undecided gaps between
    # them allowed): the inflection starts the first that follows one of the other sign
    last = 0
    k, end = 2, sign.size - 2
    while k < end:
        j = k
        while j < end and sign[j] == sign[k]:
            j += 1
        if sign[k] != 0 and j - k >= need:
            if last and sign[k] != last:
                return float(yy[k])
            last = sign[k]
        k = j
    return math.nan


def transfer_peak(heights_d, f, above=1.0):
    """The height (D) of the momentum transfer's maximum above ``above`` D (NaN if f has
    no interior maximum there: it falls all the way)."""
    y, f = np.asarray(heights_d, dtype=float), np.asarray(f, dtype=float)
    sel = y > above
    if sel.sum() < 3:
        return math.nan
    k = int(np.argmax(f[sel]))
    return float(y[sel][k]) if 0 < k < sel.sum() - 1 else math.nan


def profile_bands(records, key, heights_key, grid):
    """Per theta: the seed mean and standard deviation of one profile on ``grid`` (D), over
    the runs alive at their end (a dead run's profile is a bed at rest)."""
    groups = defaultdict(list)
    for r in records:
        prof = r.get("profiles") or {}
        if prof.get(key) and r["outcome"] == "alive":
            groups[float(r["theta"])].append(np.interp(grid, prof[heights_key], prof[key],
                                                       left=np.nan, right=np.nan))
    return {th: (np.nanmean(v, axis=0), np.nanstd(v, axis=0, ddof=1) if len(v) > 1
                 else np.zeros(len(grid)), len(v)) for th, v in sorted(groups.items())}


def focus(records, theta_min: float, diameter: float, u_star_of, n_boot: int = 500,
          seed: int = 0, from_d: float = 1.0) -> dict:
    """The Bagnold focus (mm above the bed): the pairwise crossings of the seed-mean wind
    profiles u(y) (m/s) for theta > theta_min, above ``from_d`` D; its 95 % interval from
    the seeds resampled at each theta."""
    grid = np.linspace(0.0, 40.0, 801)
    by_theta = defaultdict(list)
    for r in records:
        if r["theta"] > theta_min and r["outcome"] == "alive" and r.get("profiles"):
            p = r["profiles"]
            by_theta[float(r["theta"])].append(
                np.interp(grid, p["wind_heights_D"], p["u_over_u_star"]) * u_star_of(r))
    if len(by_theta) < 2:
        return {"height_mm": math.nan, "low_mm": math.nan, "high_mm": math.nan,
                "n_pairs": 0, "pairs": 0, "thetas": sorted(by_theta)}

    def height(groups):
        c = crossings(grid, [np.mean(v, axis=0) for v in groups], from_d)
        return float(np.mean(c)) if c else math.nan, c

    groups = [by_theta[t] for t in sorted(by_theta)]
    h, c = height(groups)
    mm = diameter * 1e3
    lo = hi = math.nan
    if min(len(g) for g in groups) >= 2:  # one seed at a theta: nothing to resample
        rng = np.random.default_rng(seed)
        boots = [height([[g[i] for i in rng.integers(0, len(g), len(g))] for g in groups])[0]
                 for _ in range(n_boot)]
        boots = np.array([b for b in boots if math.isfinite(b)])
        if boots.size:
            lo, hi = np.percentile(boots, [2.5, 97.5])
    pairs = len(groups) * (len(groups) - 1) // 2
    return {"height_mm": h * mm, "low_mm": float(lo) * mm, "high_mm": float(hi) * mm,
            "n_pairs": len(c), "pairs": pairs, "crossings_mm": [x * mm for x in c],
            "thetas": sorted(by_theta)}


def profile_numbers(records: list[dict], concentration_records=None) -> list[dict]:
    """Per theta (live runs): seeds with profiles, the median (and range) over seeds of f's
    peak height above 1 D and how many seeds have one; the inflection height of ln c from
    the seeds together (inflection_height), from ``concentration_records`` where given
    (the concentration needs dumps, which not every study writes)."""
    def by_theta(rs):
        groups = defaultdict(list)
        for r in rs:
            if r["outcome"] == "alive" and r.get("profiles"):
                groups[float(r["theta"])].append(r["profiles"])
        return groups

    groups = by_theta(records)
    with_dumps = by_theta(records if concentration_records is None else concentration_records)
    out = []
    for theta, profs in sorted(groups.items()):
        peaks = [transfer_peak(p["f_heights_D"], p["f_D_over_stress"]) for p in profs]
        row = {"theta": theta, "seeds": len(profs)}
        xs = [x for x in peaks if math.isfinite(x)]
        row["peak_seeds"] = len(xs)
        row["peak_D"] = float(np.median(xs)) if xs else math.nan
        row["peak_range_D"] = (min(xs), max(xs)) if xs else (math.nan, math.nan)
        with_c = [p for p in with_dumps.get(theta, []) if p["concentration"]]
        row["concentration_seeds"] = len(with_c)
        row["inflection_D"] = (inflection_height(
            with_c[0]["grain_heights_D"], [p["concentration"] for p in with_c])
            if len(with_c) >= 2 else math.nan)
        out.append(row)
    return out
