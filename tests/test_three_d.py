"""3D runs (dimension=3) tied to the 2D model and to closed forms.

A grain in a 3D box whose spanwise position and velocity are constant sees exactly the
forces of the same grain in 2D: the 3D kernels add z terms that are zero for it, so its
x-y trajectory is the 2D one to round-off (the dump's float32: 1e-6 relative). A
spanwise velocity is damped by the drag on the relative velocity (the air has none
along z) as the closed form of a grain in a uniform wind says.
"""

import math

import h5py
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from saltation import parameters, physics
from saltation.analysis.run.dump import read_dump
from saltation.checks import flight_reference, reference_drag_coefficient
from saltation.parameters import ConfigError

from conftest import D, single_grain_run

P = parameters.resolve()
DEPTH = 4.0  # D


def _frames(out, spec):
    with h5py.File(out) as h5:
        dt = h5.attrs["dt"]
    return read_dump(spec.out.with_suffix(".dump"), dt)


@pytest.mark.parametrize("mode, scene", [("uniform", "plain"), ("log", "lift")])
def test_a_grain_in_the_x_y_plane_follows_the_2d_trajectory(tmp_path, mode, scene):
    """Drag (uniform wind), and drag with lift in the log wind (whose origin, the grain
    surface, is the 3D floor's: each run is checked against the ODE at its own origin,
    and in the uniform wind the two runs against each other to the dump's float32)."""
    u_star, y0, duration = 0.6, 12 * D, 0.02
    runs = {}
    for name, grain, depth in (("2d", (D, 10 * D, y0, 0.0, 0.0), None),
                               ("3d", (D, 10 * D, y0, 2.0 * D, 0.0, 0.0, 0.0), DEPTH)):
        out, spec = single_grain_run(tmp_path / name, grain, duration, {"wind_mode": mode},
                                     u_star=u_star, scene=scene, depth_D=depth)
        with h5py.File(out) as h5:
            origin = float(np.mean(h5["wind/h_grain"][:]))
        runs[name] = (_frames(out, spec), origin)
    f2, o2 = runs["2d"]
    f3, o3 = runs["3d"]
    assert f3.z is not None and np.all(f3.z[:, 0] == pytest.approx(2.0 * D, rel=1e-6))
    assert np.all(f3.vz[:, 0] == 0.0)  # nothing pushes it along z
    if mode == "uniform":
        np.testing.assert_allclose(f3.x[:, 0], f2.x[:, 0], rtol=1e-6)
        np.testing.assert_allclose(f3.y[:, 0], f2.y[:, 0], rtol=1e-6)
        np.testing.assert_allclose(f3.vx[:, 0], f2.vx[:, 0], rtol=1e-6, atol=1e-7)
        np.testing.assert_allclose(f3.vy[:, 0], f2.vy[:, 0], rtol=1e-6, atol=1e-7)
    else:
        # tolerance of tests/test_single_grain.py's lift test (the callback's hold)
        sol = flight_reference(P, u_star, o3, (y0, 0.0, 0.0), duration, lift=True)(f3.time)
        np.testing.assert_allclose(f3.y[:, 0], sol[0], rtol=1e-3)
        np.testing.assert_allclose(f3.vy[:, 0], sol[2], rtol=1e-3, atol=1e-3)


