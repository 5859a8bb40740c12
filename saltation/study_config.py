"""The study (Snakemake) configuration: its JSON schema and validation.

The schema of ``parameters:`` is generated from the parameter table, so a key
misspelt in a config file is the same clear error as on the command line.
"""
from __future__ import annotations

import math
import re

import jsonschema

from saltation import parameters
from saltation.parameters import ConfigError
from saltation.readers import read_yaml
from saltation.scenes import SCENES

# The bed of the strong-wind run (figure 6, u* = 1.4 m/s, theta about 0.45): at theta = 0.45
# a bed of 500 grains nearly empties (its surface falls from 2.9 D to 1.2 D) and gives 12 %
# more flux than one of 1000, which is within 3 % of one of 2000 (docs/flux_law.md, bed
# depletion); the default sweep's other runs (theta up to 0.1) keep the 500, where 1000
# grains give 1.01 +- 0.012 times their flux. A study with a deeper bed keeps its own.
STRONG_WIND_GRAINS = 1000


def schema() -> dict:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "type": "object",
        "additionalProperties": False,
        "required": ["thetas", "seeds", "duration"],
        "properties": {
            "name": {"type": "string", "default": "study",
                     "description": "the study's name (its report's title)"},
            "thetas": {"type": "array", "minItems": 1,
                       "items": {"type": "number", "exclusiveMinimum": 0},
                       "description": "Shields numbers of the sweep"},
            "scenes": {"type": "array", "minItems": 1, "default": ["plain"],
                       "items": {"enum": list(SCENES)},
                       "description": "the scenes run at every theta and seed: plain (grains "
                                      "released at wind-on), perturb (the bed kicked every "
                                      "perturb_period), lift (aerodynamic lift on)"},
            "seeds": {"type": "array", "minItems": 1, "items": {"type": "integer"},
                      "description": "one bed per seed, reused by every theta"},
            "duration": {"type": "number", "exclusiveMinimum": 0,
                         "description": "physical time per run (s)"},
            "dump": {"type": "boolean", "default": True,
                     "description": "write each run's LAMMPS dump (for the snapshot figure "
                                    "and movies; the largest output)"},
            "ranks": {
                "type": "integer", "minimum": 1, "default": 1,
                "description": "MPI ranks of every run (`saltation run --ranks`): each run job "
                               "takes that many cores here and asks SLURM for that many "
                               "tasks; worth it for large boxes and 3D beds only"},
            "checkpoint_interval": {
                "type": "number", "minimum": 0,
                "description": "physical time between a run's checkpoints (s; 0: none); "
                               "default: that of `saltation run --checkpoint-interval`"},
            "continuation": {
                "type": "object", "additionalProperties": False,
                "description": "step theta down from a saltating state: the first theta "
                               "continues the final state of the from-rest run at `from_theta`,"
                               " every next one the final state of the one before",
                "required": ["from_theta", "thetas"],
                "properties": {
                    **_continued_runs(),
                    "duration": {"type": "number", "exclusiveMinimum": 0,
                                 "description": "physical time per step (s); default: duration"},
                }},
            "lifetime": {
                "type": "object", "additionalProperties": False,
                "description": "lifetime of the saltating state: the final state of every "
                               "seed's from-rest run at `from_theta` continued at each theta "
                               "of `thetas` (not a chain: each from the same saturated state)",
                "required": ["from_theta", "thetas", "duration"],
                "properties": {
                    **_continued_runs(),
                    "duration": {"type": "number", "exclusiveMinimum": 0,
                                 "description": "the cap (s): runs stop earlier when "
                                                "transport dies"},
                }},
            "strong_wind": {
                "type": "object", "additionalProperties": False,
                "description": "one run at a strong wind for figure 6 (feedback against the "
                               "log law)",
                "properties": {
                    "u_star": {"type": "number", "exclusiveMinimum": 0, "default": 1.4,
                               "description": "shear velocity (m/s); docs/model.md (figures): 1.4 m/s"},
                    "duration": {"type": "number", "exclusiveMinimum": 0, "default": 0.5,
                                 "description": "physical time of the run (s)"},
                    "n_grains": {"type": "integer", "minimum": 1, "default": STRONG_WIND_GRAINS,
                                 "description": "mobile grains of this run's own bed (1; "
                                                "default: 1000 or the study's n_grains if "
                                                "larger): a strong wind empties the default "
                                                "bed of 500 (docs/flux_law.md, bed depletion)"},
                }},
            "records": {
                "type": "array", "uniqueItems": True, "default": ["rest", "saltating"],
                "items": {"enum": ["rest", "saltating", "flux"]},
                "description": "which runs leave a per-run record (records/, small JSON "
                               "meant to be committed; target `records`): the runs from "
                               "rest and/or the lifetime runs of the saltating state, or "
                               "(flux) the runs from rest as samples of the saturated flux, "
                               "which may stop early once it is known to flux_precision"},
            "search": _search_schema(),
            "report": {"type": "boolean", "default": True,
                       "description": "annotate the figures for `snakemake --report`"},
            "parameters": {"type": "object", "additionalProperties": False, "default": {},
                           "properties": parameters.json_schema_properties(),
                           "description": "model parameters changed from their defaults "
                                          "(name: value; `saltation params` lists them with "
                                          "units, defaults and sources)"},
        },
    }


