"""What the onset statistics' report reads: the records' groups by contact law and start,
the parameters and the saltating states' making from the study configs, the records of
other studies for the CSV only, and how far each statistics study is (``status``).
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from saltation.analysis import survival
from saltation.analysis.survival import models
from saltation.readers import read_record, read_yaml


STUDY_CONFIGS = Path("config/statistics")  # where the saltating states' making is read
# the hysteresis control's records: the normal law's saltating states made as the letter
# law's (config/sensitivity_saltating/defaults.yaml)
CONTROL = Path("studies/sensitivity_saltating/defaults/records")
ONSET_SUMMARY = Path("docs/onset_summary.csv")  # the one-seed study's runs (claim 4)


def _groups(rows):
    return sorted({(r["law"], r["start"]) for r in rows})


def _select(rows, law, start):
    return [r for r in rows if r["law"] == law and r["start"] == start]


def _arrays(sel):
    """theta, lifetime, died, cap of rows, as arrays."""
    return (np.array([r["theta"] for r in sel], dtype=float),
            np.array([r["lifetime"] for r in sel], dtype=float),
            np.array([r["outcome"] == "died" for r in sel], dtype=bool),
            np.array([r["cap"] for r in sel], dtype=float))


def _decay_sets(rows, law):
    """The runs whose decay is fitted, per kind: the ignited starts from rest (known to
    live past the ignition time, their entry) and the saltating states (entry 0)."""
    rest = [r for r in _select(rows, law, "rest") if models.ignited(r)]
    return {"ignited": (rest, models.IGNITION_TIME),
            "saltating": (_select(rows, law, "saltating"), 0.0)}


def _record_parameters(records) -> dict:
    """The parameters of the first plain-scene record of each contact law (the physical
    constants the flux in grains and the shear velocities need)."""
    out = {}
    for f in survival.record_files(records):
        r = read_record(f)
        if r.get("scene", "plain") == "plain" and r["law"] not in out:
            out[r["law"]] = r["parameters"]
    return out


def _saltating_design(folder=STUDY_CONFIGS) -> dict:
    """How each law's saltating states were made, from the statistics study configs with a
    lifetime block: {law: {from_theta, duration (s, the start run)}}."""
    out = {}
    for path in sorted(Path(folder).glob("*.yaml")):
        c = read_yaml(path)
        if isinstance(c, dict) and "lifetime" in c:
            law = (c.get("parameters") or {}).get("contact_model", "normal")
            out[law] = {"from_theta": float(c["lifetime"]["from_theta"]),
                        "duration": float(c["duration"])}
    return out


CSV_EXTRA = ("ignited", "study")  # docs/onset_statistics.csv's columns after the model's


def other_studies(records, pool_models: bool = False) -> list[dict]:
    """The plain scene's rows of other studies' records (files or folders) for the CSV
    only (such as the finite-size searches at other box widths, studies/finite_size/):
    each study (survival.study_of) is read on its own, as its parameters differ."""
    by_study = {}
    for f in survival.record_files(records):
        by_study.setdefault(survival.study_of(f), []).append(f)
    return [r for study in sorted(by_study)
            for r in survival.read_records(by_study[study], pool_models=pool_models)
            if r["scene"] == "plain"]


def status(configs, studies=Path("studies/statistics")) -> str:
    """How far each statistics study is: records present against the runs its config
    plans (the `records` target's files, study_config.record_files), per start, scene
    and theta. A record present counts once it passes the schema (read_record): an empty
    or cut-short file is named, not counted."""
    from saltation.study_config import load_and_validate, record_files

    lines = ["| study | start | theta | records | planned |", "|---|---|---|---|---|"]
    for path in map(Path, configs):
        folder = studies / path.stem
        by_point = {}  # records/START/SCENE/thetaT -> [present, planned]
        for f in record_files(load_and_validate(path), folder):
            count = by_point.setdefault(str(Path(f).parent), [0, 0])
            count[0] += (folder / f).exists() and bool(read_record(folder / f))
            count[1] += 1
        for point, (done, planned) in by_point.items():
            _, start, scene, theta = point.split("/")
            lines.append(f"| {path.stem} | {start}{'' if scene == 'plain' else ', ' + scene} | "
                         f"{theta.removeprefix('theta')} | {done} | {planned} |")
    return "\n".join(lines) + "\n"
