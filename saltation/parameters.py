"""Every parameter of a run: name, unit, default and where the default comes from.

This table is the one place where a parameter is defined. The command line
(``--set name=value``), the Snakemake config schema, the README table and the
HDF5 attributes of a run are all generated from it.

Lengths given in ``D`` are multiples of the mean grain diameter ``diameter``.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any


class ConfigError(ValueError):
    """Bad user input: the message says what is wrong and how to fix it."""


@dataclass(frozen=True)
class Parameter:
    name: str
    default: Any
    unit: str
    doc: str
    source: str
    minimum: float | None = None  # inclusive
    maximum: float | None = None  # inclusive
    positive: bool = False  # strictly > 0
    choices: tuple[str, ...] | None = None
    bed: bool = False  # changes how a bed is poured (a bed is reused only where these agree)

    @property
    def kind(self) -> type:
        return type(self.default)

    def convert(self, value: Any) -> Any:
        """Convert a (possibly string) value to this parameter's type and check it."""
        kind = self.kind
        try:
            if kind is bool:
                if isinstance(value, str):
                    low = value.strip().lower()
                    if low not in ("true", "false", "1", "0", "yes", "no", "on", "off"):
                        raise ValueError(value)
                    value = low in ("true", "1", "yes", "on")
                else:
                    value = bool(value)
            elif kind is int:
                if isinstance(value, float) and not value.is_integer():
                    raise ValueError(value)
                value = int(value)
            elif kind is float:
                value = float(value)
                if not math.isfinite(value):
                    raise ValueError(value)
            else:
                value = str(value)
        except (TypeError, ValueError):
            raise ConfigError(
                f"parameter {self.name!r}: {value!r} is not a valid {kind.__name__}"
                f" ({self.doc}, unit {self.unit})"
            ) from None
        if self.choices is not None and value not in self.choices:
            raise ConfigError(
                f"parameter {self.name!r}: {value!r} is not one of {', '.join(self.choices)}"
            )
        if kind in (int, float):
            unit = "" if self.unit in ("1", "-") else f" {self.unit}"  # no "0.99 1"
            if self.positive and not value > 0:
                raise ConfigError(
                    f"parameter {self.name!r} ({self.doc}) must be > 0{unit}, got {value}"
                )
            if self.minimum is not None and value < self.minimum:
                raise ConfigError(
                    f"parameter {self.name!r} ({self.doc}) must be >= {self.minimum}{unit},"
                    f" got {value}"
                )
            if self.maximum is not None and value > self.maximum:
                raise ConfigError(
                    f"parameter {self.name!r} ({self.doc}) must be <= {self.maximum}{unit},"
                    f" got {value}"
                )
        return value