def _kind(prop: dict) -> str:
    """A schema entry's type in words."""
    if "enum" in prop:
        return "one of " + ", ".join(map(str, prop["enum"]))
    kind = prop.get("type", "")
    if kind == "array":
        item = _kind(prop.get("items", {}))
        return f"list of {item}s" if " " not in item else f"list, each {item}"
    return {"number": "number", "integer": "integer", "boolean": "true/false",
            "string": "text", "object": "block"}.get(kind, kind)


def _keys(sch: dict, prefix: str = ""):
    """(key path, entry, required) of every key of a schema, blocks before their keys."""
    for key, prop in sch.get("properties", {}).items():
        path = f"{prefix}{key}"
        yield path, prop, key in sch.get("required", ())
        if prop.get("type") == "object" and key != "parameters":
            yield from _keys(prop, path + "/")


def keys_table() -> str:
    """Every key of a study config (from the schema: one place): its type, default and
    meaning, as a markdown page (docs/config.md; `saltation check --keys`)."""
    import json

    lines = ["# The keys of a study config", "",
             "Generated from the schema (saltation/study_config.py, the search block from "
             "analysis/survival/onset_search.py) by `saltation check --keys > docs/config.md`; "
             "`saltation check CONFIG` checks a config against it. A key in a block is "
             "written block/key: in YAML, nested under the block.", "",
             "| key | type | default | meaning |", "|---|---|---|---|"]
    for path, prop, required in _keys(schema()):
        default = ("required" if required else
                   json.dumps(prop["default"]) if "default" in prop else "-")
        meaning = prop.get("description", "").replace("|", "/")
        lines.append(f"| `{path}` | {_kind(prop)} | {default} | {meaning} |")
    return "\n".join(lines) + "\n"


def _check_unknown_keys(value, sch: dict, where=()) -> None:
    """A key the schema does not know is refused with the close ones named, as the
    command line does for parameters (jsonschema would only say "Additional properties
    are not allowed")."""
    import difflib

    if not isinstance(value, dict) or "properties" not in sch:
        return
    known = sch["properties"]
    for key in value:
        if key not in known and sch.get("additionalProperties") is False:
            close = difflib.get_close_matches(str(key), list(known), n=3, cutoff=0.6)
            hint = f" (did you mean {', '.join(close)}?)" if close else ""
            place = "/".join(map(str, where)) or "the top level"
            lists = ("`saltation params` lists them" if where[-1:] == ("parameters",)
                     else "`saltation check --keys` lists them")
            raise ConfigError(f"config error at {place}: unknown key {key!r}{hint}; {lists}")
        if key in known:
            _check_unknown_keys(value[key], known[key], (*where, key))


def _search_schema() -> dict:
    from saltation.analysis.survival.onset_search import SCHEMA

    return SCHEMA


def _continued_runs() -> dict:
    """The schema of what `continuation` and `lifetime` share: where their runs start
    (the from-rest runs at from_theta of a scene) and at which theta they go on."""
    return {"from_theta": {"type": "number", "exclusiveMinimum": 0,
                           "description": "the theta of the from-rest runs whose final "
                                          "states are continued (one of `thetas`)"},
            "thetas": {"type": "array", "minItems": 1,
                       "items": {"type": "number", "exclusiveMinimum": 0},
                       "description": "the Shields numbers the saltating states go on at"},
            "scene": {"enum": list(SCENES), "default": "plain",
                      "description": "the scene of those from-rest runs (one of `scenes`)"}}


def _check_start(config: dict, key: str, why: str) -> dict:
    """The `key` block (continuation or lifetime) with its scene filled in; its runs must
    start from runs the study makes."""
    block = config[key]
    block.setdefault("scene", "plain")
    if block["from_theta"] not in config["thetas"]:
        raise ConfigError(f"config error at {key}/from_theta: {block['from_theta']} is not "
                          f"one of `thetas` ({why})")
    if block["scene"] not in config["scenes"]:
        raise ConfigError(f"config error at {key}/scene: {block['scene']!r} is not one of "
                          "`scenes`")
    return block


