"""One saltation run: a bed, a Shields number, a scene -> an HDF5 result and a dump.

Everything is checked before LAMMPS starts (``check_run``): bad input raises
ConfigError and writes nothing. A run that goes numerically wrong raises
RunError naming the step, the grain and the likely cause.
"""
from __future__ import annotations

import contextlib
import gc
import math
import os
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from saltation import checkpoint, datafile, parameters, physics, readers
from saltation.atomic import exclusive_lock, partial_path, write_text
from saltation.checkpoint import LoopState
from saltation.interrupt import watch_signals
from saltation.grain_surface import surface_of_grains
from saltation.lammps_driver import new_lammps, run_template
from saltation.parameters import ConfigError
from saltation.plugins.wind_fix import WindFix
from saltation.progress import Progress
from saltation.scenes import (SCENES, choose_perturbed, lift_clear, release_positions,
                              surface_grains)
from saltation.statistics import run_saturated_flux
from saltation.stopping import flux_known, flux_threshold, last_active_time, transport_died
from saltation.system import mobile_views, system_variables


class RunError(RuntimeError):
    """The run went numerically wrong; the message names step, grain and likely cause."""


@dataclass
class RunSpec:
    bed: Path
    theta: float
    u_star: float
    scene: str
    duration: float
    seed: int
    out: Path
    p: dict
    dump: bool = True
    final_state: Path | None = None
    release: bool = True  # False for a continuation run (the bed is a saltating state)
    floor: bool = True  # the bed has floor grains
    checkpoint_interval: float = checkpoint.DEFAULT_INTERVAL  # s of physical time; 0: none
    # the last checkpoint of ``out`` to go on from (check_run(resume=True) found it)
    resume_from: checkpoint.Checkpoint | None = None
    restart: Path | None = None  # a LAMMPS restart of the bed (continuations), read instead
    ranks: int = 1  # MPI ranks of the run (saltation/mpi.py)


def restart_of(data_file) -> Path:
    """The LAMMPS restart written beside a --final-state data file: the same grains, with
    the friction variant's contact history, which a data file cannot hold."""
    data_file = Path(data_file)
    return data_file.with_name(data_file.name + ".restart")


