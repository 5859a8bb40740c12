"""Height profiles of a run: grain concentration and flux density from the dump
(MDAnalysis), wind, grain stress and momentum transfer from the HDF5 result.

Heights are measured from the bed level h0 that the wind fix recorded at the
time of each frame (the profile update nearest in time), so a bed that erodes
or grows does not smear the profiles.
"""
from __future__ import annotations

import numpy as np
from MDAnalysis.analysis.base import AnalysisBase

from saltation.grain_surface import solid_fraction
from saltation.parameters import depth


class GrainProfiles(AnalysisBase):
    """Time-averaged profiles of the grains in a dump, against height above the bed.

    Parameters
    ----------
    universe : MDAnalysis Universe of a run's dump (``analysis.dump.open_dump``).
    edges : slab edges (m) relative to the bed level, increasing, evenly spaced.
    width : box length L_x (m).
    depth : depth of the area of the flux q (m): the 2D system's thickness T, or the
        spanwise width L_z of a 3D box.
    three_d : the dump is of a 3D run: the solid fraction is of balls over L_x L_z dy.
    bed_level : float, or (times (s), levels (m)) arrays: h0 at each frame is the level
        recorded nearest in time.

    After ``run()``, ``results`` holds (per slab, at ``results.heights``, the slab
    centres relative to h0):
      * ``concentration``: solid fraction, exact per grain (2D: area fraction of the
        discs; 3D: volume fraction of the balls);
      * ``flux_density``: sum m v_x / (L_x T dy) over grains centred in the slab, with T
        the depth of the 2D box (system_thickness D, as in the flux q): kg/(m^2 s); its
        integral over height is q (kg/(m s));
      * ``n_frames``.
    """

    def __init__(self, universe, edges, width, depth, bed_level=0.0, three_d=False, **kwargs):
        super().__init__(universe.trajectory, **kwargs)
        edges = np.asarray(edges, dtype=float)
        steps = np.diff(edges)
        if edges.ndim != 1 or edges.size < 2 or np.any(steps <= 0) or \
                not np.allclose(steps, steps[0], rtol=1e-9):
            raise ValueError("edges must be at least two evenly spaced increasing heights")
        if not width > 0 or not depth > 0:
            raise ValueError(f"the box width and depth must be > 0 m, got {width}, {depth}")
        self._u = universe
        self.edges = edges
        self.dy = float(steps[0])
        self.width = float(width)
        self.depth = float(depth)
        self._ball_depth = self.depth if three_d else 0.0  # solid_fraction's 3D switch
        if np.ndim(bed_level) == 0:
            self._levels = (np.zeros(1), np.full(1, float(bed_level)))
        else:
            t, h = (np.asarray(a, dtype=float) for a in bed_level)
            if t.size == 0 or t.shape != h.shape:
                raise ValueError("bed_level needs matching, non-empty times and levels")
            self._levels = (t, h)

    def level_at(self, time):
        t, h = self._levels
        return float(h[int(np.argmin(np.abs(t - time)))])

    def _prepare(self):
        n = self.edges.size - 1
        self._phi_sum = np.zeros(n)
        self._q_sum = np.zeros(n)
        self._phi = np.zeros(n)

    def _single_frame(self):
        ts = self._ts
        y = ts.positions[:, 1].astype(np.float64) - self.level_at(ts.time) - self.edges[0]
        r = 0.5 * np.asarray(ts.data["diameter"], dtype=np.float64)
        m = np.asarray(ts.data["mass"], dtype=np.float64)
        vx = ts.velocities[:, 0].astype(np.float64)
        keep = (y + r > 0.0) & (y - r < self.edges[-1] - self.edges[0])
        solid_fraction(y[keep], r[keep], int(keep.sum()), self.dy, self.width, self._phi,
                       self._ball_depth)
        self._phi_sum += self._phi
        k = np.floor(y / self.dy).astype(int)
        inside = (k >= 0) & (k < self._q_sum.size)
        np.add.at(self._q_sum, k[inside], m[inside] * vx[inside])

    def _conclude(self):
        n = max(self.n_frames, 1)
        self.results.heights = 0.5 * (self.edges[1:] + self.edges[:-1])
        self.results.concentration = self._phi_sum / n
        self.results.flux_density = self._q_sum / (n * self.width * self.depth * self.dy)
        self.results.n_frames = self.n_frames


