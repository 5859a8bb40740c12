"""The momentum-balance diagnostic of benchmarks/grain_stress_balance.py, which decides the
grain_stress default (docs/model.md): the drag it sums must be the wind's push on grains at
rest, in the stress units of the wind."""
import math
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "benchmarks"))
import grain_stress_balance  # noqa: E402

from saltation import parameters, physics  # noqa: E402


def _cheng_drag(u, d, p):
    """Cheng (1997) by hand: F = (pi d^2/8) rho_a C_d u^2, C_d = ((32/Re)^(2/3) + 1)^(3/2)."""
    re = p["air_density"] * u * p["diameter"] / p["air_viscosity"]
    cd = ((32.0 / re) ** (2.0 / 3.0) + 1.0) ** 1.5
    return math.pi * d * d / 8.0 * p["air_density"] * cd * u * u


def test_resting_drag_is_the_winds_push_over_the_stress_it_carries():
    """Two grains at rest in the wind (one below the wind's zero): the sum is the drag of the
    one in the wind, positive (downwind), over L_x T rho_a u*^2. Tolerance 1e-9 relative:
    the same formula evaluated two ways; a sign, an area or a unit slip fails by O(1)."""
    p = parameters.resolve({"system_thickness": 0.5})
    p["u_star"] = physics.u_star_from_theta(0.01, p)
    D = p["diameter"]
    wind = {0.001: 3.0, 0.0002: 0.0}
    ratio = grain_stress_balance.resting_drag_ratio([0.001, 0.0002], [D, 1.1 * D],
                                                    wind.__getitem__, p)
    area = p["box_width"] * D * 0.5 * D
    expected = _cheng_drag(3.0, D, p) / area / (p["air_density"] * p["u_star"] ** 2)
    assert ratio > 0
    assert ratio == pytest.approx(expected, rel=1e-9)
