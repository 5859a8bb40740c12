"""Fluid forces and the wind profile (plugins/wind.py) against closed forms."""
import math

import numpy as np
import pytest

from saltation.plugins import wind

RHO, MU, KAPPA, D = 1.174, 1.8702e-5, 0.4, 2e-4
Y0 = D / 30


def test_cheng_drag_matches_the_formula_and_stokes_limit():
    visc = MU / (RHO * D)
    for speed in (1e-3, 0.1, 1.0, 5.0):
        re = speed / visc
        cd = ((32 / re) ** (2 / 3) + 1) ** 1.5
        fx, fy = wind.drag_force(-speed, 0.0, D, RHO, visc, wind.CHENG)
        assert fx == pytest.approx(math.pi * D**2 / 8 * RHO * cd * speed**2, rel=1e-12)
        assert fy == 0.0
    # Re -> 0: C_d -> 32/Re, F -> 4 pi mu D v (to first order in Re^(2/3))
    fx, _ = wind.drag_force(-1e-9, 0.0, D, RHO, visc, wind.CHENG)
    assert fx == pytest.approx(4 * math.pi * MU * D * 1e-9, rel=1e-4)


def test_schiller_naumann_drag():
    visc = MU / (RHO * D)
    speed = 1.0
    re = speed / visc
    cd = 24 / re * (1 + 0.15 * re**0.687)
    fx, _ = wind.drag_force(-speed, 0.0, D, RHO, visc, wind.SCHILLER_NAUMANN)
    assert fx == pytest.approx(math.pi * D**2 / 8 * RHO * cd, rel=1e-12)


def test_lift_is_upward_in_shear_and_follows_the_formula():
    visc = MU / (RHO * D)
    u, dudy, vx = 3.0, 500.0, 1.0
    vr = vx - u
    fl = wind.lift_force(vr, 0.0, u, dudy, vx, D, RHO, visc, wind.CHENG, 0.425)
    re = abs(vr) / visc
    cd = ((32 / re) ** (2 / 3) + 1) ** 1.5
    assert fl == pytest.approx(math.pi * D**3 / 4 * RHO * 0.425 * cd * (u - vx) * dudy, rel=1e-12)
    assert fl > 0


def _profile(tau, origin, u_star=0.5, dy=D / 2, n=150):
    ut, ub, yl = np.zeros(n), np.zeros(n), np.zeros(n)
    clipped = wind.integrate_profile(tau, u_star, RHO, KAPPA, Y0, origin, dy, ut, ub, yl)
    return ut, ub, yl, clipped


def _u(y, prof, origin, h0, dy=D / 2):
    ut, ub, yl, _ = prof
    out = np.empty_like(y)
    return wind.winds_at(y, ut, ub, yl, origin, Y0, h0, KAPPA, dy, out)


def test_no_grain_stress_gives_the_log_law_to_rounding():
    origin = 3.1 * D
    prof = _profile(np.zeros(150), origin)
    y = np.linspace(origin + Y0, 70 * D, 997)
    exact = 0.5 / KAPPA * np.log((y - origin) / Y0)
    np.testing.assert_allclose(_u(y, prof, origin, origin), exact, rtol=1e-12, atol=1e-14)
    assert np.all(_u(np.array([origin - D, origin + 0.5 * Y0]), prof, origin, origin) == 0.0)


def test_prescribed_stress_satisfies_the_discrete_equation_and_momentum_balance():
    u_star, dy, n = 0.5, D / 2, 150
    rho_us2 = RHO * u_star**2
    origin = 3.0 * D
    edges = np.arange(n) * dy
    # a grain stress decaying with height, exceeding rho u*^2 low down (clipped there)
    tau = 1.3 * rho_us2 * np.exp(-(edges - origin) / (4 * D))
    tau[edges < origin] = 1.3 * rho_us2
    ut, ub, yl, clipped = prof = _profile(tau, origin, u_star, dy, n)
    for k in range(n):
        r = 1 - tau[k] / rho_us2
        assert ut[k] == pytest.approx(u_star * math.sqrt(r) if r > 0 else 0.0, rel=1e-12, abs=1e-15)
    # across every slab above the origin: u(top) - u(bottom) = u_tau/kappa ln(top/bottom)
    for k in range(int(origin / dy) + 1, n - 1):
        lo, hi = k * dy, (k + 1) * dy
        du = _u(np.array([hi * (1 - 1e-12)]), prof, origin, origin)[0] - _u(np.array([lo]), prof, origin, origin)[0]
        assert du == pytest.approx(ut[k] / KAPPA * math.log((hi - origin) / (lo - origin)), rel=1e-9, abs=1e-12)
    # momentum balance: fluid stress rho u_tau^2 plus grain stress = rho u*^2 where unclipped
    unclipped = ut > 0
    np.testing.assert_allclose(RHO * ut[unclipped] ** 2 + tau[unclipped], rho_us2, rtol=1e-12)
    assert clipped == int(np.sum((edges >= origin) & ~unclipped))
    # the wind is continuous at slab edges
    y = edges[int(origin / dy) + 2:-1]
    np.testing.assert_allclose(_u(y * (1 - 1e-13), prof, origin, origin), _u(y, prof, origin, origin), atol=1e-9)


