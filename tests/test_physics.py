"""Pure functions of saltation/physics.py against closed forms."""
import math

import numpy as np
import pytest

from saltation import parameters, physics

P = parameters.resolve()


@pytest.mark.parametrize("e", [0.12, 0.37, 0.5, 0.9])
def test_damping_ratio_inverts_restitution(e):
    # closed form e = exp(-pi z / sqrt(1 - z^2)); exact to rounding
    assert physics.restitution_from_damping_ratio(physics.damping_ratio(e)) == pytest.approx(e, rel=1e-12)


def test_letter_damping_ratio_gives_e_037():
    # docs/model.md (contacts): gamma/sqrt(2k) = 0.3 reads as a damping ratio 0.3 -> e = 0.37 (two digits)
    assert physics.restitution_from_damping_ratio(0.3) == pytest.approx(0.37, abs=0.005)


def test_stiffness_and_duration_are_inverse():
    m = 1e-8
    k = physics.stiffness_for_duration(3e-5, m, 0.37)
    assert physics.contact_duration(k, m, 0.37) == pytest.approx(3e-5, rel=1e-12)
    # undamped limit: t_c = pi sqrt(m/k)
    assert physics.contact_duration(k, m, 0.999999) == pytest.approx(math.pi * math.sqrt(m / k), rel=1e-5)


def test_contact_coefficients_mean_pair_and_shortest():
    cc = physics.contact_coefficients(P)
    m = float(physics.sphere_mass(P["diameter"], P["grain_density"]))
    assert physics.contact_duration(cc.kn, m / 2, 0.37) == pytest.approx(P["contact_time"], rel=1e-12)
    dmin, _ = physics.diameter_range(P)
    mmin = float(physics.sphere_mass(dmin, P["grain_density"]))
    expect = min(physics.contact_duration(cc.kn, mmin / 2, 0.37),
                 physics.contact_duration(cc.kn, mmin, 0.12))
    assert cc.t_c_shortest == pytest.approx(expect, rel=1e-12)
    assert cc.dt == pytest.approx(P["dt_fraction"] * expect, rel=1e-12)


def test_shields_number_round_trip_and_scale():
    u = physics.u_star_from_theta(0.1, P)
    s = P["grain_density"] / P["air_density"]
    assert u == pytest.approx(math.sqrt(0.1 * (s - 1) * 9.81 * 2e-4), rel=1e-12)
    assert physics.theta_from_u_star(u, P) == pytest.approx(0.1, rel=1e-12)
    assert physics.flux_scale(P) == pytest.approx(2650 * math.sqrt((s - 1) * 9.81 * 8e-12), rel=1e-12)


def test_diameters_truncated_gaussian():
    rng = np.random.default_rng(0)
    d = physics.draw_diameters(200_000, P, rng) / P["diameter"]
    assert d.min() >= 0.7 - 1e-12 and d.max() <= 1.3 + 1e-12
    # a Gaussian truncated at +-2 std has std 0.8796 of the untruncated one;
    # 200k samples: standard errors ~ 3e-4 on the mean and ~2e-4 on the std
    assert d.mean() == pytest.approx(1.0, abs=2e-3)
    assert d.std() == pytest.approx(0.15 * 0.8796, rel=1e-2)