_P = Parameter
PARAMETERS: tuple[Parameter, ...] = (
    # --- grains and fluid -------------------------------------------------
    _P("n_grains", 500, "1", "number of mobile grains", "letter: about 500 grains", minimum=1,
       maximum=10 ** 7, bed=True),
    _P("diameter", 2.0e-4, "m", "mean grain diameter D", "letter", minimum=1.0e-6, maximum=0.1,
       bed=True),
    _P("diameter_spread", 0.15, "D", "standard deviation of the Gaussian diameter distribution",
       "letter", minimum=0.0, maximum=0.3, bed=True),
    _P("diameter_cutoff", 2.0, "std", "the diameter distribution is truncated at mean +- this many std",
       "choice: 2 std keeps the smallest grain at 0.7 D (contact time and dt follow the smallest pair)",
       positive=True, maximum=4.0, bed=True),
    _P("grain_density", 2650.0, "kg/m^3", "grain density rho_s", "letter (quartz)", minimum=1.0,
       maximum=1.0e5, bed=True),
    _P("air_density", 1.174, "kg/m^3", "air density rho_a (near 0: the vacuum of the "
       "single-grain checks)", "letter", positive=True, maximum=1.0e3),
    _P("air_viscosity", 1.8702e-5, "Pa s", "dynamic viscosity of air mu", "letter",
       positive=True, maximum=10.0),
    _P("gravity", 9.81, "m/s^2", "gravitational acceleration g (0 only for single-grain checks)",
       "standard gravity", minimum=0.0, maximum=1000.0, bed=True),
    _P("von_karman", 0.4, "1", "von Karman constant kappa", "letter", positive=True),
    _P("roughness", 1.0 / 30.0, "D", "aerodynamic roughness length y0", "letter: y0 = D/30",
       positive=True, maximum=1.0),
    # --- box --------------------------------------------------------------
    _P("box_width", 250.0, "D", "periodic box length L_x", "letter", minimum=10.0,
       maximum=1.0e5, bed=True),
    _P("box_height", 75.0, "D", "height of the reflecting lid", "letter", minimum=10.0,
       maximum=1.0e5, bed=True),
    _P("dimension", 2, "1", "2: discs in the x-y plane, the stress area A = L_x T "
       "(system_thickness); 3: spheres in a box periodic along z too, A = L_x L_z (box_depth)",
       "design card: 2D (the letter's model); 3 measures which T a 2D slice stands for",
       minimum=2, maximum=3, bed=True),
    _P("box_depth", 4.0, "D", "spanwise periodic width L_z of a 3D box (dimension=3 only)",
       "choice: the narrowest 3D box of the thickness study (docs/model.md, 3D)",
       minimum=1.0, maximum=1.0e4, bed=True),
    # --- contacts ---------------------------------------------------------
    _P("contact_model", "normal", "-", "normal: spring-dashpot on the normal, momentum "
       "conserving, e per pair; letter: the letter's law, forces scaled by each grain's own "
       "mass (plugin only); viscous: dashpot on the full relative velocity; friction: Coulomb "
       "friction with rotation (viscous and friction always run on pair granular)",
       "letter: normal-only spring-dashpot", choices=("normal", "letter", "viscous", "friction"), bed=True),
    _P("pair_backend", "plugin", "-", "plugin: the project's compiled LAMMPS pair style and "
       "integrator (plugins/contact/); granular: LAMMPS's pair granular with its fixes (the "
       "reference; always used by the viscous and friction models)",
       "benchmarks/overhead.py: the plugin is 3.8-7.8 times faster per step (theta 0.1, "
       "0.015, 0.01), tests/test_plugin.py: the same forces to 1e-10",
       choices=("plugin", "granular"), bed=True),
    _P("restitution_correction", True, "-", "plugin: correct the dashpot for the discrete "
       "Verlet step so that the realised restitution, averaged over contact phases, is the "
       "parameter's at any dt_fraction", "tests/test_contacts.py: without it e drifts by -2 % "
       "(grains) to -16 % (floor) at dt = t_c/20", bed=True),
    _P("restitution", 0.37, "1", "normal restitution coefficient grain-grain",
       "letter: damping ratio gamma/sqrt(2k) = 0.3", positive=True, maximum=0.99, bed=True),
    _P("restitution_wall", 0.12, "1", "normal restitution grain-floor grain and grain-bottom wall",
       "letter: gamma_w = 0.8 with the same k", positive=True, maximum=0.99, bed=True),
    _P("contact_time", 3.0e-5, "s", "contact duration of a head-on collision of two mean grains "
       "(sets the spring stiffness)", "benchmarks/flux_accuracy.py: -1.0 +- 1.0 % in the flux "
       "at theta = 0.1 against 2e-5 s (both at dt_fraction 0.05), -4.1 +- 0.9 % at theta = "
       "0.02 (both at 0.15; 100 and 43 runs; 2e-5 s costs 1.5 times as much); 5e-5 s lost 5 % "
       "(the first flux benchmark); its onset lies 0.0008 above the rigid limit, its flux at theta = 0.02 "
       "about 12 % below it (docs/model.md, 'Why 3e-5 s stays the default')",
       minimum=1.0e-8, maximum=1.0e-2, bed=True),
    _P("dt_fraction", 0.15, "1", "time step over the shortest contact duration of any pair",
       "benchmarks/flux_accuracy.py: at theta = 0.1 the flux does not change from 0.1 to 0.2 "
       "(-2.8, -2.6, -2.4 +- 1 % against t_c 2e-5 s, dt_fraction 0.05); 0.15 is the longest "
       "step with the restitution within 1 % (benchmarks/accuracy.py)", positive=True,
       maximum=2.0, bed=True),
    _P("friction", 0.5, "1", "Coulomb friction coefficient (contact_model=friction only)",
       "typical for quartz sand", minimum=0.0, bed=True),
    _P("neighbor_skin", 0.75, "D", "neighbour-list skin (LAMMPS rebuilds the list whenever a "
       "grain has moved half of it, so any skin is exact; it only changes the speed)",
       "benchmarks/overhead.py with the plugin at dt_fraction 0.15: 0.75 D is 3-8 % faster "
       "than 0.5 D (a list build costs as much as 7 steps) and than 1 D", positive=True, bed=True),
    # --- fluid forces -----------------------------------------------------
    _P("drag_law", "cheng", "-", "drag coefficient law", "letter: Cheng (1997)",
       choices=("cheng", "schiller_naumann")),
    _P("reynolds_diameter", "mean", "-", "diameter in the particle Reynolds number: the mean D or "
       "the grain's own d", "letter: mean diameter", choices=("mean", "own")),
    _P("lift_ratio", 0.425, "1", "lift coefficient over drag coefficient C_l/C_d (lift scene)",
       "letter", minimum=0.0),
    _P("callback_interval", 20, "steps", "drag and lift are recomputed every this many steps",
       "benchmarks (docs/benchmarks/): coupling overhead <= 1.10 of bare LAMMPS; flight error "
       "0.01 D after 0.05 s", minimum=1),
    _P("wind_update_interval", 500, "steps", "N: the wind profile is recomputed every N steps",
       "choice: 0.44 ms at the default dt, far below the 30 ms relaxation time", minimum=1),
    _P("wind_relaxation_time", 0.03, "s", "relaxation time of the wind profile towards the one "
       "computed from the newest grain stress", "prototype: stable up to theta = 0.2",
       minimum=0.0),
    _P("wind_mode", "feedback", "-", "feedback: the profile feels the grain stress; log: the "
       "undisturbed log law; uniform: u = u* at every height (single-grain checks)",
       "docs/model.md (wind)", choices=("feedback", "log", "uniform")),
    _P("slab_height", 0.5, "D", "height of the slabs of the wind profile", "choice",
       minimum=0.01, maximum=5.0),
    _P("bed_rule", "letter", "-", "letter: h0 where the computed wind first exceeds "
       "bed_wind_threshold; grain: h0 at the grain surface", "letter", choices=("letter", "grain")),
    _P("bed_wind_threshold", 0.1, "u*", "wind speed that marks the bed level (bed_rule=letter)",
       "letter", minimum=0.0, maximum=1.0),
    _P("grain_stress", "all", "-", "which grains' drag counts as grain stress tau_g: all (every "
       "mobile grain, resting surface grains too) or moving (only grains faster than "
       "settle_speed)", "the letter as written (all); benchmarks/grain_stress_balance.py: under "
       "moving the wind pushes a bed at rest with 6 - 12 rho_a u*^2 (docs/model.md)",
       choices=("all", "moving")),
    _P("system_thickness", 1.0, "D", "thickness T of the 2D system in the cross-section "
       "A = L_x T that turns the grains' drag into a stress and their momentum into q~",
       "choice: one grain layer (the letter: 'a finite system thickness', not given)",
       minimum=0.01, maximum=100.0),
    # --- scenes -----------------------------------------------------------
    _P("n_released", 10, "1", "grains released from rest above the bed at wind-on", "docs/model.md (scenes)",
       minimum=0),
    _P("release_height_min", 5.0, "D", "lowest release height above the bed surface", "choice",
       positive=True),
    _P("release_height_max", 20.0, "D", "highest release height above the bed surface", "choice",
       positive=True),
    _P("perturb_period", 1.0, "s", "period of the bed perturbations (perturb scene)", "letter",
       positive=True),
    _P("perturb_probability", 0.2, "1", "probability that a surface grain is lifted",
       "letter: c = 0.2", minimum=0.0, maximum=1.0),
    _P("perturb_height", 1.0, "D", "how far a perturbed grain is lifted (further, in quarter "
       "steps up to 4 times this, where that would overlap a grain; a grain with no free "
       "place stays)", "letter", positive=True),
    _P("perturb_column_width", 1.0, "D", "width of the columns whose topmost grain is a surface "
       "grain", "choice", positive=True),
    # --- output, checks and stopping -----------------------------------------
    _P("flux_interval", 1.0e-3, "s", "sampling interval of the flux time series", "choice",
       positive=True),
    _P("dump_interval", 0.05, "s", "interval of the LAMMPS dump (0: no dump)", "choice",
       minimum=0.0),
    _P("check_interval", 0.01, "s", "physical time between health checks and progress updates",
       "choice", positive=True),
    _P("overlap_check_interval", 100, "steps", "the largest overlap is checked against "
       "overlap_abort at the first callback at or after every this many steps (the plugin's "
       "pair style records the deepest contact of every step; with pair granular the check "
       "searches the pairs at that moment)",
       "benchmarks/overhead.py: reading the plugin's record costs nothing; the search costs "
       "40-55 us inside a run, 2 % of the run time at every 40 steps; every 100 steps stops a "
       "blow-up within 0.3 ms",
       minimum=1),
    _P("overlap_abort", 0.5, "d", "abort when an overlap exceeds this fraction of the pair's "
       "mean diameter", "choice: far above the 0.12 D of strong wind", positive=True, maximum=1.0),
    _P("stop_when_settled", True, "-", "stop the run once transport has died", "docs/model.md (what a run measures)"),
    _P("settle_flux_threshold", 1.0e-4, "q~", "flux below which transport counts as stopped, "
       "for a system one grain thick (divided by system_thickness: saltation/stopping.py)",
       "about one grain at 0.1 m/s", positive=True),
    _P("settle_speed", 0.05, "m/s", "no grain may move faster than this for transport to count "
       "as stopped", "about sqrt(g D)", positive=True),
    _P("settle_hold", 0.2, "s", "transport must stay stopped this long (in the perturb scene: "
       "this plus one perturb_period)", "choice", positive=True),
    _P("flux_precision", 0.0, "1", "stop once the saturated flux is known to this relative "
       "standard error (second half of the run, 8 blocks) at two checks in a row; 0: run the "
       "full duration",
       "choice: off, so that runs of a sweep have equal lengths unless asked", minimum=0.0),
    _P("flux_min_time", 0.5, "s", "the precision stop is not tried before this time",
       "choice: twice the 0.25 s the flux takes to saturate at theta = 0.1", minimum=0.0),
    # --- bed preparation -----------------------------------------------------
    _P("bed_speed_tolerance", 1.0e-4, "m/s", "pouring stops when the fastest grain is slower",
       "choice: 0.2 % of sqrt(g D)", positive=True, bed=True),
    _P("bed_max_time", 3.0, "s", "pouring gives up (error) after this physical time", "choice",
       positive=True, bed=True),
)

