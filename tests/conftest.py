"""Shared fixtures: a real bed (made once per test session); single-grain helpers."""
from __future__ import annotations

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
