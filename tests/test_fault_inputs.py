"""Fault injection (issue 37) for the readers of study configs and of per-run records and
for `--set`: each bad input is one ConfigError naming the file and what is wrong; through
a command's main it is exit 2 and one line on stderr, no traceback, before any work; and
no file changes (every file below the test's folder is hashed before and after)."""
from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest
import yaml

from saltation import cli
from saltation.analysis import survival
from saltation.analysis.survival import records as survival_records
from saltation.analysis.reports import finite_size, flux_law
from saltation.analysis.reports import sensitivity as sensitivity_report
from saltation.analysis.reports import statistics as statistics_report
from saltation.analysis.survival import onset_search
from saltation.parameters import ConfigError, parse_assignments
from saltation.readers import read_record
from saltation.study_config import load_and_validate
from conftest import hashes

ROOT = Path(__file__).resolve().parents[1]
MISSING = None  # as a file's content: no such file

GOOD_CONFIG = "thetas: [0.01, 0.02]\nseeds: [1]\nduration: 1.0\n"
RECORD = {"law": "normal", "start": "rest", "scene": "plain", "theta": 0.01, "seed": 1,
          "outcome": "died", "lifetime": 0.3, "cap": 10.0, "q_sat": 0.0, "q_sat_err": 0.0,
          "wall_time": 3.0, "duration_simulated": 0.5,
          "parameters": {"contact_model": "normal", "restitution": 0.37},
          "versions": {"model": 2}}
GOOD_RECORD = json.dumps(RECORD, indent=1)


def _record(**fields) -> str:
    return json.dumps(RECORD | fields, indent=1)


def _write(path: Path, content) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    if content is not MISSING:
        path.write_bytes(content if isinstance(content, bytes) else content.encode())
    return path


def _one_line(err: str, *words) -> None:
    """The message of a bad input: one line with the project's prefix, no traceback, and
    the words given in it."""
    err = err.strip()
    assert err.startswith("saltation: error:") and "\n" not in err, err
    assert "Traceback" not in err
    for w in words:
        assert w in err, err


# --- study configs (saltation.readers.read_yaml, study_config.load_and_validate) ----------

CONFIG_CASES = [  # (fault, the file's content, words of the message)
    ("missing", MISSING, "does not exist"),
    ("empty", "", "is empty"),
    ("blank", "\n   \n", "is empty"),
    ("truncated", GOOD_CONFIG[:15], "is not valid YAML"),
    ("garbage", "}{ ::: [[ @`", "is not valid YAML"),
    ("garbage bytes", b"\x89HDF\r\n\x1a\n\x00\x00\xff\xfe", "is not UTF-8 text"),
    ("non-UTF-8", GOOD_CONFIG.encode() + b"name: caf\xe9\n", "is not UTF-8 text"),
    ("wrong kind: a list", "- 0.01\n- 0.02\n", "must be a mapping"),
    ("wrong kind: a number", "3\n", "must be a mapping"),
    ("duplicate key", GOOD_CONFIG + "seeds: [2]\n", "gives the key 'seeds' twice (lines 2 and 4)"),
    ("duplicate nested key", GOOD_CONFIG + "parameters:\n  restitution: 0.3\n  restitution: "
     "0.5\n", "gives the key 'restitution' twice (lines 5 and 6)"),
    ("duplicate key in a flow mapping", GOOD_CONFIG + "strong_wind: {u_star: 1, u_star: 2}\n",
     "gives the key 'u_star' twice (line 4)"),
    ("NaN theta", GOOD_CONFIG.replace("0.02", ".nan"),
     "config error at thetas/1: nan is not a finite number"),
    ("infinite theta", GOOD_CONFIG.replace("0.02", ".inf"),
     "config error at thetas/1: inf is not a finite number"),
    ("NaN duration", GOOD_CONFIG.replace("1.0", ".nan"),
     "config error at duration: nan is not a finite number"),
    ("an overflowing duration", GOOD_CONFIG.replace("1.0", "1e400"),
     "config error at duration: inf is not a finite number"),
    ("-inf parameter", GOOD_CONFIG + "parameters:\n  restitution: -.inf\n",
     "config error at parameters/restitution: -inf is not a finite number"),
    ("NaN in a block", GOOD_CONFIG + "lifetime:\n  from_theta: 0.02\n  thetas: [.nan]\n"
     "  duration: 5\n", "config error at lifetime/thetas/0: nan"),
    ("seed -1", GOOD_CONFIG.replace("[1]", "[-1]"),
     "config error at seeds/0: the seed must be an integer from 0 to 4294967295, got -1"),
    ("seed 2**32", GOOD_CONFIG.replace("[1]", "[1, 4294967296]"),
     "config error at seeds/1: the seed must be an integer from 0 to 4294967295, got "
     "4294967296"),
]