BY_NAME: dict[str, Parameter] = {p.name: p for p in PARAMETERS}


# the parameters a bed depends on (the workflow passes only these to `saltation bed`)
BED_PARAMETERS: frozenset[str] = frozenset(p.name for p in PARAMETERS if p.bed)


def defaults() -> dict[str, Any]:
    return {name: p.default for name, p in BY_NAME.items()}


def resolve(overrides: dict[str, Any] | None = None) -> dict[str, Any]:
    """Defaults updated by ``overrides``, converted and checked; raises ConfigError."""
    values = defaults()
    for name, raw in (overrides or {}).items():
        if name not in BY_NAME:
            close = [n for n in BY_NAME if n.startswith(name[:4])]
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            raise ConfigError(
                f"unknown parameter {name!r}{hint}; `saltation params` lists them all"
            )
        values[name] = BY_NAME[name].convert(raw)
    if values["contact_model"] == "letter" and values["pair_backend"] != "plugin":
        raise ConfigError("contact_model=letter exists only in the plugin: set "
                          "pair_backend=plugin")
    if uses_plugin(values) and values["restitution_correction"]:
        from saltation.physics import largest_omega_dt

        om = largest_omega_dt(values)
        if om >= OMEGA_LIMIT:
            raise ConfigError(f"dt_fraction = {values['dt_fraction']} is too long a step for the "
                              f"restitution correction (omega_0 dt = {om:.3g} rad of the "
                              f"shortest contact, limit {OMEGA_LIMIT}): lower dt_fraction or "
                              "set restitution_correction=false")
    if values["dimension"] == 2 and values["box_depth"] != BY_NAME["box_depth"].default:
        raise ConfigError(f"box_depth = {values['box_depth']:g} D is the spanwise width of a 3D "
                          "box: set dimension=3 with it, or leave it out (a 2D system's depth "
                          "is system_thickness)")
    if values["dimension"] == 3 and values["system_thickness"] != \
            BY_NAME["system_thickness"].default:
        raise ConfigError(f"system_thickness = {values['system_thickness']:g} D is the 2D "
                          "model's stand-in for the spanwise width; a 3D box has a real one: "
                          "leave system_thickness out and set box_depth")
    if values["release_height_max"] < values["release_height_min"]:
        raise ConfigError("release_height_max must be >= release_height_min")
    if values["grain_density"] <= values["air_density"]:
        raise ConfigError(f"grain_density = {values['grain_density']:g} kg/m^3 must exceed "
                          f"air_density = {values['air_density']:g} kg/m^3: grains lighter "
                          "than air have no Shields number (it divides by rho_s - rho_a)")
    return values


