"""Shared fixtures: a real bed (made once per test session) and single-grain runs."""
from __future__ import annotations

import numpy as np
import pytest

from saltation import datafile, parameters
from saltation.bed import floor_layer, prepare_bed
from saltation.simulation import check_run, run

D = 2.0e-4


@pytest.fixture(scope="session")
def bed_file(tmp_path_factory):
    """A default bed (500 grains, seed 1): about 10 s to pour."""
    path = tmp_path_factory.mktemp("bed") / "bed_seed1.data"
    prepare_bed(path, seed=1, quiet=True)
    return path


def write_grain_box(path, grains, width_D=20.0, height_D=75.0, seed=0):
    """A data file with a floor layer and the given mobile grains [(d, x, y, vx, vy)] (SI)."""
    p = parameters.resolve({"box_width": width_D, "box_height": height_D})
    fd, fx, fy = floor_layer(p, np.random.default_rng(seed))
    g = np.array(grains, dtype=float).reshape(-1, 5)
    n = len(g)
    datafile.write_data(
        path, types=np.r_[np.full(n, datafile.MOBILE), np.full(fd.size, datafile.FLOOR)],
        diameters=np.r_[g[:, 0], fd], density=p["grain_density"], x=np.r_[g[:, 1], fx],
        y=np.r_[g[:, 2], fy], vx=np.r_[g[:, 3], np.zeros(fd.size)],
        vy=np.r_[g[:, 4], np.zeros(fd.size)], box_width=width_D * D, box_height=height_D * D)


def single_grain_run(tmp_path, grain, duration, overrides, u_star=1e-9, scene="plain",
                     width_D=20.0, height_D=75.0, name="run"):
    """Run one mobile grain through the real LAMMPS + wind-callback path.

    Returns (HDF5 path, RunSpec). The dump holds the trajectory.
    """
    bed = tmp_path / f"{name}.data"
    write_grain_box(bed, [grain], width_D, height_D)
    ov = {"n_grains": 1, "box_width": width_D, "box_height": height_D, "n_released": 0,
          "stop_when_settled": False, "dump_interval": 1e-3, "flux_interval": 1e-3}
    ov.update(overrides)
    spec = check_run(bed, scene, duration, seed=0, out=tmp_path / f"{name}.h5",
                     u_star=u_star, overrides=ov)
    run(spec, quiet=True)
    return spec.out, spec
