"""Fluid forces, the wind profile and the grain surface against closed forms
(saltation/fluid_forces.py, wind_profile.py, grain_surface.py; plugins/wind_kernels.py)."""
import math

import numpy as np
import pytest

from saltation import fluid_forces, grain_surface, wind_profile
from saltation.plugins import wind_kernels

RHO, MU, KAPPA, D = 1.174, 1.8702e-5, 0.4, 2e-4
Y0 = D / 30


def test_cheng_drag_matches_the_formula_and_stokes_limit():
    visc = MU / (RHO * D)
    for speed in (1e-3, 0.1, 1.0, 5.0):
        re = speed / visc
        cd = ((32 / re) ** (2 / 3) + 1) ** 1.5
        fx, fy = fluid_forces.drag_force(-speed, 0.0, D, RHO, visc, fluid_forces.CHENG)
        assert fx == pytest.approx(math.pi * D**2 / 8 * RHO * cd * speed**2, rel=1e-12)
        assert fy == 0.0
    # Re -> 0: C_d -> 32/Re, F -> 4 pi mu D v (to first order in Re^(2/3))
    fx, _ = fluid_forces.drag_force(-1e-9, 0.0, D, RHO, visc, fluid_forces.CHENG)
    assert fx == pytest.approx(4 * math.pi * MU * D * 1e-9, rel=1e-4)


def test_schiller_naumann_drag():
    visc = MU / (RHO * D)
    speed = 1.0
    re = speed / visc
    cd = 24 / re * (1 + 0.15 * re**0.687)
    fx, _ = fluid_forces.drag_force(-speed, 0.0, D, RHO, visc, fluid_forces.SCHILLER_NAUMANN)
    assert fx == pytest.approx(math.pi * D**2 / 8 * RHO * cd, rel=1e-12)


def test_lift_is_upward_in_shear_and_follows_the_formula():
    visc = MU / (RHO * D)
    u, dudy, vx = 3.0, 500.0, 1.0
    vr = vx - u
    fl = fluid_forces.lift_force(vr, 0.0, u, dudy, vx, D, RHO, visc, fluid_forces.CHENG, 0.425)
    re = abs(vr) / visc
    cd = ((32 / re) ** (2 / 3) + 1) ** 1.5
    assert fl == pytest.approx(math.pi * D**3 / 4 * RHO * 0.425 * cd * (u - vx) * dudy, rel=1e-12)
    assert fl > 0


def _profile(tau, origin, u_star=0.5, dy=D / 2, n=150):
    ut, ub, yl = np.zeros(n), np.zeros(n), np.zeros(n)
    clipped = wind_profile.integrate_profile(tau, u_star, RHO, KAPPA, Y0, origin, dy, ut, ub, yl)
    return ut, ub, yl, clipped


def _u(y, prof, origin, h0, dy=D / 2):
    ut, ub, yl, _ = prof
    out = np.empty_like(y)
    return wind_profile.winds_at(y, ut, ub, yl, origin, Y0, h0, KAPPA, dy, out)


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
    tau = wind_profile.grain_stress_at_edges(binned, 10.0, area=2.0)
    np.testing.assert_allclose(tau, [3.5, 1.5, 0.5, 0.5])


def test_threshold_height_of_the_log_law():
    origin = 3.0 * D
    ut, ub, yl, _ = _profile(np.zeros(150), origin)
    h = wind_profile.wind_threshold_height(0.05, ut, ub, yl, origin, Y0, KAPPA, D / 2)
    assert h == pytest.approx(origin + Y0 * math.exp(KAPPA * 0.05 / 0.5), rel=1e-12)


