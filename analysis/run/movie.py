"""A movie of a run: the grains at their true size coloured by speed, the wind profile
beside them and the flux below, frame by frame from the run's dump (read with
MDAnalysis) and its HDF5 result.

    saltation movie RUN.dump --out RUN.gif [--fps 12] [--window 0 100] [--top 30]

GIF through Pillow (matplotlib's PillowWriter); .mp4 through ffmpeg if it is installed.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from saltation.analysis.run.dump import read_dump  # noqa: E402
from saltation.analysis.run.figures import floor_of, grain_discs  # noqa: E402
from saltation.atomic import atomic_path  # noqa: E402
from saltation.parameters import ConfigError, check_writable  # noqa: E402
from saltation.readers import read_result  # noqa: E402


def _check_options(fps, window, every, top) -> None:
    """Each option refused in one line that names it, before any file is read."""
    if not (math.isfinite(fps) and fps > 0):
        raise ConfigError(f"--fps must be > 0 (frames per second), got {fps:g}")
    if not every >= 1:
        raise ConfigError(f"--every must be >= 1 (use every n-th dump frame), got {every}")
    if window is not None:
        x0, x1 = window
        if not (math.isfinite(x0) and math.isfinite(x1) and x0 < x1):
            raise ConfigError(f"--window {x0:g} {x1:g}: X0 must be below X1 (x in D, e.g. "
                              "--window 0 100)")
    if top is not None and not (math.isfinite(top) and top > 0):
        raise ConfigError(f"--top must be > 0 (the height shown, in D), got {top:g}")


def render_movie(dump, out, fps=12.0, window=None, every=1, top=None, dpi=80):
    """Write the movie of the run whose dump is ``dump`` (its result is DUMP.h5) to
    ``out`` (.gif or .mp4). window: (x0, x1) in D; every: use every n-th frame; top:
    the height shown, in D (default: the highest grain of any frame, at least 20 D)."""
    dump, out = Path(dump), Path(out)
    h5_path = dump.with_suffix(".h5")
    _check_options(fps, window, every, top)
    if out.suffix not in (".gif", ".mp4"):
        raise ConfigError(f"the movie must end in .gif or .mp4, got {out}")
    if out.suffix == ".mp4" and shutil.which("ffmpeg") is None:
        raise ConfigError("an .mp4 needs ffmpeg (apt-get install ffmpeg); write a .gif instead")
    if not dump.exists():
        raise ConfigError(f"no dump {dump}: make one with `saltation run ...` (without "
                          "--no-dump)")
    h5 = read_result(h5_path, ["flux/time", "flux/q", "wind/time", "wind/heights", "wind/u",
                               "wind/h0"], attrs=["diameter", "dt", "theta", "scene",
                                                  "box_width"],
                     finite=["diameter", "dt", "box_width", "flux/time", "wind/time",
                             "wind/heights", "wind/h0"], what="result beside the dump")
    D, dt = float(h5.attrs["diameter"]), float(h5.attrs["dt"])
    theta, scene = float(h5.attrs["theta"]), str(h5.attrs["scene"])
    width = float(h5.attrs["box_width"]) * D
    t_q, q = h5["flux/time"], h5["flux/q"]
    t_w, heights, u, h0 = h5["wind/time"], h5["wind/heights"], h5["wind/u"], h5["wind/h0"]
    if not len(t_w):
        raise ConfigError(f"the result {h5_path} holds no wind profile (a run shorter than "
                          "one wind update?): the movie draws the wind beside the grains")
    check_writable(out, "movie")
    fr = read_dump(dump, dt)
    frames = np.arange(0, len(fr.time), int(every))
    fx, fy, fd = floor_of(h5_path)
    speed = np.hypot(fr.vx, fr.vy)
    vmax = max(float(np.percentile(speed, 99.5)), 1e-3)
    x0, x1 = window if window else (0.0, width / D)
    if top is None:  # where nearly all grains are (a rare high hop may leave the frame)
        top = max(float(np.percentile(fr.y, 99.9) / D) + 2.0, 20.0)

    aspect = (top + 4) / (x1 - x0)
    fig = plt.figure(figsize=(10, 10 * aspect * 0.8 + 2.4))
    grid = fig.add_gridspec(2, 1, height_ratios=(3.2, 1), hspace=0.45, left=0.07, right=0.8)
    ax = fig.add_subplot(grid[0])
    axw = ax.inset_axes([1.03, 0.0, 0.22, 1.0])  # the wind beside, exactly as tall
    axq = fig.add_subplot(grid[1])
    ax.set_xlim(x0, x1)
    ax.set_ylim(0, top)
    ax.set_aspect("equal")
    ax.set_xlabel("x / D")
    ax.set_ylabel("y / D")
    ax.text(0.99, 0.97, "grains at true size; grey: the immobile floor", transform=ax.transAxes,
            ha="right", va="top", fontsize=7, color="0.4")
    if fd.size:
        grain_discs(ax, fx, fy, fd, D)
    coll = grain_discs(ax, fr.x[0], fr.y[0], fr.diameter, D, color=speed[0], vmax=vmax)
    cax = ax.inset_axes([0.02, 0.9, 0.22, 0.035])
    fig.colorbar(coll, cax=cax, orientation="horizontal")
    cax.set_title("grain speed (m/s)", fontsize=8)
    cax.tick_params(labelsize=7)
    title = ax.set_title("")
    axw.set_xlabel("wind u (m/s)\n(dotted: bed level h0)")
    axw.tick_params(labelleft=False)
    axw.set_ylim(0, top)
    shown = heights / D <= top
    axw.set_xlim(0, max(float(np.nanmax(u[:, shown])) * 1.05, 1e-3))
    wind_line, = axw.plot([], [], color="C0")
    bed_line = axw.axhline(0, color="0.5", lw=0.8, ls=":")
    axq.plot(t_q, q, lw=0.8, color="0.3")
    axq.set_xlabel("time since wind-on (s)")
    axq.set_ylabel("flux q~")
    marker = axq.axvline(fr.time[0], color="C3", lw=1.0)

    def draw(k):
        i = frames[k]
        coll.set_offsets(np.column_stack([fr.x[i], fr.y[i]]) / D)
        coll.set_array(speed[i])
        j = int(np.clip(np.searchsorted(t_w, fr.time[i]), 0, len(t_w) - 1))
        wind_line.set_data(u[j], heights / D)
        bed_line.set_ydata([h0[j] / D, h0[j] / D])
        marker.set_xdata([fr.time[i], fr.time[i]])
        title.set_text(f"{scene}, theta = {theta:.3g}: t = {fr.time[i]:.3f} s")
        return coll, wind_line, bed_line, marker, title

    from matplotlib.animation import FFMpegWriter, FuncAnimation, PillowWriter

    anim = FuncAnimation(fig, draw, frames=len(frames), blit=False)
    writer = PillowWriter(fps=fps) if out.suffix == ".gif" else FFMpegWriter(fps=fps)
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_path(out, keep_suffix=True) as tmp:
        anim.save(tmp, writer=writer, dpi=dpi)
    plt.close(fig)
    return len(frames)