def test_a_spanwise_velocity_decays_by_drag_alone(tmp_path):
    """Still air (uniform wind of 1e-12 m/s), no gravity: a grain launched along z slows as
    dv/dt = -(pi D^2 / 8) rho_a C_d |v| v / m, and keeps its x and y. Tolerance 1e-3: the
    callback's hold, as in tests/test_single_grain.py."""
    vz0, duration = 0.1, 0.05  # 0.5 D per dump frame: the periodic z is unwrapped
    out, spec = single_grain_run(tmp_path, (D, 10 * D, 30 * D, 1.0 * D, 0.0, 0.0, vz0),
                                 duration, {"wind_mode": "uniform", "gravity": 0.0},
                                 u_star=1e-12, depth_D=DEPTH)
    fr = _frames(out, spec)
    m = float(physics.sphere_mass(D, P["grain_density"]))
    visc = P["air_viscosity"] / (P["air_density"] * D)

    def rhs(t, s):
        c = math.pi * D**2 / 8 * P["air_density"] * reference_drag_coefficient(
            abs(s[1]) / visc, "cheng") * abs(s[1])
        return [s[1], -c * s[1] / m]

    ref = solve_ivp(rhs, (0, duration), [1.0 * D, vz0], method="DOP853", rtol=1e-11,
                    atol=1e-14, dense_output=True)
    np.testing.assert_allclose(fr.vz[:, 0], ref.sol(fr.time)[1], rtol=1e-3)
    unwrapped = np.unwrap(fr.z[:, 0], period=DEPTH * D)  # periodic along z
    np.testing.assert_allclose(unwrapped, ref.sol(fr.time)[0], rtol=1e-3)
    assert fr.vz[-1, 0] < 0.9 * vz0  # the drag made a difference well above the tolerance
    assert np.all(fr.y[:, 0] == fr.y[0, 0])  # (the dump's float32 of 30 D: to 1e-8)
    np.testing.assert_allclose(fr.vx[:, 0], 0.0, atol=1e-9)


@pytest.mark.parametrize("over, words", [
    ({"box_depth": 8.0}, "set dimension=3"),
    ({"dimension": 3, "system_thickness": 0.5}, "leave system_thickness out"),
    ({"dimension": 3, "box_depth": 0.5}, "must be >= 1.0 D"),
    ({"dimension": 4}, "must be <= 3"),
])
def test_bad_3d_parameters_are_refused_with_the_reason(over, words):
    with pytest.raises(ConfigError, match=words):
        parameters.resolve(over)


def test_a_bed_poured_in_3d_runs_and_its_flux_is_over_the_3d_area(tmp_path):
    """A small 3D bed (50 x 4 D, 400 grains: as deep as the default 2D bed) poured and run
    at theta 0.05 through the command line: the result says 3D, its grains fill the depth,
    and q~ equals the dump's sum m v_x / (L_x L_z) (the same area as the wind fix's), to
    the dump's float32 (1e-5 relative: the fix sees the half-step velocity, the dump the
    full step, as in the 2D check of tests/test_analysis.py)."""
    from saltation import cli
    from saltation.analysis.run.dump import flux

    over = ["--set", "dimension=3", "--set", "box_depth=4", "--set", "box_width=50",
            "--set", "n_grains=400"]
    bed = tmp_path / "bed.data"
    assert cli.main(["bed", "--seed", "2", "--out", str(bed), "--quiet"] + over) == 0
    out = tmp_path / "r.h5"
    assert cli.main(["run", "--bed", str(bed), "--theta", "0.05", "--duration", "0.1",
                     "--seed", "2", "--out", str(out), "--quiet",
                     "--set", "dump_interval=0.01"] + over) == 0
    with h5py.File(out) as h5:
        assert int(h5.attrs["dimension"]) == 3 and float(h5.attrs["box_depth"]) == 4.0
        dt, scale = float(h5.attrs["dt"]), float(h5.attrs["flux_scale"])
        t_q, q = h5["flux/time"][:], h5["flux/q"][:]
    fr = read_dump(out.with_suffix(".dump"), dt)
    assert np.ptp(fr.z[0]) > 3.0 * D  # the grains fill the spanwise width
    q_dump = flux(fr, DEPTH * D, scale)
    at = np.searchsorted(t_q, fr.time[1:] - 1e-12)
    assert q_dump[-1] > 1e-3  # moving grains, so the comparison means something
    np.testing.assert_allclose(q_dump[1:], q[at], rtol=0.05)