# omega_0 dt up to which the plugin's restitution correction exists (its DampingTable)
OMEGA_LIMIT = 1.2


# Parameters added after runs were recorded, with the value that reproduces the runs made
# before they existed (a record that lacks one was made with this value): records of the
# same model compare equal with and without them (analysis/survival.read_records).
ADDED_LATER = {"grain_stress": "all", "system_thickness": 1.0, "dimension": 2, "box_depth": 4.0}


def depth_in_d(p: dict) -> float:
    """The depth (in D) of the horizontal area A = L_x x depth over which the grain stress
    and q~ are taken: the 2D system's thickness T, or a 3D box's spanwise width L_z."""
    return float(p["box_depth"] if p.get("dimension", 2) == 3 else p.get("system_thickness", 1.0))


def depth(p: dict) -> float:
    """``depth_in_d`` in m."""
    return depth_in_d(p) * float(p["diameter"])


def uses_plugin(p: dict) -> bool:
    """The run's contacts and integration come from the project's LAMMPS plugin."""
    return p["pair_backend"] == "plugin" and p["contact_model"] in ("normal", "letter")


def check_writable(path, what="output file", tail: str = "") -> None:
    """ConfigError unless the file ``path`` can be written: it is no folder, and its folder
    takes a new file or can be created (a file named ``path`` + ``tail``, e.g. the longer
    ".partial" name it is first written under). Tried for real, since only the file system knows
    (no permission, a read-only file system, /proc, a name too long): the missing folders
    and the file are made under their own names inside a temporary folder in the nearest
    existing ancestor, which is removed again. Nothing is left behind, and nothing of
    another process is touched. The message names the path and the system's reason."""
    import shutil
    import tempfile
    from pathlib import Path

    path = Path(path)
    try:
        if path.is_dir():
            raise ConfigError(f"cannot write the {what} {path}: it is a folder")
        folder, missing = path.parent.resolve(), []
        while not folder.exists():
            folder, missing = folder.parent, [folder.name, *missing]
        if not folder.is_dir():
            raise ConfigError(f"cannot write the {what} {path}: {folder} is a file, not a folder")
    except OSError as exc:
        raise ConfigError(f"cannot write the {what} {path}: {exc.strerror}") from None
    try:
        trial = tempfile.mkdtemp(prefix=".saltation-write-test-", dir=folder)
    except OSError as exc:
        where = (f"cannot create the folder {folder / missing[0]}" if missing
                 else f"cannot create files in {folder}")
        raise ConfigError(f"cannot write the {what} {path}: {where} ({exc.strerror}); "
                          "choose a folder you can write to") from None
    try:
        inner = Path(trial).joinpath(*missing)
        inner.mkdir(parents=True, exist_ok=True)
        (inner / (path.name + tail)).touch()
    except OSError as exc:
        raise ConfigError(f"cannot write the {what} {path}: {exc.strerror}") from None
    finally:
        shutil.rmtree(trial, ignore_errors=True)


