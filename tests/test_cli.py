"""Bad input exits with code 2 and one clear message, before any work, writing nothing;
a run that goes numerically wrong exits with code 3. Through the command line."""
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from saltation.cli import main
from saltation.study_config import load_and_validate, validate

# the installed console script (pyproject's [project.scripts])
SALTATION = str(Path(sys.executable).with_name("saltation"))


def _args(bed, out, *extra):
    return ["run", "--bed", str(bed), "--scene", "plain", "--duration", "0.1", "--seed", "1",
            "--out", str(out), *extra]


def _files(path):
    return sorted(p.relative_to(path) for p in path.rglob("*"))


def _one_line(err, words):
    """The message of a bad input: one line, the project's prefix, no traceback."""
    err = err.strip()
    assert words in err, err
    assert err.startswith("saltation: error:") and "\n" not in err, err


# (extra arguments of `saltation run`, words the one-line message must hold); BED, OUT,
# NOTDATA and UNDER_FILE stand for files the test makes, UNWRITABLE for a folder in which
# nothing can be made (the `unwritable` fixture)
RUN_CASES = [
    (["--theta", "-0.1"], "theta must be > 0"),
    (["--theta", "nan"], "theta must be > 0"),
    (["--u-star", "0"], "u* must be > 0"),
    (["--u-star", "nan"], "u* must be > 0"),
    (["--theta", "0.1", "--scene", "windy"], "unknown scene 'windy'"),
    (["--theta", "0.1", "--set", "restitutoin=0.3"], "unknown parameter 'restitutoin'"),
    (["--theta", "0.1", "--set", "dt_fraction=2.5"], "must be <= 2.0, got 2.5"),
    (["--theta", "0.1", "--set", "restitution=1.5"], "must be <= 0.99, got 1.5"),
    (["--theta", "0.1", "--set", "restitution=abc"], "is not a valid float"),
    (["--theta", "0.1", "--set", "n_grains=400"], "has 500 mobile grains but n_grains = 400"),
    (["--theta", "0.1", "--set", "box_width=300"], "wide but box_width"),
    (["--theta", "0.1", "--bed", "NOTDATA"], "is not a LAMMPS data file"),
    (["--theta", "0.1", "--duration", "0"], "duration must be > 0"),
    (["--theta", "0.1", "--duration", "-1"], "duration must be > 0"),
    (["--theta", "0.1", "--out", "OUT.txt"], "must end in .h5"),
    (["--theta", "0.1", "--set", "wind_update_interval=510"], "must be a multiple of"),
    (["--theta", "0.1", "--out", "UNDER_FILE/r.h5"], "is a file, not a folder"),
    (["--theta", "0.1", "--final-state", "UNDER_FILE/s.data"], "cannot write the final state"),
    (["--theta", "0.1", "--out", "UNWRITABLE/nope/r.h5"],
     "cannot create the folder UNWRITABLE/nope"),
    (["--theta", "0.1", "--out", "UNWRITABLE/r.h5"], "cannot create files in UNWRITABLE"),
    (["--theta", "0.1", "--final-state", "UNWRITABLE/nope/s.data"],
     "cannot write the final state UNWRITABLE/nope/s.data: cannot create the folder"),
    (["--theta", "0.1", "--set", "n_released=400"], "only"),
    (["--theta", "0.1", "--set", "release_height_min=70", "--set", "release_height_max=74"],
     "reaches the lid"),
    (["--theta", "0.1", "--seed", "-5"], "seed must be an integer from 0"),
    (["--theta", "0.1", "--bed", "MISSING"], "does not exist"),
    (["--theta", "0.1", "--set", "contact_model=letter", "--set", "pair_backend=granular"],
     "pair_backend=plugin"),
    (["--theta", "0.1", "--checkpoint-interval", "-1"], "checkpoint interval must be >= 0"),
    (["--theta", "0.1", "--checkpoint-interval", "nan"], "checkpoint interval must be >= 0"),
    # parameters: finite, physical bounds (issue 37: these overflowed or gave NaN, exit 0)
    (["--theta", "0.1", "--set", "gravity=0"], "a Shields number needs gravity > 0"),
    (["--theta", "0.1", "--set", "system_thickness=1e-300"], "must be >= 0.01 D"),
    (["--theta", "0.1", "--set", "contact_time=1e-300"], "must be >= 1e-08 s"),
    (["--theta", "0.1", "--set", "contact_time=1e300"], "must be <= 0.01 s"),
    (["--theta", "0.1", "--set", "diameter=1e-300"], "must be >= 1e-06 m"),
    (["--theta", "0.1", "--set", "slab_height=1e-300"], "must be >= 0.01 D"),
    (["--theta", "0.1", "--set", "grain_density=1"], "must exceed air_density"),
    (["--theta", "0.1", "--set", "callback_interval=1000000000", "--set",
      "wind_update_interval=1000000000"], "longer than the run's 0.1 s"),
    (["--theta", "0.1", "--set", "flux_interval=1e-6"], "shorter than one callback"),
    (["--theta", "0.1", "--set", "dump_interval=1e-4"], "shorter than flux_interval"),
    (["--theta", "0.1", "--set", "restitution=0.3", "--set", "restitution=0.5"],
     "given twice"),
    # a bed is checked against every parameter its grains were made with
    (["--theta", "0.1", "--set", "grain_density=1000"], "holds grains of density 2650"),
    (["--theta", "0.1", "--set", "diameter_spread=0"],
     "was made with diameter_spread = 0.15 (this run: 0)"),
    (["--theta", "0.1", "--bed", "FOLDER"], "is a folder: give its data file"),
    (["--theta", "0.1", "--bed", "CUT_BED"], "is cut short or damaged"),
    (["--theta", "0.1", "--bed", "NAN_BED"], "has a non-finite x"),
    (["--theta", "0.1", "--bed", "OUTSIDE_BED"], "lies outside the box"),
    # outputs may not be inputs, nor each other
    (["--theta", "0.1", "--final-state", "BED"], "final state BED is also its bed"),
    (["--theta", "0.1", "--final-state", "OUT"], "is also its final state"),
    (["--theta", "0.1", "--out", "DOT_H5"], "has no name before its .h5"),
]


