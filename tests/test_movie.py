"""`saltation movie` on a tiny dump: every frame rendered, grains at their true size."""
import numpy as np
import pytest
from PIL import Image

from saltation.cli import main

from conftest import D, single_grain_run


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    d = tmp_path_factory.mktemp("movie")
    out, spec = single_grain_run(d, (D, 10 * D, 12 * D, 0.5, 0.0), 0.012,
                                 {"wind_mode": "log", "dump_interval": 1e-3}, u_star=0.5)
    return out


@pytest.mark.slow
def test_movie_has_one_frame_per_dump_frame(tiny_run, tmp_path, capsys):
    gif = tmp_path / "m.gif"
    assert main(["movie", str(tiny_run.with_suffix(".dump")), "--out", str(gif),
                 "--fps", "10"]) == 0
    im = Image.open(gif)
    assert im.n_frames == 13  # t = 0, 1, ..., 12 ms
    # the grain moves between frames: the pictures differ
    im.seek(0)
    a = np.asarray(im.convert("RGB"), dtype=float)
    im.seek(12)
    b = np.asarray(im.convert("RGB"), dtype=float)
    assert np.abs(a - b).sum() > 0
    assert "13 frames" in capsys.readouterr().out
    assert not list(tmp_path.glob("*.partial*"))


def test_the_grain_is_drawn_at_its_true_size(tiny_run):
    """grain_discs draws a disc of diameter d as d / D data units wide."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from saltation.analysis.run.figures import grain_discs

    fig, ax = plt.subplots(figsize=(4, 4), dpi=100)
    ax.set_xlim(0, 4)
    ax.set_ylim(0, 4)
    ax.set_aspect("equal")
    ax.set_axis_off()
    fig.subplots_adjust(0, 0, 1, 1)
    grain_discs(ax, np.array([2 * D]), np.array([2 * D]), np.array([2 * D]), D)
    fig.canvas.draw()
    img = np.asarray(fig.canvas.buffer_rgba())[:, :, 0]
    plt.close(fig)
    row = img[img.shape[0] // 2]
    painted = np.count_nonzero(row < 200)  # the grey disc across the middle row
    # 2 D of a 4 D wide, 400 px figure: 200 px (anti-aliased edges: +-3 px)
    assert abs(painted - 200) <= 3


@pytest.mark.parametrize("args, words", [  # UNWRITABLE: a folder in which nothing can be made
    (["--out", "m.avi"], "must end in .gif or .mp4"),
    (["--out", "m.gif", "--fps", "0"], "fps must be > 0"),
    (["--out", "UNWRITABLE/nope/m.gif"], "cannot write the movie UNWRITABLE/nope/m.gif: "
     "cannot create the folder UNWRITABLE/nope"),
])
def test_bad_movie_input(tiny_run, tmp_path, unwritable, capsys, args, words):
    args = [str(tmp_path / a) if a.startswith("m.") else a.replace("UNWRITABLE", str(unwritable))
            for a in args]
    before = sorted(tmp_path.rglob("*"))
    assert main(["movie", str(tiny_run.with_suffix(".dump")), *args]) == 2
    err = capsys.readouterr().err.strip()
    assert words.replace("UNWRITABLE", str(unwritable)) in err and "\n" not in err, err
    assert sorted(tmp_path.rglob("*")) == before and not (unwritable / "nope").exists()


def test_a_missing_dump_says_how_to_make_one(tmp_path, capsys):
    assert main(["movie", str(tmp_path / "none.dump"), "--out", str(tmp_path / "m.gif")]) == 2
    assert "--no-dump" in capsys.readouterr().err


def _frozen_copy(run_h5, folder):
    """A copy of the run (its result and its dump) whose grains stay at their first
    positions in every frame: the same times, velocities (colours), wind and flux, so the
    same titles and flux marker frame by frame. Returns the copy's dump."""
    import shutil

    shutil.copy(run_h5, folder / "frozen.h5")
    out, first, atoms = [], {}, False
    for line in run_h5.with_suffix(".dump").read_text().splitlines():
        cols = line.split()
        if line.startswith("ITEM:"):
            atoms = line.startswith("ITEM: ATOMS")
        elif atoms:  # id type x y z vx vy vz diameter mass
            cols[2:5] = first.setdefault(cols[0], cols[2:5])
            line = " ".join(cols)
        out.append(line)
    (folder / "frozen.dump").write_text("\n".join(out) + "\n")
    return folder / "frozen.dump"


@pytest.mark.slow
def test_the_movie_moves_the_grains(tiny_run, tmp_path):
    """The movie of the run against the movie of a copy whose grains are frozen (same
    titles, colours, wind and flux marker): equal in the first frame, different once the
    grain has moved (it flies 0.5 m/s, 6 D in 12 ms). A movie that moved the marker and
    the title but not the grains would make the two equal in every frame. The height
    shown is fixed (by default it follows the grains' heights, which differ)."""
    from saltation.analysis.run.movie import render_movie

    frames = {}
    for name, dump in (("moving", tiny_run.with_suffix(".dump")),
                       ("frozen", _frozen_copy(tiny_run, tmp_path))):
        gif = tmp_path / f"{name}.gif"
        assert render_movie(dump, gif, every=6, top=20.0) == 3  # t = 0, 6 and 12 ms
        im = Image.open(gif)
        frames[name] = []
        for k in range(im.n_frames):
            im.seek(k)
            frames[name].append(np.asarray(im.convert("RGB"), dtype=float))
    np.testing.assert_array_equal(frames["moving"][0], frames["frozen"][0])
    for k in (1, 2):
        assert np.abs(frames["moving"][k] - frames["frozen"][k]).sum() > 0, k