def check_run(bed, scene, duration, seed, out, theta=None, u_star=None, overrides=None,
              dump=True, final_state=None, release=True, checkpoint_interval=None,
              resume=False, ranks=1) -> RunSpec:
    """Validate every input of a run; raise ConfigError with one clear message."""
    p = parameters.resolve(overrides)
    if (theta is None) == (u_star is None):
        raise ConfigError("give exactly one of --theta (Shields number) or --u-star (m/s)")
    if theta is not None and not p["gravity"] > 0:
        raise ConfigError("gravity = 0: a Shields number needs gravity > 0 (it divides by "
                          "g); drive a run without gravity by --u-star")
    if theta is not None:
        theta = float(theta)
        if not (math.isfinite(theta) and theta > 0):
            raise ConfigError(f"the Shields number theta must be > 0, got {theta}")
        u_star = physics.u_star_from_theta(theta, p)
    else:
        u_star = float(u_star)
        if not (math.isfinite(u_star) and u_star > 0):
            raise ConfigError(f"the shear velocity u* must be > 0 m/s, got {u_star}")
        theta = physics.theta_from_u_star(u_star, p)
    if scene not in SCENES:
        raise ConfigError(f"unknown scene {scene!r}: choose one of {', '.join(SCENES)}")
    if scene == "perturb" and p["dimension"] == 3:
        raise ConfigError("the perturb scene lifts the topmost grain of each column along x; "
                          "its 3D form (columns over x and z) is not written yet: run plain or "
                          "lift in 3D")
    duration = float(duration)
    if not (math.isfinite(duration) and duration > 0):
        raise ConfigError(f"the duration must be > 0 s, got {duration}")
    n_cb = p["callback_interval"]
    if p["wind_update_interval"] % n_cb:
        raise ConfigError(f"wind_update_interval ({p['wind_update_interval']} steps) must be a "
                          f"multiple of callback_interval ({n_cb} steps)")
    _check_intervals(p, duration)
    bed = Path(bed)
    if bed.is_dir():
        raise ConfigError(f"the bed {bed} is a folder: give its data file, e.g. "
                          f"{bed / 'bed_seed1.data'}")
    if not bed.is_file():
        raise ConfigError(f"bed file {bed} does not exist: make one with "
                          f"`saltation bed --seed 1 --out {bed}`")
    bed_data = readers.read_bed(bed)
    head = bed_data["header"]
    n_mobile = head["types"].get(datafile.MOBILE, 0)
    if n_mobile != p["n_grains"]:
        raise ConfigError(f"bed file {bed} has {n_mobile} mobile grains but n_grains = "
                          f"{p['n_grains']}: use a bed made with the same n_grains")
    width = p["box_width"] * p["diameter"]
    if head["xhi"] is None or not math.isclose(head["xhi"] - head["xlo"], width, rel_tol=1e-6):
        raise ConfigError(f"bed file {bed} is {(head['xhi'] or 0) - (head['xlo'] or 0):.6g} m "
                          f"wide but box_width * diameter = {width:.6g} m: use a bed made with "
                          "the same box_width and diameter")
    flat = bool((bed_data["atoms"]["z"] == 0.0).all())
    if p["dimension"] == 2 and not flat:
        raise ConfigError(f"bed file {bed} holds grains off the plane z = 0 (a 3D bed): run "
                          "it with --set dimension=3 and its box_depth, or make a 2D bed")
    if p["dimension"] == 3:
        depth = p["box_depth"] * p["diameter"]
        have = (head["zhi"] or 0.0) - (head["zlo"] or 0.0)
        if flat or not math.isclose(have, depth, rel_tol=1e-6):
            raise ConfigError(f"bed file {bed} is {'a 2D bed' if flat else f'{have:.6g} m deep'}"
                              f" but this 3D run needs box_depth * diameter = {depth:.6g} m: "
                              "make a bed with `saltation bed --set dimension=3 --set "
                              f"box_depth={p['box_depth']:g}`")
    readers.check_bed_made_with(bed, bed_data["atoms"], p)
    if parameters.uses_plugin(p):
        from saltation.plugins import contact_plugin

        contact_plugin.library()  # built now if missing: a failure is one line, exit 2
    out = Path(out)
    if out.name == ".h5":
        raise ConfigError(f"the output file {out} has no name before its .h5: give one, "
                          "e.g. --out results/run.h5")
    if out.suffix != ".h5":
        raise ConfigError(f"the output file must end in .h5, got {out}")
    from saltation import mpi

    if mpi.size() > 1 and not mpi.is_child():
        raise ConfigError(f"this run was started on {mpi.size()} MPI ranks by hand: give "
                          f"`saltation run --ranks {mpi.size()}` instead (it starts them, "
                          "and only one of them writes the outputs)")
    mpi.check_ranks(int(ranks), p)
    if ranks > 1 and scene == "perturb":
        raise ConfigError("--ranks: the perturb scene moves grains from one rank's view; it "
                          "runs on one rank so far")
    if not mpi.is_child():  # (the ranks' command checked the outputs once, for all)
        _check_outputs(bed, out, _dumps(dump, p), Path(final_state) if final_state else None,
                       release)
        _check_space(out, p, duration, _dumps(dump, p))
    seed = parameters.check_seed(seed)
    if release:
        _check_release(bed_data["atoms"], p)
    if checkpoint_interval is None:
        checkpoint_interval = checkpoint.DEFAULT_INTERVAL
    checkpoint_interval = float(checkpoint_interval)
    if not (math.isfinite(checkpoint_interval) and checkpoint_interval >= 0):
        raise ConfigError(f"the checkpoint interval must be >= 0 s (0: no checkpoints), got "
                          f"{checkpoint_interval}")
    restart = None
    if not release:  # a continuation: the bed's restart and wind state, checked now
        if restart_of(bed).exists():
            restart = readers.check_restart(restart_of(bed), "bed's restart")
        if wind_state_path(bed).exists():
            readers.read_wind_state(wind_state_path(bed))
        elif p["wind_mode"] == "feedback":
            import sys

            print(f"saltation: warning: no wind state {wind_state_path(bed)} beside the bed: "
                  "the wind starts from the log law, not from the grain stress of the run "
                  "that left the bed", file=sys.stderr)
    spec = RunSpec(bed=bed, theta=theta, u_star=u_star, scene=scene, duration=duration,
                   seed=int(seed), out=out, p=p, dump=dump,
                   final_state=Path(final_state) if final_state else None,
                   release=bool(release), floor=head["types"].get(datafile.FLOOR, 0) > 0,
                   checkpoint_interval=checkpoint_interval, restart=restart,
                   ranks=int(ranks))
    if resume:  # a checkpoint of another run is an error now, not later
        spec.resume_from = checkpoint.latest(spec)
        _check_resume_duration(spec)
    return spec


def _check_intervals(p: dict, duration: float) -> None:
    """The callback interval must fit in the run (else the run would be stretched to one
    callback, or never end), and intervals in seconds must be at least one callback (the
    flux is sampled at callbacks: a shorter interval would be stored but not used)."""
    dt = physics.contact_coefficients(p).dt
    steps = duration / dt
    if steps > 1e11:
        raise ConfigError(f"{duration:g} s at a step of {dt:.3g} s is {steps:.3g} steps: "
                          "far beyond any run (raise contact_time or dt_fraction, or shorten "
                          "the duration)")
    callback = p["callback_interval"] * dt
    if callback > duration:  # (a run shorter than a wind update is one on the log law)
        raise ConfigError(f"callback_interval = {p['callback_interval']} steps is "
                          f"{callback:.4g} s, longer than the run's {duration:g} s, which "
                          "is a whole number of callbacks: lower it or run longer")
    for name in ("flux_interval", "check_interval"):
        if p[name] < callback * (1 - 1e-9):
            raise ConfigError(f"{name} = {p[name]:g} s is shorter than one callback "
                              f"(callback_interval x dt = {callback:.4g} s), where the flux "
                              f"is sampled: raise it to at least {callback:.4g} s")
    if 0 < p["dump_interval"] < p["flux_interval"] * (1 - 1e-9):
        raise ConfigError(f"dump_interval = {p['dump_interval']:g} s is shorter than "
                          f"flux_interval = {p['flux_interval']:g} s, of which it is a multiple: "
                          "raise it (0: no dump)")


def _dumps(dump: bool, p: dict) -> bool:
    return bool(dump) and p["dump_interval"] > 0