def test_solid_fraction_integrates_each_disc_exactly():
    y = np.array([1.0 * D, 2.3 * D]); r = np.array([0.5 * D, 0.6 * D])
    dy, width = D / 4, 10 * D
    phi = np.zeros(20)
    grain_surface.solid_fraction(y, r, 2, dy, width, phi)
    assert phi.sum() * width * dy == pytest.approx(math.pi * (r**2).sum(), rel=1e-12)
    # the slab through the first disc's centre of height dy holds a known segment area
    k = int(1.0 * D / dy)
    lo, hi = k * dy - y[0], (k + 1) * dy - y[0]
    seg = lambda z: z * math.sqrt(r[0]**2 - z * z) + r[0]**2 * math.asin(z / r[0])
    assert phi[k] * width * dy == pytest.approx(seg(hi) - seg(lo), rel=1e-12)


def _square_packing(rows, bottom, columns=50):
    """rows of touching discs of diameter D on a square lattice, lowest grain bottom at bottom"""
    y = np.concatenate([np.full(columns, bottom + (j + 0.5) * D) for j in range(rows)])
    return y, np.full(y.size, D / 2), columns * D


def _surface(y, r, width, dy, height=12 * D):
    phi = np.zeros(int(round(height / dy)))
    grain_surface.solid_fraction(y, r, y.size, dy, width, phi)
    return grain_surface.grain_surface(phi, dy, D)


@pytest.mark.parametrize("slabs_per_diameter", [2, 3, 4])
def test_grain_surface_of_square_packings(slabs_per_diameter):
    # Three rows of touching discs, top of the grains at bottom + 3 D. The running mean
    # over one D of a square packing is exactly phi_bed / 2 at the top of the grains, so
    # the surface is bottom + 3 D; with phi uniform within a slab the error is at most
    # 0.010 D at D/2 (0.0026 D at D/3, 0.0011 D at D/4) over offsets of the packing
    # against the slabs; the bound is 0.02 D. A window off-centre by half a slab
    # is 0.25 D (D/2) or 0.125 D (D/4) off.
    dy = D / slabs_per_diameter
    for bottom in np.linspace(0.0, D, 21):
        h = _surface(*_square_packing(3, bottom), dy)
        assert abs(h - (bottom + 3 * D)) < 0.02 * D, (bottom, h)
    # a packing aligned with the slab edges is exact
    assert _surface(*_square_packing(3, 0.0), dy) == pytest.approx(3 * D, abs=1e-9 * D)


@pytest.mark.parametrize("slabs_per_diameter", [2, 3, 4])
def test_grain_surface_of_a_hexagonal_packing_matches_fine_slabs(slabs_per_diameter):
    # Four rows of a hexagonal packing (row spacing sqrt(3)/2 D): the reference is the same
    # rule on slabs of D/64, where slab discretisation is below 1e-4 D; the bound as above.
    # (solid_fraction sees heights only, so the rows' horizontal shift does not enter)
    columns, spacing = 50, math.sqrt(3) / 2 * D
    for bottom in np.linspace(0.0, D, 7):
        y = np.concatenate([np.full(columns, bottom + 0.5 * D + j * spacing) for j in range(4)])
        r = np.full(y.size, D / 2)
        fine = _surface(y, r, columns * D, D / 64)
        assert bottom + 3 * spacing < fine < bottom + 3 * spacing + D  # inside the top row
        coarse = _surface(y, r, columns * D, D / slabs_per_diameter)
        assert abs(coarse - fine) < 0.02 * D, (bottom, coarse, fine)


def _hexagonal_surface_exact(rows_y):
    """The grain surface of full rows of touching discs of diameter D at the heights
    rows_y (m), independently of grain_surface.py: the solid fraction's running mean over
    one D is s(y) = (Phi(y + D/2) - Phi(y - D/2)) / D, with Phi the rows' solid area below
    y per unit width (a disc's area below a line in closed form, r^2 acos(-h/r) +
    h sqrt(r^2 - h^2)); its maximum by a bounded search, its half-maximum crossing above
    the top row by root finding, both to 1e-12 D."""
    from scipy import optimize

    r = D / 2
    rows_y = np.asarray(rows_y)

    def s(y):
        def area_below(h):  # per disc, over the D of width one disc takes in a row
            h = np.clip(h - rows_y, -r, r)
            return np.sum(r * r * np.arccos(-h / r) + h * np.sqrt(r * r - h * h)) / D
        return (area_below(y + r) - area_below(y - r)) / D

    grid = np.linspace(0.0, rows_y[-1] + D, 1001)
    k = int(np.argmax([s(v) for v in grid]))
    peak = optimize.minimize_scalar(lambda v: -s(v), bounds=(grid[max(k - 1, 0)], grid[k + 1]),
                                    method="bounded", options={"xatol": 1e-12 * D})
    half = -peak.fun / 2
    return optimize.brentq(lambda v: s(v) - half, rows_y[-1], rows_y[-1] + D, xtol=1e-12 * D)


