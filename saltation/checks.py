"""Closed-form and reference checks of the numerics, shared by the tests and the benchmarks.

* ``single_grain_run``: one grain through the real LAMMPS + wind-fix path.
* ``flight_reference``: the same grain's equations of motion in the logarithmic
  wind integrated by scipy (DOP853, rtol 1e-11).
* ``collide``: a head-on collision (grain-grain, grain-wall, grain-floor grain)
  through lammps_inputs/system.lmp, returning restitution and contact duration.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from saltation import datafile, parameters, physics
from saltation.bed import floor_layer
from saltation.lammps_driver import new_lammps, run_template
from saltation.simulation import check_run, run
from saltation.system import mobile_views, system_variables


def write_grain_box(path, grains, width_D=20.0, height_D=75.0, seed=0, depth_D=None):
    """A data file with a floor layer and the given mobile grains [(d, x, y, vx, vy)] (SI);
    ``depth_D``: a 3D box that deep (D), the grains then (d, x, y, z, vx, vy, vz)."""
    three = depth_D is not None
    over = {"box_width": width_D, "box_height": height_D}
    if three:
        over |= {"dimension": 3, "box_depth": depth_D}
    p = parameters.resolve(over)
    D = p["diameter"]
    fd, fx, fy, fz = floor_layer(p, np.random.default_rng(seed))
    g = np.array(grains, dtype=float).reshape(-1, 7 if three else 5)
    if not three:  # (d, x, y, vx, vy) -> (d, x, y, z = 0, vx, vy, vz = 0)
        g = np.c_[g[:, :3], np.zeros(len(g)), g[:, 3:], np.zeros(len(g))]
    n, zero = len(g), np.zeros(fd.size)
    datafile.write_data(
        path, types=np.r_[np.full(n, datafile.MOBILE), np.full(fd.size, datafile.FLOOR)],
        diameters=np.r_[g[:, 0], fd], density=p["grain_density"], x=np.r_[g[:, 1], fx],
        y=np.r_[g[:, 2], fy], vx=np.r_[g[:, 4], zero], vy=np.r_[g[:, 5], zero],
        z=np.r_[g[:, 3], fz] if three else None, vz=np.r_[g[:, 6], zero] if three else None,
        box_width=width_D * D, box_height=height_D * D,
        box_depth=depth_D * D if three else None)


def single_grain_run(workdir, grain, duration, overrides, u_star=1e-9, scene="plain",
                     width_D=20.0, height_D=75.0, name="run", depth_D=None):
    """Run one mobile grain (d, x, y, vx, vy) through LAMMPS and the wind fix; ``depth_D``:
    in a 3D box that deep (D), the grain (d, x, y, z, vx, vy, vz).

    Returns (HDF5 path, RunSpec). The dump (every 1 ms unless overridden) holds the
    trajectory.
    """
    workdir = Path(workdir)
    bed = workdir / f"{name}.data"
    write_grain_box(bed, [grain], width_D, height_D, depth_D=depth_D)
    ov = {"n_grains": 1, "box_width": width_D, "box_height": height_D, "n_released": 0,
          "stop_when_settled": False, "dump_interval": 1e-3, "flux_interval": 1e-3}
    if depth_D is not None:
        ov |= {"dimension": 3, "box_depth": depth_D}
    ov.update(overrides)
    spec = check_run(bed, scene, duration, seed=0, out=workdir / f"{name}.h5",
                     u_star=u_star, overrides=ov)
    run(spec, quiet=True)
    return spec.out, spec


def reference_drag_coefficient(re, law):
    """C_d of the drag laws, written out here independently of saltation/fluid_forces.py (which
    computes C_d |v_r| in a rearranged form for speed): the reference must not share
    the fix's code."""
    if law == "cheng":
        return ((32.0 / re) ** (2.0 / 3.0) + 1.0) ** 1.5
    if re < 1000.0:
        return 24.0 / re * (1.0 + 0.15 * re**0.687)
    return 0.44


def flight_reference(p, u_star, origin, state0, duration, lift=False):
    """Dense scipy solution [y, vx, vy](t) of a mean grain in the log wind above ``origin``.

    u(y) = u*/kappa ln((y - origin)/y0); drag F = -(pi D^2/8) rho_a C_d |v_r| v_r and lift
    F_l = (pi D^3/4) rho_a C_l (u - v_x) du/dy, C_l = lift_ratio C_d, written out here
    (not the fix's functions), with Re = rho_a |v_r| D / mu.
    """
    from scipy.integrate import solve_ivp

    D = p["diameter"]
    m = float(physics.sphere_mass(D, p["grain_density"]))
    mu, law = p["air_viscosity"], p["drag_law"]
    kappa, y0, g, rho_a = p["von_karman"], p["roughness"] * D, p["gravity"], p["air_density"]

    def rhs(t, s):
        y, vx, vy = s
        z = y - origin
        uw, dudy = u_star / kappa * math.log(z / y0), u_star / (kappa * z)
        vrx, vry = vx - uw, vy
        speed = math.hypot(vrx, vry)
        cd = reference_drag_coefficient(rho_a * speed * D / mu, law)
        c = math.pi * D**2 / 8.0 * rho_a * cd * speed
        fx, fy = -c * vrx, -c * vry
        if lift:
            fy += math.pi * D**3 / 4.0 * rho_a * p["lift_ratio"] * cd * (uw - vx) * dudy
        return [vy, fx / m, fy / m - g]

    return solve_ivp(rhs, (0, duration), list(state0), method="DOP853", rtol=1e-11,
                     atol=1e-14, dense_output=True).sol