# a number as YAML 1.2 writes it; PyYAML (YAML 1.1, also Snakemake's --configfile) reads
# one without a dot or without the exponent's sign, such as 1e-4, as a string
_YAML12_NUMBER = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")


def _numbers_as_numbers(value, sch: dict):
    """``value`` with every string that is a YAML 1.2 number where ``sch`` (the schema of
    that place) asks for a number made a float, in place for mappings and lists."""
    kinds = sch.get("type")
    if "number" in (kinds if isinstance(kinds, list) else [kinds]) \
            and isinstance(value, str) and _YAML12_NUMBER.fullmatch(value.strip()):
        return float(value)
    if isinstance(value, dict):
        for key, sub in sch.get("properties", {}).items():
            if key in value:
                value[key] = _numbers_as_numbers(value[key], sub)
    elif isinstance(value, list) and "items" in sch:
        value[:] = [_numbers_as_numbers(v, sch["items"]) for v in value]
    return value


def _check_finite(value, where=()) -> None:
    """NaN and the infinities (YAML's .nan, .inf) are no value of any key: refused wherever
    they stand (a schema's minimum lets NaN through, as every comparison with it is
    false), the place named."""
    if isinstance(value, float) and not math.isfinite(value):
        raise ConfigError(f"config error at {'/'.join(map(str, where)) or '(top level)'}: "
                          f"{value} is not a finite number")
    items = value.items() if isinstance(value, dict) else \
        enumerate(value) if isinstance(value, list) else ()
    for key, sub in items:
        _check_finite(sub, (*where, key))


def _check_seeds(config: dict) -> None:
    """Each seed within the range every run takes (parameters.check_seed)."""
    for i, seed in enumerate(config["seeds"]):
        try:
            parameters.check_seed(seed)
        except ConfigError as exc:
            raise ConfigError(f"config error at seeds/{i}: {exc}") from None


def _check_no_repeats(config: dict) -> None:
    """A value repeated in a list that names runs (thetas, scenes, seeds, the continuation's
    and the lifetime's thetas) would name the same run twice: refused, the repeat named.
    Thetas count as the same when their path labels (6 significant digits) agree."""
    run_lists = {("thetas",): theta_label, ("scenes",): str, ("seeds",): int,
                 ("continuation", "thetas"): theta_label, ("lifetime", "thetas"): theta_label}
    for keys, label in run_lists.items():
        values = config
        for key in keys:
            values = (values or {}).get(key)
        seen = {}
        for i, v in enumerate(values or []):
            j = seen.setdefault(label(v), i)
            if j != i:
                where = "/".join(keys)
                same = (f"repeats {where}/{j}" if v == values[j] else f"names the same runs "
                        f"as {where}/{j} ({values[j]}; to 6 significant digits)")
                raise ConfigError(f"config error at {where}/{i}: {v} {same}: each value "
                                  "names its own runs, remove the repeat")


def _check_search(config: dict) -> None:
    """An adaptive onset search (analysis/survival/onset_search.py) places runs of one scene (from
    rest: plain, perturb or lift; the saltating state: plain): its config asks for those
    records and nothing it cannot place."""
    from saltation.analysis.survival.onset_search import settings

    start = "saltating" if config.get("lifetime") else "rest"
    if len(config["scenes"]) != 1 or (start == "saltating" and config["scenes"] != ["plain"]):
        allowed = "[plain]" if start == "saltating" else "[plain], [perturb] or [lift]"
        raise ConfigError(f"config error at scenes: an onset search runs one scene ({allowed}"
                          f"), got {config['scenes']}")
    if config["records"] != [start]:
        block = "with" if start == "saltating" else "without"
        raise ConfigError(f"config error at records: an onset search {block} a lifetime "
                          f"block records its runs from {start} (records: [{start}]), got "
                          f"{config['records']}")
    if config.get("continuation"):
        raise ConfigError("config error at search: an onset search has no continuation "
                          "runs; make those a study of their own")
    s = settings(config)
    if s["min_runs"] > s["max_runs"]:
        raise ConfigError(f"config error at search/min_runs: {s['min_runs']} is more than "
                          f"max_runs ({s['max_runs']})")


