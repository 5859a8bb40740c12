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

    from saltation.analysis.figures import grain_discs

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


@pytest.mark.parametrize("args, words", [
    (["--out", "m.avi"], "must end in .gif or .mp4"),
    (["--out", "m.gif", "--fps", "0"], "fps must be > 0"),
])
def test_bad_movie_input(tiny_run, tmp_path, capsys, args, words):
    args = [str(tmp_path / a) if a.startswith("m.") else a for a in args]
    assert main(["movie", str(tiny_run.with_suffix(".dump")), *args]) == 2
    assert words in capsys.readouterr().err


def test_a_missing_dump_says_how_to_make_one(tmp_path, capsys):
    assert main(["movie", str(tmp_path / "none.dump"), "--out", str(tmp_path / "m.gif")]) == 2
    assert "--no-dump" in capsys.readouterr().err
