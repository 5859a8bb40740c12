"""When a run stops early: transport has died, or the saturated flux is known well enough.
Pure functions of the recorded series (the run driver, saltation/simulation.py, calls
them after every chunk; tests/test_stopping.py checks them without LAMMPS)."""
from __future__ import annotations

import numpy as np

from saltation.statistics import saturated_flux


def flux_threshold(p) -> float:
    """The flux q~ below which transport counts as stopped, for a run's parameters ``p``:
    settle_flux_threshold is the q~ of about one grain at 0.1 m/s in a system one grain
    thick, and q~ is the grains' momentum over the area A = L_x T (system_thickness T, in
    D), so the same grains give q~ / T: the threshold scales with 1 / T and stands for the
    same motion at every thickness (without it a bed at rest of T = 0.125 D, whose creep at
    a few mm/s puts q~ above 1e-4, would count as transporting). In 3D the depth is the
    box's L_z (parameters.depth)."""
    from saltation.parameters import depth_in_d

    return float(p["settle_flux_threshold"]) / depth_in_d(p)


def last_active_time(t, q, vmax, flux_threshold: float, speed: float, since: float) -> float:
    """The last time (s) among the samples (t, q~, fastest grain speed) at which transport
    was active, q~ > flux_threshold or a grain faster than speed (m/s); ``since`` if none
    of these samples was."""
    t, q, vmax = (np.asarray(a, dtype=float) for a in (t, q, vmax))
    active = np.flatnonzero((q > flux_threshold) | (vmax > speed))
    return float(t[active[-1]]) if active.size else float(since)


def transport_died(t_now: float, t_active: float, hold: float) -> bool:
    """Transport counts as died once it has stayed inactive for ``hold`` seconds."""
    return t_now - t_active >= hold


def flux_known(t, q, t_now: float, precision: float, min_time: float) -> bool:
    """True once the saturated flux (the rule of saltation.statistics) has a relative
    standard error of at most ``precision``, not before ``min_time`` (s) nor with fewer
    than 16 samples; never for ``precision`` <= 0."""
    if precision <= 0 or t_now < min_time or len(q) < 16:
        return False
    mean, err, _ = saturated_flux(np.asarray(t), np.asarray(q))
    return bool(mean > 0 and err <= precision * mean)
