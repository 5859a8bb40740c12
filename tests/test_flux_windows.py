"""The survivors' flux over windows of their run (analysis/reports/flux_windows.py) on a synthetic
study whose flux is known."""
from __future__ import annotations

import math

import numpy as np
import pytest

from saltation.analysis.reports import flux_windows as fw


def _study(tmp_path, write_record):
    """Records at theta 0.011: two runs from rest alive at the 10 s cap whose q~ relaxes as
    0.001 (1 + k e^(-t / 2 s)) (k = 0.5 and 1.5), one that died, and a saltating state alive
    at its cap with no run file (its HDF5 stayed on another machine)."""
    import h5py

    t = np.arange(0.0, 10.0, 1e-3)
    for seed, (outcome, k) in enumerate([("alive", 0.5), ("alive", 1.5), ("died", 0.0)], 1):
        rec = tmp_path / "records" / "rest" / "plain" / "theta0.011" / f"seed{seed}.json"
        write_record(rec, start="rest", theta=0.011, seed=seed, outcome=outcome)
        h5 = fw.run_file(tmp_path, rec)
        assert h5 == tmp_path / "results/runs/plain/theta0.011" / f"seed{seed}.h5"
        h5.parent.mkdir(parents=True, exist_ok=True)
        with h5py.File(h5, "w") as f:
            f["flux/time"], f["flux/q"] = t, 0.001 * (1 + k * np.exp(-t / 2))
            f.attrs["complete"] = True
    rec = tmp_path / "records" / "saltating" / "plain" / "theta0.011" / "seed1.json"
    write_record(rec, start="saltating", theta=0.011, outcome="alive")
    return tmp_path


def test_the_window_means_follow_the_relaxing_flux(tmp_path, write_record):
    study = _study(tmp_path, write_record)
    rows = fw.table(study, [0.5, 5.0, 10.0])
    rest, salt = rows
    assert (rest["start"], rest["alive"], rest["runs"], rest["missing"]) == ("rest", 2, 3, 0)
    # the mean of 0.001 (1 + k e^(-t/2)) over [a, b): 0.001 (1 + k 2 (e^(-a/2) - e^(-b/2)) /
    # (b - a)), averaged over k = 0.5 and 1.5 (k = 1); samples every 1 ms: the sum differs
    # from the integral by about the step over the window's length, 1e-3 / 4.5 (a 2e-4
    # relative tolerance would miss it: 1e-3 holds it)
    for (a, b), m in zip([(0.5, 5.0), (5.0, 10.0)], rest["means"]):
        exact = 0.001 * (1 + 2 * (math.exp(-a / 2) - math.exp(-b / 2)) / (b - a))
        assert m == pytest.approx(exact, rel=1e-3)
    # the scatter between the two runs: their window means differ by d (k differs by 1);
    # two values' standard deviation is d / sqrt(2), the standard error d / 2
    d = 0.001 * 2 * (math.exp(-0.25) - math.exp(-2.5)) / 4.5
    assert rest["errors"][0] == pytest.approx(d / 2, rel=1e-3)
    # the saltating state: alive, but its run file is elsewhere
    assert (salt["alive"], salt["missing"]) == (1, 1) and math.isnan(salt["means"][0])
    md = fw.markdown(rows, [0.5, 5.0, 10.0])
    assert "| saltating | 0.011 | 1/1 (1 without a run file) |" in md


def test_bad_windows_and_a_study_without_run_files_are_refused(tmp_path, capsys,
                                                              write_record):
    study = _study(tmp_path, write_record)
    assert fw.main([str(study), "--windows", "5", "1"]) == 2
    assert "increasing order" in capsys.readouterr().err
    assert fw.main([str(tmp_path / "nowhere")]) == 2
    assert "no records/ folder" in capsys.readouterr().err
    assert fw.main([str(study), "--theta", "0.011"]) == 0
    # two studies (here the same one twice) into one file, with the command that made it
    out = tmp_path / "docs" / "flux.md"
    assert fw.main([str(study), str(study), "--windows", "0.5", "5", "--out", str(out)]) == 0
    text = out.read_text()
    assert text.count(f"## {study}") == 2 and "--windows 0.5 5`" in text
    assert "| rest | 0.011 | 2/3 |" in text
    # a study without records refused before anything is read or written
    out.unlink()
    assert fw.main([str(study), str(tmp_path / "nowhere"), "--out", str(out)]) == 2
    assert not out.exists()
    for f in (study / "results").rglob("*.h5"):
        f.unlink()
    assert fw.main([str(study)]) == 2
    assert "HDF5 files" in capsys.readouterr().err


def test_the_run_folders_are_where_the_workflow_writes_the_runs():
    # flux_windows finds a record's run file by the workflow's paths: a rule that moved its
    # output (workflow/rules/simulate.smk, analyse.smk) would leave every run "without a
    # run file"
    from pathlib import Path

    rules = "".join(p.read_text() for p in
                    (Path(__file__).parents[1] / "workflow" / "rules").glob("*.smk"))
    for folder in set(fw.RUN_FOLDERS.values()):
        assert f'"{folder}/{{scene}}/theta{{theta}}/seed{{seed}}.h5"' in rules, folder