def _damaged_beds(bed_file, work) -> dict:
    """Copies of the bed: cut short, with a NaN position, with a grain outside the box."""
    lines = Path(bed_file).read_text().splitlines(keepends=True)
    atoms = next(i for i, ln in enumerate(lines) if ln.startswith("Atoms")) + 2
    beds = {"CUT_BED": lines[:atoms + 19]}
    for name, column, value in (("NAN_BED", 4, "nan"), ("OUTSIDE_BED", 5, "1.0")):
        words = lines[atoms].split()
        words[column] = value
        beds[name] = lines[:atoms] + [" ".join(words) + "\n"] + lines[atoms + 1:]
    paths = {}
    for name, text in beds.items():
        paths[name] = work / f"{name.lower()}.data"
        paths[name].write_text("".join(text))
    return {name: str(path) for name, path in paths.items()}


@pytest.mark.parametrize("extra, words", RUN_CASES)
def test_bad_run_input(bed_file, tmp_path, unwritable, capsys, extra, words):
    work = tmp_path / "work"
    work.mkdir()
    (work / "notdata.data").write_text("hello\n")
    (work / "afile").write_text("")
    subs = {"NOTDATA": str(work / "notdata.data"), "MISSING": str(work / "nope.data"),
            "OUT.txt": str(work / "r.txt"), "UNDER_FILE/r.h5": str(work / "afile" / "r.h5"),
            "UNDER_FILE/s.data": str(work / "afile" / "s.data"), "FOLDER": str(work),
            "BED": str(bed_file), "OUT": str(work / "r.h5"), "DOT_H5": str(work / ".h5"),
            **_damaged_beds(bed_file, work)}
    args = _args(bed_file, work / "r.h5")
    extra = [subs.get(a, a).replace("UNWRITABLE", str(unwritable)) for a in extra]
    words = words.replace("UNWRITABLE", str(unwritable)).replace("BED", str(bed_file))
    for flag in ("--bed", "--out", "--seed", "--duration", "--scene"):  # the case's value wins
        if flag in extra:
            i = args.index(flag)
            del args[i:i + 2]
    before = _files(work)
    code = main(args + extra)
    assert code == 2
    _one_line(capsys.readouterr().err, words)
    assert _files(work) == before  # nothing written, not even a LAMMPS log
    assert not (unwritable / "nope").exists()


