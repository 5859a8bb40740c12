"""Fluid forces on one grain: drag (Cheng or Schiller-Naumann) and lift
(docs/model.md: fluid forces). Pure compiled functions, SI units."""
from __future__ import annotations

import math

import numpy as np

from saltation.compiled import jit

CHENG = 0
SCHILLER_NAUMANN = 1
DRAG_LAWS = {"cheng": CHENG, "schiller_naumann": SCHILLER_NAUMANN}


# (1023 - 1023/3) << 52: a double's bits divided by 3 plus this are within a few per cent
# of the cube root's bits (the exponent divided by 3)
_CBRT_BIAS = 682 << 52


@jit
def cube_roots(x, out):
    """out[i] = x[i]^(1/3) for x >= 0 (C-contiguous float64 arrays, x >= 1e-300 or 0):
    a guess from the bits, then three Halley steps y <- y (y^3 + 2x) / (2 y^3 + x), each
    cubing the error (within 1e-15 of libm's cbrt; no library call, so the loop is twice
    as fast as pow in a loop)."""
    bits = x.view(np.int64)
    guess = out.view(np.int64)
    for i in range(x.shape[0]):
        guess[i] = _CBRT_BIAS + bits[i] // 3
    for i in range(x.shape[0]):
        xi = x[i]
        y = out[i]
        for _ in range(3):
            y3 = y * y * y
            y *= (y3 + 2.0 * xi) / (2.0 * y3 + xi)  # (the ratio first: no underflow)
        out[i] = y if xi > 0.0 else 0.0


@jit
def drag_speed_coefficient(speed_sq, visc_speed, law, a=-1.0, cbrt_sq=-1.0):
    """C_d |v_r| (m/s) for the squared relative speed |v_r|^2 (m^2/s^2).

    visc_speed = mu / (rho_a d_Re), so that Re = |v_r| / visc_speed.
    Cheng (1997): C_d = ((32/Re)^(2/3) + 1)^(3/2), hence
        C_d |v_r| = ((32 visc_speed)^(2/3) + |v_r|^(2/3))^(3/2)   (finite at v_r = 0),
    with |v_r|^(2/3) = (|v_r|^2)^(1/3): no square root on the way.
    Schiller-Naumann: C_d = 24/Re (1 + 0.15 Re^0.687) for Re < 1000, 0.44 above.
    ``a`` = (32 visc_speed)^(2/3) if the caller has it (one pow less per grain), and
    ``cbrt_sq`` = (|v_r|^2)^(1/3) (from cube_roots for all grains at once).
    """
    if law == CHENG:
        if a < 0.0:
            a = (32.0 * visc_speed) ** (2.0 / 3.0)
        t = a + (cbrt_sq if cbrt_sq >= 0.0 else speed_sq ** (1.0 / 3.0))
        return t * math.sqrt(t)
    speed = math.sqrt(speed_sq)
    re = speed / visc_speed
    if re < 1000.0:
        return 24.0 * visc_speed * (1.0 + 0.15 * re**0.687)
    return 0.44 * speed


@jit
def drag_factor(speed_sq, d, rho_a, visc_speed, law, a=-1.0, cbrt_sq=-1.0):
    """-(pi d^2 / 8) rho_a C_d |v_r| (kg/s) at |v_r|^2 = speed_sq: the drag on a sphere of
    diameter d is this times v_r, component by component (x, y, and z in 3D)."""
    return -(math.pi * d * d / 8.0) * rho_a * drag_speed_coefficient(speed_sq, visc_speed, law,
                                                                    a, cbrt_sq)


@jit
def drag_force(vrx, vry, d, rho_a, visc_speed, law, a=-1.0, cbrt_sq=-1.0):
    """Drag (N) on a sphere of diameter d moving at v_r relative to the air, in the x-y
    plane: F = -(pi d^2 / 8) rho_a C_d |v_r| v_r."""
    c = drag_factor(vrx * vrx + vry * vry, d, rho_a, visc_speed, law, a, cbrt_sq)
    return c * vrx, c * vry


@jit
def lift_force(vrx, vry, u, dudy, vx, d, rho_a, visc_speed, law, lift_ratio, a=-1.0,
               cbrt_sq=-1.0, vrz=0.0):
    """Vertical lift (N): (pi d^3/4) rho_a C_l (u - v_x) du/dy with C_l = lift_ratio C_d
    (vrz: the spanwise relative velocity of a 3D run, in |v_r| only)."""
    speed_sq = vrx * vrx + vry * vry + vrz * vrz
    if speed_sq == 0.0:
        return 0.0
    cd = drag_speed_coefficient(speed_sq, visc_speed, law, a, cbrt_sq) / math.sqrt(speed_sq)
    return (math.pi * d**3 / 4.0) * rho_a * lift_ratio * cd * (u - vx) * dudy