def wind_profiles(h5, t_from):
    """Mean wind u(y) and grain stress tau_g(y) after ``t_from`` (s), from a run's HDF5.

    Returns heights above the bed (m, mean h0 subtracted per record, on the slab edges
    of the run), u (m/s), tau_g (Pa) and the momentum transfer per volume
    f = -d tau_g / dy (N/m^3) at the slab centres, and the number of records used.
    """
    t = h5["wind/time"][:]
    sel = t >= t_from
    if not sel.any():
        sel = np.ones_like(t, dtype=bool)
    y = h5["wind/heights"][:]
    h0 = h5["wind/h0"][:][sel]
    origin = float(np.mean(h5["wind/h_grain"][:][sel]))
    u = h5["wind/u"][:][sel].astype(np.float64)
    tau = h5["wind/tau_g"][:][sel].astype(np.float64)
    # re-express every record on heights above its own h0, on the common grid y - mean(h0)
    ref = float(np.mean(h0))
    grid = y - ref
    u_rel = np.array([np.interp(grid, y - h, ui, left=0.0, right=ui[-1])
                      for h, ui in zip(h0, u)])
    tau_rel = np.array([np.interp(grid[:-1], y[:-1] - h, ti, left=ti[0], right=0.0)
                        for h, ti in zip(h0, tau)])
    tau_mean = tau_rel.mean(axis=0)
    dy = float(y[1] - y[0])
    f = -np.diff(tau_mean) / dy
    return {"heights": grid, "u": u_rel.mean(axis=0), "tau_heights": grid[:-1],
            "tau_g": tau_mean, "f_heights": 0.5 * (grid[1:-1] + grid[:-2]), "f": f,
            "n_records": int(sel.sum()), "h0_mean": ref, "origin_mean": origin}


def steady_profiles(h5_path, profile_top=40.0, profile_bottom=-5.0, slab=0.5):
    """The profiles of a run in the steady state: (groups, attrs).

    The steady state is the second half of the simulated time (the rule of
    ``results.saturated_flux``). Grain profiles (from the dump, when the run wrote one)
    span profile_bottom..profile_top diameters around h0 in slabs of ``slab`` D; the wind,
    the grain stress and the momentum transfer come from the HDF5 result."""
    from saltation.analysis.run.dump import flux, open_dump, read_dump
    from saltation.readers import read_result

    wind = ["wind/time", "wind/heights", "wind/h0", "wind/h_grain", "wind/u", "wind/tau_g"]
    numbers = ["duration_simulated", "diameter", "dt", "box_width", "flux_scale", "air_density",
               "u_star", "theta"]
    h5 = read_result(h5_path, wind, numbers + ["scene", "seed"], finite=wind + numbers,
                     nonempty=["wind/time"])
    a = h5.attrs
    t_from = 0.5 * float(a["duration_simulated"])
    w = wind_profiles(h5, t_from)
    levels = (h5["wind/time"], h5["wind/h0"])
    D, dt = float(a["diameter"]), float(a["dt"])
    groups = {"grain_heights": np.zeros(0), "concentration": np.zeros(0),
              "flux_density": np.zeros(0), "q_dump_time": np.zeros(0), "q_dump": np.zeros(0)}
    n_frames = 0
    dump = a.get("dump", "none")
    if dump != "none":
        u = open_dump(dump, dt)
        edges = np.arange(profile_bottom, profile_top + 0.5 * slab, slab) * D
        times = np.asarray(u.trajectory.dump_index.steps) * dt  # (no frame parsed for it)
        first = int(np.searchsorted(times, t_from))
        thickness = depth(a)  # the wind fix's T, or L_z in 3D (m)
        prof = GrainProfiles(u, edges, float(a["box_width"]) * D, thickness, bed_level=levels,
                             three_d=int(a.get("dimension", 2)) == 3)
        prof.run(start=min(first, len(times) - 1))
        fr = read_dump(dump, dt)
        groups.update(grain_heights=prof.results.heights,
                      concentration=prof.results.concentration,
                      flux_density=prof.results.flux_density, q_dump_time=fr.time,
                      q_dump=flux(fr, thickness, float(a["flux_scale"])))
        n_frames = int(prof.results.n_frames)
    groups.update(wind_heights=w["heights"], u=w["u"], tau_heights=w["tau_heights"],
                  tau_g=w["tau_g"], f_heights=w["f_heights"], f=w["f"])
    attrs = {k: a[k] for k in ("theta", "u_star", "scene", "seed", "diameter")}
    attrs.update(rho_a_u_star2=float(a["air_density"]) * float(a["u_star"]) ** 2,
                 steady_from=t_from, n_frames=n_frames, n_wind_records=w["n_records"],
                 h0_mean=w["h0_mean"], origin_mean=w["origin_mean"], source=str(h5_path),
                 units=("heights m above h0; concentration area fraction; flux_density "
                        "kg/(m^2 s); u m/s; tau_g Pa; f N/m^3; q_dump dimensionless"))
    return groups, attrs