BED_CASES = [
    (["--seed", "-5"], "seed must be an integer from 0"),
    (["--seed", "1", "--out", "UNDER_FILE/b.data"], "is a file, not a folder"),
    (["--seed", "1", "--out", "UNWRITABLE/nope/b.data"],
     "cannot create the folder UNWRITABLE/nope"),
    (["--seed", "1", "--set", "diameter_spread=0.5"], "must be <= 0.3 D, got 0.5"),
    (["--seed", "1", "--set", "n_grain=10"], "unknown parameter 'n_grain'"),
]


@pytest.mark.parametrize("extra, words", BED_CASES)
def test_bad_bed_input(tmp_path, unwritable, capsys, extra, words):
    (tmp_path / "afile").write_text("")
    extra = [str(tmp_path / "afile" / "b.data") if a == "UNDER_FILE/b.data" else
             a.replace("UNWRITABLE", str(unwritable)) for a in extra]
    args = ["bed", *extra] + ([] if "--out" in extra else ["--out", str(tmp_path / "b.data")])
    before = _files(tmp_path)
    code = main(args)
    assert code == 2
    _one_line(capsys.readouterr().err, words.replace("UNWRITABLE", str(unwritable)))
    assert _files(tmp_path) == before
    assert not (unwritable / "nope").exists()


# every other command that writes: (module with main(argv), its arguments, words);
# UNWRITABLE as above, RECORDS a folder of records (none: the output is checked first)
WRITER_CASES = [
    ("saltation.cli", ["params", "--readme", "UNWRITABLE/nope/README.md"], "cannot read"),
    ("saltation.analysis.reports.statistics", ["RECORDS", "--docs", "UNWRITABLE/nope"],
     "cannot write the statistics report's file UNWRITABLE/nope/onset_statistics.csv: "
     "cannot create the folder UNWRITABLE/nope"),
    ("saltation.analysis.survival.records", ["RECORDS", "--out", "UNWRITABLE/nope/runs.csv"],
     "cannot write the table of runs"),
    ("saltation.analysis.survival.records", ["RECORDS", "--out", "OUT/runs.csv", "--table",
                                     "UNWRITABLE/t.md"], "cannot write the per-theta table"),
    ("saltation.analysis.run.compare", ["OUT", "--out", "UNWRITABLE/nope/variants.md"],
     "cannot write the table UNWRITABLE/nope/variants.md: cannot create the folder"),
    ("saltation.analysis.run.compare", ["OUT", "--out", "OUT/v.md", "--figure",
                                    "UNWRITABLE/nope/v.png"], "cannot write the figure"),
]


@pytest.mark.parametrize("module, args, words", WRITER_CASES)
def test_every_writer_refuses_an_output_it_cannot_make(tmp_path, unwritable, capsys, module,
                                                        args, words):
    import importlib

    (tmp_path / "records").mkdir()
    subs = {"RECORDS": str(tmp_path / "records"), "OUT": str(tmp_path),
            "UNWRITABLE": str(unwritable)}

    def sub(text):
        for key, value in subs.items():
            text = text.replace(key, value)
        return text

    before = _files(tmp_path)
    assert importlib.import_module(module).main([sub(a) for a in args]) == 2
    _one_line(capsys.readouterr().err, sub(words))
    assert _files(tmp_path) == before
    assert not (unwritable / "nope").exists()


