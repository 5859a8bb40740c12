"""Runs on a real bed: the bed holds, h0 sits at the surface, the output is complete,
the dump flux (MDAnalysis) agrees with the in-run flux, instability aborts cleanly."""
import h5py
import numpy as np
import pytest

from saltation import datafile, physics
from saltation.analysis.run.dump import flux, read_dump
from saltation.scenes import surface_grains
from saltation.simulation import RunError, check_run, run

D = 2.0e-4


@pytest.fixture(scope="module")
def quiet_bed_run(bed_file, tmp_path_factory):
    """Plain scene far below onset (theta = 0.005), nothing released, 0.3 s.

    (At theta = 0.01 the undisturbed log wind of the first milliseconds already pulls
    exposed surface grains out of their pockets.)
    """
    out = tmp_path_factory.mktemp("quiet") / "quiet.h5"
    spec = check_run(bed_file, "plain", 0.3, 1, out, theta=0.005,
                     overrides={"n_released": 0, "stop_when_settled": False,
                                "dump_interval": 0.05})
    run(spec, quiet=True)
    return spec


def test_the_bed_holds_below_onset(quiet_bed_run):
    spec = quiet_bed_run
    with h5py.File(spec.out) as h5:
        q = h5["flux/q"][:]
        scale = h5.attrs["flux_scale"]
    fr = read_dump(spec.out.with_suffix(".dump"), 1.0)
    total_mass = fr.mass.sum()
    area = spec.p["box_width"] * D * D
    mean_vx = q * scale * area / total_mass  # the bed's mean horizontal velocity (m/s)
    # at wind-on the surface grains shift in their pockets (measured peak 1.2e-4 m/s), then
    # the bed is at rest; a sliding bed accelerates all run long and reaches cm/s within
    # 0.1 s (docs/model.md, grains). Bounds: 1e-3 m/s (2 % of sqrt(g D)) throughout; in the
    # last third 5e-6 m/s for the vibration of the resting contacts (measured 1.5e-6 m/s at
    # dt_fraction 0.15, changing sign: no drift), and its mean below 1e-6 m/s
    assert np.max(np.abs(mean_vx)) < 1e-3
    late = mean_vx[-len(mean_vx) // 3:]
    assert np.max(np.abs(late)) < 5e-6
    assert abs(np.mean(late)) < 1e-6
    # the bed as a whole stays put: a few exposed grains shift by up to a diameter into a
    # neighbouring pocket at wind-on (measured: 8 of 500), the rest not at all; a sliding
    # bed moves every grain
    moved = np.hypot(fr.x[-1] - fr.x[0], fr.y[-1] - fr.y[0])
    assert np.median(moved) < 1e-3 * D
    assert np.mean(moved > 0.1 * D) < 0.05


def test_h0_at_the_bed_surface_when_nothing_moves(quiet_bed_run, bed_file):
    spec = quiet_bed_run
    with h5py.File(spec.out) as h5:
        h0 = h5["wind/h0"][:]
        hg = h5["wind/h_grain"][:]
    a = datafile.read_atoms(bed_file)
    mob = a["type"] == datafile.MOBILE
    r = a["diameter"][mob] / 2
    top = surface_grains(a["x"][mob], a["y"][mob], r, spec.p["box_width"] * D, D, hg[0], D)
    surface = float(np.mean(a["y"][mob][top] + r[top]))  # mean top of the surface grains
    # the grain surface (half the bed's solid fraction over one D) lies 0.013-0.019 D above
    # the mean top of the surface grains for the beds of seeds 1-3; a window off-centre by
    # half a slab put it 0.25 D higher
    assert np.all(np.abs(hg - surface) < 0.05 * D)
    # bed_rule = letter: with nothing moving the wind is the log law from hg, which reaches
    # 0.1 u* at y0 exp(0.1 kappa) = 0.0347 D above hg (the grain rule would give hg itself);
    # at the first update (tau still 0 but for one relaxation step); later the drag held by
    # the resting surface grains counts as grain stress, slows the wind near the bed and
    # raises h0 (to 0.045 D above hg after 0.3 s), never lowers it
    p = spec.p
    expected = p["roughness"] * D * np.exp(p["bed_wind_threshold"] * p["von_karman"])
    assert h0[0] - hg[0] == pytest.approx(expected, abs=1e-3 * D)
    assert np.all(h0 - hg > expected - 1e-3 * D) and np.all(h0 - hg < 0.1 * D)
    # and the wind is zero below h0, end to end: in every recorded profile
    with h5py.File(spec.out) as h5:
        u, heights, u_star = h5["wind/u"][:], h5["wind/heights"][:], h5.attrs["u_star"]
    for k in range(u.shape[0]):
        below = heights < h0[k]
        assert below.any() and np.all(u[k, below] == 0.0)
        assert u[k, ~below][0] >= 0.1 * u_star * (1 - 1e-6)


def test_result_file_has_the_promised_content(quiet_bed_run):
    with h5py.File(quiet_bed_run.out) as h5:
        for name in ("flux/time", "flux/q", "wind/time", "wind/heights", "wind/u", "wind/h0",
                     "wind/tau_g", "perturbations/time"):
            assert name in h5, name
        a = h5.attrs
        assert a["theta"] == pytest.approx(0.005) and a["scene"] == "plain" and a["seed"] == 1
        assert a["u_star"] == pytest.approx(physics.u_star_from_theta(0.005, quiet_bed_run.p))
        assert a["restitution"] == 0.37 and a["restitution.unit"] == "1"
        assert a["contact_time.unit"] == "s"
        for key in ("version_lammps", "version_numpy", "version_saltation", "config"):
            assert a[key]
        assert a["complete"]
        assert h5["wind/u"].shape == (h5["wind/time"].size, h5["wind/heights"].size)
        # the resting surface grains take part of the stress (no clipping)
        assert np.max(h5["wind/clipped_fraction"][:]) == 0.0
        tau = h5["wind/tau_bed_ratio"][:]
        assert 0.1 < tau[-1] < 1.0
        # the written profile is the one of the written stress: across every slab above the
        # bed, u(top) - u(bottom) = u_tau/kappa ln((top - h_g)/(bottom - h_g)) with u_tau from
        # the recorded tau_g (float32 records: 1e-4)
        p = quiet_bed_run.p
        u, tau_g = h5["wind/u"][-1].astype(float), h5["wind/tau_g"][-1].astype(float)
        edges, hg, h0 = h5["wind/heights"][:], h5["wind/h_grain"][-1], h5["wind/h0"][-1]
        u_star = a["u_star"]
        u_tau = u_star * np.sqrt(np.clip(1 - tau_g / (p["air_density"] * u_star**2), 0, None))
        k = np.flatnonzero(edges[:-1] > h0 + D)[:40]
        du = u[k + 1] - u[k]
        expect = u_tau[k] / p["von_karman"] * np.log((edges[k + 1] - hg) / (edges[k] - hg))
        np.testing.assert_allclose(du, expect, rtol=1e-4, atol=1e-6)


def test_dump_flux_agrees_with_the_in_run_flux(bed_file, tmp_path):
    out = tmp_path / "salt.h5"
    spec = check_run(bed_file, "plain", 0.06, 2, out, theta=0.1,
                     overrides={"dump_interval": 0.005})
    run(spec, quiet=True)
    with h5py.File(out) as h5:
        t, q, dt, scale = h5["flux/time"][:], h5["flux/q"][:], h5.attrs["dt"], h5.attrs["flux_scale"]
    fr = read_dump(out.with_suffix(".dump"), dt)
    qd = flux(fr, D, scale)
    idx = np.searchsorted(t, fr.time - 1e-12)
    np.testing.assert_allclose(t[idx], fr.time, rtol=1e-9)  # same steps
    # the wind fix sees the half-step velocity, the dump the full-step one: they differ by
    # dt/2 times the accelerations (contacts: up to ~1e4 m/s^2 -> ~1e-3 of the flux)
    np.testing.assert_allclose(qd[1:], q[idx][1:], rtol=1e-2)
    assert qd[-1] > 1e-3  # grains are moving: the comparison is not of zeros


def test_an_unstable_setting_aborts_with_step_grain_and_cause(bed_file, tmp_path):
    out = tmp_path / "soft.h5"
    # contacts 300 times too soft: gravity alone pushes grains through each other
    # (one callback per step: at such a long step, 20 would be longer than a flux sample)
    spec = check_run(bed_file, "plain", 0.5, 1, out, theta=0.1,
                     overrides={"contact_time": 0.01, "callback_interval": 1,
                                "wind_update_interval": 20})
    with pytest.raises(RunError) as err:
        run(spec, quiet=True)
    msg = str(err.value)
    assert "step " in msg and "grains " in msg and "contact_time" in msg
    assert not out.exists() and not out.with_suffix(".dump").exists()


def test_perturbations_are_applied_and_logged(bed_file, tmp_path):
    out = tmp_path / "perturb.h5"
    spec = check_run(bed_file, "perturb", 0.05, 3, out, theta=0.005,
                     overrides={"perturb_period": 0.02, "n_released": 0,
                                "stop_when_settled": False, "dump_interval": 0})
    run(spec, quiet=True)
    with h5py.File(out) as h5:
        t, n = h5["perturbations/time"][:], h5["perturbations/count"][:]
    # the period is rounded to a whole number of callback intervals
    hold = spec.p["callback_interval"] * physics.contact_coefficients(spec.p).dt
    np.testing.assert_allclose(t, [0.02, 0.04], atol=hold)
    # about 250 columns of one D, each surface grain lifted with probability 0.2: ~50;
    # binomial spread ~6, so 25..80 fails only for a broken selection
    assert np.all((25 < n) & (n < 80))
    # the run's record (analysis/survival/records.py) judges each kick: the first one hits the
    # bed at rest (nothing released)
    from saltation.analysis import survival

    kicks = survival.record(out, "rest")["perturbations"]
    assert kicks and kicks[0]["time"] == pytest.approx(t[0], abs=1e-12)
    assert all(k["time"] in t for k in kicks)


def test_lifted_grains_never_overlap_a_neighbour():
    from saltation.scenes import lift_clear

    # two touching grains side by side and one grain above-right of the first
    x = np.array([1.0, 2.0, 1.9]) * D
    y = np.array([1.0, 1.0, 2.0]) * D
    r = np.full(3, D / 2)
    y2, lifted = lift_clear(x, y, r, [0], D, 20 * D)
    # lifting grain 0 by D would put it 0.9 D from grain 2: it goes up further
    assert y2[0] > 2.0 * D and y2[1] == y[1] and y2[2] == y[2]
    assert list(lifted) == [0]
    d = np.hypot(x[0] - x[2], y2[0] - y2[2])
    assert d >= D


def test_a_grain_with_no_free_place_above_stays():
    from saltation.scenes import lift_clear

    # a column of grains in flight right above grain 0, one D apart up to 6 D: every
    # lift from 1 D to the cap of 4 D lands inside one of them (the perturb run at
    # theta = 0.013, seed 3, placed a grain 0.56 D into a grain in flight this way and
    # stopped on a runaway overlap)
    x = np.full(7, 1.0 * D)
    y = np.arange(1.0, 8.0) * D + 0.5 * D * np.r_[0, np.ones(6)]
    r = np.full(7, D / 2)
    y2, lifted = lift_clear(x, y, r, [0], D, 20 * D)
    assert lifted.size == 0 and np.array_equal(y2, y)


def test_lifting_many_grains_makes_no_overlap():
    from saltation.scenes import lift_clear

    # a random loose packing of 300 grains in a periodic box of 20 D, with grains in
    # flight above; lift every grain of the lowest layer: no lifted grain may end closer
    # than touching to any other (including the ones lifted before it), and a grain that
    # could not be lifted is left exactly where it was
    rng = np.random.default_rng(7)
    width = 20 * D
    x = rng.uniform(0, width, 300)
    y = rng.uniform(0, 15 * D, 300)
    r = rng.uniform(0.35, 0.65, 300) * D
    chosen = np.flatnonzero(y < 3 * D)
    y2, lifted = lift_clear(x, y, r, chosen, D, width)
    assert 0 < lifted.size <= chosen.size
    stayed = np.setdiff1d(np.arange(300), lifted)
    assert np.array_equal(y2[stayed], y[stayed])
    for i in lifted:
        dx = np.abs(x - x[i])
        dx = np.minimum(dx, width - dx)
        d = np.hypot(dx, y2 - y2[i])
        d[i] = np.inf
        assert np.all(d >= (r + r[i]) * (1 - 1e-12))


def test_a_continuation_run_keeps_the_grains_in_flight(bed_file, tmp_path):
    first, state = tmp_path / "first.h5", tmp_path / "first.final.data"
    run(check_run(bed_file, "plain", 0.06, 2, first, theta=0.1, dump=False,
                  final_state=state), quiet=True)
    cont = tmp_path / "cont.h5"
    run(check_run(state, "plain", 0.02, 2, cont, theta=0.05, dump=False, release=False),
        quiet=True)
    with h5py.File(first) as a, h5py.File(cont) as b:
        q_end, q_start = a["flux/q"][-1], b["flux/q"][0]
        assert bool(b.attrs["continuation"]) and b["release/id"].size == 0
        assert bool(b.attrs["wind_carried"])  # the grain stress profile came along
    # velocities carry over: the first flux sample (at the set-up callback) is the
    # saltating one, not the zero of a bed at rest
    assert q_end > 5e-3
    assert q_start == pytest.approx(q_end, rel=0.2)
    # the wind state carried: the relaxed grain stress of the first run's end (its last
    # record, stored as float32), on the same slabs, and it is what the next fix starts from
    import json

    from saltation.plugins.wind_fix import WindFix
    from saltation.simulation import _read_wind_state, wind_state_path

    carried = json.loads(wind_state_path(state).read_text())
    with h5py.File(first) as a:
        last_tau, edges = a["wind/tau_g"][-1], a["wind/heights"][:-1]
        u_star = a.attrs["u_star"]
    np.testing.assert_allclose(carried["slab_edges"], edges, rtol=1e-12)
    np.testing.assert_allclose(carried["tau_g"], last_tau, rtol=1e-6, atol=1e-9)
    assert carried["u_star"] == pytest.approx(u_star, rel=1e-12) and max(carried["tau_g"]) > 0
    p = check_run(state, "plain", 0.02, 2, cont, theta=0.05, release=False).p
    fix = WindFix(p, u_star=0.3, dt=1e-6, lift=False, lid_y=p["box_height"] * D,
                  record_flux_every=10**9, flux_scale=1.0)
    assert _read_wind_state(wind_state_path(state), fix)
    np.testing.assert_allclose(fix.tau, carried["tau_g"], rtol=1e-12)


def test_the_precision_stop_ends_a_run_once_the_flux_is_known(bed_file, tmp_path):
    out = tmp_path / "precise.h5"
    target = 0.25
    spec = check_run(bed_file, "plain", 1.0, 2, out, theta=0.1, dump=False,
                     overrides={"flux_precision": target, "flux_min_time": 0.04})
    summary = run(spec, quiet=True)
    assert summary["stopped_precise"] and summary["duration_simulated"] < 0.5
    from saltation.statistics import saturated_flux

    with h5py.File(out) as h5:
        q, err, _ = saturated_flux(h5["flux/time"][:], h5["flux/q"][:])
        assert bool(h5.attrs["stopped_precise"])
    assert err <= target * q  # the rule the run stopped on, recomputed from its file


def test_no_grain_fits_through_the_floor():
    """Runs over a floor have no bottom wall (lammps_inputs/system.lmp): that holds only if
    the floor's gaps are far narrower than the smallest grain. Between two floor grains
    side by side, a grain of diameter d would have to overlap each of them by about d/2
    to reach y = 0; the overlap abort stops a run at half a diameter long before."""
    import numpy as np

    from saltation import parameters
    from saltation.bed import floor_layer

    p = parameters.resolve({})
    for seed in range(1, 6):
        d, x, _, _ = floor_layer(p, np.random.default_rng(seed))
        width = p["box_width"] * D
        gaps = np.diff(np.r_[x - d / 2, width + x[0] - d[0] / 2]) - np.r_[d[:-1], d[-1]]
        smallest = (1 - p["diameter_cutoff"] * p["diameter_spread"]) * D
        assert gaps.min() > -1e-12 * D  # side by side, not overlapping
        assert gaps.max() < 0.01 * smallest  # the comment in system.lmp says so
