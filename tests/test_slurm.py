"""The `slurm` Snakemake profile on a real SLURM: the tiny sweep submitted with sbatch.

Needs a SLURM controller that answers; on this kind of machine start a single-node one with

    bash tests/slurm/start_slurm.sh    # installs slurm + munge with apt-get if missing
    .venv/bin/python -m pytest -m slurm
    bash tests/slurm/stop_slurm.sh

Otherwise the test is skipped, saying why; under `make test-slurm` (SALTATION_REQUIRE_SLURM=1)
it fails instead. About 4 minutes on 2 cores: each job of the tiny
sweep (bed, runs, analysis, figures: 11 jobs) is one sbatch job, plus the plugin's polling;
then one run on 2 ranks (ranks: 2) as a job of two tasks.
"""
from __future__ import annotations

import csv
import os
import re
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

REPO = Path(__file__).resolve().parents[1]
SNAKEMAKE = Path(sys.executable).with_name("snakemake")  # the one of this environment
TIMEOUT = 900  # s for the whole sweep

# Overrides on the command line, for a test cluster without an accounting database (slurmdbd):
# there `sacct` exits 1 ("Slurm accounting storage is disabled") and the plugin, which polls
# with sacct by default, then never sees a job end and waits forever. squeue sees finished
# jobs for MinJobAge (600 s in tests/slurm/start_slurm.sh). Short polling intervals and kept
# job logs are for the test only.
TEST_ARGS = [
    "--slurm-status-command", "squeue",
    "--slurm-init-seconds-before-status-checks", "5",
    "--seconds-between-status-checks", "5",
    "--slurm-keep-successful-logs",
]


def _no_slurm_reason() -> str | None:
    """None if sbatch is on PATH and a controller answers sinfo, else why not."""
    hint = "start one with `bash tests/slurm/start_slurm.sh`"
    for tool in ("sbatch", "squeue", "sinfo"):
        if shutil.which(tool) is None:
            return f"`{tool}` is not on PATH: no SLURM here ({hint})"
    try:
        r = subprocess.run(["sinfo", "-h", "-o", "%P %a %D %t"], capture_output=True,
                           text=True, timeout=30)
    except subprocess.TimeoutExpired:
        return f"no SLURM controller answers (sinfo timed out after 30 s; {hint})"
    if r.returncode != 0 or not r.stdout.strip():
        err = (r.stderr.strip().splitlines() or ["no partition"])[-1]
        return f"no SLURM controller answers (sinfo: {err}; {hint})"
    return None


@pytest.fixture(scope="module")
def slurm():
    """Skip without SLURM, unless SALTATION_REQUIRE_SLURM=1 (set by `make test-slurm`,
    which has just started one): then a missing controller is a failure."""
    reason = _no_slurm_reason()
    if reason:
        if os.environ.get("SALTATION_REQUIRE_SLURM") == "1":
            pytest.fail(f"make test-slurm started SLURM, but {reason}")
        pytest.skip(reason)


def _job_states(job_ids, run_id) -> dict:
    """SLURM's state of each job: squeue (finished jobs stay for MinJobAge), else sacct."""
    states = {}
    r = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%T",
                        "--name", run_id], capture_output=True, text=True, timeout=30)
    for line in r.stdout.splitlines():
        jid, _, state = line.partition("|")
        states[jid.strip()] = state.strip()
    missing = [j for j in job_ids if j not in states]
    if missing and shutil.which("sacct"):
        r = subprocess.run(["sacct", "-X", "--parsable2", "--noheader",
                            "--format=JobIdRaw,State", "-j", ",".join(missing)],
                           capture_output=True, text=True, timeout=30)
        for line in r.stdout.splitlines():
            jid, _, state = line.partition("|")
            states[jid.strip()] = state.strip()
    return states


def _job_stats(out: str) -> dict:
    """{rule: count} of the first "Job stats:" table of a Snakemake log, without "total"."""
    block = out[out.index("Job stats:"):].splitlines()[3:]
    counts = {}
    for line in block:
        m = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if not m:
            break
        counts[m.group(1)] = int(m.group(2))
    counts.pop("total", None)
    return counts


def _mtime(path: Path) -> float | None:
    return path.stat().st_mtime if path.exists() else None