def test_the_console_script_refuses_an_output_folder_it_cannot_make(bed_file, unwritable):
    """The installed `saltation`: one line, exit 2, nothing made, for bed and run."""
    for args in (["bed", "--seed", "1", "--out", f"{unwritable}/nope/b.data"],
                 _args(bed_file, f"{unwritable}/nope/r.h5", "--theta", "0.1")):
        proc = subprocess.run([SALTATION, *args], capture_output=True, text=True)
        assert proc.returncode == 2, proc.stderr
        _one_line(proc.stderr, f"cannot create the folder {unwritable}/nope")
        assert "Traceback" not in proc.stderr
        assert not (unwritable / "nope").exists()


GOOD_STUDY = "thetas: [0.01, 0.02]\nseeds: [1]\nduration: 1.0\n"
STUDY_CASES = [  # (the config file's text, words of the message); MISSING: no such file
    ("MISSING", "does not exist"),
    ("thetas: [0.01\n", "is not valid YAML"),
    ("- 0.01\n- 0.02\n", "must be a mapping"),
    ("seeds: [1]\nduration: 1.0\n", "'thetas' is a required property"),
    (GOOD_STUDY + "thetaz: [0.1]\n", "unknown key 'thetaz' (did you mean thetas?)"),
    (GOOD_STUDY.replace("0.01", "-0.01"), "config error at thetas/0"),
    (GOOD_STUDY.replace("1.0", "0"), "config error at duration"),
    (GOOD_STUDY + "scenes: [windy]\n", "config error at scenes/0"),
    (GOOD_STUDY + "parameters:\n  restitution: 1.5\n", "1.5 is greater than the maximum of 0.99"),
    (GOOD_STUDY + "parameters:\n  restitutoin: 0.3\n",
     "unknown key 'restitutoin' (did you mean restitution"),
    (GOOD_STUDY + "checkpoint_interval: -1\n", "config error at checkpoint_interval"),
    (GOOD_STUDY + "continuation:\n  from_theta: 0.05\n  thetas: [0.01]\n",
     "is not one of `thetas`"),
    (GOOD_STUDY + "continuation:\n  from_theta: 0.02\n  thetas: [0.03]\n", "must decrease"),
    (GOOD_STUDY + "lifetime:\n  from_theta: 0.05\n  thetas: [0.01]\n  duration: 5\n",
     "lifetime/from_theta: 0.05 is not one of `thetas`"),
    (GOOD_STUDY + "lifetime:\n  from_theta: 0.02\n  thetas: [0.01]\n", "'duration' is a required"),
    (GOOD_STUDY + "parameters:\n  contact_time: 1e-4x\n", "'1e-4x' is not of type 'number'"),
    # a repeated value would name the same runs twice
    (GOOD_STUDY.replace("0.02", "0.01"), "thetas/1: 0.01 repeats thetas/0"),
    (GOOD_STUDY.replace("0.02", "0.0100000001"),
     "thetas/1: 0.0100000001 names the same runs as thetas/0 (0.01; to 6 significant digits)"),
    (GOOD_STUDY.replace("[1]", "[1, 2, 1]"), "seeds/2: 1 repeats seeds/0"),
    (GOOD_STUDY + "scenes: [plain, lift, plain]\n", "scenes/2: plain repeats scenes/0"),
    (GOOD_STUDY + "continuation:\n  from_theta: 0.02\n  thetas: [0.01, 0.01]\n",
     "continuation/thetas/1: 0.01 repeats continuation/thetas/0"),
    (GOOD_STUDY + "lifetime:\n  from_theta: 0.02\n  thetas: [0.01, 0.01]\n  duration: 5\n",
     "lifetime/thetas/1: 0.01 repeats lifetime/thetas/0"),
]


@pytest.mark.parametrize("text, words", STUDY_CASES)
def test_bad_study_config(tmp_path, capsys, text, words):
    path = tmp_path / "study.yaml"
    if text != "MISSING":
        path.write_text(text)
    before = _files(tmp_path)
    assert main(["check", str(path)]) == 2
    _one_line(capsys.readouterr().err, words)
    assert _files(tmp_path) == before


