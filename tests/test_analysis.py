"""Analysis functions on synthetic data whose answers are known exactly.

Dumps are written in the LAMMPS text format of lammps_inputs/run.lmp and read back
through MDAnalysis (float32: tolerances 1e-6 relative). The fits get noise-free
data from their own model and must return its parameters to 1e-9.
"""
import math

import numpy as np
import pytest

from saltation import parameters, physics
from saltation.analysis.run import aggregate
from saltation.analysis.run.dump import flux, open_dump, read_dump
from saltation.analysis.run.profiles import GrainProfiles, wind_profiles

D = 2.0e-4
W, H = 50 * D, 75 * D
DT = 1.0e-6


def write_dump(path, frames):
    """frames: list of (step, rows) with rows (id, type, x, y, vx, vy, diameter, mass)."""
    with open(path, "w") as fh:
        for step, rows in frames:
            fh.write(f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n"
                     f"ITEM: BOX BOUNDS pp ff pp\n0 {W!r}\n0 {H!r}\n-0.0001 0.0001\n"
                     "ITEM: ATOMS id type x y z vx vy vz diameter mass\n")
            for i, t, x, y, vx, vy, d, m in rows:
                fh.write(f"{i} {t} {x!r} {y!r} 0 {vx!r} {vy!r} 0 {d!r} {m!r}\n")


def grains(ys, vxs, d=D, x0=2 * D):
    m = float(physics.sphere_mass(d, 2650.0))
    return [(i + 1, 1, x0 + 1.5 * D * i, y, vx, 0.0, d, m) for i, (y, vx) in
            enumerate(zip(ys, vxs))]


def test_flux_of_grains_at_known_velocities(tmp_path):
    p = parameters.resolve()
    rows = grains([10 * D, 20 * D, 30 * D], [1.0, 2.0, -0.5])
    write_dump(tmp_path / "a.dump", [(0, rows), (100, rows)])
    fr = read_dump(tmp_path / "a.dump", DT)
    m = rows[0][7]
    expected = m * (1.0 + 2.0 - 0.5) / (W * D) / physics.flux_scale(p)
    q = flux(fr, D, physics.flux_scale(p))
    np.testing.assert_allclose(q, expected, rtol=1e-6)
    np.testing.assert_allclose(fr.time, [0.0, 100 * DT])


def test_concentration_and_flux_density_of_grains_at_known_heights(tmp_path):
    # slabs of 2 D; discs of diameter D centred in slabs 1, 1 and 2 lie wholly in them
    dy = 2 * D
    edges = np.arange(0, 11) * dy
    ys = [2.5 * D, 2.5 * D, 5.5 * D]
    rows = grains(ys, [1.0, 3.0, 2.0])
    write_dump(tmp_path / "b.dump", [(0, rows), (10, rows), (20, rows)])
    prof = GrainProfiles(open_dump(tmp_path / "b.dump", DT), edges, W, D).run()
    phi = np.zeros(10)
    disc = math.pi * (D / 2) ** 2 / (W * dy)
    phi[1], phi[2] = 2 * disc, disc
    # float32 positions: a disc touching a slab edge leaks ~1e-13 into the next slab
    np.testing.assert_allclose(prof.results.concentration, phi, rtol=1e-6, atol=1e-9)
    m = rows[0][7]
    qd = np.zeros(10)
    qd[1], qd[2] = m * 4.0 / (W * D * dy), m * 2.0 / (W * D * dy)
    np.testing.assert_allclose(prof.results.flux_density, qd, rtol=1e-6)
    # the integral over height is the flux q = sum m v_x / (L_x D)
    assert np.sum(prof.results.flux_density) * dy == pytest.approx(m * 6.0 / (W * D), rel=1e-6)
    assert prof.results.n_frames == 3
    np.testing.assert_allclose(prof.results.heights, (np.arange(10) + 0.5) * dy)


