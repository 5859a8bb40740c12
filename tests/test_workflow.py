"""The Snakemake workflow: lint, dry runs of the shipped configs, a tiny end-to-end
sweep that is killed midway and resumed, and an added theta that runs only what
depends on it."""
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import h5py
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKE = [sys.executable, "-m", "snakemake", "-s", str(ROOT / "Snakefile")]


def snakemake(*args, cwd=ROOT, check=True):
    r = subprocess.run([*SNAKE, *map(str, args)], cwd=cwd, capture_output=True, text=True)
    if check and r.returncode:
        raise AssertionError(f"snakemake {' '.join(map(str, args))} failed:\n{r.stdout}\n{r.stderr}")
    return r


def planned_jobs(*args, cwd):
    """{rule: count} of a dry run."""
    r = snakemake("-n", *args, cwd=cwd)
    return job_counts(r.stdout + r.stderr)


def job_counts(text):
    """{rule: count} of the output of a dry run."""
    block = text[text.index("Job stats:"):]
    counts = {}
    for line in block.splitlines()[3:]:
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if not m:
            break
        counts[m.group(1)] = int(m.group(2))
    return counts


@pytest.fixture(scope="module")
def default_dry_run(tmp_path_factory):
    """The output of one dry run of the default study with its shell commands (Snakemake
    takes seconds to start: the tests that read the same plan share it)."""
    work = tmp_path_factory.mktemp("default")
    r = snakemake("-n", "--printshellcmds", "--directory", work, cwd=work)
    return r.stdout + r.stderr


@pytest.mark.slow
def test_lint_is_clean():
    r = snakemake("--lint")
    assert "Lints for" not in r.stdout + r.stderr
    assert "good condition" in r.stdout + r.stderr


@pytest.mark.parametrize("name", ["default", pytest.param("paper", marks=pytest.mark.slow)])
def test_dry_run_lists_every_job(name, tmp_path, request):
    cfg = yaml.safe_load((ROOT / "config" / f"{name}.yaml").read_text())
    if name == "default":  # the study Snakemake runs when given no config
        jobs = job_counts(request.getfixturevalue("default_dry_run"))
    else:
        jobs = planned_jobs("--configfile", ROOT / "config" / f"{name}.yaml", "--directory",
                            tmp_path, cwd=tmp_path)
    n_runs = len(cfg["thetas"]) * len(cfg["scenes"]) * len(cfg["seeds"])
    assert jobs["bed"] == len(cfg["seeds"])
    assert jobs["run"] == n_runs
    assert jobs["profile"] == n_runs
    assert jobs["continuation"] == len(cfg["continuation"]["thetas"]) * len(cfg["seeds"])
    assert jobs["figures"] == 1 and jobs["aggregate"] == 1


def test_jobs_name_no_path_of_the_checkout_and_follow_the_defaults(default_dry_run,
                                                                   monkeypatch):
    """The commands (whose params Snakemake compares to decide reruns) name no
    interpreter path, so another checkout continues a study instead of redoing it; a
    changed parameter default changes the runs' fingerprint, so they are redone."""
    text = default_dry_run
    assert "python -m saltation.cli run" in text
    assert sys.executable not in text and str(Path(sys.executable).parent) not in text
    from saltation import parameters
    from saltation.study_config import fingerprint

    assert fingerprint({}) == fingerprint({"restitution": 0.37})  # the default, spelt out
    assert fingerprint({}) != fingerprint({"dt_fraction": 0.1})
    old = parameters.BY_NAME["dt_fraction"]
    monkeypatch.setitem(parameters.BY_NAME, "dt_fraction",
                        parameters.Parameter(**{**old.__dict__, "default": 0.1}))
    assert fingerprint({}) == fingerprint({"dt_fraction": 0.1})  # a changed default counts
    assert fingerprint({}, {"n_grains"}) == fingerprint({"dt_fraction": 0.05}, {"n_grains"})