def exits_on_bad_input(main):
    """A command's ``main(argv) -> int`` whose ConfigError becomes one line on stderr
    (``saltation: error: MESSAGE``) and exit code 2, as for every command of the project."""
    import functools
    import sys

    @functools.wraps(main)
    def checked(argv=None) -> int:
        try:
            return main(argv)
        except ConfigError as exc:
            print(f"saltation: error: {exc}", file=sys.stderr)
            return 2

    return checked


def check_seed(seed) -> int:
    """A random seed: an integer from 0 to 2^32 - 1."""
    if not 0 <= int(seed) < 2**32:
        raise ConfigError(f"the seed must be an integer from 0 to 4294967295, got {seed}")
    return int(seed)


def parse_assignments(items: list[str]) -> dict[str, str]:
    """``["a=1", "b=x"]`` -> ``{"a": "1", "b": "x"}``. A name given twice is refused: which
    of the two was meant cannot be told, and the last would win without a word."""
    out: dict[str, str] = {}
    for item in items or []:
        if "=" not in item:
            raise ConfigError(f"--set expects name=value, got {item!r}")
        name, value = (part.strip() for part in item.split("=", 1))
        if not name:
            raise ConfigError(f"--set {item!r}: the name before '=' is missing (--set "
                              "name=value; `saltation params` lists the names)")
        if name in out:
            raise ConfigError(f"--set {name} is given twice ({name}={out[name]} and "
                              f"{name}={value}): give each parameter once")
        out[name] = value
    return out


