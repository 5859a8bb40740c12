"""The project's LAMMPS plugin (plugins/contact/) against LAMMPS's pair granular, the
discrete restitution correction, and the letter's contact law.

Tolerances:
* forces: the plugin computes the same linear spring-dashpot as pair granular
  (``hooke`` with ``damping coeff_restitution``) in a different order of operations:
  equal to 1e-10 relative (measured 1e-15 .. 1e-13);
* restitution with the correction: averaged over 32 contact phases within 1 % of the
  parameter for every size pair and the floor (the correction makes the 64-phase mean
  exact; the 32-phase sample of one LAMMPS run differs from it by up to 0.6 %, measured);
  without the correction the floor misses by 10-30 % at these steps.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from saltation import checks, datafile, parameters, physics
from saltation.lammps_driver import new_lammps, run_template
from saltation.checks import write_grain_box
from saltation.simulation import check_run, open_system, run
from saltation.system import mobile_views, system_variables

D = 2.0e-4
SIZE_PAIRS = [(0.7, 0.7), (1.0, 1.0), (0.7, 1.3), (1.3, 1.3)]


def pair_forces(data_file, backend, p_over=None, velocities=False, lammps_bins=False):
    """Contact forces (N) on the mobile grains of a data file, sorted by id: ``run 0``
    with only the contacts acting (no gravity, no wind). ``lammps_bins``: LAMMPS's default
    neighbour bins (pair granular's) instead of the plugin template's wide ones, so that
    both sum a grain's contacts in the same order."""
    p = parameters.resolve({"pair_backend": backend, "restitution_correction": False,
                            **(p_over or {})})
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", system_variables(p, str(data_file)))
        if backend == "granular":  # the plugin's integrator has gravity in its kick
            lmp.command("unfix gravity")
        if lammps_bins:
            lmp.command("neigh_modify binsize 0.0")
        if velocities:  # the same random velocities in both instances: dashpots active
            lmp.command("velocity mobile create 2.0e14 4928459 dist gaussian mom no rot no")
        lmp.command("run 0")
        a = mobile_views(lmp)
        mob = np.flatnonzero(a["type"] == datafile.MOBILE)
        order = mob[np.argsort(a["id"][mob])]
        f = lmp.numpy.extract_atom("f")[: len(a["id"])][order, :2].copy()
        v = a["v"][order, :2].copy()
    finally:
        lmp.close()
    return f, v


@pytest.fixture(scope="module")
def saltating_state(bed_file, tmp_path_factory):
    """The bed after 0.15 s at theta = 0.1 (released grains hit it and splash)."""
    d = tmp_path_factory.mktemp("saltating")
    state = d / "state.data"
    spec = check_run(bed_file, "plain", 0.15, 1, d / "r.h5", theta=0.1,
                     overrides={"stop_when_settled": False}, dump=False, final_state=state)
    run(spec, quiet=True)
    return state


@pytest.mark.parametrize("state, moving", [("bed", False), ("bed", True), ("saltating", False)])
def test_forces_equal_pair_granular(bed_file, saltating_state, state, moving):
    path = bed_file if state == "bed" else saltating_state
    fg, vg = pair_forces(path, "granular", velocities=moving)
    fp, vp = pair_forces(path, "plugin", velocities=moving, lammps_bins=True)
    np.testing.assert_array_equal(vg, vp)  # the same state in both
    scale = np.abs(fg).max()
    assert scale > 0
    # per grain, relative to that grain's force (floored at 1e-6 of the largest, where the
    # contact forces on a grain cancel to rounding)
    rel = np.abs(fp - fg).max(axis=1) / np.maximum(np.abs(fg).max(axis=1), 1e-6 * scale)
    assert rel.max() < 1e-10
    if moving:  # the dashpots carry a good share of the force: damping is compared too
        fs, _ = pair_forces(path, "plugin", velocities=False, lammps_bins=True)
        assert np.abs(fp - fs).max() > 0.1 * scale
    # The template's wide bins give the same contacts in another order, and a pair across
    # the periodic boundary may have the other grain as the ghost, whose x (x + width) is
    # rounded: the gap moves by an ulp of the box width, the force by kn times that
    # (3e-16 N here, 1e-9 of the net force of a grain whose contacts cancel). Allowed:
    # 10 such ulps per grain; a missing contact is 1e-8 N or more (a tenth of the bed's
    # contacts overlap by less than 6e-10 m, 4e-8 N).
    fw, _ = pair_forces(path, "plugin", velocities=moving)
    p = parameters.resolve({"restitution_correction": False})
    ulp_force = physics.contact_coefficients(p).kn * np.spacing(p["box_width"] * D)
    np.testing.assert_allclose(fw, fp, rtol=0, atol=10 * ulp_force)


def test_a_set_up_that_re_sorts_the_atoms_gets_the_new_list_coefficients(saltating_state):
    """The pair keeps per-pair coefficients in the order of the neighbour list. A run
    set-up rebuilds the list and LAMMPS re-sorts the atoms in memory there; the forces
    after a re-sort must be those before it (the same positions: equal to rounding,
    1e-12 relative). Keyed on the build counter that set-ups reset, the coefficients of
    the old order stayed and the forces were off by orders of magnitude."""
    p = parameters.resolve({"restitution_correction": False})
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", system_variables(p, str(saltating_state)))
        forces = []
        for binsize in (0.0, 2 * D, 0.5 * D):  # LAMMPS's default, then two other orders
            lmp.command(f"atom_modify sort 1000 {binsize}")
            lmp.command("run 0")
            a = mobile_views(lmp)
            order = np.argsort(a["id"])
            forces.append(lmp.numpy.extract_atom("f")[: len(a["id"])][order, :2].copy())
            if binsize > 0:
                assert not np.array_equal(a["id"], np.sort(a["id"]))  # atoms out of id order
    finally:
        lmp.close()
    scale = np.abs(forces[0]).max()
    for f in forces[1:]:
        np.testing.assert_allclose(f, forces[0], rtol=0, atol=1e-12 * scale)


@pytest.mark.parametrize("kind, d1, d2", [("pair", *s) for s in SIZE_PAIRS]
                         + [("floor", 0.7, 1.0), ("floor", 1.3, 1.0), ("wall", 0.7, None)])
def test_restitution_corrected_for_the_step(tmp_path, kind, d1, d2):
    p = parameters.resolve({"gravity": 0.0})  # the default dt_fraction
    e_target = p["restitution"] if kind == "pair" else p["restitution_wall"]
    e = checks.restitution_over_phases(tmp_path, p, kind, d1 * D, d2 * D if d2 else None)
    assert e.mean() == pytest.approx(e_target, rel=0.01)
    if kind != "pair" and d1 == 0.7:  # the shortest floor contact: uncorrected it misses
        q = dict(p, restitution_correction=False)
        e_raw = checks.restitution_over_phases(tmp_path, q, kind, d1 * D, d2 * D if d2 else None)
        assert abs(e_raw.mean() / e_target - 1) > 0.05


def test_the_correction_does_not_change_the_spring(tmp_path):
    """At a step so small that the discrete dashpot is exact, the corrected and the plain
    plugin agree with the closed form, and with each other to 0.3 %."""
    p = parameters.resolve({"gravity": 0.0, "dt_fraction": 0.005})
    es = [checks.restitution_over_phases(tmp_path, dict(p, restitution_correction=c), "pair",
                                         0.7 * D, 1.3 * D, n=8).mean() for c in (True, False)]
    assert es[0] == pytest.approx(p["restitution"], rel=0.005)
    assert es[0] == pytest.approx(es[1], rel=0.003)


# --- the letter's law -------------------------------------------------------------------

LETTER = {"contact_model": "letter", "gravity": 0.0}


@pytest.mark.parametrize("d1, d2", SIZE_PAIRS)
def test_letter_law_same_duration_and_restitution_for_every_pair(tmp_path, d1, d2):
    p = parameters.resolve(dict(LETTER, dt_fraction=0.01, restitution_correction=False))
    v = 1.0
    x1, x2 = 5 * D, 5 * D + (d1 + d2) * D / 2 + 1e-7
    e, tc, vel = checks.collide(tmp_path, [(d1 * D, x1, 30 * D, v / 2, 0),
                                           (d2 * D, x2, 30 * D, -v / 2, 0)], [1, 1], v, 0, p)
    # every pair: omega_0^2 = 2k, the duration is contact_time whatever the sizes (to the
    # two steps the contact detection resolves: 2 %), e within 3 % at 100 steps per contact
    assert tc == pytest.approx(p["contact_time"], rel=0.02)
    assert e == pytest.approx(p["restitution"], rel=0.03)
    # equal and opposite accelerations: both velocities change by (1 + e) v / 2, so the
    # pair's momentum changes by (m2 - m1)(1 + e) v / 2 (zero only for equal grains)
    m1, m2 = (float(physics.sphere_mass(d * D, p["grain_density"])) for d in (d1, d2))
    dv1, dv2 = vel[0, 0] - v / 2, vel[1, 0] + v / 2
    assert dv1 == pytest.approx(-(1 + e) * v / 2, rel=1e-9)
    assert dv2 == pytest.approx((1 + e) * v / 2, rel=1e-9)
    dp = m1 * dv1 + m2 * dv2
    assert dp == pytest.approx((m2 - m1) * (1 + e) * v / 2, rel=1e-9, abs=1e-12 * m1 * v)
    if d1 != d2:
        assert abs(dp) > 0.1 * m1 * v  # not conserved: a real difference


@pytest.mark.parametrize("kind, d1, d2", [("pair", 0.7, 1.3), ("pair", 1.0, 1.0),
                                          ("floor", 0.7, 1.0), ("wall", 1.3, None)])
def test_letter_law_restitution_corrected(tmp_path, kind, d1, d2):
    p = parameters.resolve(LETTER)
    e_target = p["restitution"] if kind == "pair" else p["restitution_wall"]
    e = checks.restitution_over_phases(tmp_path, p, kind, d1 * D, d2 * D if d2 else None)
    assert e.mean() == pytest.approx(e_target, rel=0.01)


def test_letter_law_floor_contact_like_an_immobile_grain(tmp_path):
    """A grain on a frozen floor grain: omega_0^2 = k, so the contact lasts
    pi / (sqrt(k) sqrt(1 - zeta_w^2)), longer than a grain pair's."""
    p = parameters.resolve(dict(LETTER, dt_fraction=0.01, restitution_correction=False))
    cc = physics.contact_coefficients(p)
    d1, d2 = 0.8 * D, 1.2 * D
    e, tc, _ = checks.collide(tmp_path, [(d1, 5 * D, d2 / 2 + (d1 + d2) / 2 + 1e-7, 0, -1.0),
                                         (d2, 5 * D, d2 / 2, 0, 0)], [1, 2], 1.0, 1, p)
    zw = physics.damping_ratio(p["restitution_wall"])
    assert tc == pytest.approx(math.pi / (math.sqrt(cc.kn) * math.sqrt(1 - zw**2)), rel=0.02)
    assert e == pytest.approx(p["restitution_wall"], rel=0.03)


def test_letter_law_time_step_follows_one_duration():
    p = parameters.resolve({"contact_model": "letter"})
    cc = physics.contact_coefficients(p)
    assert cc.t_c_shortest == pytest.approx(p["contact_time"], rel=1e-12)
    assert cc.dt == pytest.approx(p["dt_fraction"] * p["contact_time"], rel=1e-12)
    normal = physics.contact_coefficients(parameters.resolve({}))
    assert cc.dt > 1.5 * normal.dt  # the normal law's dt follows the 0.7 D pair


def test_letter_law_needs_the_plugin():
    with pytest.raises(parameters.ConfigError, match="pair_backend=plugin"):
        parameters.resolve({"contact_model": "letter", "pair_backend": "granular"})


def test_same_flux_series_with_both_backends_until_chaos(saltating_state, tmp_path):
    """0.05 s from the same saltating state, restitution uncorrected (the same physics):
    the flux series agree to rounding at first; rounding differences (1e-16) then grow by
    about 1e3 per millisecond (measured: 1e-12 after 3.3 ms, 1e-6 after 8.9 ms, 1 %
    after 27 ms from the theta = 0.1 state), as chaos makes any two trajectories part."""
    import h5py

    q = {}
    for backend in ("granular", "plugin"):
        spec = check_run(saltating_state, "plain", 0.05, 1, tmp_path / f"{backend}.h5",
                         theta=0.1, overrides={"pair_backend": backend, "flux_interval": 1e-4,
                                               "restitution_correction": False},
                         dump=False, release=False)
        run(spec, quiet=True)
        with h5py.File(spec.out) as h5:
            t, q[backend] = h5["flux/time"][:], h5["flux/q"][:]
    rel = np.abs(q["plugin"] - q["granular"]) / np.abs(q["granular"])
    early = t <= 2e-3
    assert early.sum() >= 15
    assert rel[early].max() < 1e-9
    assert rel.max() > 1e-6  # they do part: the comparison above is not trivially equal


# --- building and loading -------------------------------------------------------------


def test_a_plugin_that_cannot_be_built_says_how_to_go_on(monkeypatch, tmp_path, capsys,
                                                         bed_file):
    """No cmake: the set-up's build and a run both fail with one line that names
    pair_backend=granular, before anything is written; with it the run goes on."""
    from saltation import cli
    from saltation.plugins import contact_plugin

    monkeypatch.setattr(contact_plugin, "LIBRARY", tmp_path / "lib" / "missing.so")
    real_which = contact_plugin.shutil.which
    monkeypatch.setattr(contact_plugin.shutil, "which",
                        lambda name: None if name == "cmake" else real_which(name))
    with pytest.raises(contact_plugin.PluginError) as err:
        contact_plugin.build()
    assert "pair_backend=granular" in str(err.value) and "\n" not in str(err.value)
    out = tmp_path / "r.h5"
    args = ["run", "--bed", str(bed_file), "--theta", "0.05", "--duration", "0.001",
            "--seed", "1", "--out", str(out), "--quiet", "--no-dump"]
    assert cli.main(args) == 2
    msg = capsys.readouterr().err.strip()
    assert len(msg.splitlines()) == 1 and "pair_backend=granular" in msg
    assert not any(tmp_path.glob("r.*"))
    assert cli.main(args + ["--set", "pair_backend=granular"]) == 0
    assert out.is_file()


def test_a_broken_plugin_file_is_refused_in_one_line(monkeypatch, tmp_path, capsys, bed_file):
    """A file that is not a LAMMPS plugin (LAMMPS itself would only warn): loading it and a
    run both fail in one line naming the way on, the run before anything is written."""
    from saltation import cli
    from saltation.plugins import contact_plugin

    fake = tmp_path / "lib" / "saltation_contact.so"
    fake.parent.mkdir()
    fake.write_bytes(b"not a shared library")
    monkeypatch.setattr(contact_plugin, "LIBRARY", fake)
    monkeypatch.setattr(contact_plugin, "up_to_date", lambda: True)
    lmp = new_lammps()
    try:
        with pytest.raises(contact_plugin.PluginError, match="pair_backend=granular"):
            contact_plugin.load(lmp)
    finally:
        lmp.close()
    out = tmp_path / "r.h5"
    assert cli.main(["run", "--bed", str(bed_file), "--theta", "0.05", "--duration", "0.001",
                     "--seed", "1", "--out", str(out), "--quiet", "--no-dump"]) == 2
    msg = capsys.readouterr().err.strip()
    assert len(msg.splitlines()) == 1 and "not a loadable LAMMPS plugin" in msg
    assert not any(tmp_path.glob("r.*"))


def _run_with_margin(state, margin, steps, other_integrator=False, redo=()):
    """Positions and velocities (sorted by id) after ``steps`` steps with the short
    contact list's margin ``margin`` (m), and how often the list was made; ``redo``:
    LAMMPS commands given before the run."""
    from saltation.plugins.contact_plugin import contact_list_builds

    p = parameters.resolve({})
    v = {**system_variables(p, str(state)), "margin": margin}
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", v)
        if other_integrator:  # a second integrator, on no atom: the pair cannot know
            lmp.command("group nobody empty")  # how far grains move
            lmp.command("fix other nobody nve")
            lmp.command("unfix step")  # nor can the step fix check the list for LAMMPS
            lmp.command(f"fix step mobile saltation/step gravity {v['gravity']}")
            lmp.command("neigh_modify every 1 delay 0 check yes")
        for command in redo:
            if command.startswith("fix step"):
                lmp.command("unfix step")
            lmp.command(command)
        lmp.command(f"run {steps}")
        a = mobile_views(lmp)
        order = np.argsort(a["id"])
        return a["x"][order, :2].copy(), a["v"][order, :2].copy(), contact_list_builds(lmp)
    finally:
        lmp.close()


def test_the_short_contact_list_changes_no_force(saltating_state):
    """Between neighbour-list builds the pair loops over the pairs whose gap was below the
    margin, remade once the fastest grain's steps add up to half of it. It holds the same
    pairs in the same order as the full list, less pairs that cannot touch, so 2000 steps
    of splash from the saltating state must end in the same positions and velocities bit
    for bit as without it (-1). A margin of 1e-3 D remakes it every few steps: a move the
    bound missed would leave out a contact that formed, and the trajectories would part.
    A margin above the skin never needs a remake between list builds; auto, the default,
    picks one from the grains' speed at every remake."""
    skin = parameters.resolve({})["neighbor_skin"] * D
    x0, v0, _ = _run_with_margin(saltating_state, -1.0, 2000)
    x1, v1, tight = _run_with_margin(saltating_state, 1e-3 * D, 2000)
    x2, v2, wide = _run_with_margin(saltating_state, 2.0 * skin, 2000)
    x4, v4, _ = _run_with_margin(saltating_state, "auto", 2000)  # the default
    # floor-floor pairs left out of LAMMPS's list (pair granular's template) or not (the
    # plugin's: the pair skips them)
    x5, v5, _ = _run_with_margin(saltating_state, "auto", 2000,
                                 redo=["neigh_modify exclude type 2 2"])
    for x, v in ((x1, v1), (x2, v2), (x4, v4), (x5, v5)):
        np.testing.assert_array_equal(x, x0)
        np.testing.assert_array_equal(v, v0)
    assert wide >= 2  # the neighbour list was rebuilt in these steps (grains in flight)
    assert tight > 10 * wide  # the tight list was remade between the list builds
    # with a second integrator the pair cannot bound the moves: the full list, always
    x3, v3, fallback = _run_with_margin(saltating_state, 1e-3 * D, 2000, other_integrator=True)
    np.testing.assert_array_equal(x3, x0)
    assert fallback == wide


def test_the_step_fix_checks_the_list_as_lammps_does(saltating_state):
    """fix saltation/step neighbor_check yes (the template's default) makes LAMMPS's test
    for a list rebuild, LAMMPS's own being off: the same test on
    the same positions, so 2000 steps of splash rebuild the list at the same steps and end
    in the same state bit for bit as with LAMMPS's check at every step (neighbor_check no).
    A late rebuild (a missed check) would part the trajectories: the list order changes
    the sums' rounding, and a missed contact changes the motion."""
    g = parameters.resolve({})["gravity"]
    lammps_check = [f"fix step mobile saltation/step gravity {g}",
                    "neigh_modify every 1 delay 0 check yes"]
    # a margin of 1 m: the contact list is remade at the list builds only, and counts them
    x0, v0, builds0 = _run_with_margin(saltating_state, 1.0, 2000, redo=lammps_check)
    x1, v1, builds1 = _run_with_margin(saltating_state, 1.0, 2000)
    np.testing.assert_array_equal(x1, x0)
    np.testing.assert_array_equal(v1, v0)
    assert builds1 == builds0 >= 2


def _first_rebuild(tmp_path, lammps_check):
    """The step of the first neighbour-list build after the set-up, for two free grains
    at 40 D: A drifting at 0.5 m/s, B three times as fast but sent back and forth every
    10 steps (it never gets farther than 0.2 of the skin from where it started). A is the
    one that crosses half the skin, at about step 57; B's steps alone add up to half the
    skin by step 19, so the step fix must bound the moves by what it measured then, not
    by the sum of the fastest grain's steps."""
    from saltation.plugins.contact_plugin import contact_list_builds

    u = 0.5
    write_grain_box(tmp_path / "two.data", [(D, 5 * D, 40 * D, u, 0.0),
                                            (D, 12 * D, 40 * D, 3 * u, 0.0)])
    p = parameters.resolve({"gravity": 0.0})
    v = {**system_variables(p, str(tmp_path / "two.data")), "margin": 1.0}  # 1 m: remade
    # at the list builds only, so that it counts them
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", v)
        if lammps_check:
            lmp.command("unfix step")
            lmp.command("fix step mobile saltation/step gravity 0.0")
            lmp.command("neigh_modify every 1 delay 0 check yes")
        lmp.command("group fast id 2")
        lmp.command("run 0")
        builds = contact_list_builds(lmp)
        for step in range(1, 200):
            if step > 1 and step % 10 == 1:
                lmp.command(f"velocity fast set {3 * u * (-1) ** (step // 10)} 0.0 0.0")
            lmp.command("run 1 pre no post no")
            if contact_list_builds(lmp) > builds:
                return step
    finally:
        lmp.close()
    return None


def test_a_rattling_grain_does_not_hide_one_that_moves_away(tmp_path):
    """The step fix's list check against LAMMPS's, where the fastest grain is not the one
    that moves farthest: the same first rebuild step, the one of grain A (half the skin,
    0.375 D = 7.5e-5 m at 0.5 m/s and dt = 2.64 us: step 57, to a step)."""
    ours = _first_rebuild(tmp_path, lammps_check=False)
    theirs = _first_rebuild(tmp_path, lammps_check=True)
    assert theirs is not None and ours == theirs
    dt = physics.contact_coefficients(parameters.resolve({})).dt
    assert abs(theirs - 0.375 * D / (0.5 * dt)) <= 1.5


@pytest.mark.parametrize("redo, message", [
    (["fix step mobile nve"], "there is none"),
    (["group nobody empty", "fix other nobody nve"], "also moves atoms"),
    (["neigh_modify every 1000000000 delay 0 check no"], "never rebuilds the list"),
])
def test_a_list_nobody_checks_is_refused(saltating_state, redo, message):
    """With LAMMPS's list check off (the template), the run must not start without fix
    saltation/step's check, or with an integrator the fix cannot see, or with check no."""
    with pytest.raises(Exception, match=message):
        _run_with_margin(saltating_state, "auto", 10, redo=redo)


# --- fix saltation/step against the five fixes it replaces -------------------------------


def _trajectory(state, fused, steps, kick=None):
    """Positions and velocities (sorted by id) after ``steps`` steps of the plugin's pair
    with fix saltation/step (fused) or with nve, gravity, wall/reflect, freeze, enforce2d."""
    p = parameters.resolve({"restitution_correction": False})
    v = system_variables(p, str(state))
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", v)
        if not fused:
            lmp.command("unfix step")
            lmp.command("neigh_modify every 1 delay 0 check yes")  # LAMMPS's own list check
            lmp.command("fix freeze floor freeze")
            lmp.command("fix integrate mobile nve")
            lmp.command(f"fix gravity mobile gravity {v['gravity']} vector 0 -1 0")
            lmp.command("fix lid mobile wall/reflect yhi EDGE")
            lmp.command("fix 2d all enforce2d")
        if kick is not None:  # one grain sent up to the lid
            lmp.command(f"group kicked id {kick}")
            lmp.command(f"set group kicked y {v['lid_height'] - 0.6 * D}")
            lmp.command("velocity kicked set 0.3 4.0 0.0")
        lmp.command(f"run {steps}")
        a = mobile_views(lmp)
        order = np.argsort(a["id"])
        return a["x"][order, :2].copy(), a["v"][order, :2].copy(), a["id"][order].copy()
    finally:
        lmp.close()


def test_fused_step_equals_the_fixes_it_replaces(saltating_state):
    """300 steps from the saltating state, one grain bouncing off the lid: the same
    positions and velocities. Folding gravity into the kick changes the rounding (1e-16
    relative per step), which the grain contacts amplify: 1e-9 D in position and
    1e-7 m/s in velocity leave room for that and fail for any real difference (a wrong
    half step of gravity moves grains by g dt^2 = 7e-11 m = 3.4e-7 D per step)."""
    xf, vf, ids = _trajectory(saltating_state, True, 300, kick=7)
    xl, vl, _ = _trajectory(saltating_state, False, 300, kick=7)
    np.testing.assert_allclose(xf, xl, rtol=0, atol=1e-9 * D)
    np.testing.assert_allclose(vf, vl, rtol=0, atol=1e-7)
    k = int(np.flatnonzero(ids == 7)[0])
    assert vf[k, 1] < 0  # the kicked grain came back down from the lid


def _flight_of_grains(tmp_path, sort_every):
    """Eight grains of different sizes blown through a uniform wind (no contacts: they
    fly at one height, apart, and overtake each other across the periodic x boundary),
    with the neighbour list rebuilt at every step and LAMMPS re-sorting the atoms in
    memory every ``sort_every`` steps (0: never). Positions and velocities by id."""
    sizes = [0.7, 1.3, 0.8, 1.2, 0.9, 1.1, 1.0, 0.75]
    grains = [(s * D, (2.5 * k + 1) * D, 40 * D, 0.0, 0.0) for k, s in enumerate(sizes)]
    write_grain_box(tmp_path / "g.data", grains, width_D=20.0)
    spec = check_run(tmp_path / "g.data", "plain", 1.0, 0, tmp_path / "g.h5", u_star=4.0,
                     overrides={"n_grains": len(sizes), "box_width": 20.0, "n_released": 0,
                                "wind_mode": "uniform", "gravity": 0.0},
                     dump=False, release=False)
    lmp, fix = open_system(spec, flux_every=10**9)
    try:
        lmp.command("neigh_modify every 1 delay 0 check no")
        lmp.command(f"atom_modify sort {sort_every} {2 * D}")
        lmp.command("run 6000")
        a = mobile_views(lmp)
        mob = np.flatnonzero(a["type"] == datafile.MOBILE)
        order = mob[np.argsort(a["id"][mob])]
        return a["x"][order, :2].copy(), a["v"][order, :2].copy()
    finally:
        lmp.close()


def test_the_wind_force_follows_its_grain_when_atoms_are_sorted(tmp_path):
    """fix saltation/step holds each grain's wind force between callbacks; when LAMMPS
    re-sorts the atoms in memory the force must move with its grain (copy_arrays). The
    grains never touch, so each one's motion does not depend on the order of atoms: with
    sorting at every step and without, the same to rounding (1e-12 relative), where a
    force left behind at the old index would push a grain of another size (measured:
    velocities off by 0.8 % with the forces not moved)."""
    x0, v0 = _flight_of_grains(tmp_path / "a", 0)
    x1, v1 = _flight_of_grains(tmp_path / "b", 1)
    assert np.ptp(v0[:, 0]) > 0.05 * np.abs(v0[:, 0]).max()  # sizes fly at different speeds
    np.testing.assert_allclose(v1, v0, rtol=1e-12, atol=0)
    np.testing.assert_allclose(x1, x0, rtol=1e-12, atol=1e-12 * D)


def test_the_lid_reflects_and_loses_no_grain(saltating_state):
    x, v, ids = _trajectory(saltating_state, True, 2000, kick=7)
    p = parameters.resolve({})
    assert np.all(x[:, 1] <= p["box_height"] * D)
    assert len(ids) == datafile.read_header(saltating_state)["atoms"]  # mobile and floor


def test_the_pair_records_the_deepest_contact_of_every_step(saltating_state):
    """The plugin's record of the deepest contact (read by the wind fix instead of a search
    of all pairs) against a search after every one of 300 steps: the same overlap (to
    rounding: the same positions, the same formula) and the same two grains."""
    from saltation.plugins import wind_kernels

    p = parameters.resolve({})
    v = system_variables(p, str(saltating_state))
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", v)
        lmp.command("run 0")
        from saltation.plugins.contact_plugin import overlap_record

        rec = overlap_record(lmp)
        width = p["box_width"] * D
        best = (0.0, None)
        n_all = lmp.get_natoms()
        head = np.full(10**5, -1, dtype=np.int64)
        nxt, cidx = np.empty(n_all, np.int64), np.empty(n_all, np.int64)
        for step in range(0, 301):  # step 0: the forces of the set-up of `run 0`
            if step:
                lmp.command("run 1 pre no post no")
            a = mobile_views(lmp)
            ov, i, j = wind_kernels.max_overlap(a["x"], a["radius"], len(a["id"]), width, 1.4 * D,
                                        head, nxt, cidx)
            pair = {int(a["id"][i]), int(a["id"][j])}
            floor = {int(t) for t, ty in zip(a["id"], a["type"]) if ty == datafile.FLOOR}
            if ov > best[0] and not pair <= floor:  # floor pairs do not interact
                best = (ov, pair, step)
        assert rec[0] == pytest.approx(best[0], rel=1e-9)
        assert {int(rec[1]), int(rec[2])} == best[1]
        assert int(rec[3]) == best[2]
    finally:
        lmp.close()


def test_the_correction_limit_is_the_same_in_python_and_in_the_plugin():
    """parameters.OMEGA_LIMIT refuses a too long step before LAMMPS starts; the plugin's
    DampingTable has the same limit in C++ (one number, written twice: kept equal here)."""
    import re

    from saltation.plugins.contact_plugin import SOURCE

    header = (SOURCE / "discrete_damping.h").read_text()
    m = re.search(r"OMEGA_LIMIT\s*=\s*([0-9.eE+-]+)\s*;", header)
    assert m and float(m.group(1)) == parameters.OMEGA_LIMIT


def test_the_plugin_counts_as_built_only_when_newer_than_every_source(tmp_path, monkeypatch):
    """up_to_date() decides whether a run rebuilds the plugin: an edited source (C++,
    header or CMakeLists.txt) newer than the library must make it False, or every run and
    every test of this file would go on with the old library. Modification times are set
    by hand, 10 s apart (far above any file system's time resolution)."""
    import os

    from saltation.plugins import contact_plugin

    source = tmp_path / "contact"
    (source / "lib").mkdir(parents=True)
    files = [source / n for n in ("pair.cpp", "pair.h", "CMakeLists.txt", "notes.md")]
    library = source / "lib" / "saltation_contact.so"
    monkeypatch.setattr(contact_plugin, "SOURCE", source)
    monkeypatch.setattr(contact_plugin, "LIBRARY", library)
    for f in files:
        f.write_text("x")
        os.utime(f, (1000.0, 1000.0))
    assert not contact_plugin.up_to_date()  # never built
    library.write_bytes(b"so")
    os.utime(library, (2000.0, 2000.0))
    assert contact_plugin.up_to_date()
    for edited in files[:3]:  # each kind of source, edited after the build
        os.utime(edited, (3000.0, 3000.0))
        assert not contact_plugin.up_to_date(), edited.name
        os.utime(edited, (1000.0, 1000.0))
    assert contact_plugin.up_to_date()
    os.utime(files[3], (3000.0, 3000.0))  # a file that is no source does not count
    assert contact_plugin.up_to_date()