def test_grain_surface_of_a_hexagonal_packing_matches_the_exact_rule():
    # Four rows of a hexagonal packing (row spacing sqrt(3)/2 D) against the rule computed
    # in closed form (_hexagonal_surface_exact), not against the function itself: on slabs
    # of D/64 within 1e-4 D (measured 7e-6 D: phi uniform within a slab is the only
    # approximation), on D/2 ... D/4 within the 0.02 D (measured 0.012 D at D/2).
    # A half-maximum threshold of 0.48 instead of 0.5 is 0.018 D off.
    columns, spacing = 50, math.sqrt(3) / 2 * D
    for bottom in np.linspace(0.0, D, 7):
        rows_y = bottom + 0.5 * D + spacing * np.arange(4)
        exact = _hexagonal_surface_exact(rows_y)
        y = np.repeat(rows_y, columns)
        r = np.full(y.size, D / 2)
        assert abs(_surface(y, r, columns * D, D / 64) - exact) < 1e-4 * D, bottom
        for slabs_per_diameter in (2, 3, 4):
            coarse = _surface(y, r, columns * D, D / slabs_per_diameter)
            assert abs(coarse - exact) < 0.02 * D, (bottom, slabs_per_diameter)


def test_max_overlap_finds_the_worst_pair_across_the_periodic_edge():
    width = 20 * D
    x = np.array([[0.1 * D, D, 0], [width - 0.3 * D, D, 0], [10 * D, D, 0], [10.9 * D, D, 0.0]])
    r = np.full(4, D / 2)
    cell = width / 19
    head = np.full(19 * 12, -1, dtype=np.int64)
    ov, i, j = wind_kernels.max_overlap(x, r, 4, width, cell, head, np.empty(4, np.int64), np.empty(4, np.int64))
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
        ov, i, j = wind_kernels.max_overlap(x, r, n, width, width / ncx, head, nxt, cidx)
        assert ov == pytest.approx(best, abs=1e-12) and best > 0.1
        assert (head == -1).all()


# --- oblique relative velocities and the high-Re branch (a kernel that used
# |v_rx| + |v_ry|, or only v_rx, for the speed fails these) ------------------------------

VISC = MU / (RHO * D)
OBLIQUE = (-0.6, 0.8)  # |v_r| = 1 m/s exactly


@pytest.mark.parametrize("law", [fluid_forces.CHENG, fluid_forces.SCHILLER_NAUMANN])
def test_drag_on_an_oblique_relative_velocity(law):
    vrx, vry = OBLIQUE
    re = 1.0 / VISC
    cd = (((32 / re) ** (2 / 3) + 1) ** 1.5 if law == fluid_forces.CHENG
          else 24 / re * (1 + 0.15 * re**0.687))
    c = math.pi * D**2 / 8 * RHO * cd * 1.0  # |v_r| = 1
    fx, fy = fluid_forces.drag_force(vrx, vry, D, RHO, VISC, law)
    assert fx == pytest.approx(-c * vrx, rel=1e-12)
    assert fy == pytest.approx(-c * vry, rel=1e-12)


