"""Restitution and contact duration of the LAMMPS contacts against the closed form.

Two grains (or a grain and the wall / a frozen floor grain) collide head-on with
no gravity and no wind, through lammps_inputs/system.lmp. Closed form for the
linear spring-dashpot: e = exp(-pi z/sqrt(1-z^2)), t_c = pi/(sqrt(k/m_eff) sqrt(1-z^2)).
At dt_fraction = 0.01 (>= 100 steps per contact) the velocity-Verlet dashpot,
which uses the half-step velocity, leaves errors below 1.5 % in e and the contact
duration is resolved to about two steps; tolerances: 3 % in e, 3 % in t_c. A
mapping that ignored the pair mass would miss by 20-100 % across these sizes.
"""
import math

import numpy as np
import pytest

from saltation import datafile, parameters, physics
from saltation.lammps_driver import new_lammps, run_template
from saltation.system import mobile_views, system_variables

D = 2.0e-4
P = parameters.resolve({"dt_fraction": 0.01, "gravity": 0.0})
CC = physics.contact_coefficients(P)
W, H = 20 * D, 75 * D


def collide(tmp_path, grains, types, normal_speed, gap_axis, p=P, with_velocity=False):
    """Run until the contact is over; return (e, contact duration in s[, final velocities])."""
    g = np.array(grains, float)
    path = tmp_path / "pair.data"
    datafile.write_data(path, types=types, diameters=g[:, 0], density=P["grain_density"],
                        x=g[:, 1], y=g[:, 2], vx=g[:, 3], vy=g[:, 4], box_width=W, box_height=H)
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", system_variables(p, str(path)))
        lmp.command("run 0")
        n_steps = int(3 * 7.3e-5 / CC.dt)  # longer than the longest contact here
        touching, t_in, t_out = False, None, None
        for s in range(n_steps):
            lmp.command("run 1 pre no post no")
            a = mobile_views(lmp)
            order = np.argsort(a["id"])
            x, r = a["x"][order], a["radius"][order]
            if len(order) == 1:
                ov = r[0] - x[0, 1]
            else:
                ov = r[0] + r[1] - math.hypot(*(x[0, :2] - x[1, :2]))
            if ov > 0 and not touching:
                touching, t_in = True, s
            elif ov <= 0 and touching:
                t_out = s
                break
        v = mobile_views(lmp)["v"][np.argsort(mobile_views(lmp)["id"])]
    finally:
        lmp.close()
    assert t_out is not None, "the contact did not end"
    if gap_axis == 0:
        e = -(v[0, 0] - v[1, 0]) / normal_speed
    else:
        e = v[0, 1] / normal_speed
    if with_velocity:
        return e, (t_out - t_in) * CC.dt, v
    return e, (t_out - t_in) * CC.dt


def mass(d):
    return float(physics.sphere_mass(d, P["grain_density"]))


@pytest.mark.parametrize("d1, d2", [(0.7, 0.7), (1.0, 1.0), (0.7, 1.3), (1.3, 1.3)])
def test_grain_grain_head_on(tmp_path, d1, d2):
    d1, d2 = d1 * D, d2 * D
    v = 1.0
    x1, x2 = 5 * D, 5 * D + (d1 + d2) / 2 + 1e-7
    e, tc = collide(tmp_path, [(d1, x1, 30 * D, v / 2, 0), (d2, x2, 30 * D, -v / 2, 0)],
                    [1, 1], v, 0)
    m_eff = mass(d1) * mass(d2) / (mass(d1) + mass(d2))
    assert e == pytest.approx(P["restitution"], rel=0.03)
    assert tc == pytest.approx(physics.contact_duration(CC.kn, m_eff, P["restitution"]), rel=0.03)


@pytest.mark.parametrize("d1", [0.7, 1.3])
def test_grain_on_the_wall(tmp_path, d1):
    d1 *= D
    e, tc = collide(tmp_path, [(d1, 5 * D, d1 / 2 + 1e-7, 0, -1.0)], [1], 1.0, 1)
    # the wall is immobile: m_eff = m of the grain
    assert e == pytest.approx(P["restitution_wall"], rel=0.03)
    assert tc == pytest.approx(physics.contact_duration(CC.kn, mass(d1), P["restitution_wall"]), rel=0.03)


def test_grain_on_a_frozen_floor_grain(tmp_path):
    d1, d2 = 0.8 * D, 1.2 * D
    e, tc = collide(tmp_path, [(d1, 5 * D, d2 / 2 + (d1 + d2) / 2 + 1e-7, 0, -1.0),
                               (d2, 5 * D, d2 / 2, 0, 0)], [1, 2], 1.0, 1)
    # fix freeze makes LAMMPS treat the floor grain as infinitely heavy
    assert e == pytest.approx(P["restitution_wall"], rel=0.03)
    assert tc == pytest.approx(physics.contact_duration(CC.kn, mass(d1), P["restitution_wall"]), rel=0.03)


@pytest.mark.parametrize("model", ["normal", "viscous", "friction"])
def test_contact_variants_oblique_collision(tmp_path, model):
    """Oblique hit (tangential relative speed half the normal one): the normal-only model
    keeps the tangential relative velocity (measured +6 %: the normal turns during the
    contact), the viscous dashpot damps it strongly (measured -84 %), friction with
    rotation less (measured -27 %)."""
    p = parameters.resolve({"dt_fraction": 0.01, "gravity": 0.0, "contact_model": model})
    v, vt = 1.0, 0.5
    x1, x2 = 5 * D, 5 * D + D + 1e-7
    _, _, vel = collide(tmp_path, [(D, x1, 30 * D, v / 2, vt / 2), (D, x2, 30 * D, -v / 2, -vt / 2)],
                        [1, 1], v, 0, p=p, with_velocity=True)
    vt_after = vel[0, 1] - vel[1, 1]
    if model == "normal":
        assert 0.97 * vt < vt_after < 1.1 * vt
    elif model == "viscous":
        assert abs(vt_after) < 0.5 * vt
    else:
        assert 0.5 * vt < vt_after < 0.9 * vt