def output_files(out, dump=True, final_state=None) -> dict:
    """Every file a run writes, by what it is: all are written under their partial names
    and moved into place together once the run succeeded, in this order: the result
    last (a result file means the rest are in place), a final state after its companions
    (as a bed after its sidecar)."""
    out = Path(out)
    files = {"final state's sidecar": final_state and datafile.sidecar(final_state),
             "final state's restart": final_state and restart_of(final_state),
             "final wind state": final_state and wind_state_path(final_state),
             "final state": final_state, "LAMMPS log": out.with_suffix(".lammps.log"),
             "dump": out.with_suffix(".dump") if dump else None, "result": out}
    return {what: Path(path) for what, path in files.items() if path}


def _check_outputs(bed, out, dump, final_state, release) -> None:
    """No output may be an input or another output, and the file system must take every
    name the run writes (the partial names and the checkpoints' are the longest)."""
    files = output_files(out, dump, final_state)
    inputs = {"bed": bed}
    if not release:
        inputs.update({"bed's restart": restart_of(bed), "bed's wind state":
                       wind_state_path(bed)})
    seen = {Path(path).resolve(): what for what, path in inputs.items()}
    for what, path in files.items():
        other = seen.get(path.resolve())
        if other is not None:
            flag = "--final-state" if what.startswith("final") else "--out"
            raise ConfigError(f"the run's {what} {path} is also its {other}: it would be "
                              f"overwritten; choose another {flag}")
        seen[path.resolve()] = what
    for what, path in reversed(files.items()):  # the result first, then the dump, ...
        # (".previous", which the earlier output is moved aside to, is the longest tail)
        parameters.check_writable(path, what, tail=".previous")
    # the longest name a checkpoint takes: stepN.restart.partial, N up to 10^12 steps
    parameters.check_writable(checkpoint.directory(out) / f"step{10 ** 12}.restart",
                              "checkpoint", tail=".partial")


# bytes per grain of one dump frame (id, type and eight numbers at 9 significant digits)
# and of one checkpoint (a LAMMPS restart with contact history, and the fix's records)
_DUMP_BYTES_PER_GRAIN = 140
_CHECKPOINT_BYTES_PER_GRAIN = 600


def _check_space(out, p, duration, dump) -> None:
    """A run whose outputs would not fit is refused before it starts (LAMMPS may crash
    when the disk fills up under its dump). Estimated from the grains and frames."""
    import shutil

    frames = int(duration / p["dump_interval"]) + 2 if dump else 0
    n = p["n_grains"]
    need = n * (frames * _DUMP_BYTES_PER_GRAIN + 2 * _CHECKPOINT_BYTES_PER_GRAIN) \
        + 40 * duration / p["flux_interval"] + (1 << 20)
    folder = Path(out).resolve().parent
    while not folder.exists():
        folder = folder.parent
    free = shutil.disk_usage(folder).free
    if free < 1.2 * need:
        raise ConfigError(f"the run's outputs need about {need / 1e6:.0f} MB in {folder}, "
                          f"which has {free / 1e6:.0f} MB free: free some space, write "
                          "elsewhere (--out), or dump less (--no-dump, --set "
                          "dump_interval=...)")


def _check_resume_duration(spec: RunSpec) -> None:
    """A checkpoint may be resumed with a longer duration, or a shorter one that still
    ends after it; past its own end the run would never advance and its result would claim
    the checkpoint's longer time (a lifetime record would call it alive at the shorter
    cap). Refuse that case with what to do."""
    cp = spec.resume_from
    if cp is None:
        return
    dt = physics.contact_coefficients(spec.p).dt
    total = schedule(spec, dt).total
    if cp.step > total:
        at = math.ceil(cp.step * dt * 1e4) / 1e4  # s, up to 0.1 ms (a whole callback step)
        raise ConfigError(
            f"the checkpoint in {checkpoint.directory(spec.out)} is at t = {at:g} s, past the "
            f"duration of {spec.duration:g} s asked: resume with --duration >= {at:g}, "
            "or remove that folder to run the shorter duration afresh")


def _surface_and_tops(x, y, radius, mobile, p):
    """The grain surface (m) of all grains (floor included) and the indices of the surface
    grains among the mobile ones: where released grains come from."""
    D = p["diameter"]
    width = p["box_width"] * D
    phi = np.zeros(int(math.ceil(p["box_height"] / p["slab_height"])))
    surface = surface_of_grains(y, radius, p["slab_height"] * D, width, D, phi)
    mob = np.flatnonzero(mobile)
    top = mob[surface_grains(x[mob], y[mob], radius[mob], width, D, surface, D)]
    return surface, top


def _check_release(a, p) -> None:
    """The released grains must exist and fit below the lid (checked on the bed's atoms
    ``a``, before LAMMPS starts, with the rules _release_grains applies)."""
    n = p["n_released"]
    if n == 0:
        return
    D = p["diameter"]
    surface, top = _surface_and_tops(a["x"], a["y"], a["diameter"] / 2.0,
                                     a["type"] == datafile.MOBILE, p)
    if surface + p["release_height_max"] * D > 0.95 * p["box_height"] * D:
        raise ConfigError(f"release_height_max = {p['release_height_max']} D above the bed "
                          f"surface ({surface / D:.1f} D) reaches the lid at "
                          f"{p['box_height']} D: lower it or raise box_height")
    if top.size < n:
        raise ConfigError(f"n_released = {n} but the bed has only {top.size} surface grains: "
                          "release fewer")