def test_schiller_naumann_above_re_1000_is_constant_cd():
    speed = 1500.0 * VISC * 1.2  # Re = 1800
    fx, _ = fluid_forces.drag_force(-speed, 0.0, D, RHO, VISC, fluid_forces.SCHILLER_NAUMANN)
    assert fx == pytest.approx(math.pi * D**2 / 8 * RHO * 0.44 * speed**2, rel=1e-12)
    # continuity is not claimed by the law; just below, the Re < 1000 formula applies
    s2 = 999.0 * VISC
    fx2, _ = fluid_forces.drag_force(-s2, 0.0, D, RHO, VISC, fluid_forces.SCHILLER_NAUMANN)
    cd = 24 / 999.0 * (1 + 0.15 * 999.0**0.687)
    assert fx2 == pytest.approx(math.pi * D**2 / 8 * RHO * cd * s2**2, rel=1e-12)


def test_lift_on_an_oblique_relative_velocity():
    vrx, vry = OBLIQUE
    u, dudy = 3.0, 500.0
    vx = u + vrx
    fl = fluid_forces.lift_force(vrx, vry, u, dudy, vx, D, RHO, VISC, fluid_forces.CHENG, 0.425)
    re = 1.0 / VISC  # from |v_r| = 1, not from v_rx alone
    cd = ((32 / re) ** (2 / 3) + 1) ** 1.5
    assert fl == pytest.approx(math.pi * D**3 / 4 * RHO * 0.425 * cd * (u - vx) * dudy, rel=1e-12)


def test_threshold_height_of_a_clipped_feedback_profile():
    """Grain stress above rho u*^2 in the lowest slabs: the wind stays zero there, and h0
    is where it first reaches 0.1 u*, with the wind just below it still slower."""
    u_star, dy, n = 0.5, D / 2, 150
    origin = 3.0 * D
    edges = np.arange(n) * dy
    tau = RHO * u_star**2 * np.where(edges < origin + 2 * D, 1.2,
                                     0.9 * np.exp(-(edges - origin - 2 * D) / (3 * D)))
    ut, ub, yl, clipped = _profile(tau, origin, u_star, dy, n)
    assert clipped >= 3
    thr = 0.1 * u_star
    h0 = wind_profile.wind_threshold_height(thr, ut, ub, yl, origin, Y0, KAPPA, dy)
    assert h0 > origin + 2 * D  # above the clipped slabs, not at the log law's origin
    u_at = lambda y: wind_profile.wind_at(y, ut, ub, yl, origin, Y0, origin, KAPPA, dy)[0]
    assert u_at(h0) == pytest.approx(thr, rel=1e-9)
    assert u_at(h0 - 1e-3 * D) < thr


def test_cube_roots_against_libm():
    """The drag's |v_r|^(2/3) comes from fluid_forces.cube_roots (a guess from the bits and
    three Halley steps): within 4 ulps (1e-15 relative) of numpy's cbrt from 1e-300 to
    1e30, zero at zero; an error there is an error of the drag of the same size."""
    rng = np.random.default_rng(7)
    x = np.r_[0.0, 10.0 ** rng.uniform(-300, 30, 200_000), np.linspace(1.0, 8.0, 100_001)]
    out = np.empty_like(x)
    fluid_forces.cube_roots(x, out)
    assert out[0] == 0.0
    np.testing.assert_allclose(out[1:], np.cbrt(x[1:]), rtol=1e-15, atol=0)


# --- the force kernel alone ------------------------------------------------------------


def _kernel(x, v, radius, mass, types, re_visc, u=2.0, weight=10.0, nslab=8, dy=D,
            stress_speed_sq=0.0):
    """The wind fix's two calls: the force kernel, and for grain_stress = moving
    (stress_speed_sq > 0) the binning of the moving grains' drag."""
    f = np.full((len(mass), 3), 7.0)  # garbage the kernel must overwrite
    binned = np.zeros(nslab)
    ut, ub, yl = np.zeros(nslab), np.full(nslab, u), np.zeros(nslab)  # u = u everywhere
    moving = stress_speed_sq > 0
    out = wind_kernels.apply_fluid_forces(x, v, radius, mass, types, 1, f, re_visc, RHO, fluid_forces.CHENG,
                                  0.0, ut, ub, yl, -1.0, Y0, -1.0, KAPPA, dy, binned,
                                  0.0 if moving else weight, 7.5 * D, np.empty((4, len(mass))))
    if moving:
        wind_kernels.bin_moving_drag(x, v, types, 1, f, dy, binned, weight, stress_speed_sq)
    return f, binned, out