def test_a_bad_config_is_one_clear_error_before_any_job(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("thetas: [0.01]\nseeds: [1]\nduration: 1\nparameters: {dt_fractoin: 0.1}\n")
    r = snakemake("-n", "--configfile", bad, "--directory", tmp_path, cwd=tmp_path, check=False)
    assert r.returncode != 0
    assert "dt_fractoin" in r.stderr + r.stdout
    assert not (tmp_path / "results").exists()


def test_a_study_folder_that_takes_no_files_is_one_clear_error(tmp_path, unwritable):
    r = snakemake("-n", "--directory", unwritable, cwd=tmp_path, check=False)
    text = r.stdout + r.stderr
    assert r.returncode != 0
    assert f"cannot create the folder {unwritable}/results" in text, text
    assert "Traceback" not in text, text  # refused by the config check, not by a crash
    assert not (unwritable / "results").exists() and not (unwritable / ".snakemake").exists()


@pytest.mark.slow
def test_tiny_sweep_killed_resumed_and_extended(tmp_path):
    """About 1.5 minutes: once its first run has finished, the sweep is killed (all of it,
    SIGKILL) right after the first checkpoint of a run under way; resume; add a theta. The
    kill comes from the test hook of saltation/checkpoint.py, at a known point however
    fast the machine is."""
    from saltation.checkpoint import KILL_AFTER_CHECKPOINT

    cfg = ROOT / "config" / "tiny.yaml"
    args = ["--configfile", cfg, "--directory", tmp_path, "--cores", "1",
            "--workflow-profile", ROOT / "workflow" / "profiles" / "default"]
    runs = tmp_path / "results" / "runs" / "plain"
    # the bed and the first run, to their end
    snakemake(runs.relative_to(tmp_path) / "theta0.005" / "seed1.h5", *args, cwd=tmp_path)
    # the rest of the sweep, in a session of its own: the next job to write a checkpoint
    # (config/tiny.yaml: every 0.02 s) kills its process group, Snakemake with it
    killed_sweep = subprocess.run([*SNAKE, *map(str, args)], cwd=tmp_path,
                                  start_new_session=True, stdout=subprocess.DEVNULL,
                                  stderr=subprocess.DEVNULL,
                                  env=dict(os.environ, **{KILL_AFTER_CHECKPOINT: "group"}))
    assert killed_sweep.returncode == -signal.SIGKILL, "the sweep should have been killed"
    killed = [f for f in (tmp_path / "results").rglob("*.checkpoint") if list(f.glob("*.npz"))]
    assert len(killed) == 1, "one run should have been killed after its first checkpoint"
    killed_h5 = killed[0].with_name(killed[0].name.removesuffix(".checkpoint") + ".h5")
    done = {p: p.stat().st_mtime for p in runs.glob("theta*/seed1.h5")}
    assert len(done) == 1, "the sweep should have been killed after its first run"
    finished = next(iter(done)).parent.name[len("theta"):]
    # what is left to do: not the bed, not the finished run, but the killed one
    todo = planned_jobs(*args, cwd=tmp_path)
    assert "bed" not in todo
    assert todo["run"] == 1
    dry = snakemake("-n", *args, cwd=tmp_path)
    assert str(killed_h5.relative_to(tmp_path)) in dry.stdout + dry.stderr
    assert not killed_h5.exists()  # its partial result was never taken for a result
    # resume: a hard kill leaves Snakemake's lock behind (`--unlock`, as the README says);
    # the killed job's partial output is redone; the finished run stays untouched
    snakemake("--unlock", *args, cwd=tmp_path)
    snakemake(*args, cwd=tmp_path)
    for p, mtime in done.items():
        assert p.stat().st_mtime == mtime, f"{p} was recomputed"
    with h5py.File(killed_h5) as h5:  # the killed job went on from its checkpoint
        # from its first checkpoint (config/tiny.yaml: 0.02 s, to a whole callback step)
        assert h5.attrs["resumed_at"].tolist() == pytest.approx([0.02], abs=1e-4)
    rows = (tmp_path / "results" / "summary.csv").read_text().splitlines()
    assert len(rows) == 1 + 3  # two thetas from rest, one continuation step
    assert rows[0].startswith("theta,u_star,scene,seed,start,q_sat,q_sat_err,")
    for n in range(1, 8):  # the six figures of docs/model.md and figure 7
        fig = next((tmp_path / "results" / "figures").glob(f"fig{n}_*.png"))
        assert fig.stat().st_size > 10_000 and fig.with_suffix(".pdf").exists()
    assert (tmp_path / "results" / "study.json").exists()
    snakemake("--configfile", cfg, "--directory", tmp_path, "--report",
              tmp_path / "report.html", cwd=tmp_path)
    report = (tmp_path / "report.html").read_text(errors="replace")
    assert "fig3_onset" in report and "summary.csv" in report
    # nothing left to do
    r = snakemake("-n", *args, cwd=tmp_path)
    assert "Nothing to be done" in r.stdout + r.stderr
    # one more theta: its run and its analysis, the tables and figures; no bed, no old run
    extended = yaml.safe_load(cfg.read_text())
    extended["thetas"] = [0.005, 0.05, 0.1]
    (tmp_path / "more.yaml").write_text(yaml.safe_dump(extended))
    args[1] = tmp_path / "more.yaml"
    more = planned_jobs(*args, cwd=tmp_path)
    assert more.get("run") == 1 and more.get("profile") == 1
    assert "bed" not in more and "continuation" not in more and "strong_wind" not in more
    assert finished == "0.005"


@pytest.mark.slow
def test_records_are_never_redone_and_a_missing_one_redoes_only_its_run(tmp_path):
    """The statistics studies' contract (issue 12, item 5): a study whose per-run records
    are committed goes on, on another machine, without redoing the runs that have one."""
    from saltation.analysis.reports import statistics as statistics_report
    from saltation.analysis.reports.field import FIELD_THRESHOLDS
    from saltation.analysis import survival

    cfg = ROOT / "config" / "tiny.yaml"
    args = ("records", "--configfile", cfg, "--directory", tmp_path, "--cores", "1")
    snakemake(*args, cwd=tmp_path)
    records = sorted((tmp_path / "records").rglob("*.json"))
    assert [p.relative_to(tmp_path).as_posix() for p in records] == [
        "records/rest/plain/theta0.005/seed1.json", "records/rest/plain/theta0.1/seed1.json",
        "records/saltating/plain/theta0.05/seed1.json"]
    rows = survival.read_records([tmp_path / "records"])
    salt = next(r for r in rows if r["start"] == "saltating")
    assert (salt["theta"], salt["cap"], salt["outcome"]) == (0.05, 0.03, "alive")
    assert all(r["wall_time"] > 0 and r["law"] == "normal" for r in rows)
    # a lifetime run must continue a saltating state: not one whose start run died
    dead = tmp_path / "dead_start.h5"
    shutil.copy(tmp_path / "results/runs/plain/theta0.1/seed1.h5", dead)
    with h5py.File(dead, "a") as h5:
        h5.attrs["settled"], h5.attrs["settle_time"] = True, 0.04
    with pytest.raises(ValueError, match="continues no saltating state.*active at 0.04 s"):
        survival.record(tmp_path / "results/lifetime/plain/theta0.05/seed1.h5", "saltating",
                        start_h5=dead)
    # nor a run that stopped alive well before its cap (an early stop on the flux)
    early = tmp_path / "early_stop.h5"
    shutil.copy(tmp_path / "results/runs/plain/theta0.1/seed1.h5", early)
    with h5py.File(early, "a") as h5:
        h5.attrs["duration_simulated"] = 0.05
    with pytest.raises(ValueError, match="stopped at 0.050 s with transport alive"):
        survival.record(early, "rest")
    # a fresh clone: the records only (no HDF5, no beds, no Snakemake metadata)
    for folder in ("results", ".snakemake"):
        subprocess.run(["rm", "-rf", str(tmp_path / folder)], check=True)
    assert planned_jobs(*args, cwd=tmp_path) == {"records": 1, "total": 1}  # the target, a no-op
    # one record lost: its run (and its bed) only, not the lifetime run that shares the bed
    (tmp_path / "records/rest/plain/theta0.005/seed1.json").unlink()
    assert planned_jobs(*args, cwd=tmp_path) == {"bed": 1, "run": 1, "record_rest": 1,
                                                  "records": 1, "total": 4}
    # the tables and figures from whatever records there are
    docs = tmp_path / "docs"
    figures = {n: docs / f"{n}.png" for n in statistics_report.FIGURES}
    num = statistics_report.build([tmp_path / "records"], FIELD_THRESHOLDS,
                                  docs / "onset_statistics.csv", docs / "README.md",
                                  docs / "numbers.json", figures)
    assert (docs / "onset_statistics.csv").read_text().count("\n") == 1 + 2
    assert set(num["groups"]) == {"normal/rest", "normal/saltating"}
    assert "2 runs, 1-1 seeds per point" in (docs / "README.md").read_text()
    for f in figures.values():
        assert f.stat().st_size > 10_000 and f.with_suffix(".pdf").exists()


def test_the_strong_wind_run_names_each_parameter_once(tmp_path):
    """A study that sets n_grains and stop_when_settled itself: the strong-wind jobs put their
    own values in place of the study's (saltation refuses a --set name given twice), and
    the other runs keep the study's."""
    config = yaml.safe_load((ROOT / "config" / "default.yaml").read_text())
    config["parameters"] = dict(config.get("parameters") or {}, n_grains=600,
                                stop_when_settled=True)
    path = tmp_path / "strong.yaml"
    path.write_text(yaml.safe_dump(config))
    r = snakemake("-n", "--printshellcmds", "--configfile", path, "--directory", tmp_path,
                  cwd=tmp_path)
    commands = [ln for ln in (r.stdout + r.stderr).splitlines() if "saltation.cli" in ln]
    strong = [c for c in commands if "--u-star" in c]
    assert strong and all(c.count("--set n_grains=") == 1 and "--set n_grains=1000" in c
                          and c.count("--set stop_when_settled=") == 1
                          and "--set stop_when_settled=false" in c for c in strong), strong
    plain = [c for c in commands if " run " in c and "--u-star" not in c]
    assert plain and all("--set n_grains=600" in c for c in plain)


def test_a_study_with_ranks_runs_each_run_on_that_many_ranks(tmp_path):
    """`ranks: 2` in a study config: every run job's command has --ranks 2 and takes two
    cores (the rules' threads); without the key the commands are what they were (no --ranks: a changed param
    would rerun finished jobs); `ranks: 0` is refused by the config check."""
    config = yaml.safe_load((ROOT / "config" / "tiny.yaml").read_text())
    path = tmp_path / "ranks.yaml"
    path.write_text(yaml.safe_dump(config | {"ranks": 2}))
    r = snakemake("-n", "--printshellcmds", "--configfile", path, "--directory", tmp_path / "a",
                  cwd=tmp_path)
    text = r.stdout + r.stderr
    runs = [ln for ln in text.splitlines() if "saltation.cli run" in ln]
    assert runs and all("--ranks 2" in c for c in runs), runs
    plain = tmp_path / "plain.yaml"
    plain.write_text(yaml.safe_dump(config))
    r = snakemake("-n", "--printshellcmds", "--configfile", plain, "--directory", tmp_path / "b",
                  cwd=tmp_path)
    assert "--ranks" not in r.stdout + r.stderr
    bad = tmp_path / "bad.yaml"
    bad.write_text(yaml.safe_dump(config | {"ranks": 0}))
    r = subprocess.run([sys.executable, "-m", "saltation.cli", "check", str(bad)],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "ranks" in r.stderr, r.stderr
