"""Bad input exits with code 2 and one clear message, before any work, writing nothing."""
import subprocess
import sys

import pytest

from saltation.cli import main


def _args(bed, out, *extra):
    return ["run", "--bed", str(bed), "--scene", "plain", "--duration", "0.1", "--seed", "1",
            "--out", str(out), *extra]


@pytest.mark.parametrize("extra, words", [
    (["--theta", "-0.1"], "theta must be > 0"),
    (["--theta", "0.1", "--scene", "windy"], "unknown scene 'windy'"),
    (["--theta", "0.1", "--set", "restitutoin=0.3"], "unknown parameter 'restitutoin'"),
    (["--theta", "0.1", "--set", "dt_fraction=2.5"], "dt_fraction"),
    (["--theta", "0.1", "--set", "n_grains=400"], "has 500 mobile grains but n_grains = 400"),
    (["--theta", "0.1", "--set", "box_width=300"], "wide but box_width"),
])
def test_bad_run_input(bed_file, tmp_path, capsys, extra, words):
    out = tmp_path / "r.h5"
    code = main(_args(bed_file, out, *extra))
    err = capsys.readouterr().err.strip()
    assert code == 2
    assert words in err and err.startswith("saltation: error:") and "\n" not in err
    assert list(tmp_path.iterdir()) == []


def test_missing_bed_file(tmp_path, capsys):
    code = main(_args(tmp_path / "nope.data", tmp_path / "r.h5", "--theta", "0.1"))
    err = capsys.readouterr().err
    assert code == 2 and "does not exist" in err and "saltation bed" in err
    assert list(tmp_path.iterdir()) == []


def test_exit_code_of_the_installed_command(tmp_path):
    proc = subprocess.run([sys.executable, "-m", "saltation.cli", *_args(
        tmp_path / "nope.data", tmp_path / "r.h5", "--theta", "0.1")], capture_output=True, text=True)
    assert proc.returncode == 2 and "does not exist" in proc.stderr
