"""The LAMMPS templates: their defaults are the parameter table's, and bed.lmp runs alone
with LAMMPS's own `lmp` (no Python), as the LAMMPS examples do."""
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from saltation import datafile, parameters
from saltation.lammps_inputs import DIR
from saltation.system import system_variables


def template_defaults():
    text = (DIR / "system.lmp").read_text()
    return {m.group(1): m.group(2).strip('"') for m in
            re.finditer(r"^variable\s+(\w+)\s+index\s+(.+?)\s*$", text, re.M)}


def test_template_defaults_are_the_parameter_defaults():
    """One place for each fact: the defaults written into system.lmp for running it alone
    are those system.py derives from the table (pair granular, the example bed), to the
    17 digits they are written with."""
    expect = system_variables(parameters.resolve({"pair_backend": "granular"}),
                              "example_bed_start.data")
    got = template_defaults()
    assert set(got) == set(expect)
    for k, v in expect.items():
        if isinstance(v, float):
            assert float(got[k]) == pytest.approx(v, rel=1e-15), k
        else:
            assert got[k] == str(v), k


def test_bed_template_runs_alone(tmp_path):
    lmp = Path(sys.executable).with_name("lmp")
    if not lmp.exists():
        lmp = shutil.which("lmp")
    out = tmp_path / "bed.data"
    r = subprocess.run([str(lmp), "-in", "bed.lmp", "-var", "bed_out", str(out), "-log", "none",
                        "-screen", "none"], cwd=DIR, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stdout + r.stderr
    start = datafile.read_atoms(DIR / "example_bed_start.data")
    end = datafile.read_atoms(out)
    assert len(end["id"]) == len(start["id"])  # none lost
    mob = start["type"] == datafile.MOBILE
    # 0.1 s of pouring: the grains have fallen (the lattice started 1.1 d_max apart)
    assert np.mean(end["y"][mob]) < np.mean(start["y"][mob]) - 0.5 * 2e-4
    floor = start["type"] == datafile.FLOOR
    np.testing.assert_allclose(end["y"][floor], start["y"][floor])  # the floor stays put
