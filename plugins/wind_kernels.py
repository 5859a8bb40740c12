"""The wind fix's compiled loops over all grains (called by wind_fix.py): the fluid force
of every mobile grain with its binning into slabs, and the overlap search of pair
granular runs. The physics they apply is in saltation/fluid_forces.py and
saltation/wind_profile.py."""
from __future__ import annotations

import math


from saltation.compiled import jit
from saltation.fluid_forces import CHENG, cube_roots, drag_factor, lift_force
from saltation.wind_profile import wind_at


@jit
def apply_fluid_forces(x, v, radius, mass, types, mobile_type, f, re_visc, rho_a, law,
                       lift_ratio, ut, ub, yl, origin, y0, h0, kappa, dy, binned_force,
                       weight, lid_y, work, dim=2):
    """Write drag (and lift if lift_ratio > 0) into f for every mobile grain.

    dim 3: the drag also opposes the spanwise velocity v_z (the air has none); dim 2 never
    reads v_z.

    Adds weight * F_x into binned_force by slab of the grain centre. ``work``: a
    (4, >= n) scratch array (the wind and its shear at each grain, |v_r|^2, its cube
    root). Returns (sum m v_x (kg m/s), fastest speed (m/s), index of a non-finite grain
    or -1, 1 if a grain touches the lid else 0).
    """
    n = f.shape[0]
    nslab = binned_force.shape[0]
    u_at, dudy_at, speed_sq, cbrt_sq = work[0], work[1], work[2], work[3]
    bad = -1
    # the wind at every grain and the squared relative speed (-1: no force on this atom)
    for i in range(n):
        speed_sq[i] = -1.0
        if types[i] != mobile_type:
            continue
        yi = x[i, 1]
        vx = v[i, 0]
        vy = v[i, 1]
        if not (math.isfinite(yi) and math.isfinite(x[i, 0]) and math.isfinite(vx)
                and math.isfinite(vy)):
            bad = i
            continue
        vz = v[i, 2] if dim == 3 else 0.0
        if dim == 3 and not (math.isfinite(vz) and math.isfinite(x[i, 2])):
            bad = i
            continue
        u, dudy = wind_at(yi, ut, ub, yl, origin, y0, h0, kappa, dy)
        u_at[i] = u
        dudy_at[i] = dudy
        vrx = vx - u
        speed_sq[i] = vrx * vrx + vy * vy + vz * vz
    # |v_r|^(2/3) of all grains at once, for Cheng's drag (no library call per grain)
    if law == CHENG:
        cube_roots(speed_sq[:n], cbrt_sq[:n])
    px = 0.0
    vmax = 0.0
    lid = 0
    last_visc = -1.0
    a = -1.0
    for i in range(n):
        if speed_sq[i] < 0.0:
            f[i, 0] = 0.0
            f[i, 1] = 0.0
            f[i, 2] = 0.0
            continue
        yi = x[i, 1]
        vx = v[i, 0]
        vy = v[i, 1]
        d = 2.0 * radius[i]
        u = u_at[i]
        vrx = vx - u
        cr = cbrt_sq[i] if law == CHENG else -1.0
        if re_visc[i] != last_visc:  # the same for every grain with the mean-D Reynolds number
            last_visc = re_visc[i]
            a = (32.0 * last_visc) ** (2.0 / 3.0)
        vz = v[i, 2] if dim == 3 else 0.0
        c = drag_factor(speed_sq[i], d, rho_a, last_visc, law, a, cr)
        fx = c * vrx
        fy = c * vy
        if lift_ratio > 0.0:
            fy += lift_force(vrx, vy, u, dudy_at[i], vx, d, rho_a, last_visc, law, lift_ratio,
                             a, cr, vz)
        f[i, 0] = fx
        f[i, 1] = fy
        f[i, 2] = c * vz
        k = int(yi / dy)
        if k < 0:
            k = 0
        elif k >= nslab:
            k = nslab - 1
        binned_force[k] += weight * fx
        px += mass[i] * vx
        s = vx * vx + vy * vy + vz * vz
        if s > vmax:
            vmax = s
        if yi + radius[i] >= lid_y:
            lid = 1
    return px, math.sqrt(vmax), bad, lid


@jit
def bin_moving_drag(x, v, types, mobile_type, f, dy, binned_force, weight, speed_sq):
    """grain_stress = moving: add weight * F_x into binned_force by slab of the grain centre
    for the mobile grains whose squared speed is at least ``speed_sq`` (m^2/s^2), from the
    forces ``f`` that apply_fluid_forces wrote (called with weight 0 for the binning, so
    the default rule's kernel stays as it is)."""
    nslab = binned_force.shape[0]
    for i in range(f.shape[0]):
        if types[i] != mobile_type:
            continue
        vx = v[i, 0]
        vy = v[i, 1]
        vz = v[i, 2]  # 0 in 2D
        if vx * vx + vy * vy + vz * vz < speed_sq:
            continue
        k = int(x[i, 1] / dy)
        if k < 0:
            k = 0
        elif k >= nslab:
            k = nslab - 1
        binned_force[k] += weight * f[i, 0]


@jit
def max_overlap(x, radius, n, width, cell, head, nxt, cidx, depth=0.0, types=None,
                frozen_type=-1):
    """Largest overlap over the pair's mean diameter among n discs (periodic in x), or
    among n balls of a 3D box ``depth`` deep (m, periodic in z; 0: 2D). The cells are
    columns over x and y holding every z: a pair that overlaps is in neighbouring cells
    in 3D as well. ``types``: pairs of two grains of ``frozen_type`` are left out (the 3D
    floor's rows overlap by design; frozen grains never touch each other).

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
                    frozen_pair = types is not None and types[i] == frozen_type \
                        and types[j] == frozen_type
                    if (db != 0 or da != 0 or j > i) and not frozen_pair:
                        dx = x[j, 0] - x[i, 0]
                        if dx > half:
                            dx -= width
                        elif dx < -half:
                            dx += width
                        dyy = x[j, 1] - x[i, 1]
                        rs = radius[i] + radius[j]
                        d2 = dx * dx + dyy * dyy
                        if depth > 0.0:
                            dz = x[j, 2] - x[i, 2]
                            if dz > 0.5 * depth:
                                dz -= depth
                            elif dz < -0.5 * depth:
                                dz += depth
                            d2 += dz * dz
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
