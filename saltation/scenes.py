"""How transport is started and sustained (docs/model.md (scenes)): released grains and bed perturbations.

Pure functions on position arrays; the run driver applies their results to LAMMPS.
"""
from __future__ import annotations

import numpy as np

SCENES = ("plain", "perturb", "lift")


def surface_grains(x, y, radius, width, column_width, surface, diameter):
    """Indices of the surface grains: the topmost grain of each column of width
    ``column_width`` (m) among the grains resting in the bed, i.e. with their centre
    less than one diameter above the grain surface ``surface`` (m); airborne grains
    are not surface grains."""
    resting = np.flatnonzero(y < surface + diameter)
    if resting.size == 0:
        return resting
    ncol = max(int(round(width / column_width)), 1)
    col = np.minimum((np.mod(x[resting], width) / width * ncol).astype(int), ncol - 1)
    top = np.full(ncol, -1)
    best = np.full(ncol, -np.inf)
    tops = y[resting] + radius[resting]
    for k, c in enumerate(col):
        if tops[k] > best[c]:
            best[c] = tops[k]
            top[c] = resting[k]
    return top[top >= 0]


def choose_perturbed(surface_idx, probability, rng):
    """Each surface grain is picked with the given probability."""
    return surface_idx[rng.random(surface_idx.size) < probability]


def release_positions(n, rng, width, surface, hmin, hmax, spacing):
    """n positions (x, y in m) at random heights in [surface+hmin, surface+hmax], at
    least ``spacing`` apart (rejection sampling)."""
    xs, ys = [], []
    tries = 0
    while len(xs) < n:
        tries += 1
        if tries > 10000 * max(n, 1):
            raise ValueError(f"cannot place {n} released grains {spacing:.3g} m apart between "
                             f"{hmin:.3g} and {hmax:.3g} m above the bed")
        px, py = rng.uniform(0.0, width), rng.uniform(surface + hmin, surface + hmax)
        dx = np.abs(np.asarray(xs) - px)
        dx = np.minimum(dx, width - dx)
        if len(xs) and np.min(dx**2 + (np.asarray(ys) - py) ** 2) < spacing**2:
            continue
        xs.append(px)
        ys.append(py)
    return np.array(xs), np.array(ys)


def lift_clear(x, y, radius, chosen, height, width, step=None, max_height=None):
    """New heights of the ``chosen`` grains lifted by ``height`` (m), and the indices of
    the grains actually lifted. A grain whose lifted position would overlap another grain
    (a neighbour in the next column, a grain in flight) goes up further in steps of
    ``step`` (default height/4), at most to ``max_height`` above its start (default
    4 x height); a grain with no free place up to there stays where it is (placing it
    into an overlap would fire it off the overlapping grain). The grains are lifted one
    after the other, each seeing where the earlier ones went."""
    y = np.array(y, dtype=float)
    step = height / 4 if step is None else step
    max_height = 4 * height if max_height is None else max_height
    lifted = []
    for i in chosen:
        dx = np.abs(x - x[i])
        dx = np.minimum(dx, width - dx)
        reach2 = (radius + radius[i]) ** 2
        lift = height
        while lift <= max_height * (1 + 1e-12):
            dist2 = dx**2 + (y - (y[i] + lift)) ** 2
            dist2[i] = np.inf
            if np.all(dist2 >= reach2):
                y[i] += lift
                lifted.append(int(i))
                break
            lift += step
    return y, np.array(lifted, dtype=int)
