"""Where the bed is: the solid fraction of the grains per slab and the grain surface
h_g, the origin of the log law (docs/model.md: grain surface). Pure compiled functions."""
from __future__ import annotations

import math

import numpy as np

from saltation.compiled import jit


@jit
def _disc_area_below(z, r):
    """Area of a disc of radius r below the line at height z from its centre."""
    if z <= -r:
        return 0.0
    if z >= r:
        return math.pi * r * r
    return z * math.sqrt(r * r - z * z) + r * r * math.asin(z / r) + 0.5 * math.pi * r * r


@jit
def _ball_volume_below(z, r):
    """Volume of a ball of radius r below the plane at height z from its centre."""
    if z <= -r:
        return 0.0
    if z >= r:
        return 4.0 / 3.0 * math.pi * r * r * r
    h = r + z  # the cap's height
    return math.pi * h * h * (3.0 * r - h) / 3.0


@jit
def solid_fraction(y, radius, n, dy, width, out, depth=0.0):
    """Solid fraction of the grains in each slab, exact per grain: in 2D (depth 0) the
    area fraction of discs through their centres over width x dy; in 3D the volume
    fraction of balls over width x depth x dy (the horizontal average)."""
    out[:] = 0.0
    nslab = out.shape[0]
    for i in range(n):
        r = radius[i]
        k0 = max(int((y[i] - r) / dy), 0)
        k1 = min(int((y[i] + r) / dy), nslab - 1)
        for k in range(k0, k1 + 1):
            lo = k * dy - y[i]
            if depth > 0.0:
                out[k] += _ball_volume_below(lo + dy, r) - _ball_volume_below(lo, r)
            else:
                out[k] += _disc_area_below(lo + dy, r) - _disc_area_below(lo, r)
    norm = width * dy * (depth if depth > 0.0 else 1.0)
    for k in range(nslab):
        out[k] /= norm


@jit
def _merge_sorted(a, b, lo, hi):
    """The values of the sorted arrays a and b within [lo, hi], sorted (duplicates kept)."""
    out = np.empty(a.size + b.size)
    i = j = n = 0
    while i < a.size or j < b.size:
        if j >= b.size or (i < a.size and a[i] <= b[j]):
            v = a[i]
            i += 1
        else:
            v = b[j]
            j += 1
        if lo <= v <= hi:
            out[n] = v
            n += 1
    return out[:n]


@jit
def grain_surface(phi, dy, diameter):
    """Top of the resting bed (m) from the solid fraction per slab (docs/model.md, wind).

    phi is taken uniform within each slab. Its running mean over one diameter, centred on
    the height y, s(y) = (Phi(y + D/2) - Phi(y - D/2)) / D with Phi the cumulative solid
    height, is then linear between the heights where y +- D/2 is a slab edge, so it is
    evaluated there and its half-maximum crossing is exact: phi_bed is the largest s, and
    the surface is where s, going up from that maximum, first falls to phi_bed / 2.
    (A running mean of round(D/dy) slabs placed at slab centres is off-centre by half a
    slab for an even count: 0.25 D too high at the default slab height D/2.)
    """
    edges = np.arange(phi.size + 1) * dy
    cumulative = np.zeros(phi.size + 1)
    cumulative[1:] = np.cumsum(phi) * dy
    r = 0.5 * diameter
    y = _merge_sorted(edges - r, edges + r, 0.0, edges[-1])
    s = (np.interp(y + r, edges, cumulative) - np.interp(y - r, edges, cumulative)) / diameter
    k = int(np.argmax(s))
    half = 0.5 * s[k]
    if half <= 0.0:
        return 0.0
    while k + 1 < s.size and s[k + 1] > half:
        k += 1
    if k + 1 >= s.size:
        return y[k]
    a, b = s[k], s[k + 1]
    return y[k] + (a - half) / (a - b) * (y[k + 1] - y[k])


def surface_of_grains(y, radius, dy, width, diameter, phi, depth=0.0):
    """Grain surface (m) of grains at heights y: fills phi (solid fraction per slab; depth
    > 0: of a 3D box that deep, m) and applies ``grain_surface`` to it."""
    y = np.ascontiguousarray(y, dtype=float)
    solid_fraction(y, radius, y.size, dy, width, phi, depth)
    return grain_surface(phi, dy, diameter)
