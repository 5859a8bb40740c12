"""Shared fixtures: a real bed (made once per test session); single-grain helpers."""
from __future__ import annotations

import os
from pathlib import Path

import pytest

from saltation.bed import prepare_bed
from saltation.checks import single_grain_run, write_grain_box  # noqa: F401 (for the tests)

D = 2.0e-4


@pytest.fixture(scope="session")
def bed_file(tmp_path_factory):
    """A default bed (500 grains, seed 1): about 10 s to pour."""
    path = tmp_path_factory.mktemp("bed") / "bed_seed1.data"
    prepare_bed(path, seed=1, quiet=True)
    return path


@pytest.fixture
def unwritable(tmp_path):
    """An existing folder in which nothing can be made: a folder of mode 0o555, or /proc
    for root (whom no mode stops)."""
    if os.geteuid() == 0:
        yield Path("/proc")
        return
    folder = tmp_path / "read-only"
    folder.mkdir(mode=0o555)
    yield folder
    folder.chmod(0o755)