def _steps(interval, dt, multiple):
    """An interval (s) as a whole number of steps, a multiple of ``multiple`` (at least one)."""
    return max(int(round(interval / dt / multiple)), 1) * multiple


def _autocorrelation_lag1(series):
    s = np.asarray(series, dtype=float)
    s = s[s.size // 2:]
    if s.size < 4:
        return float("nan")
    t = np.arange(s.size)
    s = s - np.polyval(np.polyfit(t, s, 1), t)
    den = float(np.dot(s, s))
    return float(np.dot(s[:-1], s[1:]) / den) if den > 0 else float("nan")


@dataclass(frozen=True)
class Schedule:
    """The intervals of a run in steps, each a multiple of callback_interval."""
    dt: float  # s
    total: int
    chunk: int  # between health checks and progress updates
    flux_every: int
    dump_every: int  # 0: no dump
    period: int  # between perturbations (0: none)
    checkpoint_every: int  # 0: no checkpoints


def schedule(spec: RunSpec, dt: float) -> Schedule:
    p = spec.p
    n_cb = p["callback_interval"]
    flux_every = _steps(p["flux_interval"], dt, n_cb)
    dumping = spec.dump and p["dump_interval"] > 0
    total = _steps(spec.duration, dt, n_cb)
    every = _steps(spec.checkpoint_interval, dt, n_cb) if spec.checkpoint_interval > 0 else 0
    return Schedule(dt=dt, total=total, chunk=_steps(p["check_interval"], dt, n_cb),
                    flux_every=flux_every,
                    dump_every=_steps(p["dump_interval"], dt, flux_every) if dumping else 0,
                    period=_steps(p["perturb_period"], dt, n_cb) if spec.scene == "perturb" else 0,
                    checkpoint_every=every if every < total else 0)


def run(spec: RunSpec, quiet: bool = False) -> dict:
    """Run the simulation described by ``spec``; return the summary written as attributes.
    With ``spec.resume_from`` it goes on from that checkpoint.

    Every output is written under its partial name and moved into place only after the
    run succeeded (``output_files``); a run that fails, or is stopped by SIGINT or SIGTERM
    (interrupt.Interrupted), leaves the earlier outputs as they were and keeps its last
    checkpoint. A lock on ``spec.out`` keeps a second run off the same outputs."""
    from saltation import mpi

    spec.out.parent.mkdir(parents=True, exist_ok=True)
    lead = mpi.rank() == 0  # several ranks: rank 0 writes the run's files (saltation/mpi.py)
    # the ranks run under the lock their launching command holds
    lock = contextlib.nullcontext() if mpi.is_child() else exclusive_lock(spec.out, "run")
    with lock, watch_signals() as watch:
        files = output_files(spec.out, _dumps(spec.dump, spec.p), spec.final_state)
        staged = {what: partial_path(path) for what, path in files.items()}
        try:
            summary = _simulate(spec, quiet or not lead, staged, watch)
            if not lead:
                return summary
            _move_into_place(staged, files)
            checkpoint.remove(spec.out)  # under the lock: no other run resumes it now
        except BaseException as exc:
            if not lead:
                raise
            # the dump and log stay for --resume and to tell what went wrong; a bad input
            # found by LAMMPS (a damaged restart) leaves nothing but a resumed run's dump
            keep = {"dump", "LAMMPS log"} if not isinstance(exc, ConfigError) else \
                {"dump"} if spec.resume_from is not None else set()
            for what, path in staged.items():
                if what not in keep:
                    path.unlink(missing_ok=True)
            raise
    return summary


def _move_into_place(staged: dict, files: dict) -> None:
    """Move the ``staged`` outputs to their ``files`` names in order (the result last),
    all or none: the earlier outputs are first moved aside (NAME.previous), and if a move
    fails, what was moved goes back and the earlier outputs are restored before the error
    is raised on."""
    moved, aside = [], {}
    try:
        for what, final in files.items():
            if final.exists():
                previous = final.with_name(final.name + ".previous")
                os.replace(final, previous)
                aside[what] = previous
            os.replace(staged[what], final)
            moved.append(what)
    except OSError:
        for what in reversed(moved):
            os.replace(files[what], staged[what])
        for what, previous in aside.items():
            os.replace(previous, files[what])
        raise
    for previous in aside.values():
        previous.unlink(missing_ok=True)


def _simulate(spec: RunSpec, quiet: bool, staged: dict, watch) -> dict:
    """The run itself, writing its outputs to the ``staged`` paths."""
    p = spec.p
    cc = physics.contact_coefficients(p)
    dt = cc.dt
    plan = schedule(spec, dt)
    width = p["box_width"] * p["diameter"]
    rng = np.random.default_rng(spec.seed)
    resumed = spec.resume_from
    dump_tmp = staged.get("dump") if plan.dump_every else None
    lead = spec.ranks == 1 or _rank() == 0
    if resumed is not None and dump_tmp is not None and lead:
        checkpoint.truncate_dump(dump_tmp, resumed.dump_bytes, resumed.step)
    lmp, fix = open_system(spec, plan.flux_every, plan.dump_every, dump_tmp, resumed,
                           log_file=staged["LAMMPS log"])
    try:
        natoms = lmp.get_natoms()
        if resumed is None:
            release = _release_grains(lmp, p, rng, width, spec.ranks) if spec.release \
                else _no_release()
            carried = not spec.release and _read_wind_state(wind_state_path(spec.bed), fix)
            state = LoopState(next_perturb=plan.period if plan.period else -1)
        else:
            fix.restore(resumed.fix)
            rng.bit_generator.state = resumed.rng
            release, carried, state = resumed.release, resumed.carried, resumed.loop
            state.resumed_at.append(state.step * dt)
        # the objects made so far live as long as the run: keep the garbage collector off
        # them (its passes were 3 % of a run's time)
        gc.freeze()
        wall0, wall_before = time.perf_counter(), state.wall_time

        def save(st):
            st.wall_time = wall_before + time.perf_counter() - wall0
            size = dump_tmp.stat().st_size if dump_tmp is not None and dump_tmp.is_file() else 0
            checkpoint.save(lmp, spec, st, fix.state(), rng, release, carried, size,
                            lead=lead)

        summary = _loop(lmp, fix, spec, plan, state, rng, natoms, quiet, save, watch=watch)
        wall = wall_before + time.perf_counter() - wall0
        if spec.final_state is not None:
            lmp.command(f"write_data {staged['final state']} nocoeff")
            lmp.command("write_restart " + str(staged["final state's restart"]))
            if lead:
                _write_wind_state(staged["final wind state"], fix, step_time=dt)
                _write_final_sidecar(staged["final state's sidecar"], spec, state.step * dt)
    finally:
        lmp.close()
    summary.update(wall_time=wall, wind_carried=bool(carried), release=release, dt=dt,
                   dump_every=plan.dump_every, flux_every=plan.flux_every, kn=cc.kn,
                   kn_unit=cc.kn_unit, t_c_shortest=cc.t_c_shortest,
                   resumed_at=np.asarray(state.resumed_at, dtype=float),
                   health=_health(fix, dt))
    _check_finite_records(fix, dt)
    flux = fix.records.flux
    q_sat, q_err, _ = run_saturated_flux(np.asarray(flux["time"], dtype=float),
                                         np.asarray(flux["q"], dtype=float),
                                         summary["settled"])
    scale = physics.flux_scale(p)
    summary.update(q_sat=q_sat, q_sat_err=q_err, q_sat_kg_per_m_s=q_sat * scale,
                   q_sat_kg_per_m_s_err=q_err * scale)
    if lead:
        _write_result(spec, fix, summary, staged["result"],
                      spec.out.with_suffix(".dump") if plan.dump_every else None)
    return summary


def _rank() -> int:
    from saltation import mpi

    return mpi.rank()


def open_system(spec: RunSpec, flux_every: int, dump_every: int = 0, dump_file=None,
                resumed: checkpoint.Checkpoint | None = None, log_file=None):
    """LAMMPS with the run template read and the wind fix registered (nothing run yet).
    The grains come from the checkpoint ``resumed`` (its step goes on), else from the
    bed's restart (a continuation: its time starts at 0) or its data file."""
    p = spec.p
    dt = physics.contact_coefficients(p).dt
    restart = resumed.restart if resumed is not None else spec.restart
    variables = system_variables(p, str(spec.bed), floor=spec.floor, restart=restart)
    variables.update(callback_interval=p["callback_interval"], dump_every=dump_every,
                     dump_file=str(dump_file), dump_append=1 if resumed is not None else 0,
                     reset_step=1 if restart is not None and resumed is None else 0)
    lmp = new_lammps(log_file=log_file or spec.out.with_suffix(".lammps.log"))
    try:
        try:
            run_template(lmp, "run.lmp", variables)
        except Exception as exc:  # noqa: BLE001 - LAMMPS errors arrive as plain exceptions
            # only an error of reading the restart is blamed on it (another, of a pair
            # style or a fix after it, is the run's own: its log says what)
            if restart is None or "restart" not in str(exc).lower():
                raise
            raise ConfigError(f"LAMMPS cannot read the restart {restart} "
                              f"({str(exc).splitlines()[0]}): it is damaged or cut short; "
                              "remake it, or remove it (a checkpoint's: remove its folder "
                              "to start afresh)") from None
        fix = WindFix(p, u_star=spec.u_star, dt=dt, lift=spec.scene == "lift",
                      lid_y=p["box_height"] * p["diameter"], record_flux_every=flux_every,
                      flux_scale=physics.flux_scale(p))
        fix.register(lmp)
    except Exception:
        lmp.close()
        raise
    return lmp, fix


def wind_state_path(data_file) -> Path:
    """The wind state written beside a --final-state data file (JSON)."""
    data_file = Path(data_file)
    return data_file.with_name(data_file.name + ".wind.json")


def _write_wind_state(path, fix, step_time):
    """The relaxed grain stress profile, so that a continuation starts from it."""
    import json

    state = {"slab_edges": fix.edges()[:-1].tolist(), "slab_edges.unit": "m",
             "tau_g": fix.tau.tolist(), "tau_g.unit": "Pa", "u_star": fix.u_star,
             "u_star.unit": "m/s", "time": fix._last_step * step_time, "time.unit": "s"}
    write_text(path, json.dumps(state))


def _check_finite_records(fix: WindFix, dt: float) -> None:
    """A result with a non-finite flux or wind profile is never written (RunError): it
    names the first time the series went wrong. (The diagnostics, such as the wind at
    5 D above the bed, may be undefined: a single grain has no bed.)"""
    essential = {"flux": ("time", "q", "vmax"), "wind": ("time", "u", "tau_g")}
    for group, series in fix.records.groups().items():
        for name in essential[group]:
            values = series[name]
            a = np.asarray(values, dtype=float)
            bad = ~np.isfinite(a)
            if bad.any():
                row = int(np.flatnonzero(bad.reshape(a.shape[0], -1).any(axis=1))[0])
                t = np.asarray(series["time"], dtype=float)[row]
                raise RunError(f"the {group} series {name} became non-finite at t = {t:.5f} s "
                               f"(step {int(round(t / dt))}): the grain stress or the profile "
                               "overflowed (an extreme parameter: system_thickness, "
                               "air_density, u*?)")


def _write_final_sidecar(path, spec: RunSpec, time_s: float) -> None:
    """The sidecar of a --final-state (datafile.sidecar): what its grains were made with,
    so that a continuation on it is checked as a bed is."""
    import json

    from saltation.provenance import versions

    info = {"made_by": "saltation run", "bed": str(spec.bed), "theta": spec.theta,
            "seed": spec.seed, "scene": spec.scene, "time_s": time_s,
            "parameters": spec.p, "units": parameters.units(), "versions": versions()}
    Path(path).write_text(json.dumps(info, indent=1, default=float))


def _read_wind_state(path, fix) -> bool:
    """Start the fix from the grain stress of the run that wrote the bed (if it did)."""
    import json

    if not path.is_file() or fix.p["wind_mode"] != "feedback":
        return False
    state = readers.read_wind_state(path)
    fix.tau[:] = np.interp(fix.edges()[:-1], state["slab_edges"], state["tau_g"], right=0.0)
    return True


def _no_release():
    return {"id": np.zeros(0, int), "x": np.zeros(0), "y": np.zeros(0)}


def _release_grains(lmp, p, rng, width, ranks: int = 1):
    """Move n_released surface grains to random heights above the bed, at rest (check_run
    has made sure there are enough and that they fit below the lid). On one rank the
    grains are this process's LAMMPS arrays, moved in place. On several ranks every rank
    gathers all grains (by id, from LAMMPS), makes the same choice with the same random
    numbers, and LAMMPS's ``set`` moves them (their owner applies it); the grains are then
    in id order, not in the one rank's storage order, so the same seed picks other grains
    than on one rank: a seed fixes a run for its number of ranks."""
    n = p["n_released"]
    if n == 0:
        return _no_release()
    D = p["diameter"]
    if ranks == 1:
        a = mobile_views(lmp)
        x, radius, types, ids = a["x"], a["radius"], a["type"], a["id"]
    else:
        natoms = lmp.get_natoms()
        x = np.ctypeslib.as_array(lmp.gather_atoms("x", 1, 3)).reshape(natoms, 3)
        radius = np.ctypeslib.as_array(lmp.gather_atoms("radius", 1, 1))
        types = np.ctypeslib.as_array(lmp.gather_atoms("type", 0, 1))
        ids = np.arange(1, natoms + 1)
    surface, top = _surface_and_tops(x[:, 0], x[:, 1], radius, types == datafile.MOBILE, p)
    chosen = rng.choice(top, size=n, replace=False)
    xs, ys = release_positions(n, rng, width, surface, p["release_height_min"] * D,
                               p["release_height_max"] * D, 1.5 * D)
    if ranks == 1:
        x[chosen, 0] = xs
        x[chosen, 1] = ys
        a["v"][chosen, :] = 0.0
    else:
        for i, xi, yi in zip(ids[chosen], xs, ys):
            lmp.command(f"set atom {int(i)} x {float(xi)!r} y {float(yi)!r} vx 0.0 vy 0.0 "
                        "vz 0.0")
    return {"id": ids[chosen].copy(), "x": xs, "y": ys}


def _loop(lmp, fix, spec, plan: Schedule, state: LoopState, rng, natoms, quiet, save,
          watch=None):
    """Advance LAMMPS chunk by chunk from ``state`` until the duration, the death of
    transport or the precision stop; perturb, and ``save(state)`` a checkpoint, on
    their schedules. Returns the summary of the time loop. A signal noted by ``watch``
    stops it after the chunk (interrupt.Interrupted)."""
    p = spec.p
    dt = plan.dt
    D = p["diameter"]
    width = p["box_width"] * D
    setup = True
    settled = False
    precise = None  # time at which the saturated flux reached flux_precision
    # with perturbations, transport must stay dead across one perturbation to count as died
    hold = p["settle_hold"] + (p["perturb_period"] if plan.period else 0.0)
    threshold = flux_threshold(p)  # q~ of one grain at 0.1 m/s at this system's thickness
    progress = Progress(spec.duration, f"{spec.scene} theta={spec.theta:.4g}", quiet=quiet)
    flux = fix.records.flux
    saved = spec.resume_from.step if spec.resume_from is not None else 0  # last checkpoint
    while state.step < plan.total:
        n = min(plan.chunk, plan.total - state.step)
        if state.next_perturb >= 0:
            n = min(n, state.next_perturb - state.step)
        if plan.checkpoint_every:
            n = min(n, plan.checkpoint_every - state.step % plan.checkpoint_every)
        _advance(lmp, n, setup, natoms, dt)
        setup = False
        state.step += n
        _check_health(lmp, fix, natoms, state.step, dt)
        n = state.n_seen
        state.t_active = last_active_time(flux["time"][n:], flux["q"][n:], flux["vmax"][n:],
                                          threshold, p["settle_speed"],
                                          since=state.t_active)
        state.n_seen = len(flux["time"])
        t = state.step * dt
        if state.step == state.next_perturb:
            state.perturb_n.append(_perturb(lmp, fix, p, rng, width))
            state.perturb_t.append(t)
            state.next_perturb += plan.period
            setup = True
        q = flux["q"][-1] if flux["q"] else 0.0
        progress.update(t, f"q~ = {q:8.5f}  h0 = {fix.h0 / D:5.2f} D")
        if p["stop_when_settled"] and transport_died(t, state.t_active, hold):
            settled = True
            break
        # two checks in a row: the 8-block error scatters, one dip below target is not enough
        state.hits = state.hits + 1 if flux_known(flux["time"], flux["q"], t,
                                                  p["flux_precision"], p["flux_min_time"]) else 0
        if state.hits >= 2:
            precise = t
            break
        if plan.checkpoint_every and state.step % plan.checkpoint_every == 0 \
                and state.step < plan.total:
            save(state)
            saved = state.step
            setup = True  # the resumed run starts with a full set-up: so does this one
        if watch is not None:
            if spec.ranks > 1:
                _agree_on_signal(lmp, watch)
            watch.check(_where_stopped(spec, plan, state.step, saved))
    if watch is not None:  # a signal in the last chunk: stopped all the same
        if spec.ranks > 1:
            _agree_on_signal(lmp, watch)
        watch.check(_where_stopped(spec, plan, state.step, saved))
    t_end = state.step * dt
    ending = ("transport died at t_s = %.3f s" % state.t_active if settled else
              "flux known to %.3g" % p["flux_precision"] if precise else "done")
    progress.done(f"{ending}, simulated {t_end:.3f} s")
    return {"duration_simulated": t_end, "settled": settled,
            "stopped_precise": precise is not None,
            "settle_time": state.t_active if settled else float("nan"),
            "perturb_time": np.array(state.perturb_t),
            "perturb_count": np.array(state.perturb_n, dtype=int)}


def _agree_on_signal(lmp, watch) -> None:
    """Several ranks: a signal that any rank has noted is every rank's, so that all stop
    after the same chunk (the launcher passes Ctrl-C to each, not at the same instant)."""
    from saltation.plugins import contact_plugin

    seen = contact_plugin.allreduce(lmp, np.array([float(watch.signum or 0)]), "max")[0]
    if seen and watch.signum is None:
        watch.signum = int(seen)


def _where_stopped(spec, plan: Schedule, step: int, saved: int) -> str:
    """Where an interrupted run stopped and how it goes on (from its last checkpoint, of
    step ``saved``; 0: none)."""
    dt = plan.dt
    at = f"at t = {step * dt:.3f} s (step {step}); {spec.out} and its other outputs untouched"
    if saved:
        return (f"{at}; its checkpoint at t = {saved * dt:.3f} s is kept in "
                f"{checkpoint.directory(spec.out)}: the same command with --resume goes on "
                "from there")
    why = "none is configured" if not plan.checkpoint_every else "none was due yet"
    return f"{at}; no checkpoint ({why}): run it again to start afresh"


def _advance(lmp, n, setup, natoms, dt):
    """``run n`` in LAMMPS; a LAMMPS error becomes a RunError naming step and grains."""
    try:
        lmp.command(f"run {n} pre {'yes' if setup else 'no'} post no")
    except Exception as exc:  # LAMMPS errors arrive as plain exceptions
        now = int(lmp.get_thermo("step"))
        lost = _missing_grains(lmp, natoms)
        raise RunError(f"LAMMPS stopped at step {now} (t = {now * dt:.5f} s): "
                       f"{str(exc).splitlines()[0]}{lost}. "
                       "Lost atoms or a blow-up usually mean the time step is too large "
                       "for the contact stiffness (lower dt_fraction) or the contacts are "
                       "too soft (lower contact_time).") from None


def _check_health(lmp, fix, natoms, step, dt):
    """Raise RunError if the wind fix recorded an error or grains were lost."""
    if fix.error is not None:
        s, msg = fix.error
        raise RunError(f"step {s} (t = {s * dt:.5f} s): {msg}")
    if lmp.get_natoms() != natoms:
        raise RunError(f"step {step}: {natoms - lmp.get_natoms()} grains were lost: the time "
                       "step is too large for the contacts (lower dt_fraction)")


def _missing_grains(lmp, natoms) -> str:
    """", grains 3, 17 ... left the box" after LAMMPS lost atoms (empty if none or unknown)."""
    try:
        ids = set(int(i) for i in mobile_views(lmp)["id"])
    except Exception:  # noqa: BLE001 - LAMMPS may be past reading after an error
        return ""
    gone = sorted(set(range(1, natoms + 1)) - ids)
    if not gone:
        return ""
    more = f" and {len(gone) - 8} more" if len(gone) > 8 else ""
    return f"; grains {', '.join(map(str, gone[:8]))}{more} left the box"


def _perturb(lmp, fix, p, rng, width):
    """Lift each surface grain by perturb_height with probability perturb_probability;
    returns how many were lifted (a grain with no free place above stays)."""
    D = p["diameter"]
    a = mobile_views(lmp)
    mob = np.flatnonzero(a["type"] == datafile.MOBILE)
    top = mob[surface_grains(a["x"][mob, 0], a["x"][mob, 1], a["radius"][mob], width,
                             p["perturb_column_width"] * D, fix.origin, D)]
    chosen = choose_perturbed(top, p["perturb_probability"], rng)
    a["x"][:, 1], lifted = lift_clear(a["x"][:, 0], a["x"][:, 1], a["radius"], chosen,
                                      p["perturb_height"] * D, width)
    return int(lifted.size)


def _health(fix: WindFix, dt: float) -> dict:
    """The run's health figures from the fix's counters and records: lid contacts, the
    deepest overlap, the stress balance at the bed, clipping and oscillation of the
    profile (means over the second half of the profile updates)."""
    wind = fix.records.wind
    tau_bed = np.asarray(wind["tau_bed_ratio"])
    fluid_bed = np.asarray(wind["fluid_bed_ratio"])
    half = slice(tau_bed.size // 2, None)
    return {
        "lid_contact_share": fix.n_lid / max(fix.n_callbacks, 1),
        "max_overlap": fix.max_overlap, "max_overlap.unit": "pair mean diameter",
        "max_overlap_time": fix.max_overlap_step * dt,
        "max_overlap_grains": list(fix.max_overlap_pair),
        "tau_bed_ratio_mean": float(np.mean(tau_bed[half])) if tau_bed.size else float("nan"),
        "stress_balance_mean": float(np.mean((tau_bed + fluid_bed)[half])) if tau_bed.size
        else float("nan"),
        "clipped_fraction_mean": float(np.mean(np.asarray(wind["clipped_fraction"])[half]))
        if tau_bed.size else float("nan"),
        "oscillation_lag1": _autocorrelation_lag1(wind["u_5D"]),
    }


def _write_result(spec: RunSpec, fix: WindFix, summary: dict, path, dump_path):
    """The HDF5 result, written to ``path`` (its staged name); ``dump_path`` is where
    the dump will be."""
    from saltation.output import write_h5
    from saltation.provenance import versions

    p = spec.p
    ver = versions()
    attrs = {
        "theta": spec.theta, "u_star": spec.u_star, "u_star.unit": "m/s", "scene": spec.scene,
        "seed": spec.seed, "bed": str(spec.bed), "continuation": not spec.release,
        "ranks": spec.ranks,
        "duration_requested": spec.duration,
        "duration_requested.unit": "s", "duration_simulated": summary["duration_simulated"],
        "duration_simulated.unit": "s", "settled": summary["settled"],
        "stopped_precise": summary["stopped_precise"],
        "settle_time": summary["settle_time"], "settle_time.unit": "s",
        "dt": summary["dt"], "dt.unit": "s", "wall_time": summary["wall_time"],
        "wall_time.unit": "s (the time loop only: no set-up, no output)",
        "checkpoint_interval": spec.checkpoint_interval, "checkpoint_interval.unit": "s",
        "resumed_at": summary["resumed_at"], "resumed_at.unit": "s",
        "wind_carried": summary["wind_carried"], "kn": summary["kn"], "kn.unit": summary["kn_unit"],
        "t_c_shortest": summary["t_c_shortest"], "t_c_shortest.unit": "s",
        "flux_scale": physics.flux_scale(p), "flux_scale.unit": "kg/(m s)",
        # the saturated flux (saltation.statistics.run_saturated_flux: the mean of q~ over
        # the second half of the run, its error from 8 blocks; 0 once transport died)
        "q_sat": summary["q_sat"], "q_sat.unit": "1 (q~, over A = L_x T)",
        "q_sat_err": summary["q_sat_err"], "q_sat_err.unit": "1 (q~)",
        "q_sat_kg_per_m_s": summary["q_sat_kg_per_m_s"],
        "q_sat_kg_per_m_s.unit": "kg/(m s) (q~ x flux_scale)",
        "q_sat_kg_per_m_s_err": summary["q_sat_kg_per_m_s_err"],
        "q_sat_kg_per_m_s_err.unit": "kg/(m s)",
        "dump": str(dump_path) if dump_path else "none",
        "config": p, "versions": ver, "version_saltation": ver["saltation"],
        "version_lammps": ver["lammps"], "version_numpy": ver["numpy"],
    }
    for name, value in p.items():
        attrs[name] = value
        attrs[name + ".unit"] = parameters.BY_NAME[name].unit
    attrs.update({"health." + k: v for k, v in summary["health"].items()})
    groups = fix.records.arrays()
    groups["wind"]["heights"] = fix.edges()
    groups["perturbations"] = {"time": summary["perturb_time"], "count": summary["perturb_count"]}
    groups["release"] = {k: summary["release"][k] for k in ("id", "x", "y")}
    group_attrs = {group: {f"{name}.unit": unit for name, unit in units.items()}
                   for group, units in fix.records.UNITS.items()}
    for group, note in fix.records.NOTES.items():
        group_attrs[group]["note"] = note
    group_attrs["wind"]["heights.unit"] = "m"
    group_attrs["perturbations"] = {"time.unit": "s", "count.unit": "grains lifted"}
    group_attrs["release"] = {"x.unit": "m", "y.unit": "m"}
    write_h5(path, attrs, groups, group_attrs, atomic=False)