@pytest.mark.slurm
def test_tiny_sweep_through_the_slurm_profile(slurm, tmp_path):
    config = REPO / "config" / "tiny.yaml"
    thetas = yaml.safe_load(config.read_text())["thetas"]
    work = tmp_path / "work"
    work.mkdir()
    cmd = [str(SNAKEMAKE), "--executor", "slurm",
           "--workflow-profile", str(REPO / "workflow" / "profiles" / "slurm"),
           "--configfile", str(config),
           "-s", str(REPO / "Snakefile"),
           "--directory", str(work),
           *TEST_ARGS]
    repo_summary = _mtime(REPO / "results" / "summary.csv")
    log = tmp_path / "snakemake.out"
    with open(log, "w") as fh:
        proc = subprocess.Popen(cmd, cwd=work, stdout=fh, stderr=subprocess.STDOUT,
                                text=True, start_new_session=True)
        try:
            rc = proc.wait(timeout=TIMEOUT)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)  # Snakemake waits out SIGTERM on its jobs
            proc.wait()
            rc = None
    out = log.read_text()
    run_ids = re.findall(r"SLURM run ID: (\S+)", out)
    if rc is None and run_ids:
        subprocess.run(["scancel", "--name", run_ids[0]], timeout=30)
    tail = "\n".join(out.splitlines()[-40:])
    assert rc == 0, f"snakemake {'timed out' if rc is None else f'exited {rc}'}:\n{tail}"

    # the sweep's table in the tmp work directory: a row for each theta of the config
    # (runs from rest; the tiny config may add continuation rows), nothing in the repo's
    summary = work / "results" / "summary.csv"
    assert summary.is_file(), f"no {summary}:\n{tail}"
    rows = list(csv.DictReader(summary.open()))
    rest = sorted(float(r["theta"]) for r in rows if r.get("start", "rest") == "rest")
    assert rest == pytest.approx(sorted(thetas)), rows
    assert _mtime(REPO / "results" / "summary.csv") == repo_summary, "wrote to the repo's results/"
    # every target is there: a plain dry run has nothing left to do
    dry = subprocess.run([str(SNAKEMAKE), "-n", "--configfile", str(config), "-s",
                          str(REPO / "Snakefile"), "--directory", str(work)], cwd=work,
                         capture_output=True, text=True, timeout=300)
    assert "Nothing to be done" in dry.stdout + dry.stderr, dry.stdout + dry.stderr

    # ... and every job but the local ones was an sbatch job: one submission each, its SLURM
    # log under .snakemake/slurm_logs/rule_<name>/, COMPLETED in SLURM's own records
    stats = _job_stats(out)
    local = re.findall(r"^localrule (\w+):", out, flags=re.M)
    remote = {rule for rule in stats if rule not in local}
    assert {"bed", "run", "summary"} <= remote, stats
    assert len(run_ids) == 1, tail
    job_ids = re.findall(r"has been submitted with SLURM jobid (\d+)", out)
    assert len(job_ids) == sum(stats[r] for r in remote), f"sbatch jobs {job_ids}, {stats}"
    logdir = work / ".snakemake" / "slurm_logs"
    logs = {p.stem: p for p in logdir.rglob("*.log")}
    assert set(job_ids) <= set(logs), f"SLURM logs {sorted(logs)} for jobs {job_ids}"
    assert {logs[j].relative_to(logdir).parts[0] for j in job_ids} == {
        f"rule_{r}" for r in remote}
    states = _job_states(job_ids, run_ids[0])
    assert all(states.get(j) == "COMPLETED" for j in job_ids), states


@pytest.mark.slurm
def test_a_run_on_two_ranks_through_the_slurm_profile(slurm, tmp_path):
    """A study of one run with `ranks: 2` (issue 41): the run job asks SLURM for two tasks
    of one core, runs `saltation run --ranks 2` inside its allocation (the MPI wheel's
    mpiexec), and its result says 2 ranks."""
    import h5py

    config = {"name": "ranks2", "thetas": [0.1], "scenes": ["plain"], "seeds": [1],
              "duration": 0.03, "dump": False, "records": ["rest"], "ranks": 2,
              "parameters": {"contact_model": "normal"}}
    path = tmp_path / "ranks2.yaml"
    path.write_text(yaml.safe_dump(config))
    work = tmp_path / "work"
    work.mkdir()
    cmd = [str(SNAKEMAKE), "records", "--executor", "slurm",
           "--workflow-profile", str(REPO / "workflow" / "profiles" / "slurm"),
           "--configfile", str(path), "-s", str(REPO / "Snakefile"),
           "--directory", str(work), *TEST_ARGS]
    done = subprocess.run(cmd, cwd=work, capture_output=True, text=True, timeout=TIMEOUT)
    out = done.stdout + done.stderr
    assert done.returncode == 0, "\n".join(out.splitlines()[-40:])
    with h5py.File(work / "results" / "runs" / "plain" / "theta0.1" / "seed1.h5") as h5:
        assert int(h5.attrs["ranks"]) == 2
    run_ids = re.findall(r"SLURM run ID: (\S+)", out)
    r = subprocess.run(["squeue", "--states=all", "--noheader", "--format=%i|%C|%K",
                        "--name", run_ids[0]], capture_output=True, text=True, timeout=30)
    cpus = sorted(int(line.split("|")[1]) for line in r.stdout.splitlines() if line.strip())
    assert cpus and max(cpus) == 2, r.stdout  # the run job: two tasks of one core
