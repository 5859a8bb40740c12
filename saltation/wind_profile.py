"""The wind profile with grain feedback (docs/model.md: wind): the log law integrated slab
by slab from the grain stress, the bed level h0, the stress's relaxation.

The wind profile lives on horizontal slabs of height ``dy``; slab k spans
[k dy, (k+1) dy). A profile is described by, per slab:
    ut[k]  local shear velocity u_tau (m/s),
    yl[k]  the lowest height of the slab where the log law applies (m),
    ub[k]  the wind speed at yl[k] (m/s),
and by scalars: the origin of the log law ``origin`` (the grain surface, m), the
roughness ``y0`` (m) and the bed level ``h0`` (m) below which the wind is zero.
Inside slab k (y >= h0 and y >= origin + y0):
    u(y)    = ub[k] + ut[k]/kappa * ln((y - origin)/(yl[k] - origin))
    du/dy   = ut[k] / (kappa (y - origin))
which is the exact solution of du/dy = u_tau/(kappa (y - origin)) for a u_tau that
is constant in each slab, so with ut = u* everywhere it is the log law exactly.
"""
from __future__ import annotations

import math

import numpy as np

from saltation.compiled import jit


@jit
def wind_at(y, ut, ub, yl, origin, y0, h0, kappa, dy):
    """Wind speed u (m/s) and shear du/dy (1/s) at height y (m)."""
    if y < h0 or y < origin + y0:
        return 0.0, 0.0
    k = int(y / dy)
    n = ut.shape[0]
    if k >= n:
        k = n - 1
    z = y - origin
    u = ub[k] + ut[k] / kappa * math.log(z / (yl[k] - origin))
    return u, ut[k] / (kappa * z)


@jit
def winds_at(ys, ut, ub, yl, origin, y0, h0, kappa, dy, out):
    """wind_at for an array of heights; fills out (m/s)."""
    for i in range(ys.shape[0]):
        out[i] = wind_at(ys[i], ut, ub, yl, origin, y0, h0, kappa, dy)[0]
    return out


# --- computing a profile from the grain stress ----------------------------------------------------


@jit
def integrate_profile(tau, u_star, rho_a, kappa, y0, origin, dy, ut, ub, yl):
    """Fill ut, ub, yl (length n) from the grain stress tau (Pa) at the slab lower edges.

    u_tau of slab k = u* sqrt(1 - tau[k]/(rho_a u*^2)), 0 where tau exceeds rho_a u*^2.
    u = 0 at origin + y0. Returns the number of clipped slabs above the origin.
    """
    n = ut.shape[0]
    stress = rho_a * u_star * u_star
    ys = origin + y0
    u_prev = 0.0
    clipped = 0
    started = False
    for k in range(n):
        r = 1.0 - tau[k] / stress
        ut[k] = u_star * math.sqrt(r) if r > 0.0 else 0.0
        lo = k * dy
        hi = lo + dy
        if lo >= origin and ut[k] == 0.0:
            clipped += 1
        if hi <= ys:
            yl[k] = ys
            ub[k] = 0.0
            continue
        if not started:
            started = True
            yl[k] = ys
            ub[k] = 0.0
        else:
            yl[k] = lo
            ub[k] = u_prev
        u_prev = ub[k] + ut[k] / kappa * math.log((hi - origin) / (yl[k] - origin))
    return clipped


@jit
def wind_threshold_height(threshold, ut, ub, yl, origin, y0, kappa, dy):
    """Lowest height (m) where the profile reaches ``threshold`` (m/s); top if never."""
    n = ut.shape[0]
    ys = origin + y0
    if threshold <= 0.0:
        return ys
    for k in range(n):
        hi = (k + 1) * dy
        if hi <= ys:
            continue
        u_hi = ub[k] + ut[k] / kappa * math.log((hi - origin) / (yl[k] - origin))
        if u_hi >= threshold:
            if ub[k] >= threshold:
                return yl[k]
            return origin + (yl[k] - origin) * math.exp(kappa * (threshold - ub[k]) / ut[k])
    return n * dy


def grain_stress_at_edges(binned_force, weight, area):
    """tau_g (Pa) at each slab's lower edge from x-forces summed per slab of grain centres.

    binned_force[k] is sum over callbacks of (force on grains in slab k) x (steps it acted);
    dividing by the total weight gives the time mean. tau_g(y_k) sums slabs j >= k.
    """
    mean = binned_force / weight
    return np.cumsum(mean[::-1])[::-1] / area


def relaxation_fraction(interval, relaxation_time):
    """Fraction alpha by which the stress moves towards the newest value per update:
    alpha = 1 - exp(-interval/relaxation_time) (1 for no relaxation)."""
    if relaxation_time <= 0.0:
        return 1.0
    return 1.0 - math.exp(-interval / relaxation_time)
