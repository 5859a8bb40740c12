"""Restitution and contact duration of the LAMMPS contacts against the closed form.

Two grains (or a grain and the wall / a frozen floor grain) collide head-on with
no gravity and no wind, through lammps_inputs/system.lmp. Closed form for the
linear spring-dashpot: e = exp(-pi z/sqrt(1-z^2)), t_c = pi/(sqrt(k/m_eff) sqrt(1-z^2)).
At dt_fraction = 0.01 (>= 100 steps per contact) the velocity-Verlet dashpot,
which uses the half-step velocity, leaves errors below 1.5 % in e and the contact
duration is resolved to about two steps; tolerances: 3 % in e, 3 % in t_c. A
mapping that ignored the pair mass would miss by 20-100 % across these sizes.
Every test runs with both contact backends: the project's plugin (pair saltation/contact
and fix saltation/step, restitution corrected for the step) and LAMMPS's pair granular.
"""
import pytest

from saltation import checks, parameters, physics

D = 2.0e-4
P = parameters.resolve({"dt_fraction": 0.01, "gravity": 0.0})
CC = physics.contact_coefficients(P)
W, H = 20 * D, 75 * D


@pytest.fixture(params=["plugin", "granular"])
def backend(request):
    return request.param


def collide(tmp_path, grains, types, normal_speed, gap_axis, backend, p=P, with_velocity=False):
    p = dict(p, pair_backend=backend)
    e, tc, v = checks.collide(tmp_path, grains, types, normal_speed, gap_axis, p)
    return (e, tc, v) if with_velocity else (e, tc)


def mass(d):
    return float(physics.sphere_mass(d, P["grain_density"]))


@pytest.mark.parametrize("d1, d2", [(0.7, 0.7), (1.0, 1.0), (0.7, 1.3), (1.3, 1.3)])
def test_grain_grain_head_on(tmp_path, d1, d2, backend):
    d1, d2 = d1 * D, d2 * D
    v = 1.0
    x1, x2 = 5 * D, 5 * D + (d1 + d2) / 2 + 1e-7
    e, tc = collide(tmp_path, [(d1, x1, 30 * D, v / 2, 0), (d2, x2, 30 * D, -v / 2, 0)],
                    [1, 1], v, 0, backend)
    m_eff = mass(d1) * mass(d2) / (mass(d1) + mass(d2))
    assert e == pytest.approx(P["restitution"], rel=0.03)
    assert tc == pytest.approx(physics.contact_duration(CC.kn, m_eff, P["restitution"]), rel=0.03)


@pytest.mark.parametrize("d1", [0.7, 1.3])
def test_grain_on_the_wall(tmp_path, d1, backend):
    d1 *= D
    e, tc = collide(tmp_path, [(d1, 5 * D, d1 / 2 + 1e-7, 0, -1.0)], [1], 1.0, 1, backend)
    # the wall is immobile: m_eff = m of the grain
    assert e == pytest.approx(P["restitution_wall"], rel=0.03)
    assert tc == pytest.approx(physics.contact_duration(CC.kn, mass(d1), P["restitution_wall"]), rel=0.03)


def test_grain_on_a_frozen_floor_grain(tmp_path, backend):
    d1, d2 = 0.8 * D, 1.2 * D
    e, tc = collide(tmp_path, [(d1, 5 * D, d2 / 2 + (d1 + d2) / 2 + 1e-7, 0, -1.0),
                               (d2, 5 * D, d2 / 2, 0, 0)], [1, 2], 1.0, 1, backend)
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
    backend = "plugin" if model == "normal" else "granular"  # viscous, friction: granular
    _, _, vel = collide(tmp_path, [(D, x1, 30 * D, v / 2, vt / 2), (D, x2, 30 * D, -v / 2, -vt / 2)],
                        [1, 1], v, 0, backend, p=p, with_velocity=True)
    vt_after = vel[0, 1] - vel[1, 1]
    if model == "normal":
        assert 0.97 * vt < vt_after < 1.1 * vt
    elif model == "viscous":
        assert abs(vt_after) < 0.5 * vt
    else:
        assert 0.5 * vt < vt_after < 0.9 * vt