@pytest.mark.parametrize("fault, content, words", CONFIG_CASES, ids=[c[0] for c in CONFIG_CASES])
def test_a_bad_config_is_refused_naming_the_file(tmp_path, capsys, fault, content, words):
    """load_and_validate raises a ConfigError naming the file and the fault; `saltation
    check` exits 2 with that one line; the folder's files are as they were."""
    path = _write(tmp_path / "config" / "study.yaml", content)
    before = hashes(tmp_path)
    with pytest.raises(ConfigError) as exc:
        load_and_validate(path)
    assert str(path) in str(exc.value) and words in str(exc.value)
    assert cli.main(["check", str(path)]) == 2
    _one_line(capsys.readouterr().err, str(path), words)
    assert hashes(tmp_path) == before


def test_the_seed_range_is_inclusive_at_0_and_2_to_the_32_minus_1(tmp_path, capsys):
    """The faults above differ from a valid config in the fault alone: the config at both
    ends of the seed range passes the check."""
    path = _write(tmp_path / "study.yaml", GOOD_CONFIG.replace("[1]", "[0, 4294967295]"))
    assert cli.main(["check", str(path)]) == 0
    assert "a valid study config (4 runs from rest)" in capsys.readouterr().out


# --- per-run records (saltation.readers.read_record) ---------------------------------------

