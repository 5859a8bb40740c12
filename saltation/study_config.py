"""The study (Snakemake) configuration: its JSON schema and validation.

The schema of ``parameters:`` is generated from the parameter table, so a key
misspelt in a config file is the same clear error as on the command line.
"""
from __future__ import annotations

import jsonschema

from saltation import parameters
from saltation.parameters import ConfigError
from saltation.scenes import SCENES


def schema() -> dict:
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "type": "object",
        "additionalProperties": False,
        "required": ["thetas", "seeds", "duration"],
        "properties": {
            "name": {"type": "string", "default": "study"},
            "thetas": {"type": "array", "minItems": 1,
                       "items": {"type": "number", "exclusiveMinimum": 0},
                       "description": "Shields numbers of the sweep"},
            "scenes": {"type": "array", "minItems": 1, "default": ["plain"],
                       "items": {"enum": list(SCENES)}},
            "seeds": {"type": "array", "minItems": 1, "items": {"type": "integer"},
                      "description": "one bed per seed, reused by every theta"},
            "duration": {"type": "number", "exclusiveMinimum": 0,
                         "description": "physical time per run (s)"},
            "dump": {"type": "boolean", "default": True},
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
                    "duration": {"type": "number", "exclusiveMinimum": 0, "default": 0.5},
                }},
            "records": {
                "type": "array", "uniqueItems": True, "default": ["rest", "saltating"],
                "items": {"enum": ["rest", "saltating"]},
                "description": "which runs leave a per-run record (records/, small JSON "
                               "meant to be committed; target `records`): the runs from "
                               "rest and/or the lifetime runs of the saltating state"},
            "report": {"type": "boolean", "default": True,
                       "description": "annotate the figures for `snakemake --report`"},
            "parameters": {"type": "object", "additionalProperties": False, "default": {},
                           "properties": parameters.json_schema_properties()},
        },
    }


def _continued_runs() -> dict:
    """The schema of what `continuation` and `lifetime` share: where their runs start
    (the from-rest runs at from_theta of a scene) and at which theta they go on."""
    return {"from_theta": {"type": "number", "exclusiveMinimum": 0},
            "thetas": {"type": "array", "minItems": 1,
                       "items": {"type": "number", "exclusiveMinimum": 0}},
            "scene": {"enum": list(SCENES), "default": "plain"}}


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


def validate(config: dict) -> dict:
    """Fill defaults and check ``config``; raise ConfigError naming the bad key."""
    sch = schema()
    for key, prop in sch["properties"].items():
        if "default" in prop and key not in config:
            config[key] = prop["default"]
    errors = sorted(jsonschema.Draft202012Validator(sch).iter_errors(config), key=str)
    if errors:
        e = errors[0]
        where = "/".join(str(p) for p in e.absolute_path) or "(top level)"
        raise ConfigError(f"config error at {where}: {e.message}")
    parameters.resolve(config["parameters"])  # cross-checks of the parameter table
    if config.get("continuation") is not None:
        cont = _check_start(config, "continuation", "the continuation starts from that run")
        cont.setdefault("duration", config["duration"])
        steps = [cont["from_theta"], *cont["thetas"]]
        if any(b >= a for a, b in zip(steps, steps[1:])):
            raise ConfigError("config error at continuation/thetas: they must decrease, "
                              f"starting below from_theta ({steps})")
    if config.get("lifetime") is not None:
        _check_start(config, "lifetime", "the saturated states are its runs")
    strong = config.get("strong_wind")
    if strong is not None:
        strong.setdefault("u_star", 1.4)
        strong.setdefault("duration", 0.5)
    return config


def load_and_validate(path) -> dict:
    """Read a study config file and ``validate`` it; a missing or unreadable file, or one
    that is not a YAML mapping, is a ConfigError too."""
    import yaml

    try:
        with open(path) as fh:
            config = yaml.safe_load(fh)
    except OSError as exc:
        raise ConfigError(f"cannot read the study config {path}: {exc.strerror}") from None
    except yaml.YAMLError as exc:
        first = str(exc).splitlines()[0]
        raise ConfigError(f"the study config {path} is not valid YAML ({first})") from None
    if not isinstance(config, dict):
        raise ConfigError(f"the study config {path} must be a mapping of keys (thetas, seeds, "
                          "duration, ...)")
    return validate(config)


def theta_label(theta: float) -> str:
    """Path label of a Shields number (rounded: no float noise in file names)."""
    return f"{float(theta):.6g}"


# where a run's per-run record goes in its study folder (analysis/survival.py writes it;
# the workflow's record rules and `records` target, and `make statistics-status`, use this)
RECORD_PATH = "records/{start}/{scene}/theta{theta}/seed{seed}.json"


def record_files(config: dict) -> list[str]:
    """The per-run records a validated study config plans (its `records`): of its runs
    from rest and of its lifetime runs, as paths in its study folder."""
    plans = []
    if "rest" in config["records"]:
        plans += [("rest", sc, t) for sc in config["scenes"] for t in config["thetas"]]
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