# numbers that YAML 1.1 (PyYAML, and Snakemake's --configfile) reads as strings: (the
# config's text beyond GOOD_STUDY's, where the number goes, its value)
YAML_NUMBER_CASES = [
    ("parameters:\n  contact_time: 1e-4\n", ("parameters", "contact_time"), 1e-4),
    ("parameters:\n  restitution: 1e-1\n", ("parameters", "restitution"), 0.1),
    ("parameters:\n  dump_interval: 1E-2\n", ("parameters", "dump_interval"), 0.01),
    ("parameters:\n  box_height: 8e+1\n", ("parameters", "box_height"), 80.0),
    ("strong_wind:\n  u_star: 1.4e0\n", ("strong_wind", "u_star"), 1.4),  # no sign
    ("checkpoint_interval: 5e-1\n", ("checkpoint_interval",), 0.5),
    ("lifetime:\n  from_theta: 2e-2\n  thetas: [5e-3]\n  duration: 1e1\n",
     ("lifetime", "thetas", 0), 0.005),
    ("lifetime:\n  from_theta: 2e-2\n  thetas: [5e-3]\n  duration: 1e1\n",
     ("lifetime", "duration"), 10.0),
    ("name: 1e3\n", ("name",), "1e3"),  # a string where the schema asks for one
]


@pytest.mark.parametrize("extra, keys, value", YAML_NUMBER_CASES)
def test_numbers_yaml_reads_as_strings_are_numbers(tmp_path, capsys, extra, keys, value):
    """Through `saltation check FILE` and through the dict Snakemake's own loader hands to
    the workflow's validate()."""
    from snakemake.common.configfile import load_configfile

    def at(config):
        for key in keys:
            config = config[key]
        return config

    assert isinstance(at(yaml.safe_load(extra)), str)  # what PyYAML makes of it
    path = tmp_path / "study.yaml"
    path.write_text(GOOD_STUDY + extra)
    assert main(["check", str(path)]) == 0, capsys.readouterr().err
    assert "a valid study config" in capsys.readouterr().out
    for config in (load_and_validate(path), validate(load_configfile(str(path)))):
        assert at(config) == value and type(at(config)) is type(value)


def test_a_good_study_config_passes_the_check(tmp_path, capsys):
    (tmp_path / "study.yaml").write_text(GOOD_STUDY + "scenes: [plain, lift]\n")
    assert main(["check", str(tmp_path / "study.yaml")]) == 0
    assert "a valid study config (4 runs from rest)" in capsys.readouterr().out


def test_exit_codes_of_the_installed_command(bed_file, tmp_path):
    proc = subprocess.run([sys.executable, "-m", "saltation.cli", *_args(
        tmp_path / "nope.data", tmp_path / "r.h5", "--theta", "0.1")], capture_output=True, text=True)
    assert proc.returncode == 2 and "does not exist" in proc.stderr
    # contacts 300 times too soft: the run goes numerically wrong -> exit code 3, the
    # message names the step, the grains and the cause
    proc = subprocess.run([sys.executable, "-m", "saltation.cli", *_args(
        bed_file, tmp_path / "soft.h5", "--theta", "0.1", "--set", "contact_time=0.01",
        # (intervals in steps that fit the 0.1 s run at the long step of such contacts)
        "--set", "callback_interval=1", "--set", "wind_update_interval=20",
        "--quiet")], capture_output=True, text=True)
    assert proc.returncode == 3, proc.stderr
    err = proc.stderr.strip()
    assert "run stopped" in err and "step " in err and "grains " in err and "contact_time" in err
    assert not (tmp_path / "soft.h5").exists()


def test_results_name_the_commit_of_the_code_that_made_them(tmp_path):
    import shutil
    from pathlib import Path

    from saltation.provenance import source_commit, versions

    here = Path(__file__).resolve().parent
    head = subprocess.run(["git", "-C", str(here), "rev-parse", "HEAD"], capture_output=True,
                          text=True) if shutil.which("git") else None
    if head is None or head.returncode != 0:
        assert source_commit() == "unknown"
        return
    # the commit of this checkout, marked when tracked files were edited since
    assert source_commit().removesuffix("+modified") == head.stdout.strip()
    assert versions()["source"] == source_commit()