def test_a_2d_bed_is_refused_by_a_3d_run_and_a_3d_bed_by_a_2d_run(tmp_path, capsys):
    from saltation import cli

    bed2 = tmp_path / "flat.data"
    assert cli.main(["bed", "--seed", "1", "--out", str(bed2), "--quiet", "--set",
                     "box_width=20", "--set", "n_grains=20"]) == 0
    run = ["run", "--theta", "0.05", "--duration", "0.01", "--seed", "1", "--quiet"]
    assert cli.main(run + ["--bed", str(bed2), "--out", str(tmp_path / "a.h5"), "--set",
                           "box_width=20", "--set", "n_grains=20", "--set", "dimension=3"]) == 2
    assert "is a 2D bed" in capsys.readouterr().err
    bed3 = tmp_path / "deep.data"
    over = ["--set", "box_width=20", "--set", "n_grains=40", "--set", "dimension=3",
            "--set", "box_depth=2"]
    assert cli.main(["bed", "--seed", "1", "--out", str(bed3), "--quiet"] + over) == 0
    assert cli.main(run + ["--bed", str(bed3), "--out", str(tmp_path / "b.h5"), "--set",
                           "box_width=20", "--set", "n_grains=40"]) == 2
    err = capsys.readouterr().err
    assert "off the plane z = 0 (a 3D bed)" in err and err.count("\n") == 1, err


@pytest.mark.parametrize("law, backend", [("normal", "plugin"), ("letter", "plugin"),
                                          ("normal", "granular")])
@pytest.mark.parametrize("d1, d2", [(0.7, 0.7), (1.0, 1.3), (0.7, 1.3)])
def test_binary_collisions_in_3d_give_the_set_restitution(tmp_path, law, backend, d1, d2):
    """Pairs meeting along a normal at 35 degrees in the x-z plane (every term of the 3D
    contact at work), their contacts starting at 32 phases of a step: the mean restitution
    is the set one to 1 % (tests/test_plugin.py's tolerance for the 2D pairs: the step
    correction holds on average over phases), and each collision equals the 2D one along x
    to round-off (the same relative motion along the normal)."""
    from saltation import checks

    p = parameters.resolve({"gravity": 0.0, "contact_model": law, "pair_backend": backend})
    e3 = checks.restitution_over_phases(tmp_path, p, "pair", d1 * D, d2 * D,
                                        angle=math.radians(35.0))
    e2 = checks.restitution_over_phases(tmp_path, p, "pair", d1 * D, d2 * D)
    if backend == "plugin":  # pair granular has no step correction: 0.34 for 0.37, 2D or 3D
        assert e3.mean() == pytest.approx(p["restitution"], rel=0.01)
    np.testing.assert_allclose(e3, e2, rtol=1e-9)


def test_a_3d_bed_at_rest_takes_up_the_wind_stress_as_the_2d_bed_does(tmp_path):
    """A bed at rest at theta 0.005 (far below the onset), 2D (T = D) and 3D (4 D deep,
    as many grains per bed area): at the bed level the relaxed grain stress and the fluid
    stress add up to rho_a u*^2 (to the records' float32), and the grains take up most of
    it in both (measured: 0.96 in 2D, 0.91 in 3D after 0.3 s; here after 0.15 s, with the
    relaxation time 0.03 s). A wrong area (L_x T in 3D) would put the 3D share at 0.4 x."""
    from saltation import cli

    shares = {}
    for name, over in (("2d", ["--set", "box_width=50", "--set", "n_grains=100"]),
                       ("3d", ["--set", "box_width=50", "--set", "n_grains=400", "--set",
                               "dimension=3", "--set", "box_depth=4"])):
        bed, out = tmp_path / f"{name}.data", tmp_path / f"{name}.h5"
        assert cli.main(["bed", "--seed", "3", "--out", str(bed), "--quiet"] + over) == 0
        assert cli.main(["run", "--bed", str(bed), "--theta", "0.005", "--duration", "0.15",
                         "--seed", "3", "--out", str(out), "--quiet", "--no-dump", "--set",
                         "stop_when_settled=false"] + over) == 0
        with h5py.File(out) as h5:
            grain = float(h5["wind/tau_bed_ratio"][-1])
            fluid = float(h5["wind/fluid_bed_ratio"][-1])
            assert abs(float(h5.attrs["q_sat"])) < 1e-4  # the bed stays at rest
        assert grain + fluid == pytest.approx(1.0, abs=1e-6)
        shares[name] = grain
    assert shares["2d"] > 0.85 and shares["3d"] > 0.8
    assert shares["3d"] == pytest.approx(shares["2d"], abs=0.1)


