"""The one place that opens each kind of input a command reads.

Every reader turns a missing, empty, truncated or garbage file, one of the wrong kind
or schema, or one with non-finite numbers where numbers must be finite, into a
ConfigError: one line that names the file and what is wrong with it (the commands
print it and exit 2, ``parameters.exits_on_bad_input``). Nothing here writes.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

from saltation.parameters import ConfigError


def _existing_file(path, what: str) -> Path:
    path = Path(path)
    if path.is_dir():
        raise ConfigError(f"the {what} {path} is a folder, not a file")
    if not path.is_file():
        raise ConfigError(f"the {what} {path} does not exist")
    return path


def _text(path: Path, what: str) -> str:
    """The text of the file ``path``: UTF-8, and not empty."""
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError:
        raise ConfigError(f"the {what} {path} is not UTF-8 text (a binary or damaged "
                          "file?)") from None
    except OSError as exc:
        raise ConfigError(f"cannot read the {what} {path}: {exc.strerror}") from None
    if not text.strip():
        raise ConfigError(f"the {what} {path} is empty (a run or a copy cut short?)")
    return text


def _reject_constant(name):
    raise ValueError(f"{name} is not a number JSON allows")


class _RepeatedKey(ValueError):
    """A key given twice in one JSON object (json keeps the last without a word)."""


def _object(pairs) -> dict:
    obj = {}
    for key, value in pairs:
        if key in obj:
            raise _RepeatedKey(key)
        obj[key] = value
    return obj


def read_json(path, what: str = "JSON file", strict: bool = False):
    """The value of the JSON file ``path``. The per-run records hold NaN where a value is
    undefined (no survivor, no flux); ``strict`` refuses NaN and Infinity too (for files
    whose every number must be finite: the schema of each kind says which fields). A key
    given twice in one object is refused."""
    path = _existing_file(path, what)
    text = _text(path, what)
    try:
        return json.loads(text, object_pairs_hook=_object,
                          parse_constant=_reject_constant if strict else None)
    except _RepeatedKey as exc:
        raise ConfigError(f"the {what} {path} gives the key {exc.args[0]!r} twice in one "
                          "object: only the last would count; keep one") from None
    except ValueError as exc:
        raise ConfigError(f"the {what} {path} is not valid JSON ({exc}): a file cut short "
                          "or of another kind?") from None


def finite(value) -> bool:
    """True for a finite real number (bools are not numbers here)."""
    return isinstance(value, (int, float)) and not isinstance(value, bool) \
        and math.isfinite(value)


# --- configs (study YAML) ---------------------------------------------------------------

def _repeated_key(node):
    """The first key given twice in one mapping of the YAML node tree ``node``, as (key,
    line of the first, line of the repeat), or None. PyYAML keeps the last of the two
    without a word, so the first would be silently ignored."""
    import yaml

    todo, seen_nodes = [node], set()
    while todo:
        node = todo.pop()
        if node is None or id(node) in seen_nodes:  # an alias: checked where it was made
            continue
        seen_nodes.add(id(node))
        if isinstance(node, yaml.MappingNode):
            lines = {}
            for key, value in node.value:
                if isinstance(key, yaml.ScalarNode) and key.tag != "tag:yaml.org,2002:merge":
                    line = key.start_mark.line + 1
                    if (key.tag, key.value) in lines:
                        return key.value, lines[key.tag, key.value], line
                    lines[key.tag, key.value] = line
                todo += [key, value]
        elif isinstance(node, yaml.SequenceNode):
            todo += node.value
    return None


def read_yaml(path, what: str = "study config"):
    """The value of the YAML file ``path`` (PyYAML's safe loader), with a key given twice in
    any mapping refused (the line of each named) rather than the last one kept."""
    import yaml

    path = _existing_file(path, what)
    text = _text(path, what)
    loader = yaml.SafeLoader(text)
    try:
        node = loader.get_single_node()
        repeated = _repeated_key(node)
        if repeated:
            key, first, again = repeated
            lines = f"line {first}" if first == again else f"lines {first} and {again}"
            raise ConfigError(f"the {what} {path} gives the key {key!r} twice ({lines}): "
                              "only the last would count; keep one")
        return None if node is None else loader.construct_document(node)
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0]
        raise ConfigError(f"the {what} {path} is not valid YAML ({first})") from None
    finally:
        loader.dispose()


# --- records (the per-run JSON of a study) -----------------------------------------------

def _nan(value) -> bool:
    return isinstance(value, float) and math.isnan(value)


def _at_least_0(value) -> bool:
    return finite(value) and value >= 0


def _seed(value) -> bool:
    """An integer seed in the range of parameters.check_seed (one rule for runs, configs
    and records)."""
    from saltation.parameters import check_seed

    if not isinstance(value, int) or isinstance(value, bool):
        return False
    try:
        check_seed(value)
    except ConfigError:
        return False
    return True


def _numbers(mapping, nan: bool) -> bool:
    """A mapping whose numbers are finite (or NaN, with ``nan``)."""
    return isinstance(mapping, dict) and all(
        finite(v) or (nan and _nan(v)) for v in mapping.values()
        if isinstance(v, (int, float)) and not isinstance(v, bool))


def _scene(value) -> bool:
    from saltation.scenes import SCENES

    return isinstance(value, str) and value in SCENES


def _perturbations(kicks) -> bool:
    return isinstance(kicks, list) and all(
        isinstance(k, dict) and k.keys() == {"time", "restarted"} and _at_least_0(k["time"])
        and isinstance(k["restarted"], bool) for k in kicks)


# The fields of a per-run record (analysis/survival/records.py `record` writes them): field ->
# (what it holds and must be, the test of its value). NaN stands only where a value can be
# undefined; every record has each field of RECORD_FIELDS and may have those of
# RECORD_OPTIONAL; no record has any other.
RECORD_FIELDS = {
    "law": ("the contact law (its parameters' contact_model), a name",
            lambda v: isinstance(v, str) and v != ""),
    "start": ("where the run started: rest, saltating or flux",
              lambda v: v in ("rest", "saltating", "flux")),
    "theta": ("the Shields number, finite and > 0", lambda v: finite(v) and v > 0),
    "seed": ("the run's seed, an integer from 0 to 4294967295", _seed),
    "outcome": ("died or alive (transport at the cap)", lambda v: v in ("died", "alive")),
    "lifetime": ("the time transport lived (s), finite and >= 0", _at_least_0),
    "cap": ("the run's requested duration (s), finite and >= 0", _at_least_0),
    "q_sat": ("the saturated flux q~, finite, or NaN where it is undefined",
              lambda v: finite(v) or _nan(v)),
    "q_sat_err": ("its standard error, finite and >= 0, or NaN",
                  lambda v: _at_least_0(v) or _nan(v)),
    "wall_time": ("the run's CPU time (s), finite and >= 0, or NaN where it was lost",
                  lambda v: _at_least_0(v) or _nan(v)),
    "parameters": ("the run's parameters, a mapping of finite numbers, names and flags",
                   lambda v: _numbers(v, nan=False)),
    "versions": ("what made it (versions.model, the packages), a mapping",
                 lambda v: isinstance(v, dict)),
}
RECORD_OPTIONAL = {
    "scene": ("the scene: plain (where absent), perturb or lift", _scene),
    "ranks": ("the MPI ranks the run had (1 where absent), an integer >= 2",
              lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= 2),
    "duration_simulated": ("the time simulated (s), finite and >= 0, or null where it "
                           "was not kept", lambda v: v is None or _at_least_0(v)),
    "wind": ("the wind diagnostics, a mapping of numbers (NaN where no sample)",
             lambda v: _numbers(v, nan=True)),
    "perturbations": ("the perturb scene's kicks, a list of {time, restarted}",
                      _perturbations),
    "profiles": ("a flux sample's steady-state profiles, a mapping",
                 lambda v: isinstance(v, dict)),
    "bed": ("a flux sample's bed against time, a mapping", lambda v: isinstance(v, dict)),
    "source": ("where a recovered record came from, text", lambda v: isinstance(v, str)),
}


def _shown(value) -> str:
    text = json.dumps(value)
    return text if len(text) <= 60 else text[:57] + "..."


def read_record(path) -> dict:
    """The per-run record ``path``, checked field by field against RECORD_FIELDS and
    RECORD_OPTIONAL: a record cut short, hand-edited or of another kind is named, not
    counted (an outcome that is neither died nor alive would count as neither)."""
    what = "per-run record"
    r = read_json(path, what)
    redo = "redo its run (delete the record)"
    if not isinstance(r, dict):
        raise ConfigError(f"the {what} {path} holds {_shown(r)}, not a record (a mapping of "
                          f"{', '.join(RECORD_FIELDS)}): a file of another kind?")
    for field, (meaning, _) in RECORD_FIELDS.items():
        if field not in r:
            raise ConfigError(f"the {what} {path} has no {field} ({meaning}): a file of "
                              f"another kind or a record cut short; {redo}")
    for field, value in r.items():
        if field not in RECORD_FIELDS and field not in RECORD_OPTIONAL:
            raise ConfigError(f"the {what} {path} has a field {field!r} that no record has "
                              "(saltation.readers.RECORD_FIELDS): a file of another kind?")
        meaning, ok = RECORD_FIELDS.get(field) or RECORD_OPTIONAL[field]
        if not ok(value):
            raise ConfigError(f"the {what} {path} has {field} = {_shown(value)}: it must "
                              f"be {meaning}; {redo}")
    return r


# --- results (HDF5 result, LAMMPS dump) ----------------------------------------------------

def _nonempty_file(path, what: str) -> Path:
    path = _existing_file(path, what)
    if path.stat().st_size == 0:
        raise ConfigError(f"the {what} {path} is empty (a run or a copy cut short?)")
    return path


def _one_line(exc) -> str:
    return " ".join(str(exc).split())


def _hdf5_trouble(path: Path, what: str, exc: OSError) -> str:
    """What an HDF5 file that h5py cannot open is, in one line."""
    import re

    text = _one_line(exc)
    stored = re.search(r"stored_eof = (\d+)", text)
    if "truncated file" in text:
        of = f"{path.stat().st_size} of its {stored.group(1)} bytes" if stored else "cut"
        return (f"the {what} {path} is cut short ({of}: a copy or a write that did not "
                "finish): copy it again or rerun its run")
    if "file signature not found" in text:
        return f"the {what} {path} is not an HDF5 file (a file of another kind, or damaged)"
    return (f"the {what} {path} cannot be opened as HDF5 ({text}): damaged? copy it again "
            "or rerun its run")


class Result(dict):
    """The datasets read from an HDF5 result ({"flux/q": array, ...}) and its root
    attributes as ``attrs``, named as h5py names them: code written for an open file reads
    it unchanged, and the file is closed before any work on it."""

    def __init__(self, path, attrs: dict, data: dict):
        super().__init__(data)
        self.path, self.attrs = Path(path), attrs


# datasets of a result that are no series over GROUP/time (the wind's slab edges)
_NOT_SERIES = {"wind/heights"}


def read_result(path, datasets=(), attrs=(), finite=(), nonempty=(),
                what: str = "run result") -> Result:
    """The ``datasets`` (e.g. "flux/q") and the root attributes of the HDF5 file ``path``
    (output.write_h5: a run's result, or a run's profiles). Refused: a file missing, empty,
    cut short, not HDF5 or not complete (no complete = True); one without a dataset of
    ``datasets`` or an attribute of ``attrs``; a series (GROUP/x read with GROUP/time) of
    another length than its times; a NaN or inf in one of ``finite`` (datasets or
    attributes whose every value must be finite: the caller says which); no value in one
    of the datasets ``nonempty``."""
    import h5py
    import numpy as np

    path = _nonempty_file(path, what)
    older = "a file of another kind, of an older version or damaged (rerun its run)"
    try:
        h5 = h5py.File(path, "r")
    except OSError as exc:
        raise ConfigError(_hdf5_trouble(path, what, exc)) from None
    try:
        with h5:
            found = {k: v.decode() if isinstance(v, bytes) else v
                     for k, v in h5.attrs.items()}
            if not bool(found.get("complete", False)):
                raise ConfigError(f"the {what} {path} is not complete (no complete = True, "
                                  "which a whole write sets last): rerun its run")
            for name in attrs:
                if name not in found:
                    raise ConfigError(f"the {what} {path} has no attribute {name!r}: {older}")
            data = {}
            for name in datasets:
                node = h5.get(name)
                if not isinstance(node, h5py.Dataset):
                    raise ConfigError(f"the {what} {path} has no dataset {name}: {older}")
                data[name] = node[()]
    except ConfigError:
        raise
    except (OSError, RuntimeError, ValueError, KeyError) as exc:  # what HDF5 finds damaged
        raise ConfigError(f"the {what} {path} is damaged inside ({_one_line(exc)}): copy it "
                          "again or rerun its run") from None
    for name, values in data.items():
        times = data.get(name.rsplit("/", 1)[0] + "/time")
        if times is not None and name not in _NOT_SERIES and np.ndim(values) \
                and len(values) != len(times):
            raise ConfigError(f"the {what} {path} is damaged: {name} holds {len(values)} "
                              f"values for {len(times)} times")
    for name in finite:
        values = data[name] if name in data else found[name]
        if not np.isfinite(np.asarray(values, dtype=float)).all():
            raise ConfigError(f"the {what} {path} holds NaN or inf in {name}: its run's "
                              "numbers blew up (see its LAMMPS log); rerun it with sound "
                              "parameters")
    for name in nonempty:
        if not np.size(data[name]):
            raise ConfigError(f"the {what} {path} holds no {name} (a run shorter than one "
                              "record of it?): rerun it for longer")
    return Result(path, found, data)


# A run's profiles file (analysis/run/profiles.py: analyse_run writes what steady_profiles
# returns): every dataset, and the attributes that figures 4-6 and the Bagnold focus use.
PROFILE_DATASETS = ("grain_heights", "concentration", "flux_density", "q_dump_time", "q_dump",
                    "wind_heights", "u", "tau_heights", "tau_g", "f_heights", "f")
PROFILE_ATTRS = ("theta", "u_star", "diameter", "rho_a_u_star2", "h0_mean", "origin_mean")


def read_profiles(path) -> dict:
    """A run's profiles file as one mapping of its datasets and attributes, each number of
    them finite (a profile with a NaN would draw nothing, or move the focus)."""
    r = read_result(path, PROFILE_DATASETS, PROFILE_ATTRS,
                    finite=PROFILE_DATASETS + PROFILE_ATTRS, what="profiles file")
    return {**r, **r.attrs}


# the columns of a run's dump (lammps_inputs/run.lmp)
DUMP_COLUMNS = ("id", "type", "x", "y", "z", "vx", "vy", "vz", "diameter", "mass")
_FRAME = b"ITEM: TIMESTEP\n"
_HEADER_LINES = 9  # TIMESTEP, step, NUMBER OF ATOMS, n, BOX BOUNDS, 3 bounds, ATOMS


class DumpIndex:
    """Where each frame of a checked dump begins (bytes), its step, and the grains in
    every frame."""

    def __init__(self, offsets: list, steps: list, n_atoms: int):
        self.offsets, self.steps, self.n_atoms = offsets, steps, n_atoms


def _first_header(mm, path: Path, what: str) -> tuple[int, bytes]:
    """The grains per frame and the line of columns (ITEM: ATOMS ...) from the first
    frame's header, which must be that of a run's dump: the step 0 (every run counts from
    0) and the columns of DUMP_COLUMNS."""
    rerun = "rerun its run"
    if mm[:len(_FRAME)] != _FRAME:
        begins = bytes(mm[:16])
        if begins.startswith(b"\0"):
            raise ConfigError(f"the {what} {path} begins with NUL bytes, not with a frame "
                              "(ITEM: TIMESTEP): padding from a --resume whose RUN.dump."
                              f"partial was damaged or missing; {rerun}")
        if begins.startswith(b"\x89HDF"):
            raise ConfigError(f"the {what} {path} is an HDF5 file, not a LAMMPS text dump "
                              "(give RUN.dump, not RUN.h5)")
        raise ConfigError(f"the {what} {path} does not begin with a frame (ITEM: TIMESTEP) "
                          f"but with {begins!r}: not a LAMMPS text dump, or damaged")
    lines = mm[:1 << 16].split(b"\n", _HEADER_LINES)[:_HEADER_LINES]
    try:
        if len(lines) < _HEADER_LINES or lines[2] != b"ITEM: NUMBER OF ATOMS" \
                or not lines[4].startswith(b"ITEM: BOX BOUNDS") \
                or not lines[8].startswith(b"ITEM: ATOMS"):
            raise ValueError
        step, n = int(lines[1]), int(lines[3])
        if any(len([float(v) for v in bounds.split()]) not in (2, 3) for bounds in lines[5:8]):
            raise ValueError
    except ValueError:
        raise ConfigError(f"the header of the first frame of the {what} {path} is damaged "
                          f"or cut short; {rerun}") from None
    missing = [c for c in DUMP_COLUMNS if c.encode() not in lines[8].split()[2:]]
    if missing:
        raise ConfigError(f"the {what} {path} has no column {', '.join(missing)} (a run's "
                          f"dump has {' '.join(DUMP_COLUMNS)}): a dump of another kind")
    if n < 1:
        raise ConfigError(f"the {what} {path} holds no grain in its first frame")
    if step != 0:
        raise ConfigError(f"the {what} {path} begins at step {step}, not 0: its first "
                          "frames are missing (a --resume without its RUN.dump.partial?); "
                          f"{rerun}")
    return n, lines[8]


def index_dump(path, what: str = "dump") -> DumpIndex:
    """Check a run's LAMMPS text dump without parsing its numbers (dumps reach 100s of MB:
    bytes are searched, at the speed of the disk): it begins with a run's first frame
    (``_first_header``); every frame has a whole header with the first one's columns and
    grains, then one whole line of ASCII text per grain (no NUL byte), at a later step
    than the frame before; the last frame is whole. Returns where the frames begin, so
    that the reader need not look for them again."""
    import mmap

    path = _nonempty_file(path, what)
    with open(path, "rb") as fh, mmap.mmap(fh.fileno(), 0, access=mmap.ACCESS_READ) as mm:
        n, columns = _first_header(mm, path, what)
        lines, offsets, steps, start = n + _HEADER_LINES, [], [], 0
        while start < len(mm):
            end = mm.find(b"\n" + _FRAME, start)
            end = len(mm) if end < 0 else end + 1
            frame = mm[start:end]
            where = f"frame {len(offsets)} (byte {start})"
            head = frame[:1 << 12].split(b"\n", _HEADER_LINES)
            try:
                step, count = int(head[1]), int(head[3])
                if head[2] != b"ITEM: NUMBER OF ATOMS" or head[8] != columns \
                        or not head[4].startswith(b"ITEM: BOX BOUNDS"):
                    raise ValueError
            except (ValueError, IndexError):
                bad = ("cut short or damaged: the last frame is cut short" if end == len(mm)
                       else "damaged (unlike the first frame's)")
                raise ConfigError(f"in the {what} {path}, the header of {where} is {bad}; "
                                  "rerun its run") from None
            where = f"{where}, step {step},"
            if steps and step <= steps[-1]:
                raise ConfigError(f"in the {what} {path}, {where} follows step {steps[-1]}: "
                                  "frames out of order or repeated (a --resume whose RUN."
                                  "dump.partial was not that of its checkpoint?); rerun its "
                                  "run")
            if count != n:
                raise ConfigError(f"in the {what} {path}, {where} holds {count} grains, the "
                                  f"first frame {n}: frames of several runs, or damaged")
            if b"\0" in frame:
                raise ConfigError(f"in the {what} {path}, {where} holds NUL bytes (padding "
                                  "from a damaged --resume, or a disk fault); rerun its run")
            if not frame.isascii():
                raise ConfigError(f"in the {what} {path}, {where} holds bytes that are no "
                                  "text (a disk fault, or a file of another kind appended?); "
                                  "rerun its run")
            if not frame.endswith(b"\n"):  # (only the last frame can end so)
                raise ConfigError(f"in the {what} {path}, {where} ends in the middle of a "
                                  "line: the last frame is cut short; rerun its run")
            got = frame.count(b"\n")
            if got != lines:
                cut = "the last frame is cut short" if end == len(mm) else "damaged"
                raise ConfigError(f"in the {what} {path}, {where} has {got} lines, not "
                                  f"{lines} (9 + one per grain): {cut}; rerun its run")
            offsets.append(start)
            steps.append(step)
            start = end
    return DumpIndex(offsets, steps, n)


_READER = []  # the MDAnalysis reader class of checked dumps, once made


def _checked_reader():
    """MDAnalysis' dump reader that takes the frames ``index_dump`` found (its own search
    reads every line once more) and refuses a frame whose numbers do not parse or are not
    finite. Made on first use: only the commands that read a dump import MDAnalysis."""
    if _READER:
        return _READER[0]
    import numpy as np
    from MDAnalysis.coordinates.LAMMPS import DumpReader

    class CheckedDumpReader(DumpReader):  # (no format of its own: LAMMPSDUMP stays as it is)
        def __init__(self, filename, dump_index=None, dump_what="dump", **kwargs):
            self._what = dump_what  # a copy is made without the index: it checks again
            self.dump_index = dump_index or index_dump(filename, dump_what)
            super().__init__(filename, **kwargs)

        @property
        def n_frames(self):
            self._offsets = self.dump_index.offsets
            return len(self._offsets)

        def _read_next_timestep(self):
            frame = self.ts.frame + 1
            where = f"the {self._what} {self.filename}, frame {frame}"
            try:
                ts = super()._read_next_timestep()
            except ConfigError:
                raise
            except (ValueError, IndexError) as exc:
                raise ConfigError(f"in {where}, a line cannot be read ({_one_line(exc)}): "
                                  "damaged; rerun its run") from None
            values = {"positions": ts.positions, "velocities": ts.velocities,
                      "diameters": ts.data.get("diameter", 0.0),
                      "masses": ts.data.get("mass", 0.0)}
            for name, v in values.items():
                if not np.isfinite(v).all():
                    raise ConfigError(f"in {where} (step {ts.data.get('step')}), grain "
                                      f"{name} are NaN or inf: the run's numbers blew up "
                                      "(see its LAMMPS log); rerun it with sound parameters")
            return ts

    _READER.append(CheckedDumpReader)
    return CheckedDumpReader


def open_dump(path, dt: float, what: str = "dump"):
    """An MDAnalysis Universe of the run's dump ``path``, checked by ``index_dump`` (each
    frame's numbers when it is read); ``dt`` is the MD time step (s): a frame's time is
    then ``ts.time`` = step * dt (s). ``trajectory.dump_index.steps`` are the frames' steps,
    known without reading the frames."""
    import warnings

    import MDAnalysis as mda

    index = index_dump(path, what)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        try:
            return mda.Universe(str(path), topology_format="LAMMPSDUMP",
                                format=_checked_reader(), dt=dt, dump_index=index,
                                dump_what=what, additional_columns=["diameter", "mass"])
        except ConfigError:
            raise
        except (ValueError, IndexError) as exc:
            raise ConfigError(f"the first frame of the {what} {path} cannot be read "
                              f"({_one_line(exc)}): damaged; rerun its run") from None


# --- run inputs (bed data file, checkpoint, wind state) -------------------------------------

# the parameters a bed's grains carry: a run whose values differ would record what its
# grains are not (its other bed parameters only shaped how the bed settled)
GRAIN_PARAMETERS = ("n_grains", "box_width", "box_height", "diameter", "diameter_spread",
                    "diameter_cutoff", "grain_density", "dimension", "box_depth")


def read_bed(path) -> dict:
    """The header (atoms, per-type counts, box) and atoms (id, type, diameter, density,
    x, y) of a bed data file, checked: a LAMMPS data file of grains, as many atoms as its
    header says, every number finite, every grain inside the box."""
    from saltation import datafile

    path = _existing_file(path, "bed file")
    try:
        head = datafile.read_header(path)
        atoms = datafile.read_atoms(path)
    except UnicodeDecodeError:
        raise ConfigError(f"bed file {path} is not a LAMMPS data file (not text)") from None
    except OSError as exc:
        raise ConfigError(f"cannot read the bed file {path}: {exc.strerror}") from None
    except (ValueError, IndexError) as exc:
        raise ConfigError(f"bed file {path} is not a LAMMPS data file of grains ({exc})") \
            from None
    rows = len(atoms["id"])
    if head["atoms"] != rows:
        raise ConfigError(f"bed file {path} is cut short or damaged: its header says "
                          f"{head['atoms']} atoms, its Atoms section holds {rows}")
    if None in (head["xlo"], head["xhi"], head["ylo"], head["yhi"]):
        raise ConfigError(f"bed file {path} gives no box (xlo xhi, ylo yhi lines)")
    import numpy as np

    for name in ("diameter", "density", "x", "y"):
        bad = ~np.isfinite(atoms[name])
        if bad.any():
            raise ConfigError(f"bed file {path}: grain {int(atoms['id'][bad][0])} has a "
                              f"non-finite {name}")
    outside = ((atoms["x"] < head["xlo"]) | (atoms["x"] > head["xhi"])
               | (atoms["y"] < head["ylo"]) | (atoms["y"] > head["yhi"]))
    if outside.any():
        i = int(np.flatnonzero(outside)[0])
        raise ConfigError(f"bed file {path}: grain {int(atoms['id'][i])} at (x, y) = "
                          f"({atoms['x'][i]:.6g}, {atoms['y'][i]:.6g}) m lies outside the box "
                          f"[{head['xlo']:.6g}, {head['xhi']:.6g}] x [{head['ylo']:.6g}, "
                          f"{head['yhi']:.6g}] m")
    return {"header": head, "atoms": atoms}


def check_bed_made_with(path, atoms: dict, p: dict) -> None:
    """ConfigError unless the bed ``path`` (its ``atoms`` from read_bed) was made with
    this run's GRAIN_PARAMETERS: from its sidecar PATH.json where there is one
    (``saltation bed`` and --final-state write it), and from its grains' densities in
    any case."""
    import numpy as np

    from saltation import datafile

    path = Path(path)
    mobile = atoms["type"] == datafile.MOBILE
    density = atoms["density"][mobile]
    if density.size and not np.allclose(density, p["grain_density"], rtol=1e-9, atol=0):
        raise ConfigError(f"bed file {path} holds grains of density {density[0]:.6g} kg/m^3, "
                          f"but grain_density = {p['grain_density']:.6g} kg/m^3: use a bed "
                          "made with the same grain_density")
    side = datafile.sidecar(path)
    if not side.is_file():
        return
    made = read_json(side, "bed's sidecar")
    made = made.get("parameters", {}) if isinstance(made, dict) else {}
    differ = [name for name in GRAIN_PARAMETERS
              if name in made and not _same(made[name], p[name])]
    if differ:
        said = ", ".join(f"{n} = {made[n]:g} (this run: {p[n]:g})" for n in differ)
        raise ConfigError(f"bed file {path} was made with {said} ({side}): make a bed with "
                          "this run's values (saltation bed --set ...), or run with the bed's")


def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)):
        return math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0)
    return a == b


_RESTART_MAGIC = b"LammpS RestartT\0"  # how every LAMMPS restart file begins


def check_restart(path, what: str = "restart", how: str = "remake it (rerun the run that "
                  "wrote it with --final-state), or remove it to start from the data file "
                  "alone") -> Path:
    """A LAMMPS restart file (a --final-state's FILE.restart, a checkpoint's): present,
    not empty, and beginning as LAMMPS writes one (a cut-short one LAMMPS itself refuses
    when it reads it: ``simulation.open_system`` names the file then). ``how``: what to
    do about a bad one."""
    path = _existing_file(path, what)
    with open(path, "rb") as fh:
        head = fh.read(len(_RESTART_MAGIC))
    if head != _RESTART_MAGIC:
        kind = "is empty" if not head else "is not a LAMMPS restart file"
        raise ConfigError(f"the {what} {path} {kind}: {how}")
    return path


def read_wind_state(path) -> dict:
    """The relaxed grain stress a --final-state leaves beside it (FILE.wind.json):
    slab_edges (m, increasing) and tau_g (Pa), finite lists of one length."""
    state = read_json(path, "wind state", strict=True)
    edges = state.get("slab_edges") if isinstance(state, dict) else None
    tau = state.get("tau_g") if isinstance(state, dict) else None
    if not (isinstance(edges, list) and isinstance(tau, list) and edges
            and len(edges) == len(tau) and all(map(finite, edges + tau))):
        raise ConfigError(f"the wind state {path} is not one a run writes (slab_edges and "
                          "tau_g: lists of finite numbers of one length): remake it, or "
                          "remove it to start the wind from the log law")
    if any(b <= a for a, b in zip(edges[:-1], edges[1:])):
        raise ConfigError(f"the wind state {path}: its slab_edges do not increase")
    return state


# --- a study's numbers (results/study.json) --------------------------------------------

def read_study_numbers(path) -> dict:
    """A study's numbers (workflow/scripts/aggregate.py writes them as strict JSON, a
    number not measured as null): null read back as NaN inside each entry, for the
    figures' arithmetic, while an entry that is null as a whole (a fit not made) stays
    None."""
    numbers = read_json(path, "study's numbers", strict=True)
    if not isinstance(numbers, dict):
        raise ConfigError(f"the study's numbers {path} are not a JSON object: rerun the "
                          "study's aggregate step (snakemake)")

    def nan_for_null(x):
        if x is None:
            return math.nan
        if x in ("inf", "-inf"):  # (output.strict_json writes the infinities so)
            return float(x)
        if isinstance(x, dict):
            return {k: nan_for_null(v) for k, v in x.items()}
        if isinstance(x, list):
            return [nan_for_null(v) for v in x]
        return x

    # a fit not made (flux_fit, settle_fit: null) stays None; a number not measured
    # (theta_c: null) is NaN, as the figures' arithmetic expects
    return {k: v if k in ("config", "versions") or (v is None and k.endswith("_fit"))
            else nan_for_null(v) for k, v in numbers.items()}