def validate(config: dict) -> dict:
    """Fill defaults and check ``config``; raise ConfigError naming the bad key. Numbers
    that YAML 1.1 left as strings (1e-4) become numbers, in ``config`` itself."""
    sch = schema()
    for key, prop in sch["properties"].items():
        if "default" in prop and key not in config:
            config[key] = prop["default"]
    _numbers_as_numbers(config, sch)
    _check_finite(config)
    _check_unknown_keys(config, sch)
    errors = sorted(jsonschema.Draft202012Validator(sch).iter_errors(config), key=str)
    if errors:
        e = errors[0]
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        raise ConfigError(f"config error at {where}: {e.message}")
    _check_seeds(config)
    _check_no_repeats(config)
    resolved = parameters.resolve(config["parameters"])  # cross-checks of the table
    if config.get("continuation") is not None:
        cont = _check_start(config, "continuation", "the continuation starts from that run")
        cont.setdefault("duration", config["duration"])
        steps = [cont["from_theta"], *cont["thetas"]]
        if any(b >= a for a, b in zip(steps, steps[1:])):
            raise ConfigError("config error at continuation/thetas: they must decrease, "
                              f"starting below from_theta ({steps})")
    if config.get("lifetime") is not None:
        _check_start(config, "lifetime", "the saturated states are its runs")
    if config.get("search") is not None:
        _check_search(config)
    lifetimes = [r for r in config["records"] if r in ("rest", "saltating")]
    if lifetimes and resolved["flux_precision"] > 0:
        raise ConfigError(f"config error at records: {lifetimes} records are samples of a "
                          "lifetime and need runs to their cap (flux_precision = 0); a study "
                          "of the saturated flux that stops at a precision records [flux]")
    strong = config.get("strong_wind")
    if strong is not None:
        strong.setdefault("u_star", 1.4)
        strong.setdefault("duration", 0.5)
        # never shallower than the study's own bed
        strong.setdefault("n_grains", max(STRONG_WIND_GRAINS, resolved["n_grains"]))
    return config


def load_and_validate(path) -> dict:
    """Read a study config file (saltation.readers.read_yaml: missing, empty, not UTF-8,
    not YAML or a key given twice is a ConfigError) and ``validate`` it; its errors name
    the file."""
    config = read_yaml(path, "study config")
    if not isinstance(config, dict):
        raise ConfigError(f"the study config {path} must be a mapping of keys (thetas, seeds, "
                          "duration, ...)")
    try:
        return validate(config)
    except ConfigError as exc:
        raise ConfigError(f"the study config {path}: {exc}") from None


def theta_label(theta: float) -> str:
    """Path label of a Shields number (rounded: no float noise in file names)."""
    return f"{float(theta):.6g}"


# where a run's per-run record goes in its study folder (analysis/survival/records.py writes it;
# the workflow's record rules and `records` target, and `make statistics-status`, use this)
RECORD_PATH = "records/{start}/{scene}/theta{theta}/seed{seed}.json"


def record_files(config: dict, folder=".") -> list[str]:
    """The per-run records a validated study config plans (its `records`): of its runs
    from rest and of its lifetime runs, as paths in its study folder. With a `search`
    block, the runs from rest are the next round of the adaptive onset search given the
    records already in ``folder`` (analysis/survival/onset_search.py): the records present and
    the round it asks for."""
    if config.get("search") is not None:
        from saltation.analysis.survival.onset_search import outcomes_of, plan, scene_of, start_of

        start, scene = start_of(config), scene_of(config)
        runs = list(outcomes_of(config, folder)) + plan(config, folder)
        return [RECORD_PATH.format(start=start, scene=scene, theta=theta_label(t),
                                   seed=int(seed)) for t, seed in runs]
    plans = []
    if "rest" in config["records"]:
        plans += [("rest", sc, t) for sc in config["scenes"] for t in config["thetas"]]
    if "flux" in config["records"]:
        plans += [("flux", sc, t) for sc in config["scenes"] for t in config["thetas"]]
    if "saltating" in config["records"] and config.get("lifetime"):
        plans += [("saltating", config["lifetime"]["scene"], t)
                  for t in config["lifetime"]["thetas"]]
    return [RECORD_PATH.format(start=start, scene=sc, theta=theta_label(t), seed=int(seed))
            for start, sc, t in plans for seed in config["seeds"]]


def fingerprint(parameters: dict, names=None) -> str:
    """What a study's job depends on besides its input files: every parameter value it
    uses (the config's and the defaults', resolved) and the project's version, as a short
    hash. The workflow passes it as a param, so Snakemake redoes a job when a default
    or the version changes, and not when only the checkout's location does."""
    import hashlib
    import json

    import saltation
    from saltation.parameters import resolve

    used = {k: v for k, v in resolve(parameters).items() if names is None or k in names}
    text = json.dumps({"parameters": used, "saltation": saltation.__version__}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]
