"""Fluid forces on grains and the wind profile with grain feedback (docs/model.md: fluid forces, wind).

Pure, compiled (numba) functions on numpy arrays; no LAMMPS here. The callback
that connects them to LAMMPS is ``wind_fix.py``. SI units throughout.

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
from numba import njit

# Compiled with numpy's error model: a division by zero gives inf/nan instead of
# raising. No kernel here divides by a quantity that can be zero (heights above the
# log-law origin are at least y0 > 0, pair distances sum two radii), and without the
# check numba can keep the loops tight: the force kernel runs in half the time with
# bit-identical forces (docs/benchmarks/overhead.md).
jit = njit(cache=True, error_model="numpy")

CHENG = 0
SCHILLER_NAUMANN = 1
DRAG_LAWS = {"cheng": CHENG, "schiller_naumann": SCHILLER_NAUMANN}


# --- drag and lift ---------------------------------------------------------------------


@jit
def drag_speed_coefficient(speed, visc_speed, law, a=-1.0):
    """C_d |v_r| (m/s) for relative speed |v_r| (m/s).

    visc_speed = mu / (rho_a d_Re), so that Re = |v_r| / visc_speed.
    Cheng (1997): C_d = ((32/Re)^(2/3) + 1)^(3/2), hence
        C_d |v_r| = ((32 visc_speed)^(2/3) + |v_r|^(2/3))^(3/2)   (finite at v_r = 0).
    Schiller-Naumann: C_d = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above.
    ``a`` = (32 visc_speed)^(2/3) if the caller has it (one pow less per grain).
    """
    if law == CHENG:
        if a < 0.0:
            a = (32.0 * visc_speed) ** (2.0 / 3.0)
        t = a + (speed * speed) ** (1.0 / 3.0)
        return t * math.sqrt(t)
    re = speed / visc_speed
    if re < 1000.0:
        return 24.0 * visc_speed * (1.0 + 0.15 * re**0.687)
    return 0.44 * speed


@jit
def drag_force(vrx, vry, d, rho_a, visc_speed, law, a=-1.0):
    """Drag (N) on a sphere of diameter d moving at v_r relative to the air:
    F = -(pi d^2 / 8) rho_a C_d |v_r| v_r."""
    speed = math.sqrt(vrx * vrx + vry * vry)
    c = -(math.pi * d * d / 8.0) * rho_a * drag_speed_coefficient(speed, visc_speed, law, a)
    return c * vrx, c * vry


@jit
def lift_force(vrx, vry, u, dudy, vx, d, rho_a, visc_speed, law, lift_ratio, a=-1.0):
    """Vertical lift (N): (pi d^3/4) rho_a C_l (u - v_x) du/dy with C_l = lift_ratio C_d."""
    speed = math.sqrt(vrx * vrx + vry * vry)
    if speed == 0.0:
        return 0.0
    cd = drag_speed_coefficient(speed, visc_speed, law, a) / speed
    return (math.pi * d**3 / 4.0) * rho_a * lift_ratio * cd * (u - vx) * dudy


# --- evaluating a profile ------------------------------------------------------------------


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


# --- the grain surface ---------------------------------------------------------------------------


@jit
def _disc_area_below(z, r):
    """Area of a disc of radius r below the line at height z from its centre."""
    if z <= -r:
        return 0.0
    if z >= r:
        return math.pi * r * r
    return z * math.sqrt(r * r - z * z) + r * r * math.asin(z / r) + 0.5 * math.pi * r * r


@jit
def solid_fraction(y, radius, n, dy, width, out):
    """Area fraction of grains (discs through their centres) in each slab, exact per disc."""
    out[:] = 0.0
    nslab = out.shape[0]
    for i in range(n):
        r = radius[i]
        k0 = max(int((y[i] - r) / dy), 0)
        k1 = min(int((y[i] + r) / dy), nslab - 1)
        for k in range(k0, k1 + 1):
            lo = k * dy - y[i]
            out[k] += _disc_area_below(lo + dy, r) - _disc_area_below(lo, r)
    for k in range(nslab):
        out[k] /= width * dy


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


def surface_of_grains(y, radius, dy, width, diameter, phi):
    """Grain surface (m) of grains at heights y: fills phi (solid fraction per slab)
    and applies ``grain_surface`` to it."""
    y = np.ascontiguousarray(y, dtype=float)
    solid_fraction(y, radius, y.size, dy, width, phi)
    return grain_surface(phi, dy, diameter)


# --- the per-callback kernel -------------------------------------------------------------------


@jit
def apply_fluid_forces(x, v, radius, mass, types, mobile_type, f, re_visc, rho_a, law,
                       lift_ratio, ut, ub, yl, origin, y0, h0, kappa, dy, binned_force,
                       weight, lid_y):
    """Write drag (and lift if lift_ratio > 0) into f for every mobile grain.

    Adds weight * F_x into binned_force by slab of the grain centre. Returns
    (sum m v_x (kg m/s), fastest speed (m/s), index of a non-finite grain or -1,
    1 if a grain touches the lid else 0).
    """
    n = f.shape[0]
    nslab = binned_force.shape[0]
    px = 0.0
    vmax = 0.0
    bad = -1
    lid = 0
    last_visc = -1.0
    a = -1.0
    for i in range(n):
        if types[i] != mobile_type:
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
            continue
        yi = x[i, 1]
        vx = v[i, 0]
        vy = v[i, 1]
        if not (math.isfinite(yi) and math.isfinite(x[i, 0]) and math.isfinite(vx)
                and math.isfinite(vy)):
            bad = i
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
            continue
        d = 2.0 * radius[i]
        u, dudy = wind_at(yi, ut, ub, yl, origin, y0, h0, kappa, dy)
        vrx = vx - u
        if re_visc[i] != last_visc:  # the same for every grain with the mean-D Reynolds number
            last_visc = re_visc[i]
            a = (32.0 * last_visc) ** (2.0 / 3.0)
        fx, fy = drag_force(vrx, vy, d, rho_a, last_visc, law, a)
        if lift_ratio > 0.0:
            fy += lift_force(vrx, vy, u, dudy, vx, d, rho_a, last_visc, law, lift_ratio, a)
        f[i, 0] = fx
        f[i, 1] = fy
        f[i, 2] = 0.0
        k = int(yi / dy)
        if k < 0:
            k = 0
        elif k >= nslab:
            k = nslab - 1
        binned_force[k] += weight * fx
        px += mass[i] * vx
        s = vx * vx + vy * vy
        if s > vmax:
            vmax = s
        if yi + radius[i] >= lid_y:
            lid = 1
    return px, math.sqrt(vmax), bad, lid


@jit
def max_overlap(x, radius, n, width, cell, head, nxt, cidx):
    """Largest overlap over the pair's mean diameter among n discs (periodic in x).

    Cell list with square cells of side ``cell`` (>= the largest diameter); grains
    above the top row of cells count in the top row (still exact: a pair closer than
    one cell stays within neighbouring rows). Work arrays: head (one entry per cell,
    all -1 on entry, and left so: only the cells used are cleared afterwards, which
    costs n operations instead of one per cell), nxt and cidx (length >= n).
    Returns (ratio, i, j) with -1 indices when nothing overlaps.
    """
    ncx = max(int(width / cell), 1)
    ncy = head.shape[0] // ncx
    inv = ncx / width
    for i in range(n):
        a = int(x[i, 0] * inv)
        if a < 0:
            a += ncx
        elif a >= ncx:
            a -= ncx
        b = int(x[i, 1] / cell)
        if b < 0:
            b = 0
        elif b >= ncy:
            b = ncy - 1
        c = b * ncx + a
        cidx[i] = c
        nxt[i] = head[c]
        head[c] = i
    best = 0.0
    bi = -1
    bj = -1
    half = 0.5 * width
    for i in range(n):
        c = cidx[i]
        a0 = c % ncx
        b0 = c // ncx
        for db in range(0, 2):
            b = b0 + db
            if b >= ncy:
                continue
            for da in range(-1, 2):
                if db == 0 and da < 0:
                    continue  # each neighbouring cell pair once
                if ncx < 3 and da != 0:
                    continue
                a = a0 + da
                if a < 0:
                    a += ncx
                elif a >= ncx:
                    a -= ncx
                j = head[b * ncx + a]
                while j >= 0:
                    if db != 0 or da != 0 or j > i:
                        dx = x[j, 0] - x[i, 0]
                        if dx > half:
                            dx -= width
                        elif dx < -half:
                            dx += width
                        dyy = x[j, 1] - x[i, 1]
                        rs = radius[i] + radius[j]
                        d2 = dx * dx + dyy * dyy
                        if d2 < rs * rs:
                            ov = (rs - math.sqrt(d2)) / rs
                            if ov > best:
                                best = ov
                                bi = i
                                bj = j
                    j = nxt[j]
    for i in range(n):
        head[cidx[i]] = -1
    return best, bi, bj