def test_force_kernel_bins_filters_and_sums_the_mass_flux():
    x = np.array([[1 * D, 0.5 * D, 0], [2 * D, 2.2 * D, 0], [3 * D, 2.7 * D, 0],
                  [4 * D, 0.4 * D, 0], [5 * D, 7.2 * D, 0]])
    v = np.array([[0.1, 0.0, 0], [1.0, -0.5, 0], [0.3, 0.2, 0], [0.0, 0.0, 0], [3.0, 0.0, 0]])
    radius = np.array([0.5, 0.4, 0.6, 0.5, 0.35]) * D
    mass = 2650 * math.pi * (2 * radius) ** 3 / 6
    types = np.array([1, 1, 1, 2, 1])  # grain 3 is a floor grain
    re_visc = np.full(5, VISC)
    f, binned, (px, vmax, bad, lid) = _kernel(x, v, radius, mass, types, re_visc)
    assert bad == -1 and lid == 1  # grain 4 touches the lid at 7.5 D
    assert np.all(f[3] == 0.0)  # the floor feels no wind
    expect = np.zeros(8)
    for i in (0, 1, 2, 4):
        fx, fy = fluid_forces.drag_force(v[i, 0] - 2.0, v[i, 1], 2 * radius[i], RHO, VISC, fluid_forces.CHENG)
        assert f[i, 0] == pytest.approx(fx, rel=1e-12) and f[i, 1] == pytest.approx(fy, rel=1e-12)
        assert f[i, 2] == 0.0
        expect[int(x[i, 1] / D)] += 10.0 * fx  # by the slab of the grain's centre
    np.testing.assert_allclose(binned, expect, rtol=1e-12)
    # the mass flux of the mobile grains, unequal masses
    assert px == pytest.approx(sum(mass[i] * v[i, 0] for i in (0, 1, 2, 4)), rel=1e-12)
    assert vmax == pytest.approx(3.0, rel=1e-12)


def test_grain_stress_moving_bins_only_the_faster_grains_drag():
    """grain_stress = moving: the drag of a grain slower than settle_speed is left out of
    the grain stress (the binned force) but still acts on it. Exact: the same sums with
    and without the rule."""
    x = np.array([[1 * D, 0.5 * D, 0], [2 * D, 0.6 * D, 0], [3 * D, 2.5 * D, 0]])
    v = np.array([[0.01, 0.0, 0], [0.06, 0.0, 0], [1.5, 0.2, 0]])  # 0.01, 0.06, 1.51 m/s
    radius = np.full(3, 0.5 * D)
    mass = 2650 * math.pi * D**3 / 6 * np.ones(3)
    args = (x, v, radius, mass, np.ones(3, dtype=int), np.full(3, VISC))
    f_all, b_all, _ = _kernel(*args)
    f_mov, b_mov, _ = _kernel(*args, stress_speed_sq=0.05**2)
    np.testing.assert_array_equal(f_all, f_mov)  # the forces on the grains are the same
    assert b_mov[0] == pytest.approx(10.0 * f_all[1, 0], rel=1e-12)  # grain 0 left out
    assert b_mov[2] == b_all[2] and b_all[0] == pytest.approx(10.0 * (f_all[0, 0] + f_all[1, 0]))