def analyse_run(h5_path, out, profile_top=40.0, profile_bottom=-5.0, slab=0.5):
    """Per-run analysis: ``steady_profiles`` and the flux from the dump, written to ``out``
    (HDF5, atomically)."""
    from saltation.output import write_h5

    groups, attrs = steady_profiles(h5_path, profile_top, profile_bottom, slab)
    write_h5(out, attrs, {"/": groups})


def _rounded(x, digits=5):
    """A list of floats with ``digits`` significant digits (records stay small)."""
    return [float(f"{v:.{digits}g}") for v in np.asarray(x, dtype=float)]


def record_profiles(h5_path) -> dict:
    """``steady_profiles`` as the lists a flux record keeps (docs/model.md, "What a run
    measures"): heights in D above the bed level h0; the grains' solid fraction and flux
    density (empty without a dump), the wind over u*, the grain stress and the momentum
    transfer over rho_a u*^2 (per D of height)."""
    g, a = steady_profiles(h5_path)
    D, stress = float(a["diameter"]), float(a["rho_a_u_star2"])
    return {"steady_from_s": float(a["steady_from"]), "dump_frames": int(a["n_frames"]),
            "grain_heights_D": _rounded(g["grain_heights"] / D),
            "concentration": _rounded(g["concentration"]),
            "flux_density_kg_m2_s": _rounded(g["flux_density"]),
            "wind_heights_D": _rounded(g["wind_heights"] / D),
            "u_over_u_star": _rounded(g["u"] / float(a["u_star"])),
            "tau_heights_D": _rounded(g["tau_heights"] / D),
            "tau_g_over_stress": _rounded(g["tau_g"] / stress),
            "f_heights_D": _rounded(g["f_heights"] / D),
            "f_D_over_stress": _rounded(g["f"] * D / stress)}


def bed_series(t, h_grain, h0, diameter: float, every: float = 0.1) -> dict:
    """The grain surface h_g and the bed level h0 (in D) about every ``every`` s (pure; a
    run's wind series): whether a strong wind empties the bed shows in h_g against time."""
    t = np.asarray(t, dtype=float)
    if t.size == 0:
        return {"time_s": [], "h_grain_D": [], "h0_D": []}
    # the first update at or after each multiple of ``every`` (up to round-off in the sum)
    targets = t[0] + every * np.arange(int(np.floor((t[-1] - t[0]) / every + 1e-6)) + 1)
    picks = np.unique(np.searchsorted(t, targets - 1e-6 * every))
    picks = picks[picks < t.size]
    return {"time_s": _rounded(t[picks], 6),
            "h_grain_D": _rounded(np.asarray(h_grain)[picks] / diameter),
            "h0_D": _rounded(np.asarray(h0)[picks] / diameter)}