@pytest.mark.slow  # a bed and three runs of LAMMPS
def test_a_killed_3d_run_resumes_bit_for_bit(tmp_path):
    """As tests/test_checkpoint.py's 2D case: a 3D run that SIGKILLs itself after its first
    checkpoint, resumed, gives the uninterrupted run's series and dump bit for bit (the
    z positions and velocities are in the restart like x and y)."""
    import subprocess

    from saltation import cli
    from test_checkpoint import DURATION, INTERVAL, _cli, _run_killed_then_resumed, _series

    over = ["--set", "dimension=3", "--set", "box_depth=4", "--set", "box_width=50",
            "--set", "n_grains=400"]
    bed = tmp_path / "bed.data"
    assert cli.main(["bed", "--seed", "4", "--out", str(bed), "--quiet"] + over) == 0
    straight, killed = tmp_path / "straight.h5", tmp_path / "killed.h5"
    done = subprocess.run(_cli("--bed", bed, "--theta", 0.1, "--duration", DURATION, "--seed",
                               2, "--out", straight, "--checkpoint-interval", INTERVAL, *over),
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    _run_killed_then_resumed(bed, killed, over)
    a, attrs_a = _series(straight)
    b, attrs_b = _series(killed)
    assert attrs_b["resumed_at"].tolist() == pytest.approx([INTERVAL], abs=1e-4)
    for key in a:
        np.testing.assert_array_equal(a[key], b[key], err_msg=key)
    assert a["flux/q"].max() > 0.005  # transport under way
    dumps = [path.with_suffix(".dump").read_bytes() for path in (straight, killed)]
    assert dumps[0] == dumps[1]


def test_the_overlap_search_in_3d_is_the_brute_force_one_and_skips_frozen_pairs():
    """pair granular's overlap check (the wind fix's cell search) on random balls in a
    periodic 3D box against all pairs by brute force: the same largest overlap and pair
    (exact: the same formula), with pairs of two floor grains left out (the 3D floor's
    rows overlap by design)."""
    from saltation import datafile
    from saltation.plugins import wind_kernels

    rng = np.random.default_rng(5)
    n, width, height, depth = 300, 20 * D, 10 * D, 3 * D
    x = np.c_[rng.uniform(0, width, n), rng.uniform(0, height, n), rng.uniform(0, depth, n)]
    r = rng.uniform(0.35, 0.65, n) * D
    types = np.where(rng.random(n) < 0.3, datafile.FLOOR, datafile.MOBILE).astype(np.int32)
    box = np.array([width, np.inf, depth])
    best, pair = 0.0, (-1, -1)
    for i in range(n):
        for j in range(i + 1, n):
            if types[i] == types[j] == datafile.FLOOR:
                continue
            d = x[j] - x[i]
            d[[0, 2]] -= box[[0, 2]] * np.round(d[[0, 2]] / box[[0, 2]])
            rs = r[i] + r[j]
            ov = (rs - np.sqrt(d @ d)) / rs
            if ov > best:
                best, pair = ov, (i, j)
    cell = width / int(width / (2 * r.max()))
    head = np.full(int(width / cell) * int(height / cell + 2), -1, dtype=np.int64)
    ov, i, j = wind_kernels.max_overlap(x, r, n, width, cell, head, np.empty(n, np.int64),
                                        np.empty(n, np.int64), depth, types, datafile.FLOOR)
    assert best > 0.1  # overlaps to find
    assert ov == pytest.approx(best, rel=1e-12) and {i, j} == set(pair)
