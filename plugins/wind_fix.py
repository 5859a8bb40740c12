"""The wind fix: the LAMMPS callback that applies drag and lift from a wind profile
recomputed every N steps from the binned grain stress. The plugin's ``fix
saltation/step`` calls it (and applies the force in its kicks); on pair granular,
LAMMPS's ``fix external pf/callback`` does.

Per callback (every ``callback_interval`` steps) the compiled kernel of
``wind_kernels.py`` writes the fluid force of every mobile grain into the fix's force
buffer (re-applied at each step until the next callback) and adds the
x-forces, weighted by the steps they act, into slabs by height. Every
``wind_update_interval`` steps the grain stress of that interval updates the
profile:

    tau_new(y_k) = (1/A) sum_{grains above y_k} F_x      (time mean over the interval)
    tau <- tau + alpha (tau_new - tau),  alpha = 1 - exp(-N dt / wind_relaxation_time)
    u_tau(slab k) = u* sqrt(1 - tau(y_k) / (rho_a u*^2))   (0 where negative)

and the log law is integrated exactly slab by slab from the grain surface h_g
(docs/model.md (wind)). With no grain moving, tau = 0 and the profile is the log law.

Bed level h0 (``bed_rule``):
  * ``grain``:  h0 = h_g, the height where the solid fraction (smoothed over one
    D) falls below half its bed value.
  * ``letter``: the profile is integrated from h_g, and h0 is the lowest height
    where it reaches ``bed_wind_threshold`` u*; the wind is zero below h0. The
    origin of the log law is never moved up to h0.
Grains whose centre lies below h0 feel only still-air drag.

A Python exception inside a LAMMPS callback would be swallowed by ctypes, so the
callback records any (BaseException: KeyboardInterrupt and SystemExit too) in
``self.error`` (with the step), and the driver stops the run after the chunk. Signals
are not raised there at all: saltation/interrupt.py notes them for the driver.
"""
from __future__ import annotations

import ctypes
import math

import numpy as np

from saltation import datafile, fluid_forces, wind_profile
from saltation.grain_surface import grain_surface, solid_fraction, surface_of_grains
from saltation.parameters import ConfigError, depth, uses_plugin
from saltation.plugins import contact_plugin, wind_kernels


def _view(address, shape, ctype):
    """A numpy array over LAMMPS's memory at ``address`` (no copy)."""
    return np.ctypeslib.as_array(ctypes.cast(address, ctypes.POINTER(ctype)), shape=shape)


class Records:
    """Everything the wind fix records during a run, by group, with units: the one place
    the result file's series come from (as MDAnalysis keeps what an analysis produces in
    one documented ``results``). The run appends to lists; ``arrays`` gives numpy arrays.
    """
    UNITS = {
        "flux": {"time": "s", "q": "1 (q / (rho_s sqrt((s-1) g D^3)))", "vmax": "m/s"},
        "wind": {"time": "s", "u": "m/s", "tau_g": "Pa", "h0": "m", "h_grain": "m",
                 "tau_bed_ratio": "rho_a u*^2", "fluid_bed_ratio": "rho_a u*^2",
                 "clipped_fraction": "1", "u_5D": "m/s"},
    }
    NOTES = {
        "flux": "q~ = sum m v_x / (L_x T) / flux_scale, with the half-step velocity seen by "
                "the wind fix",
        "wind": "u at slab edges; tau_g (relaxed grain stress) at slab lower edges",
    }

    def __init__(self, nslab: int):
        self.flux = {name: [] for name in self.UNITS["flux"]}
        self.wind = {name: [] for name in self.UNITS["wind"]}
        # the profile series are rows: u on the nslab + 1 slab edges, tau_g on nslab edges
        self._columns = {("wind", "u"): nslab + 1, ("wind", "tau_g"): nslab}

    def groups(self) -> dict:
        return {"flux": self.flux, "wind": self.wind}

    def arrays(self) -> dict:
        """{group: {name: numpy array}}: rows for u and tau_g (empty ones keep their width)."""
        out = {}
        for group, series in self.groups().items():
            out[group] = {}
            for name, values in series.items():
                cols = self._columns.get((group, name))
                out[group][name] = (np.asarray(values).reshape(-1, cols) if cols else
                                    np.asarray(values, dtype=float))
        return out

    def restore(self, arrays: dict) -> None:
        """Go on from ``arrays()`` of records of the same slabs."""
        for group, series in self.groups().items():
            for name in series:
                values = arrays[group][name]
                series[name] = list(values) if values.ndim > 1 else values.tolist()