def test_profiles_follow_the_bed_level_of_each_frame(tmp_path):
    # the whole system 3 D higher in the second frame, with h0 recorded 3 D higher:
    # the profile above h0 is the same in both frames
    edges = np.arange(-2, 9) * D
    a = grains([4.5 * D, 6.5 * D], [1.0, 1.0])
    b = grains([7.5 * D, 9.5 * D], [1.0, 1.0])
    write_dump(tmp_path / "c.dump", [(0, a), (1000, b)])
    levels = (np.array([0.0, 1000 * DT]), np.array([2 * D, 5 * D]))
    prof = GrainProfiles(open_dump(tmp_path / "c.dump", DT), edges, W, D,
                         bed_level=levels).run()
    disc = math.pi * (D / 2) ** 2 / (W * D)
    expected = np.zeros(10)
    expected[[4, 6]] = disc  # 2.5 D and 4.5 D above h0, slabs from -2 D
    np.testing.assert_allclose(prof.results.concentration, expected, rtol=1e-6, atol=1e-9)


def test_profile_parameters_are_checked(tmp_path):
    write_dump(tmp_path / "d.dump", [(0, grains([5 * D], [0.0]))])
    u = open_dump(tmp_path / "d.dump", DT)
    with pytest.raises(ValueError, match="evenly spaced"):
        GrainProfiles(u, [0.0, D, 3 * D], W, D)
    with pytest.raises(ValueError, match="width"):
        GrainProfiles(u, [0.0, D], 0.0, D)


def test_momentum_transfer_is_minus_the_stress_gradient(tmp_path):
    import h5py

    # tau_g falls linearly from 1 Pa at the bed to 0 at 20 D: f = 1 Pa / 20 D everywhere
    y = np.arange(0, 41) * 0.5 * D
    tau = np.clip(1.0 - y[:-1] / (20 * D), 0, None)
    with h5py.File(tmp_path / "w.h5", "w") as h5:
        h5["wind/time"] = [0.1, 0.2]
        h5["wind/heights"] = y
        h5["wind/h0"] = [0.0, 0.0]
        h5["wind/h_grain"] = [0.0, 0.0]
        h5["wind/u"] = np.vstack([y, y])
        h5["wind/tau_g"] = np.vstack([tau, tau])
    with h5py.File(tmp_path / "w.h5") as h5:
        w = wind_profiles(h5, 0.0)
    inside = w["f_heights"] < 19 * D
    np.testing.assert_allclose(w["f"][inside], 1.0 / (20 * D), rtol=1e-9)
    np.testing.assert_allclose(w["u"], y)


def test_wind_profiles_are_averaged_above_each_records_bed_level(tmp_path):
    import h5py

    # the same profile u = (y - h0) / D m/s above a bed level that moves by 2 D: the mean
    # on heights above h0 is that profile again, not a smeared one
    y = np.arange(0, 81) * 0.5 * D
    h0 = np.array([4 * D, 6 * D])
    u = np.vstack([np.clip((y - h) / D, 0, None) for h in h0])
    with h5py.File(tmp_path / "m.h5", "w") as h5:
        h5["wind/time"] = [0.1, 0.2]
        h5["wind/heights"] = y
        h5["wind/h0"] = h0
        h5["wind/h_grain"] = h0
        h5["wind/u"] = u
        h5["wind/tau_g"] = np.zeros((2, y.size - 1))
    with h5py.File(tmp_path / "m.h5") as h5:
        w = wind_profiles(h5, 0.0)
    inside = (w["heights"] > 0) & (w["heights"] < 30 * D)
    np.testing.assert_allclose(w["u"][inside], w["heights"][inside] / D, rtol=1e-9)
    assert w["h0_mean"] == pytest.approx(5 * D)


def test_flux_fit_returns_the_model_parameters():
    tc, q0, A = 0.008, 0.002, 1.7
    th = np.array([0.01, 0.02, 0.05, 0.1, 0.2])
    q = q0 + A * (th - tc) * np.sqrt(th)
    fit = aggregate.fit_flux(th, q, np.full(th.size, 1e-4), tc)
    assert fit["q0"] == pytest.approx(q0, rel=1e-9)
    assert fit["A"] == pytest.approx(A, rel=1e-9)
    assert fit["q0_err"] > 0 and fit["A_err"] > 0
    with pytest.raises(ValueError, match="at least 3"):
        aggregate.fit_flux(th[:2], q[:2], [1e-4, 1e-4], tc)


def test_settle_time_fit_returns_the_power_law():
    tc, t0, p = 0.01, 0.05, 1.3
    th = np.array([0.004, 0.006, 0.008, 0.009])
    ts = t0 * (th / (tc - th)) ** p
    fit = aggregate.fit_settle_times(th, ts, tc)
    assert fit["t0"] == pytest.approx(t0, rel=1e-9)
    assert fit["p"] == pytest.approx(p, rel=1e-9)


