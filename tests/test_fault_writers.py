"""Every command that writes, against the faults of writing: an earlier good output, a
disk that fills up while the result is written, a final rename that fails, too little
space for the outputs. Each case: the exit code, one line naming the path, no
traceback, and no earlier file changed (hashed before and after)."""
from __future__ import annotations

import errno
import os
from collections import namedtuple

import pytest

from saltation import cli, output, simulation
from conftest import hashes


def _run_args(bed, out, seed=1):
    return ["run", "--bed", str(bed), "--theta", "0.05", "--duration", "0.01", "--seed",
            str(seed), "--out", str(out), "--quiet", "--final-state",
            str(out.with_suffix(".final.data"))]


def _fail_writing_h5(*args, **kwargs):
    raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC), str(args[0]))


_real_replace = os.replace


def _fail_renaming_the_result(src, dst):
    if str(src).endswith(".h5.partial"):
        raise OSError(errno.EACCES, os.strerror(errno.EACCES), str(dst))
    return _real_replace(src, dst)


@pytest.mark.parametrize("fault, words", [
    ("disk full", "No space left on device"),
    ("failed rename", "Permission denied"),
])
def test_a_failed_final_write_leaves_the_earlier_outputs(bed_file, tmp_path, monkeypatch,
                                                         capsys, fault, words):
    out = tmp_path / "r.h5"
    assert cli.main(_run_args(bed_file, out, seed=5)) == 0  # the earlier good outputs
    capsys.readouterr()
    before = hashes(tmp_path)
    assert {"r.h5", "r.dump", "r.lammps.log", "r.final.data", "r.final.data.json"} <= set(map(str, before))
    if fault == "disk full":
        monkeypatch.setattr(output, "write_h5", _fail_writing_h5)
    else:
        monkeypatch.setattr(simulation.os, "replace", _fail_renaming_the_result)
    assert cli.main(_run_args(bed_file, out)) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("saltation: run not saved: cannot write") and "\n" not in err, err
    assert words in err and "Traceback" not in err
    after = hashes(tmp_path)
    assert {name: after.get(name) for name in before} == before
    # no half-moved set: what was moved is moved back, no partial of the result left
    assert not any(tmp_path.glob("*.previous"))
    assert not (tmp_path / "r.h5.partial").exists()
    assert not (tmp_path / "r.final.data.partial").exists()


def test_too_little_space_for_the_outputs_is_refused_before_the_run(bed_file, tmp_path,
                                                                   monkeypatch, capsys):
    usage = namedtuple("usage", "total used free")
    monkeypatch.setattr("shutil.disk_usage", lambda path: usage(10 ** 9, 10 ** 9, 10 ** 5))
    assert cli.main(_run_args(bed_file, tmp_path / "r.h5")) == 2
    err = capsys.readouterr().err.strip()
    assert "MB free" in err and str(tmp_path) in err and "\n" not in err, err
    assert list(tmp_path.iterdir()) == []  # refused before anything was made


def test_a_report_never_empties_a_committed_page(tmp_path, capsys):
    """The study reports on a path without records: exit 2, the page as it was."""
    from saltation.analysis.reports import sensitivity as sensitivity_report
    from saltation.analysis.survival import records as survival_records

    page = tmp_path / "page.csv"
    page.write_text("a\n1\n")
    before = hashes(tmp_path)
    (tmp_path / "empty").mkdir()
    for main, argv in (
            (sensitivity_report.main, [str(tmp_path / "empty.yaml"), "--docs",
                                       str(tmp_path)]),
            (survival_records.main, [str(tmp_path / "empty"), "--out", str(page)])):
        code = main(argv)
        err = capsys.readouterr().err.strip()
        assert code == 2 and "\n" not in err and "Traceback" not in err, err
    after = hashes(tmp_path)
    assert {name: after.get(name) for name in before} == before
