"""Bad input exits with code 2 and one clear message, before any work, writing nothing;
a run that goes numerically wrong exits with code 3. Through the command line."""
import subprocess
import sys

import pytest

from saltation.cli import main


def _args(bed, out, *extra):
    return ["run", "--bed", str(bed), "--scene", "plain", "--duration", "0.1", "--seed", "1",
            "--out", str(out), *extra]


def _files(path):
    return sorted(p.relative_to(path) for p in path.rglob("*"))


# (extra arguments of `saltation run`, words the one-line message must hold); BED, OUT,
# NOTDATA and UNDER_FILE stand for files the test makes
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
    (["--theta", "0.1", "--set", "n_released=400"], "only"),
    (["--theta", "0.1", "--set", "release_height_min=70", "--set", "release_height_max=74"],
     "reaches the lid"),
    (["--theta", "0.1", "--seed", "-5"], "seed must be an integer from 0"),
    (["--theta", "0.1", "--bed", "MISSING"], "does not exist"),
    (["--theta", "0.1", "--set", "contact_model=letter", "--set", "pair_backend=granular"],
     "pair_backend=plugin"),
    (["--theta", "0.1", "--checkpoint-interval", "-1"], "checkpoint interval must be >= 0"),
    (["--theta", "0.1", "--checkpoint-interval", "nan"], "checkpoint interval must be >= 0"),
]


@pytest.mark.parametrize("extra, words", RUN_CASES)
def test_bad_run_input(bed_file, tmp_path, capsys, extra, words):
    work = tmp_path / "work"
    work.mkdir()
    (work / "notdata.data").write_text("hello\n")
    (work / "afile").write_text("")
    subs = {"NOTDATA": str(work / "notdata.data"), "MISSING": str(work / "nope.data"),
            "OUT.txt": str(work / "r.txt"), "UNDER_FILE/r.h5": str(work / "afile" / "r.h5"),
            "UNDER_FILE/s.data": str(work / "afile" / "s.data")}
    args = _args(bed_file, work / "r.h5")
    extra = [subs.get(a, a) for a in extra]
    for flag in ("--bed", "--out", "--seed", "--duration"):  # the case's value wins
        if flag in extra:
            i = args.index(flag)
            del args[i:i + 2]
    before = _files(work)
    code = main(args + extra)
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert words in err, err
    assert err.startswith("saltation: error:") and "\n" not in err
    assert _files(work) == before  # nothing written, not even a LAMMPS log


BED_CASES = [
    (["--seed", "-5"], "seed must be an integer from 0"),
    (["--seed", "1", "--out", "UNDER_FILE/b.data"], "is a file, not a folder"),
    (["--seed", "1", "--set", "diameter_spread=0.5"], "must be <= 0.3 D, got 0.5"),
    (["--seed", "1", "--set", "n_grain=10"], "unknown parameter 'n_grain'"),
]


@pytest.mark.parametrize("extra, words", BED_CASES)
def test_bad_bed_input(tmp_path, capsys, extra, words):
    (tmp_path / "afile").write_text("")
    extra = [str(tmp_path / "afile" / "b.data") if a == "UNDER_FILE/b.data" else a
             for a in extra]
    args = ["bed", *extra] + ([] if "--out" in extra else ["--out", str(tmp_path / "b.data")])
    before = _files(tmp_path)
    code = main(args)
    err = capsys.readouterr().err.strip()
    assert code == 2 and words in err, err
    assert err.startswith("saltation: error:") and "\n" not in err
    assert _files(tmp_path) == before


GOOD_STUDY = "thetas: [0.01, 0.02]\nseeds: [1]\nduration: 1.0\n"
STUDY_CASES = [  # (the config file's text, words of the message); MISSING: no such file
    ("MISSING", "cannot read the study config"),
    ("thetas: [0.01\n", "is not valid YAML"),
    ("- 0.01\n- 0.02\n", "must be a mapping"),
    ("seeds: [1]\nduration: 1.0\n", "'thetas' is a required property"),
    (GOOD_STUDY + "thetaz: [0.1]\n", "'thetaz' was unexpected"),
    (GOOD_STUDY.replace("0.01", "-0.01"), "config error at thetas/0"),
    (GOOD_STUDY.replace("1.0", "0"), "config error at duration"),
    (GOOD_STUDY + "scenes: [windy]\n", "config error at scenes/0"),
    (GOOD_STUDY + "parameters:\n  restitution: 1.5\n", "1.5 is greater than the maximum of 0.99"),
    (GOOD_STUDY + "parameters:\n  restitutoin: 0.3\n", "'restitutoin' was unexpected"),
    (GOOD_STUDY + "checkpoint_interval: -1\n", "config error at checkpoint_interval"),
    (GOOD_STUDY + "continuation:\n  from_theta: 0.05\n  thetas: [0.01]\n",
     "is not one of `thetas`"),
    (GOOD_STUDY + "continuation:\n  from_theta: 0.02\n  thetas: [0.03]\n", "must decrease"),
    (GOOD_STUDY + "lifetime:\n  from_theta: 0.05\n  thetas: [0.01]\n  duration: 5\n",
     "lifetime/from_theta: 0.05 is not one of `thetas`"),
    (GOOD_STUDY + "lifetime:\n  from_theta: 0.02\n  thetas: [0.01]\n", "'duration' is a required"),
]


@pytest.mark.parametrize("text, words", STUDY_CASES)
def test_bad_study_config(tmp_path, text, words):
    path = tmp_path / "study.yaml"
    if text != "MISSING":
        path.write_text(text)
    before = _files(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "saltation.cli", "check", str(path)],
                          capture_output=True, text=True)
    err = proc.stderr.strip()
    assert proc.returncode == 2 and words in err, err
    assert err.startswith("saltation: error:") and "\n" not in err
    assert _files(tmp_path) == before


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