def test_crossings_of_straight_profiles():
    y = np.linspace(0, 10, 101)
    # u1 = 1 + y, u2 = 3 + 0.5 y cross at y = 4; u3 = 2 + 0.75 y crosses u1 at 4 and u2 at 4
    profiles = [1 + y, 3 + 0.5 * y, 2 + 0.75 * y]
    focus = aggregate.bagnold_focus(y, profiles, y_min=0.5)
    np.testing.assert_allclose(focus["crossings"], [4.0, 4.0, 4.0], atol=1e-12)
    assert focus["spread"] == pytest.approx(0.0, abs=1e-12)


def test_onset_bracket_and_means_over_seeds():
    rows = []
    for th, died in [(0.005, True), (0.008, True), (0.01, False), (0.02, False)]:
        for seed, q in [(1, 0.01), (2, 0.03)]:
            rows.append({"theta": th, "scene": "plain", "start": "rest", "seed": seed,
                         "q_sat": 0.0 if died else q, "q_sat_err": 0.001,
                         "settled": died, "settle_time": 0.1 * seed if died else math.nan})
    pts = aggregate.by_theta(rows, "plain")
    assert [p["n"] for p in pts] == [2, 2, 2, 2]
    assert pts[2]["q"] == pytest.approx(0.02)
    assert pts[2]["q_err"] == pytest.approx(0.01)  # std 0.01414 / sqrt(2)
    assert pts[0]["t_s"] == pytest.approx(0.15)
    o = aggregate.onset(pts)
    assert (o["below"], o["above"]) == (0.008, 0.01)
    assert o["theta"] == pytest.approx(0.009)
    assert o["monotone"]
    pts[0]["sustained"] = 1.0  # sustained, died, sustained: flagged
    assert not aggregate.onset(pts)["monotone"]


def test_measured_flux_laws_at_a_worked_point():
    from saltation.analysis.reports import field

    p = parameters.resolve({"diameter": 2.5e-4})  # Bagnold's reference size: no size factor
    laws = {r["name"]: r for r in field.read_table()}
    ut = field.threshold(p)
    # u*_t = 0.082 sqrt((2650 - 1.174)/1.174 * 9.81 * 2.5e-4) = 0.193 m/s
    assert ut == pytest.approx(0.082 * math.sqrt(2648.826 / 1.174 * 9.81 * 2.5e-4), rel=1e-12)
    u = 0.4
    q_b = field.law_flux("bagnold", u, p, laws["bagnold"]["constant"], laws["bagnold"]["d_ref"])
    assert q_b == pytest.approx(1.8 * 1.174 / 9.81 * u**3, rel=1e-12)  # 0.0138 kg/(m s)
    q_k = field.law_flux("kawamura", u, p, laws["kawamura"]["constant"])
    assert q_k == pytest.approx(2.78 * 1.174 / 9.81 * (u - ut) * (u + ut) ** 2, rel=1e-12)
    assert field.law_flux("lettau", 0.9 * ut, p, 4.2, 2.5e-4) == 0.0  # nothing below threshold


def _study_dir(root, name, fluxes, changes=None):
    """A finished study directory: summary.csv (plain, from rest; q 0 = died) and study.json."""
    import json

    from saltation.analysis.run.results import write_summary

    d = root / name / "results"
    d.mkdir(parents=True)
    rows = [{"theta": th, "scene": "plain", "start": "rest", "seed": seed, "q_sat": q,
             "q_sat_err": 0.0001, "settled": q == 0, "sustained": q > 0,
             "settle_time": math.nan}
            for th, qs in fluxes.items() for seed, q in qs.items()]
    write_summary(rows, d / "summary.csv")
    (d / "study.json").write_text(json.dumps({"config": {"parameters": changes or {}}}))
    return root / name


