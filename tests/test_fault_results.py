"""Bad run results and dumps (issue 37): every reader of an HDF5 result, a profiles file
or a LAMMPS dump refuses each bad input in one line that names the file and says what is
wrong, and `saltation movie` / flux_windows exit 2 with that line, no traceback, and no
file changed. The bad inputs are made from one tiny real run (a grain in 12 ms)."""
from __future__ import annotations

import shutil

import h5py
import numpy as np
import pytest

from saltation.analysis.reports import flux_windows
from saltation.analysis.run.dump import read_dump
from saltation.analysis.run.profiles import analyse_run, steady_profiles
from saltation.analysis.run.results import summarise
from saltation.cli import main
from saltation.parameters import ConfigError
from saltation.readers import DUMP_COLUMNS, index_dump, read_profiles, read_result

from conftest import D, hashes, single_grain_run

# bytes of no kind (the first not NUL, which a dump would take for padding)
GARBAGE = b"\x93" + np.random.default_rng(37).bytes(4095)


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    """A real run (RUN.h5 with RUN.dump, 13 frames of one grain) and its profiles file."""
    d = tmp_path_factory.mktemp("run")
    out, _ = single_grain_run(d, (D, 10 * D, 12 * D, 0.5, 0.0), 0.012,
                              {"wind_mode": "log", "dump_interval": 1e-3}, u_star=0.5)
    analyse_run(out, d / "profiles.h5")
    return out


# --- HDF5 files --------------------------------------------------------------------------

def _nan(h5, name):
    h5[name][0] = np.nan


def _shorter(h5, name):
    values = h5[name][:]
    del h5[name]
    h5[name] = values[:-3]