def test_an_option_given_twice_is_refused(capsys):
    """argparse would keep the last of two --theta without a word."""
    assert main(["run", "--bed", "b.data", "--theta", "0.1", "--theta", "0.2", "--duration",
                 "1", "--seed", "1", "--out", "r.h5"]) == 2
    _one_line(capsys.readouterr().err, "--theta is given twice (--theta 0.1 and --theta 0.2)")


def test_a_continuation_checks_the_restart_and_wind_state_beside_its_bed(bed_file, tmp_path,
                                                                         capsys):
    """A --continue run reads the bed's FILE.restart and FILE.wind.json: garbage, cut
    short or missing, each is one line before any output (a missing wind state only a
    warning: the wind then starts from the log law)."""
    state = tmp_path / "s.data"
    assert main(["run", "--bed", str(bed_file), "--theta", "0.1", "--duration", "0.01",
                 "--seed", "1", "--out", str(tmp_path / "a.h5"), "--no-dump", "--quiet",
                 "--final-state", str(state)]) == 0
    restart, wind = state.with_name("s.data.restart"), state.with_name("s.data.wind.json")
    good = restart.read_bytes(), wind.read_text()
    out = tmp_path / "b" / "r.h5"
    args = ["run", "--bed", str(state), "--continue", "--theta", "0.05", "--duration",
            "0.01", "--seed", "1", "--out", str(out), "--no-dump", "--quiet"]
    capsys.readouterr()
    for damage, words in ((lambda: restart.write_bytes(b"garbage" * 10),
                           f"{restart} is not a LAMMPS restart file"),
                          (lambda: restart.write_bytes(good[0][:len(good[0]) // 2]),
                           f"LAMMPS cannot read the restart {restart}"),
                          (lambda: wind.write_text('{"slab_edges": [0.0], "tau_g": []}'),
                           f"the wind state {wind} is not one a run writes"),
                          (lambda: wind.write_text(""), f"the wind state {wind} is empty")):
        restart.write_bytes(good[0])
        wind.write_text(good[1])
        damage()
        assert main(args) == 2
        _one_line(capsys.readouterr().err, words)
        assert not out.parent.exists() or not any(out.parent.glob("r.*"))
    restart.write_bytes(good[0])
    wind.unlink()
    assert main(args) == 0
    err = capsys.readouterr().err.strip()
    assert err.startswith("saltation: warning: no wind state") and "\n" not in err, err


def test_a_run_says_its_saturated_flux_as_the_study_table_reads_it(bed_file, tmp_path,
                                                                   capsys):
    """The last line and the result's attributes give q~_sat +- err and the flux in
    kg/(m s), the very numbers the study table (analysis.results.summarise) reads back
    from the file: one rule (statistics.run_saturated_flux), so equal to round-off."""
    from saltation import physics
    from saltation.analysis.run.results import summarise
    from saltation.output import read_attrs

    out = tmp_path / "r.h5"
    assert main(["run", "--bed", str(bed_file), "--theta", "0.1", "--duration", "0.05",
                 "--seed", "1", "--out", str(out), "--no-dump", "--quiet"]) == 0
    line = capsys.readouterr().out.strip()
    a, row = read_attrs(out), summarise(out)
    assert a["q_sat"] > 0 and a["q_sat"] == pytest.approx(row["q_sat"], rel=1e-12)
    assert a["q_sat_err"] == pytest.approx(row["q_sat_err"], rel=1e-12)
    scale = physics.flux_scale(parameters_of(a))
    assert a["q_sat_kg_per_m_s"] == pytest.approx(a["q_sat"] * scale, rel=1e-12)
    assert row["q_sat_kg_per_m_s"] == pytest.approx(a["q_sat_kg_per_m_s"], rel=1e-12)
    assert f"saturated flux q~ = {a['q_sat']:.4g} +- " in line
    assert f"({a['q_sat_kg_per_m_s']:.3g} +- " in line and "kg/(m s)" in line


def parameters_of(attrs) -> dict:
    import json

    return json.loads(attrs["config"])