def test_scaling_table_compares_the_flux_theta_by_theta(tmp_path):
    """Claim 7's table from two study directories: only common theta, ratio and the
    difference in units of the combined error, all by hand (to 1e-12: exact arithmetic)."""
    from saltation.analysis.run import compare

    def study(name, fluxes, changes):
        return _study_dir(tmp_path, name, {th: dict(enumerate(qs, 1))
                                           for th, qs in fluxes.items()}, changes)

    ref = study("ref", {0.02: [0.004, 0.006], 0.1: [0.040, 0.044]}, {})
    sca = study("sca", {0.02: [0.0055, 0.0065], 0.05: [0.02, 0.02]}, {"diameter": 0.0004})
    rows = compare.scaling_rows(ref, sca)
    assert [r["theta"] for r in rows] == [0.02]
    r = rows[0]
    err_ref, err_sca = 0.001, 0.0005  # std / sqrt(2) of each pair of seeds
    assert r["q_ref_err"] == pytest.approx(err_ref, rel=1e-12)
    assert r["ratio"] == pytest.approx(0.006 / 0.005, rel=1e-12)
    assert r["sigma"] == pytest.approx(0.001 / math.hypot(err_ref, err_sca), rel=1e-12)
    compare.main(["--scaling", str(ref), str(sca), "--out", str(tmp_path / "c7.md")])
    text = (tmp_path / "c7.md").read_text()
    assert "diameter = 0.0004" in text and "| 0.02 | 2 / 2 |" in text


def test_jump_test_tells_a_finite_flux_from_a_continuous_onset():
    """Died at 0.007, sustained from 0.008: a linear continuous law with the steepest
    chord from 0.008 allows s * 0.001 at 0.008 (numbers chosen by hand)."""
    def pts(q_at):
        return [{"theta": th, "q": q, "q_err": 0.0001, "sustained": float(q > 0)}
                for th, q in q_at.items()]

    jump = aggregate.jump_test(pts({0.006: 0.0, 0.007: 0.0, 0.008: 0.0010, 0.01: 0.0015}))
    assert jump["verdict"] == "jump"
    assert jump["q_allowed"] == pytest.approx(0.25 * 0.001, rel=1e-9)  # slope 0.25
    assert jump["spacing_needed"] == pytest.approx(0.0008 / 0.25, rel=1e-9)
    # the same fluxes on a coarse grid (died at 0.005): 0.25 * 0.003 = 0.00075 allowed,
    # 0.0010 - 2 * 0.0001 = 0.0008 still exceeds it; with 0.004 it no longer does
    assert aggregate.jump_test(pts({0.005: 0.0, 0.008: 0.001, 0.01: 0.0015}))["verdict"] == "jump"
    coarse = aggregate.jump_test(pts({0.004: 0.0, 0.008: 0.001, 0.01: 0.0015}))
    assert coarse["verdict"] == "undecided" and coarse["spacing"] == pytest.approx(0.004)
    # a flux rising from zero at the bracket: continuous-compatible
    lin = aggregate.jump_test(pts({0.007: 0.0, 0.008: 0.0003, 0.01: 0.0009}))
    assert lin["verdict"] == "undecided"
    # a flux that dips after theta_1: the steepest chord, (0.0055 - 0.0015) / 0.012, counts
    dip = aggregate.jump_test(pts({0.007: 0.0, 0.008: 0.0015, 0.009: 0.0012, 0.02: 0.0055}))
    assert dip["q_allowed"] == pytest.approx(0.004 / 0.012 * 0.001, rel=1e-9)
    # only one sustained point: nothing to say
    assert aggregate.jump_test(pts({0.007: 0.0, 0.008: 0.001}))["verdict"] == "undecided"


def test_seed_table_merges_the_seeds_of_several_studies(tmp_path):
    """Seed 1 from the variant study, seeds 2 and 3 from the seed study; only the seed
    study's theta; died shows as died and counts in the sustained share."""
    from saltation.analysis.run import compare

    a = _study_dir(tmp_path, "onset", {0.007: {1: 0.0}, 0.008: {1: 0.001}, 0.1: {1: 0.04}})
    b = _study_dir(tmp_path, "seeds", {0.007: {2: 0.0, 3: 0.0009}, 0.008: {2: 0.0, 3: 0.0}})
    label, t = compare.seed_outcomes("defaults", [a, b], {0.007, 0.008})
    assert t == {0.007: {1: None, 2: None, 3: 0.0009}, 0.008: {1: 0.001, 2: None, 3: None}}
    text = compare.seeds_markdown([(label, t)])
    assert "| defaults | 0.007 | died | died | 0.0009 | 1/3 |" in text
    assert "0.1 |" not in text
