"""One grain through the real LAMMPS + wind-fix path against reference solutions.

The reference ODEs are integrated by scipy (DOP853, rtol 1e-11). The wind fix
computes the fluid force every callback_interval steps from the half-step velocity
and holds it in between. That lag gives an error proportional to the hold time:
measured in the log-wind flight (docs/benchmarks/accuracy.md), 2.0 um in y and
5.4e-4 m/s in v_x for a hold of 17.6 us, 0.11 um and 3e-5 m/s for 0.9 us. The
tolerances (1e-3 relative, 1e-3 m/s, for holds up to 17.6 us, and in proportion for
longer holds: the default 20 steps of 2.6 us hold 53 us) sit about twice above that,
while a wrong coefficient (a factor 2 in the area, a sign, the wrong Reynolds number)
misses by orders of magnitude. Velocities are read from the dump by MDAnalysis (float32, ~1e-7
relative).
"""

import math

import h5py
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from saltation import parameters, physics
from saltation.checks import flight_reference, reference_drag_coefficient
from saltation.analysis.run.dump import read_dump

from conftest import D, single_grain_run

P = parameters.resolve()
RHO_S, RHO_A, MU, G = P["grain_density"], P["air_density"], P["air_viscosity"], P["gravity"]
M = float(physics.sphere_mass(D, RHO_S))
VISC = MU / (RHO_A * D)


def drag_acc(vrx, vry):
    """Cheng's drag over the mass, written out independently of the fix's kernel."""
    speed = math.hypot(vrx, vry)
    if speed == 0.0:
        return 0.0, 0.0
    c = math.pi * D**2 / 8 * RHO_A * reference_drag_coefficient(speed / VISC, "cheng") * speed
    return -c * vrx / M, -c * vry / M


def frames(h5path, spec):
    with h5py.File(h5path) as h5:
        dt = h5.attrs["dt"]
    return read_dump(spec.out.with_suffix(".dump"), dt)


def test_free_fall_is_exact(tmp_path):
    # drag switched off by a vanishing air density and viscosity: y = y0 - g t^2/2.
    # Velocity Verlet is exact for a constant force; tolerance = float32 reading of the dump.
    y0 = 60 * D
    out, spec = single_grain_run(tmp_path, (D, 10 * D, y0, 0.0, 0.0), 0.03,
                                 {"air_density": 1e-12, "air_viscosity": 1e-16})
    fr = frames(out, spec)
    t = fr.time
    np.testing.assert_allclose(fr.y[:, 0], y0 - 0.5 * G * t**2, rtol=1e-6)
    np.testing.assert_allclose(fr.vy[:, 0], -G * t, rtol=1e-5, atol=1e-7)


def test_settling_to_terminal_velocity_in_still_air(tmp_path):
    # a tall box (1 m) so the grain falls for 0.6 s, about 5 response times
    H = 5000
    y0 = (H - 10) * D
    duration = 0.6
    out, spec = single_grain_run(tmp_path, (D, 10 * D, y0, 0.0, 0.0), duration,
                                 {"wind_mode": "uniform", "dump_interval": 0.01}, u_star=1e-12,
                                 height_D=H)
    fr = frames(out, spec)

    def rhs(t, s):
        ax, ay = drag_acc(s[1], s[2])
        return [s[2], ax, ay - G]

    ref = solve_ivp(rhs, (0, duration), [y0, 0.0, 0.0], method="DOP853", rtol=1e-11,
                    atol=1e-14, dense_output=True)
    vy_ref = ref.sol(fr.time)[2]
    np.testing.assert_allclose(fr.vy[:, 0], vy_ref, rtol=1e-3, atol=1e-5)
    np.testing.assert_allclose(fr.y[:, 0], ref.sol(fr.time)[0], rtol=1e-4)
    # terminal velocity: drag = weight
    from scipy.optimize import brentq
    v_t = brentq(lambda v: drag_acc(0.0, -v)[1] - G, 1e-3, 20.0)
    assert -fr.vy[-1, 0] == pytest.approx(v_t, rel=0.03)  # within 3 % after 5 response times