def collide(workdir, grains, types, normal_speed, gap_axis, p, box=(20, 75)):
    """Two grains (or one against the wall) head-on, no gravity, no wind.

    grains: [(d, x, y, vx, vy)], types: their atom types. Runs step by step until the
    contact ends. Returns (e, contact duration in s, final velocities sorted by id).
    """
    D = p["diameter"]
    cc = physics.contact_coefficients(p)
    g = np.array(grains, float)
    path = Path(workdir) / "pair.data"
    datafile.write_data(path, types=types, diameters=g[:, 0], density=p["grain_density"],
                        x=g[:, 1], y=g[:, 2], vx=g[:, 3], vy=g[:, 4], box_width=box[0] * D,
                        box_height=box[1] * D)
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", system_variables(
            p, str(path), floor=datafile.FLOOR in np.asarray(types)))
        lmp.command("run 0")
        # far longer than any contact here (the longest: two 1.3 D grains at e_wall)
        n_steps = int(3 * 7.3e-5 * (p["contact_time"] / 3e-5) / cc.dt)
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
        a = mobile_views(lmp)
        v = a["v"][np.argsort(a["id"])].copy()
    finally:
        lmp.close()
    if t_out is None:
        raise RuntimeError("the contact did not end")
    e = -(v[0, 0] - v[1, 0]) / normal_speed if gap_axis == 0 else v[0, 1] / normal_speed
    return e, (t_out - t_in) * cc.dt, v


def restitution_over_phases(workdir, p, kind, d1, d2=None, n=32, speed=1.0, angle=None):
    """Restitution of n head-on collisions whose contacts start at n evenly spaced
    phases of a time step, all in one LAMMPS run (no gravity, no wind).

    kind: "pair" (grains d1 and d2 meet along x at +-speed/2), "floor" (d1 falls on a
    frozen floor grain d2 at speed) or "wall" (d1 falls on the bottom wall). Diameters in
    m. ``angle`` (rad, pairs only): a 3D box in which the pairs meet along the normal
    (cos angle, 0, sin angle) in the x-z plane. Returns the n restitution coefficients
    (relative normal speed after / before).
    """
    three = angle is not None
    normal = np.array([math.cos(angle), 0.0, math.sin(angle)]) if three else np.array([1.0, 0, 0])
    depth_D = 12.0  # the 3D box's depth: room for the pairs' spanwise spread
    D = p["diameter"]
    cc = physics.contact_coefficients(p)
    dt = cc.dt
    phase = (np.arange(n) + 0.5) / n
    gap = (2.0 + phase) * speed * dt  # contact starts in the third step, at that phase
    rows, types = [], []
    width_D = 4.0 * n if kind != "pair" else 20.0
    for k in range(n):
        if kind == "pair":
            y = (4.0 + 4.0 * k) * D
            c1 = np.array([5 * D, y, 3 * D])
            c2 = c1 + ((d1 + d2) / 2 + gap[k]) * normal
            v1, v2 = 0.5 * speed * normal, -0.5 * speed * normal
            rows += [(d1, c1[0], c1[1], c1[2], v1[0], 0.0, v1[2]),
                     (d2, c2[0], c2[1], c2[2], v2[0], 0.0, v2[2])]
            types += [datafile.MOBILE, datafile.MOBILE]
        elif kind == "floor":
            x = (2.0 + 4.0 * k) * D
            rows += [(d1, x, d2 / 2 + (d1 + d2) / 2 + gap[k], 0.0, 0.0, -speed, 0.0),
                     (d2, x, d2 / 2, 0.0, 0.0, 0.0, 0.0)]
            types += [datafile.MOBILE, datafile.FLOOR]
        else:
            rows.append((d1, (2.0 + 4.0 * k) * D, d1 / 2 + gap[k], 0.0, 0.0, -speed, 0.0))
            types.append(datafile.MOBILE)
    g = np.array(rows, float)  # d, x, y, z, vx, vy, vz
    path = Path(workdir) / f"phases_{kind}.data"
    height_D = 4.0 * n + 8 if kind == "pair" else 20.0
    datafile.write_data(path, types=types, diameters=g[:, 0], density=p["grain_density"],
                        x=g[:, 1], y=g[:, 2], vx=g[:, 4], vy=g[:, 5], box_width=width_D * D,
                        box_height=height_D * D, z=g[:, 3] if three else None,
                        vz=g[:, 6] if three else None, box_depth=depth_D * D if three else None)
    q = dict(p, box_width=width_D, box_height=height_D, gravity=0.0)
    if three:
        q |= {"dimension": 3, "box_depth": depth_D}
    # the longest contact here: the heaviest pair at the lowest restitution, with margin
    _, dmax = physics.diameter_range(p)
    m_max = float(physics.sphere_mass(dmax, p["grain_density"]))
    if p["contact_model"] == "letter":
        t_long = math.pi / math.sqrt(cc.kn * (1 - physics.damping_ratio(cc.e_wall) ** 2))
    else:
        t_long = physics.contact_duration(cc.kn, m_max, min(cc.e_grain, cc.e_wall))
    steps = int(3 + 2.0 * t_long / dt) + 10
    lmp = new_lammps()
    try:
        run_template(lmp, "bed.lmp", system_variables(q, str(path),
                                                       floor=kind == "floor"))
        lmp.command(f"run {steps}")
        a = mobile_views(lmp)
        mob = np.flatnonzero(a["type"] == datafile.MOBILE)
        order = mob[np.argsort(a["id"][mob])]
        v, x, r = a["v"][order], a["x"][order], a["radius"][order]
    finally:
        lmp.close()
    if kind == "pair":
        v1, v2 = v[0::2] @ normal, v[1::2] @ normal
        sep = np.linalg.norm(x[1::2] - x[0::2], axis=1)
        assert np.all(sep > r[0::2] + r[1::2]), "a contact did not end"
        return (v2 - v1) / speed
    return v[:, 1] / speed