# case -> the words of its refusal (KEY: the dataset the reader needs, ATTR: an attribute)
H5_CASES = {
    "missing": "does not exist", "a folder": "is a folder, not a file", "empty": "is empty",
    "truncated": "is cut short", "garbage": "is not an HDF5 file",
    "a dump": "is not an HDF5 file", "not complete": "is not complete",
    "no dataset": "has no dataset KEY", "no attribute": "has no attribute 'ATTR'",
    "non-finite": "holds NaN or inf in KEY", "series cut": "KEY holds 10 values for 13 times",
}
# the bytes of a bad file, from the good one
_H5_BYTES = {
    "empty": lambda good: b"",
    "truncated": lambda good: good.read_bytes()[:good.stat().st_size // 2],
    "garbage": lambda good: GARBAGE,
    "a dump": lambda good: good.with_name("run.dump").read_bytes(),
}
# the edits that spoil a copy of the good file
_H5_EDITS = {
    "not complete": lambda h5, key, attr: h5.attrs.__setitem__("complete", False),
    "no dataset": lambda h5, key, attr: h5.__delitem__(key),
    "no attribute": lambda h5, key, attr: h5.attrs.__delitem__(attr),
    "non-finite": lambda h5, key, attr: _nan(h5, key),
    "series cut": lambda h5, key, attr: _shorter(h5, key),
}


def _bad_h5(good, path, case, key, attr):
    """A bad file at ``path`` (a case of H5_CASES) made from ``good``."""
    if case == "a folder":
        path.mkdir()
    elif case in _H5_BYTES:
        path.write_bytes(_H5_BYTES[case](good))
    elif case in _H5_EDITS:
        shutil.copy(good, path)
        with h5py.File(path, "r+") as h5:
            _H5_EDITS[case](h5, key, attr)
    return path


def _words(case, key, attr) -> str:
    words = H5_CASES[case].replace("KEY", key).replace("ATTR", attr)
    if key.startswith("wind/"):  # 10 wind records, not 13 flux samples
        words = words.replace("10 values for 13", "7 values for 10")
    return words


def _movie_needs(path):
    return read_result(path, ["flux/time", "flux/q", "wind/time", "wind/u"], ["dt", "theta"],
                       finite=["flux/q", "dt"])


# reader -> (what it is given: the run or its profiles, the dataset and the attribute it
# needs, the cases that apply: a profiles file holds no series over time)
ALL = tuple(H5_CASES)
READERS = {
    "read_result": (_movie_needs, "run", "flux/q", "dt", ALL),
    "summarise": (summarise, "run", "flux/q", "theta", ALL),
    "steady_profiles": (steady_profiles, "run", "wind/h0", "diameter", ALL),
    "read_profiles": (read_profiles, "profiles", "f", "rho_a_u_star2",
                      tuple(c for c in ALL if c != "series cut")),
}


@pytest.mark.parametrize("reader, case", [(r, c) for r, spec in READERS.items()
                                          for c in spec[4]])
def test_a_bad_h5_is_refused_in_one_line(run, tmp_path, reader, case):
    read, given, key, attr, _ = READERS[reader]
    good = run if given == "run" else run.with_name("profiles.h5")
    path = _bad_h5(good, tmp_path / f"{case.replace(' ', '_')}.h5", case, key, attr)
    words = _words(case, key, attr)
    with pytest.raises(ConfigError) as exc:
        read(path)
    message = str(exc.value)
    assert str(path) in message and words in message and "\n" not in message, message


def test_a_good_h5_is_read_whole(run):
    h5 = _movie_needs(run)
    assert h5.attrs["complete"] and h5["flux/q"].shape == (13,) and h5["wind/u"].ndim == 2
    assert isinstance(h5["flux/q"], np.ndarray)  # read: the file is closed
    assert np.isfinite(read_profiles(run.with_name("profiles.h5"))["f"]).all()


# --- dumps -------------------------------------------------------------------------------

def _frames(good) -> list[bytes]:
    text = good.read_bytes()
    starts = index_dump(good).offsets + [len(text)]
    return [text[a:b] for a, b in zip(starts[:-1], starts[1:])]


def _grain_line(frame: bytes) -> bytes:
    return frame.splitlines(keepends=True)[-1]


def _with_value(f, column, value: bytes) -> bytes:
    """The dump of frames ``f`` with ``column`` of the grain in frame 4 set to ``value``."""
    lines = f[4].splitlines(keepends=True)
    cols = lines[-1].split()
    cols[DUMP_COLUMNS.index(column)] = value
    lines[-1] = b" ".join(cols) + b"\n"
    return b"".join(f[:4] + [b"".join(lines)] + f[5:])


# case -> (the bad dump made of the good one's frames f (bytes each), the words of the
# refusal); a file of another kind gets the good result's bytes (h5)
DUMP_CASES = {
    "empty": (lambda f, h5: b"", "is empty"),
    "truncated": (lambda f, h5: b"".join(f)[:len(b"".join(f)) // 2], "the last frame is cut "
                  "short"),
    "cut mid-line": (lambda f, h5: b"".join(f)[:-3], "ends in the middle of a line"),
    "garbage": (lambda f, h5: GARBAGE, "does not begin with a frame"),
    "an HDF5 file": (lambda f, h5: h5, "is an HDF5 file, not a LAMMPS text dump"),
    "padding": (lambda f, h5: b"\0" * 4096 + b"".join(f), "begins with NUL bytes"),
    "first frames lost": (lambda f, h5: b"".join(f[3:]), "begins at step"),
    "out of order": (lambda f, h5: b"".join(f[:3] + [f[4], f[3]] + f[5:]),
                     "frames out of order or repeated"),
    "a frame twice": (lambda f, h5: b"".join(f[:5] + f[4:]), "frames out of order or repeated"),
    "NUL bytes inside": (lambda f, h5: b"".join(f[:5]) + b"\0" * 64 + b"".join(f[5:]),
                         "holds NUL bytes"),
    "a line too many": (lambda f, h5: b"".join(f[:6] + [f[6] + _grain_line(f[6])] + f[7:]),
                        "has 11 lines, not 10"),
    "more grains": (lambda f, h5: b"".join(
        f[:6] + [f[6].replace(b"ATOMS\n1\n", b"ATOMS\n2\n") + _grain_line(f[6])] + f[7:]),
        "holds 2 grains, the first frame 1"),
    "no mass column": (lambda f, h5: b"".join(f).replace(b" diameter mass\n", b" diameter\n"),
                       "has no column mass"),
    "first header cut": (lambda f, h5: f[0][:40], "header of the first frame"),
    # the numbers themselves: found when the frame is read
    "non-finite": (lambda f, h5: _with_value(f, "vx", b"nan"), "grain velocities are NaN"),
    "non-finite mass": (lambda f, h5: _with_value(f, "mass", b"inf"), "grain masses are NaN"),
    "not a number": (lambda f, h5: _with_value(f, "y", b"0.0x1"), "a line cannot be read"),
}
NUMBERS = ("non-finite", "non-finite mass", "not a number")  # index_dump does not parse the numbers


def _bad_dump(good, folder, case):
    path = folder / f"{case.replace(' ', '_')}.dump"
    if case == "missing":
        return path
    if case == "a folder":
        path.mkdir()
        return path
    path.write_bytes(DUMP_CASES[case][0](_frames(good), good.with_suffix(".h5").read_bytes()))
    return path


DUMP_WORDS = {"missing": "does not exist", "a folder": "is a folder, not a file",
              **{case: words for case, (_, words) in DUMP_CASES.items()}}


def _read_frames(path):
    return read_dump(path, 1e-6)


@pytest.mark.parametrize("reader, case", [
    *(("index_dump", c) for c in DUMP_WORDS if c not in NUMBERS),
    *(("read_dump", c) for c in DUMP_WORDS)])
def test_a_bad_dump_is_refused_in_one_line(run, tmp_path, reader, case):
    path = _bad_dump(run.with_suffix(".dump"), tmp_path, case)
    with pytest.raises(ConfigError) as exc:
        {"index_dump": index_dump, "read_dump": _read_frames}[reader](path)
    message = str(exc.value)
    assert str(path) in message and DUMP_WORDS[case] in message and "\n" not in message, \
        message


def test_a_good_dump_is_indexed_as_mdanalysis_reads_it(run):
    dump = run.with_suffix(".dump")
    index = index_dump(dump)
    assert index.n_atoms == 1 and index.steps == [380 * k for k in range(13)]
    fr = read_dump(dump, 1e-6)
    assert fr.step.tolist() == index.steps and np.isfinite(fr.x).all()


# --- saltation movie -----------------------------------------------------------------------

def _refused(argv, folder, capsys, words) -> str:
    """Run ``argv`` and check the refusal: exit 2, one line on stderr holding ``words``,
    no traceback, no file below ``folder`` changed or made."""
    before = hashes(folder)
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("saltation: error: ") and \
        "Traceback" not in err, err
    assert words in err, err
    assert hashes(folder) == before
    return err


@pytest.mark.parametrize("case", sorted(DUMP_WORDS))
def test_movie_refuses_a_bad_dump(run, tmp_path, capsys, case):
    dump = _bad_dump(run.with_suffix(".dump"), tmp_path, case)
    shutil.copy(run, dump.with_suffix(".h5"))  # the good result beside it
    words = DUMP_WORDS[case] if case != "missing" else "--no-dump"
    err = _refused(["movie", str(dump), "--out", str(tmp_path / "m.gif")], tmp_path, capsys,
                   words)
    assert str(dump) in err


@pytest.mark.parametrize("case", H5_CASES)
def test_movie_refuses_a_bad_result_beside_its_dump(run, tmp_path, capsys, case):
    h5 = _bad_h5(run, tmp_path / f"{case.replace(' ', '_')}.h5", case, "wind/h0", "box_width")
    dump = h5.with_suffix(".dump")
    shutil.copy(run.with_suffix(".dump"), dump)
    err = _refused(["movie", str(dump), "--out", str(tmp_path / "m.gif")], tmp_path, capsys,
                   _words(case, "wind/h0", "box_width"))
    assert str(h5) in err


@pytest.mark.parametrize("options, words", [
    (["--window", "20", "5"], "--window 20 5: X0 must be below X1"),
    (["--window", "5", "5"], "--window 5 5: X0 must be below X1"),
    (["--window", "0", "nan"], "--window 0 nan"),
    (["--top", "-5"], "--top must be > 0"),
    (["--top", "0"], "--top must be > 0"),
    (["--every", "0"], "--every must be >= 1"),
    (["--every", "-2"], "--every must be >= 1"),
    (["--fps", "0"], "--fps must be > 0"),
    (["--fps", "inf"], "--fps must be > 0"),
])
def test_movie_refuses_bad_options(run, tmp_path, capsys, options, words):
    _refused(["movie", str(run.with_suffix(".dump")), "--out", str(tmp_path / "m.gif"),
              *options], run.parent, capsys, words)
    assert not list(tmp_path.iterdir())


# --- flux_windows ----------------------------------------------------------------------------

@pytest.mark.parametrize("spoil, words", [
    ("truncated", "is cut short"), ("no dataset", "has no dataset flux/q"),
    ("non-finite", "holds NaN or inf in flux/q"), ("garbage", "is not an HDF5 file"),
    ("record empty", "is empty"), ("record cut short", "is not valid JSON"),
])
def test_flux_windows_refuses_a_bad_run_file_or_record(run, tmp_path, capsys, write_record,
                                                       spoil, words):
    rec = write_record(tmp_path / "records" / "rest" / "plain" / "theta0.011" / "seed1.json",
                       theta=0.011, outcome="alive")
    text = rec.read_text()
    rec.write_text({"record empty": "", "record cut short": text[:len(text) // 2]}.get(spoil,
                                                                                      text))
    h5 = flux_windows.run_file(tmp_path, rec)
    h5.parent.mkdir(parents=True)
    if spoil.startswith("record"):
        shutil.copy(run, h5)
    else:
        _bad_h5(run, h5, spoil, "flux/q", "dt")
    bad = rec if spoil.startswith("record") else h5
    before = hashes(tmp_path)
    out = tmp_path / "docs" / "flux.md"
    assert flux_windows.main([str(tmp_path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err and words in err, err
    assert str(bad) in err and hashes(tmp_path) == before and not out.exists()