def test_grain_stress_sums_the_forces_above_each_edge():
    binned = np.array([4.0, 2.0, 0.0, 1.0]) * 10.0  # forces (N) x weight 10 steps
    tau = wind.grain_stress_at_edges(binned, 10.0, area=2.0)
    np.testing.assert_allclose(tau, [3.5, 1.5, 0.5, 0.5])


def test_threshold_height_of_the_log_law():
    origin = 3.0 * D
    ut, ub, yl, _ = _profile(np.zeros(150), origin)
    h = wind.wind_threshold_height(0.05, ut, ub, yl, origin, Y0, KAPPA, D / 2)
    assert h == pytest.approx(origin + Y0 * math.exp(KAPPA * 0.05 / 0.5), rel=1e-12)


def test_solid_fraction_integrates_each_disc_exactly():
    y = np.array([1.0 * D, 2.3 * D]); r = np.array([0.5 * D, 0.6 * D])
    dy, width = D / 4, 10 * D
    phi = np.zeros(20)
    wind.solid_fraction(y, r, 2, dy, width, phi)
    assert phi.sum() * width * dy == pytest.approx(math.pi * (r**2).sum(), rel=1e-12)
    # the slab through the first disc's centre of height dy holds a known segment area
    k = int(1.0 * D / dy)
    lo, hi = k * dy - y[0], (k + 1) * dy - y[0]
    seg = lambda z: z * math.sqrt(r[0]**2 - z * z) + r[0]**2 * math.asin(z / r[0])
    assert phi[k] * width * dy == pytest.approx(seg(hi) - seg(lo), rel=1e-12)


def test_grain_surface_of_a_packed_layer():
    # three rows of touching discs of diameter D (square packing), top of the grains at 3 D
    width = 50 * D
    xs = (np.arange(50) + 0.5) * D
    y = np.concatenate([np.full(50, (j + 0.5) * D) for j in range(3)])
    x = np.tile(xs, 3)
    r = np.full(x.size, D / 2)
    phi = np.zeros(150)
    wind.solid_fraction(y, r, y.size, D / 4, width, phi)
    h = wind.grain_surface(phi, D / 4, D)
    assert abs(h - 3 * D) < D  # docs/model.md (wind): within one diameter of the top


def test_max_overlap_finds_the_worst_pair_across_the_periodic_edge():
    width = 20 * D
    x = np.array([[0.1 * D, D, 0], [width - 0.3 * D, D, 0], [10 * D, D, 0], [10.9 * D, D, 0.0]])
    r = np.full(4, D / 2)
    cell = width / 19
    head = np.full(19 * 12, -1, dtype=np.int64)
    ov, i, j = wind.max_overlap(x, r, 4, width, cell, head, np.empty(4, np.int64), np.empty(4, np.int64))
    assert ov == pytest.approx(0.6, rel=1e-9) and {i, j} == {0, 1}
    assert (head == -1).all()  # left ready for the next call


@pytest.mark.parametrize("rows", [3, 40])  # 3: most grains sit above the top row of cells
def test_max_overlap_matches_all_pairs_on_random_discs(rows):
    """Cell list against the brute-force largest overlap, twice on the same work arrays
    (the second call relies on the first having cleared its cells). Exact: same pairs,
    same arithmetic, so the tolerance is rounding (1e-12)."""
    rng = np.random.default_rng(3)
    width, n = 30 * D, 120
    ncx = 25
    head = np.full(ncx * rows, -1, dtype=np.int64)
    nxt, cidx = np.empty(n, np.int64), np.empty(n, np.int64)
    for _ in range(2):
        x = np.zeros((n, 3))
        x[:, 0] = rng.uniform(0, width, n)
        x[:, 1] = rng.uniform(0, 12 * D, n)
        r = rng.uniform(0.35, 0.6, n) * D
        best = 0.0
        for a in range(n):
            for b in range(a + 1, n):
                dx = (x[b, 0] - x[a, 0] + width / 2) % width - width / 2
                rs = r[a] + r[b]
                best = max(best, (rs - np.hypot(dx, x[b, 1] - x[a, 1])) / rs)
        ov, i, j = wind.max_overlap(x, r, n, width, width / ncx, head, nxt, cidx)
        assert ov == pytest.approx(best, abs=1e-12) and best > 0.1
        assert (head == -1).all()
