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
            "parameters": {"type": "object", "additionalProperties": False, "default": {},
                           "properties": parameters.json_schema_properties()},
        },
    }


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
    return config


def theta_label(theta: float) -> str:
    """Path label of a Shields number (rounded: no float noise in file names)."""
    return f"{float(theta):.6g}"