def units() -> dict[str, str]:
    return {p.name: p.unit for p in PARAMETERS}


def json_schema_properties() -> dict[str, dict]:
    """JSON-schema properties of every parameter (used by the workflow's config schema)."""
    type_names = {bool: "boolean", int: "integer", float: "number", str: "string"}
    props = {}
    for p in PARAMETERS:
        prop: dict[str, Any] = {"type": type_names[p.kind], "description": f"{p.doc} [{p.unit}]"}
        if p.choices:
            prop["enum"] = list(p.choices)
        if p.minimum is not None:
            prop["minimum"] = p.minimum
        if p.maximum is not None:
            prop["maximum"] = p.maximum
        if p.positive:
            prop["exclusiveMinimum"] = 0
        props[p.name] = prop
    return props


def markdown_table() -> str:
    rows = ["| name | unit | default | meaning | default from |", "| --- | --- | --- | --- | --- |"]
    for p in PARAMETERS:
        d = p.default
        ds = f"{d:.6g}" if isinstance(d, float) else str(d)
        rows.append(f"| `{p.name}` | {p.unit} | {ds} | {p.doc} | {p.source} |")
    return "\n".join(rows)


def update_table_in(path) -> None:
    """Replace the markdown parameter table in the file ``path`` by the current one."""
    from pathlib import Path

    path = Path(path)
    try:
        lines = path.read_text().split("\n")
    except OSError as exc:
        raise ConfigError(f"cannot read {path}: {exc.strerror}") from None
    check_writable(path, "parameter table's file")
    header = markdown_table().split("\n", 1)[0]
    try:
        start = lines.index(header)
    except ValueError:
        raise ConfigError(f"{path} has no parameter table (a line {header!r})") from None
    end = start
    while end < len(lines) and lines[end].startswith("|"):
        end += 1
    lines[start:end] = markdown_table().split("\n")
    from saltation.atomic import write_text

    write_text(path, "\n".join(lines))