class WindFix:
    """State and callback of the wind fix. Construct, then ``register(lmp)``."""

    def __init__(self, p: dict, *, u_star: float, dt: float, lift: bool, lid_y: float,
                 record_flux_every: int, flux_scale: float, overlap_check: bool = True):
        self.p = p
        self.u_star = float(u_star)
        self.dt = float(dt)
        D = p["diameter"]
        self.D = D
        self.rho_a = p["air_density"]
        self.kappa = p["von_karman"]
        self.y0 = p["roughness"] * D
        self.dy = p["slab_height"] * D
        self.width = p["box_width"] * D
        # horizontal cross-section L_x T (2D) or L_x L_z (3D), m^2, of the stress and q~ alike
        self.dim = int(p["dimension"])
        self.area = self.width * depth(p)
        self.depth_3d = depth(p) if self.dim == 3 else 0.0  # the solid fraction's depth
        # the grain stress counts every grain, or only the moving ones (grain_stress)
        self.stress_speed_sq = p["settle_speed"] ** 2 if p["grain_stress"] == "moving" else 0.0
        self.lid_y = float(lid_y)
        self.nslab = int(math.ceil(self.lid_y / self.dy))
        self.law = fluid_forces.DRAG_LAWS[p["drag_law"]]
        self.lift_ratio = p["lift_ratio"] if lift else 0.0
        self.n_cb = int(p["callback_interval"])
        self.n_wind = int(p["wind_update_interval"])
        self.n_overlap = int(p["overlap_check_interval"])
        self.alpha = wind_profile.relaxation_fraction(self.n_wind * self.dt,
                                                      p["wind_relaxation_time"])
        self.threshold = p["bed_wind_threshold"] * self.u_star if p["bed_rule"] == "letter" else None
        self.flux_every = int(record_flux_every)
        # q~ is undefined without gravity (single-grain checks): recorded as NaN
        self.flux_norm = 1.0 / (self.area * flux_scale) if flux_scale > 0 else math.nan
        self.overlap_check = overlap_check
        self.mean_re = p["reynolds_diameter"] == "mean"

        n = self.nslab
        self.ut = np.full(n, self.u_star)
        self.ub = np.zeros(n)
        self.yl = np.zeros(n)
        self.tau = np.zeros(n)  # relaxed grain stress at slab lower edges (Pa)
        self.binned = np.zeros(n)
        self.weight = 0.0
        self.phi = np.zeros(n)
        self.origin = 0.0
        self.h0 = 0.0
        self.clipped = 0
        self._last_step = -1
        self._nlocal = -1
        self._lmp = None

        self.records = Records(n)
        self.n_callbacks = 0
        self.n_lid = 0
        self.max_overlap = 0.0
        self.max_overlap_step = -1
        self.max_overlap_pair = (-1, -1)  # grain ids
        self.error: tuple[int, str] | None = None  # (step, message)
        self.ranks = 1  # MPI ranks of the run (register reads them from LAMMPS)

    # -- checkpoints (saltation/checkpoint.py) --------------------------------------------
    _STATE_ARRAYS = ("ut", "ub", "yl", "tau", "binned", "phi")
    _STATE_SCALARS = ("weight", "origin", "h0", "clipped", "_last_step", "n_callbacks", "n_lid",
                      "max_overlap", "max_overlap_step")

    def state(self) -> dict:
        """Everything the fix carries from one step to the next, and its records."""
        arrays = {k: getattr(self, k).copy() for k in self._STATE_ARRAYS}
        for group, series in self.records.arrays().items():
            arrays.update({f"record.{group}.{name}": v for name, v in series.items()})
        scalars = {k: getattr(self, k) for k in self._STATE_SCALARS}
        scalars = {k: v.item() if isinstance(v, np.generic) else v for k, v in scalars.items()}
        scalars["max_overlap_pair"] = list(self.max_overlap_pair)
        return {"arrays": arrays, "scalars": scalars}

    def restore(self, state: dict) -> None:
        """Go on from ``state()`` of a fix built with the same parameters."""
        for k in self._STATE_ARRAYS:
            getattr(self, k)[:] = state["arrays"][k]
        arrays = state["arrays"]
        self.records.restore({group: {name: arrays[f"record.{group}.{name}"] for name in series}
                              for group, series in self.records.groups().items()})
        scalars = dict(state["scalars"])
        self.max_overlap_pair = tuple(scalars.pop("max_overlap_pair"))
        for k, v in scalars.items():
            setattr(self, k, v)

    # -- LAMMPS side ---------------------------------------------------------------------
    def register(self, lmp) -> None:
        """Register the callback on the fix that calls it: with the plugin its fix
        saltation/step "step" (which adds the force in its kicks), with pair granular
        LAMMPS's fix external "wind" (run.lmp makes the one or the other).

        The LAMMPS module's own wrapper builds three new ctypes array types and numpy
        arrays at every call (about 60 us, half the cost of a callback, measured in
        benchmarks/overhead.py). This one declares every pointer argument as a plain
        address (so ctypes builds no pointer objects either), keeps numpy views of tag,
        x and f and builds them anew only when LAMMPS hands over different arrays.
        """
        self._lmp = lmp
        self._ptrs = None
        # a run split over MPI ranks: each rank holds its own grains, and the fix reduces
        # what it needs of all of them (flux, fastest grain, lid, errors, overlap, grain
        # stress, solid fraction) with the plugin's allreduce, so that every rank computes
        # the same wind (docs/model.md, "One run on several ranks")
        self.ranks = int(lmp.extract_setting("world_size"))
        if self.ranks > 1 and not uses_plugin(self.p):
            raise ConfigError("a run on several MPI ranks needs the project's plugin "
                              "(pair_backend=plugin, contact_model normal or letter)")
        addr = ctypes.c_void_p
        read_addr = addr.from_address  # the data address a double** points to

        def raw(caller, step, nlocal, tag_ptr, x_pp, f_pp):
            try:
                key = (nlocal, tag_ptr, read_addr(x_pp).value, read_addr(f_pp).value)
                if key != self._ptrs:
                    self._ptrs = key
                    self._tag = _view(key[1], (nlocal,), lmp.c_tagint)
                    self._x = _view(key[2], (nlocal, 3), ctypes.c_double)
                    self._f = _view(key[3], (nlocal, 3), ctypes.c_double)
                    self._nlocal = -1  # arrays may have moved: refresh v, radius, mass too
            except BaseException as exc:  # noqa: BLE001 - ctypes would swallow it
                self.error = (int(step), f"{type(exc).__name__} in the wind fix: {exc}")
                return
            self.callback(caller, step, nlocal, self._tag, self._x, self._f)

        # the caller object must not be NULL (LAMMPS then counts the callback as unset)
        func_type = ctypes.CFUNCTYPE(None, ctypes.py_object, lmp.c_bigint, ctypes.c_int, addr,
                                     addr, addr)
        self._cfunc = func_type(raw)
        # LAMMPS holds only the bare function pointer: the fix (and with it _cfunc) must
        # live as long as this LAMMPS instance, or a later callback jumps into freed memory
        lmp._saltation_wind_fix = self
        if uses_plugin(self.p):
            contact_plugin.set_wind_callback(lmp, "step", self._cfunc)
        else:
            # a fresh handle of the C function, so that its argument types can be ours
            setter = lmp.lib["lammps_set_fix_external_callback"]
            setter.argtypes = [addr, ctypes.c_char_p, func_type, ctypes.py_object]
            setter.restype = None
            from lammps.core import ExceptionCheck

            with ExceptionCheck(lmp):  # a wrong fix id is an error here, not later
                setter(lmp.lmp, b"wind", self._cfunc, None)
        # the project's pair style records the deepest contact of every step itself: read
        # that record instead of searching all pairs here (pair granular has none)
        self._overlap_record = contact_plugin.overlap_record(lmp)

    def callback(self, caller, step, nlocal, tag, x, f):
        if self.error is not None and self.ranks == 1:
            f[:] = 0.0
            return
        try:
            self._callback(int(step), int(nlocal), tag, x, f)
        except BaseException as exc:  # noqa: BLE001 - ctypes would swallow even SystemExit
            f[:] = 0.0
            self.error = (int(step), f"{type(exc).__name__} in the wind fix: {exc}")

    def _refresh_views(self, nlocal):
        """Views of LAMMPS's per-atom arrays. LAMMPS re-sorts atoms in place, so views
        stay valid; they are taken anew at every run setup, when arrays may move."""
        np_ = self._lmp.numpy
        self._v = np_.extract_atom("v")[:nlocal]
        self._radius = np_.extract_atom("radius")[:nlocal]
        self._mass = np_.extract_atom("rmass")[:nlocal]
        self._types = np_.extract_atom("type")[:nlocal]
        self._nlocal = nlocal
        self._re_visc = np.full(nlocal, self.p["air_viscosity"] / (self.rho_a * self.D))
        rmax = float(self._radius.max()) if nlocal else 0.5 * self.D
        ncell_x = max(int(self.width / (2.0 * rmax)), 1)
        self._cell = self.width / ncell_x  # >= the largest diameter
        self._head = np.full(ncell_x * int(self.lid_y / self._cell + 2), -1, dtype=np.int64)
        self._nxt = np.empty(nlocal, dtype=np.int64)
        self._cidx = np.empty(nlocal, dtype=np.int64)
        self._work = np.empty((4, nlocal))  # apply_fluid_forces' scratch

    def _callback(self, step, nlocal, tag, x, f):
        repeat = step == self._last_step  # LAMMPS also calls at every run setup
        if repeat or self._last_step < 0 or nlocal != self._nlocal:
            self._refresh_views(nlocal)
        v, radius, mass, types = self._v, self._radius, self._mass, self._types
        if self._last_step < 0:
            self.update_profile(x, radius, nlocal, first=True)
        self._last_step = step
        if self.mean_re:
            re_visc = self._re_visc
        else:
            re_visc = self.p["air_viscosity"] / (self.rho_a * 2.0 * radius)
        weight = 0.0 if repeat else float(self.n_cb)
        moving = self.stress_speed_sq > 0.0  # grain_stress = moving: binned below
        if self.error is not None:  # several ranks: no forces, but every reduction goes on
            f[:] = 0.0
            px, vmax, bad, lid = 0.0, 0.0, -1, 0
        else:
            px, vmax, bad, lid = wind_kernels.apply_fluid_forces(
                x, v, radius, mass, types, 1, f, re_visc, self.rho_a, self.law,
                self.lift_ratio, self.ut, self.ub, self.yl, self.origin, self.y0, self.h0,
                self.kappa, self.dy, self.binned, 0.0 if moving else weight, self.lid_y,
                self._work, self.dim)
        if moving and bad < 0:
            wind_kernels.bin_moving_drag(x, v, types, 1, f, self.dy, self.binned, weight,
                                         self.stress_speed_sq)
        if bad >= 0:
            self.error = (step, f"grain {int(tag[bad])} has a non-finite position or velocity "
                                f"(x={x[bad, 0]:.4g} m, y={x[bad, 1]:.4g} m, v={v[bad, 0]:.4g},"
                                f"{v[bad, 1]:.4g} m/s): the time step is too large for the contact "
                                f"stiffness (lower dt_fraction or raise contact_time)")
            if self.ranks == 1:
                return
        if self.ranks > 1:  # every rank at every callback: the lid, an error, the fastest
            vmax, lid = self._agree(step, vmax, lid)
        if repeat:
            return
        self.weight += weight
        self.n_callbacks += 1
        self.n_lid += lid
        if self.overlap_check and step % self.n_overlap < self.n_cb:
            rec = self._overlap_record
            if rec is not None:  # the deepest contact of any step so far (the plugin's)
                ov, pair, at = float(rec[0]), (int(rec[1]), int(rec[2])), int(rec[3])
            else:  # the deepest contact now, from a search of all pairs
                ov, i, j = self.largest_overlap(x, radius, nlocal)
                pair, at = (int(tag[i]), int(tag[j])), step
            if self.ranks > 1:  # the deepest of every rank's, with its pair and step
                ov, pair, at = self._deepest(ov, pair, at)
            if ov > self.max_overlap:
                self.max_overlap = ov
                self.max_overlap_step = at
                self.max_overlap_pair = pair
            if ov > self.p["overlap_abort"]:
                self.error = (step, f"runaway overlap: grains {pair[0]} and {pair[1]} "
                                    f"overlap by {ov:.2f} of their mean diameter: contacts too "
                                    f"soft for the impact speed or time step too large (lower "
                                    f"contact_time or dt_fraction)")
                if self.ranks == 1:
                    return
        if step % self.flux_every == 0:
            if self.ranks > 1:
                px = float(contact_plugin.allreduce(self._lmp, np.array([px]), "sum")[0])
            flux = self.records.flux
            flux["time"].append(step * self.dt)
            flux["q"].append(px * self.flux_norm)
            flux["vmax"].append(vmax)
        if step % self.n_wind == 0 and self.weight > 0:
            self.update_profile(x, radius, nlocal)
            self.record_profile(step * self.dt)

    def _agree(self, step, vmax, lid):
        """Several ranks: the fastest grain and the lid contact over all ranks, and an
        error on any rank made every rank's (so that all stop at the same chunk)."""
        v = contact_plugin.allreduce(self._lmp, np.array(
            [vmax, float(lid), 0.0 if self.error is None else 1.0]), "max")
        if v[2] > 0.0 and self.error is None:
            self.error = (step, "a grain on another MPI rank went wrong (that rank's message "
                                "names it, in the LAMMPS log and on its standard error)")
        return float(v[0]), int(v[1])

    def _deepest(self, ov, pair, at):
        """Several ranks: the deepest overlap of all ranks', with its pair and step."""
        top = float(contact_plugin.allreduce(self._lmp, np.array([ov]), "max")[0])
        mine = np.array([*pair, at], dtype=float) if ov == top else np.full(3, -1.0)
        who = contact_plugin.allreduce(self._lmp, mine, "max")
        return top, (int(who[0]), int(who[1])), int(who[2])

    def largest_overlap(self, x, radius, nlocal):
        """(overlap / mean diameter, i, j) of the most overlapping pair, with the fix's
        cell-list work arrays (set at the first callback)."""
        return wind_kernels.max_overlap(x, radius, nlocal, self.width, self._cell, self._head,
                                        self._nxt, self._cidx, self.depth_3d, self._types,
                                        datafile.FLOOR)

    # -- the profile ---------------------------------------------------------------------
    def update_profile(self, x, radius, nlocal, first=False):
        """Relax the grain stress towards the last interval's mean and rebuild the profile."""
        mode = self.p["wind_mode"]
        if not first and mode == "feedback":
            if self.ranks > 1:  # every rank's grains' drag
                contact_plugin.allreduce(self._lmp, self.binned, "sum")
            tau_new = wind_profile.grain_stress_at_edges(self.binned, self.weight, self.area)
            self.tau += self.alpha * (tau_new - self.tau)
        self.binned[:] = 0.0
        self.weight = 0.0
        if mode == "uniform":
            # u = u* everywhere: ut = 0 and ub = u*, origin far below so that y >= origin + y0
            self.origin = -1.0
            self.h0 = -1.0
            self.ut[:] = 0.0
            self.ub[:] = self.u_star
            self.yl[:] = 0.0
            return
        if self.ranks > 1:  # the solid fraction of every rank's grains, then its surface
            solid_fraction(np.ascontiguousarray(x[:nlocal, 1]), radius, nlocal, self.dy,
                           self.width, self.phi, self.depth_3d)
            contact_plugin.allreduce(self._lmp, self.phi, "sum")
            self.origin = grain_surface(self.phi, self.dy, self.D)
        else:
            self.origin = surface_of_grains(x[:nlocal, 1], radius, self.dy, self.width,
                                            self.D, self.phi, self.depth_3d)
        self.clipped = wind_profile.integrate_profile(self.tau, self.u_star, self.rho_a,
                                                      self.kappa, self.y0, self.origin, self.dy,
                                                      self.ut, self.ub, self.yl)
        if self.threshold is None:
            self.h0 = self.origin
        else:
            self.h0 = wind_profile.wind_threshold_height(self.threshold, self.ut, self.ub,
                                                         self.yl, self.origin, self.y0,
                                                         self.kappa, self.dy)

    def wind_speed(self, y):
        """Wind speed (m/s) of the current profile at heights y (m)."""
        y = np.atleast_1d(np.asarray(y, dtype=float))
        return wind_profile.winds_at(y, self.ut, self.ub, self.yl, self.origin, self.y0,
                                     self.h0, self.kappa, self.dy, np.empty_like(y))

    def edges(self):
        return np.arange(self.nslab + 1) * self.dy

    def record_profile(self, t):
        wind = self.records.wind
        wind["time"].append(t)
        wind["u"].append(self.wind_speed(self.edges()).astype(np.float32))
        wind["tau_g"].append(self.tau.astype(np.float32))
        wind["h0"].append(self.h0)
        wind["h_grain"].append(self.origin)
        kb = min(max(int(self.h0 / self.dy), 0), self.nslab - 1)
        wind["tau_bed_ratio"].append(self.tau[kb] / (self.rho_a * self.u_star**2))
        wind["fluid_bed_ratio"].append((self.ut[kb] / self.u_star) ** 2)
        above = np.arange(self.nslab) * self.dy >= self.origin
        wind["clipped_fraction"].append(self.clipped / max(int(above.sum()), 1))
        wind["u_5D"].append(float(self.wind_speed(self.h0 + 5.0 * self.D)[0]))