@pytest.mark.parametrize("backend", ["plugin", "granular"])
def test_acceleration_by_a_uniform_wind(tmp_path, backend):
    # both ways the wind reaches the grain: held in fix saltation/step and added in its
    # kicks (plugin), or added to the forces by LAMMPS's fix external (granular)
    u = 4.0
    duration = 0.1
    out, spec = single_grain_run(tmp_path, (D, 10 * D, 40 * D, 0.0, 0.0), duration,
                                 {"wind_mode": "uniform", "gravity": 0.0, "dump_interval": 0.002,
                                  "pair_backend": backend}, u_star=u)
    fr = frames(out, spec)
    ref = solve_ivp(lambda t, s: [drag_acc(s[0] - u, 0.0)[0]], (0, duration), [0.0],
                    method="DOP853", rtol=1e-11, atol=1e-14, dense_output=True)
    np.testing.assert_allclose(fr.vx[:, 0], ref.sol(fr.time)[0], rtol=1e-3, atol=1e-4)
    np.testing.assert_allclose(fr.y[:, 0], 40 * D, rtol=1e-6)  # no vertical force
    assert fr.vx[-1, 0] > 0.4 * u  # it did accelerate substantially


def hold_tolerance(spec):
    """1e-3 for force holds up to 17.6 us, in proportion above (the error is linear)."""
    hold = spec.p["callback_interval"] * physics.contact_coefficients(spec.p).dt
    return 1e-3 * max(1.0, hold / 17.6e-6)


@pytest.mark.parametrize("callback_interval", [7, 20])
def test_flight_through_the_logarithmic_wind(tmp_path, callback_interval):
    u_star = 0.5
    y0, vx0, vy0 = 20 * D, 0.0, 0.3  # peaks near 43 D, below the lid at 75 D
    duration = 0.05
    out, spec = single_grain_run(tmp_path, (D, 10 * D, y0, vx0, vy0), duration,
                                 {"wind_mode": "log", "callback_interval": callback_interval,
                                  "wind_update_interval": 140 * callback_interval},
                                 u_star=u_star)
    tol = hold_tolerance(spec)
    with h5py.File(out) as h5:
        origin = h5["wind/h_grain"][:]
    # the grain surface (the floor) barely moves: the flying grain adds a little solid
    # fraction far above; 0.01 D at 30 D changes u by ~1e-4 relative
    assert np.ptp(origin) < 0.01 * D
    origin = float(np.mean(origin))
    fr = frames(out, spec)
    assert fr.y.min() > origin + 5 * D  # stays in the log layer
    sol = flight_reference(P, u_star, origin, (y0, vx0, vy0), duration)(fr.time)
    np.testing.assert_allclose(fr.y[:, 0], sol[0], rtol=tol)
    np.testing.assert_allclose(fr.vx[:, 0], sol[1], rtol=tol, atol=tol)
    np.testing.assert_allclose(fr.vy[:, 0], sol[2], rtol=tol, atol=tol)
    assert fr.vx[-1, 0] > 1.0  # blown downstream
    assert fr.y.max() < 70 * D  # never touched the lid


def test_lift_in_the_logarithmic_wind(tmp_path):
    """Lift scene: a grain at rest 8 D above the bed, against the ODE with drag and lift."""
    u_star = 0.6
    y0 = 12 * D
    duration = 0.02
    out, spec = single_grain_run(tmp_path, (D, 10 * D, y0, 0.0, 0.0), duration,
                                 {"wind_mode": "log"}, u_star=u_star, scene="lift")
    with h5py.File(out) as h5:
        origin = float(np.mean(h5["wind/h_grain"][:]))
    fr = frames(out, spec)
    sol = flight_reference(P, u_star, origin, (y0, 0.0, 0.0), duration, lift=True)(fr.time)
    no_lift = flight_reference(P, u_star, origin, (y0, 0.0, 0.0), duration)(fr.time)
    np.testing.assert_allclose(fr.y[:, 0], sol[0], rtol=1e-3)
    np.testing.assert_allclose(fr.vy[:, 0], sol[2], rtol=1e-3, atol=1e-3)
    # lift makes a difference far above the tolerance
    assert np.max(np.abs(sol[2] - no_lift[2])) > 10e-3