def test_the_stress_and_the_flux_share_the_systems_thickness():
    """system_thickness T: the cross-section A = L_x T D of both the grain stress and q~
    (docs/model.md): doubling T halves both for the same grains."""
    from saltation import parameters
    from saltation.plugins.wind_fix import WindFix

    fixes = [WindFix(parameters.resolve({"system_thickness": t}), u_star=0.3, dt=1e-6, lift=False,
                     lid_y=75 * D, record_flux_every=10, flux_scale=1.0) for t in (1.0, 2.0)]
    assert fixes[1].area == pytest.approx(2 * fixes[0].area, rel=1e-15)
    assert fixes[1].flux_norm == pytest.approx(0.5 * fixes[0].flux_norm, rel=1e-15)
    assert fixes[0].area == pytest.approx(250 * D * D, rel=1e-15)  # L_x D at T = 1


def test_force_kernel_reports_a_non_finite_grain_and_zeroes_its_force():
    x = np.array([[1 * D, 1.0 * D, 0], [2 * D, np.nan, 0]])
    v = np.zeros((2, 3))
    radius = np.full(2, 0.5 * D)
    mass = np.ones(2)
    f, _, (_, _, bad, _) = _kernel(x, v, radius, mass, np.array([1, 1]), np.full(2, VISC))
    assert bad == 1 and np.all(f[1] == 0.0) and f[0, 0] > 0


def test_force_kernel_with_the_grains_own_reynolds_number():
    """reynolds_diameter = own: the viscous speed mu / (rho_a d) per grain."""
    x = np.array([[1 * D, 1.0 * D, 0], [3 * D, 1.0 * D, 0]])
    v = np.zeros((2, 3))
    radius = np.array([0.35, 0.65]) * D
    visc = MU / (RHO * 2 * radius)
    f, _, _ = _kernel(x, v, radius, np.ones(2), np.array([1, 1]), visc)
    for i in range(2):
        fx, _ = fluid_forces.drag_force(-2.0, 0.0, 2 * radius[i], RHO, visc[i], fluid_forces.CHENG)
        assert f[i, 0] == pytest.approx(fx, rel=1e-12)
    mean = fluid_forces.drag_force(-2.0, 0.0, 2 * radius[0], RHO, VISC, fluid_forces.CHENG)[0]
    assert abs(f[0, 0] / mean - 1) > 1e-3  # the own-d Reynolds number made a difference


# --- the relaxation of the profile (the wind fix without LAMMPS) -------------------------


def test_the_grain_stress_relaxes_by_alpha_towards_the_newest():
    from saltation import parameters
    from saltation.plugins.wind_fix import WindFix

    p = parameters.resolve({"box_width": 20.0})
    dt, n_wind, tau_r = 1e-6, 500, 0.03
    fix = WindFix(p, u_star=0.5, dt=dt, lift=False, lid_y=75 * D, record_flux_every=10**9,
                  flux_scale=1.0)
    # a packed layer so that the grain surface is defined
    xs = (np.arange(20) + 0.5) * D
    x = np.zeros((40, 3))
    x[:, 0] = np.tile(xs, 2)
    x[:, 1] = np.repeat([0.5 * D, 1.5 * D], 20)
    r = np.full(40, D / 2)
    fix.update_profile(x, r, 40, first=True)
    alpha = 1 - math.exp(-n_wind * dt / tau_r)
    assert fix.alpha == pytest.approx(alpha, rel=1e-12)
    old = np.linspace(0.2, 0.0, fix.nslab)
    fix.tau[:] = old
    fix.binned[:] = 0.0
    fix.binned[10] = 3.0 * n_wind  # 3 N in slab 10 for the whole interval
    fix.weight = float(n_wind)
    fix.update_profile(x, r, 40)
    new = wind_profile.grain_stress_at_edges(np.r_[np.zeros(10), 3.0 * n_wind, np.zeros(fix.nslab - 11)],
                                     float(n_wind), fix.area)
    np.testing.assert_allclose(fix.tau, old + alpha * (new - old), rtol=1e-12, atol=1e-15)
    assert fix.weight == 0.0 and np.all(fix.binned == 0.0)  # the interval starts anew