RECORD_CASES = [  # (fault, the file's content, words of the message)
    ("missing", MISSING, "does not exist"),
    ("empty", "", "is empty"),
    ("truncated", GOOD_RECORD[:len(GOOD_RECORD) // 2], "is not valid JSON"),
    ("garbage", "<html>502 Bad Gateway</html>", "is not valid JSON"),
    ("garbage bytes", b"\x89HDF\r\n\x1a\n\x00\x00\xff\xfe", "is not UTF-8 text"),
    ("non-UTF-8", GOOD_RECORD.encode().replace(b'"plain"', b'"pl\xe4in"'), "is not UTF-8 text"),
    ("wrong kind: a list", "[1, 2]", "holds [1, 2], not a record"),
    ("wrong kind: a string", '"seed1"', 'holds "seed1", not a record'),
    ("duplicate key", GOOD_RECORD[:-1] + ', "outcome": "alive"}',
     "gives the key 'outcome' twice"),
    ("a field missing", json.dumps({k: v for k, v in RECORD.items() if k != "outcome"}),
     "has no outcome (died or alive"),
    ("a field no record has", _record(outcom="died"), "has a field 'outcom' that no record has"),
    ("outcome maybe", _record(outcome="maybe"), 'has outcome = "maybe": it must be died or alive'),
    ("NaN theta", _record(theta=math.nan), "has theta = NaN: it must be the Shields number"),
    ("theta 0", _record(theta=0.0), "has theta = 0.0"),
    ("theta as text", _record(theta="0.01"), 'has theta = "0.01"'),
    ("infinite lifetime", _record(lifetime=math.inf), "has lifetime = Infinity"),
    ("negative cap", _record(cap=-1.0), "has cap = -1.0"),
    ("infinite flux", _record(q_sat=math.inf), "has q_sat = Infinity"),
    ("NaN parameter", _record(parameters={"restitution": math.nan}), "has parameters = "),
    ("seed -1", _record(seed=-1), "has seed = -1: it must be the run's seed, an integer from 0 "
     "to 4294967295"),
    ("seed 2**32", _record(seed=2**32), "has seed = 4294967296"),
    ("seed 1.5", _record(seed=1.5), "has seed = 1.5"),
    ("unknown start", _record(start="resting"), 'has start = "resting"'),
    ("unknown scene", _record(scene="windy"), 'has scene = "windy"'),
    ("a kick without its outcome", _record(perturbations=[{"time": 1.0}]),
     "has perturbations = "),
]


def _record_at(tmp_path, content) -> Path:
    return _write(tmp_path / "records" / "rest" / "plain" / "theta0.01" / "seed1.json", content)


@pytest.mark.parametrize("fault, content, words", RECORD_CASES, ids=[c[0] for c in RECORD_CASES])
def test_a_bad_record_is_refused_naming_the_file(tmp_path, fault, content, words):
    """read_record raises a one-line ConfigError naming the file and the fault; the
    folder's files are as they were."""
    path = _record_at(tmp_path, content)
    before = hashes(tmp_path)
    with pytest.raises(ConfigError) as exc:
        read_record(path)
    message = str(exc.value)
    assert str(path) in message and words in message and "\n" not in message
    assert hashes(tmp_path) == before


def test_undefined_values_stand_as_nan_or_null_where_the_schema_says(tmp_path):
    """NaN is a value where a value can be undefined (no survivor's flux, a CPU time that
    was lost, a wind mean without samples), null the time simulated of a recovered record:
    such records are read, as written."""
    path = _record_at(tmp_path, _record(q_sat=math.nan, q_sat_err=math.nan,
                                        wall_time=math.nan, duration_simulated=None,
                                        wind={"u_5D_rest": math.nan, "first_s": 1.0}))
    r = read_record(path)
    assert math.isnan(r["q_sat"]) and math.isnan(r["wall_time"])
    assert r["duration_simulated"] is None and math.isnan(r["wind"]["u_5D_rest"])


def test_every_committed_record_passes_the_schema():
    """The schema is that of the records the studies made: each of the committed records
    (studies/<group>/<study>/records/, some with NaN where a value is undefined) is read."""
    files = sorted(ROOT.glob("studies/*/*/records/**/*.json"))
    assert len(files) > 3000
    records = [read_record(f) for f in files]
    assert {r["outcome"] for r in records} == {"died", "alive"}
    assert any(math.isnan(r["wall_time"]) for r in records)  # the 68 recovered ones


# --- bad records through the report and status commands ------------------------------------

MAIN_CASES = [c for c in RECORD_CASES if c[0] in (
    "missing", "empty", "truncated", "non-UTF-8", "wrong kind: a list", "duplicate key",
    "outcome maybe", "NaN theta", "seed -1")]


@pytest.mark.parametrize("fault, content, words", MAIN_CASES, ids=[c[0] for c in MAIN_CASES])
def test_the_survival_report_on_a_bad_record_exits_2(tmp_path, capsys, fault, content, words):
    """`survival RECORD --out CSV`: exit 2, one line naming the record, no CSV written."""
    path = _record_at(tmp_path, content)
    before = hashes(tmp_path)
    assert survival_records.main([str(path), "--out", str(tmp_path / "docs" / "runs.csv")]) == 2
    _one_line(capsys.readouterr().err, str(path), words)
    assert hashes(tmp_path) == before


SEARCH = {"thetas": [0.01, 0.012], "seeds": [1, 2], "duration": 1.0, "dump": False,
          "records": ["rest"], "search": {"max_runs": 6, "min_runs": 4}}


@pytest.mark.parametrize("fault, content, words",
                         [c for c in MAIN_CASES if c[2] != "does not exist"],
                         ids=[c[0] for c in MAIN_CASES if c[2] != "does not exist"])
def test_the_status_of_a_search_names_a_bad_record_not_counts_it(tmp_path, capsys,
                                                                 monkeypatch, fault, content,
                                                                 words):
    """`onset_search status CONFIG` with a bad record in the search's study folder (an empty
    file among them): exit 2, one line naming the record."""
    monkeypatch.chdir(tmp_path)
    config = _write(tmp_path / "config" / "sens" / "search.yaml", yaml.safe_dump(SEARCH))
    path = _record_at(tmp_path / "studies" / "sens" / "search", content)
    before = hashes(tmp_path)
    assert onset_search.main(["status", str(config)]) == 2
    _one_line(capsys.readouterr().err, str(path.relative_to(tmp_path)), words)
    assert hashes(tmp_path) == before


def test_the_statistics_status_names_an_empty_record_not_counts_it(tmp_path, capsys,
                                                                    monkeypatch):
    """`statistics_report --status CONFIG` with an empty record among the planned ones:
    exit 2, one line naming it (it was counted as present)."""
    monkeypatch.chdir(tmp_path)
    config = _write(tmp_path / "config" / "statistics" / "study.yaml", GOOD_CONFIG)
    path = _record_at(tmp_path / "studies" / "statistics" / "study", "")
    before = hashes(tmp_path)
    assert statistics_report.main(["--status", str(config)]) == 2
    _one_line(capsys.readouterr().err, str(path.relative_to(tmp_path)), "is empty")
    assert hashes(tmp_path) == before


# --- reports on a folder that does not exist or holds no records ----------------------------

def _reports(folder: Path, docs: Path) -> list:
    """(command, argv) of each report or status command given ``folder`` as its records or
    study folder (a config whose study is there, where it takes configs)."""
    config = _write(docs.parent / "config" / "sens" / "search.yaml", yaml.safe_dump(SEARCH))
    return [(survival_records.main, [str(folder), "--out", str(docs / "runs.csv")]),
            (statistics_report.main, [str(folder), "--docs", str(docs)]),
            (onset_search.main, ["replay", str(folder)]),
            (finite_size.main, [str(config), "--docs", str(docs)]),
            (sensitivity_report.main, [str(config), "--docs", str(docs)]),
            (flux_law.main, ["--docs", str(docs)])]


REPORT_CASES = [("survival", "no record of a plain run in"),
                ("statistics_report", "no per-run records in"),
                ("onset_search replay", "holds none"),
                ("finite_size", "none of the 1 configs given has records"),
                ("sensitivity_report", "studies/statistics/normal_rest/records does not exist"),
                ("flux_law", "no flux records in studies/flux_law/saturated/records")]


@pytest.mark.parametrize("where", ["missing", "empty"])
@pytest.mark.parametrize("i", range(len(REPORT_CASES)), ids=[c[0] for c in REPORT_CASES])
def test_a_report_on_a_folder_without_records_exits_2(tmp_path, capsys, monkeypatch, where,
                                                      i):
    """Each report on a records folder that does not exist, or one that holds none (and
    in a checkout without the studies it reads): exit 2 and one line saying so; nothing
    written."""
    monkeypatch.chdir(tmp_path)
    folder = tmp_path / "records"
    if where == "empty":
        folder.mkdir()
    main, argv = _reports(folder, tmp_path / "docs")[i]
    before = hashes(tmp_path)
    assert main(argv) == 2
    words = REPORT_CASES[i][1]
    if where == "missing" and i < 3:  # the commands given the folder itself
        words = f"{folder} does not exist"
    _one_line(capsys.readouterr().err, words)
    assert hashes(tmp_path) == before and not (tmp_path / "docs").exists()


# --- `--set NAME=VALUE` (parameters.parse_assignments) -------------------------------------

SET_CASES = [  # (the --set items, words of the message)
    (["=5"], "--set '=5': the name before '=' is missing"),
    ([" = 5"], "the name before '=' is missing"),
    (["restitution"], "--set expects name=value, got 'restitution'"),
    (["restitution=0.3", "friction=0.4", "restitution=0.5"],
     "--set restitution is given twice (restitution=0.3 and restitution=0.5)"),
    (["restitution=0.3", " restitution = 0.3"], "--set restitution is given twice"),
]


@pytest.mark.parametrize("items, words", SET_CASES)
def test_a_bad_set_is_refused_before_any_work(tmp_path, capsys, items, words):
    """parse_assignments raises a ConfigError saying what is wrong (not a list of every
    parameter name, not the last value silently); `saltation bed` exits 2 with it as one
    line before pouring anything."""
    with pytest.raises(ConfigError, match=re.escape(words)):
        parse_assignments(items)
    out = tmp_path / "bed.data"
    argv = ["bed", "--seed", "1", "--out", str(out), "--quiet"]
    for item in items:
        argv += ["--set", item]
    assert cli.main(argv) == 2
    _one_line(capsys.readouterr().err, words)
    assert list(tmp_path.iterdir()) == []


def test_a_set_value_may_hold_an_equals_sign_and_spaces_are_trimmed():
    """The name ends at the first '='; what follows is the value, trimmed."""
    assert parse_assignments(["a=1", " b = x=y "]) == {"a": "1", "b": "x=y"}
