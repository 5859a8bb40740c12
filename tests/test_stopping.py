"""When a run stops early (saltation/stopping.py), on series whose answer is known."""
import numpy as np
import pytest

from saltation.stopping import flux_known, flux_threshold, last_active_time, transport_died

T = np.arange(0, 1.0, 1e-3)


def test_last_active_time_is_the_last_sample_with_flux_or_a_fast_grain():
    q = np.where(T < 0.4, 1e-2, 0.0)
    vmax = np.where((T > 0.55) & (T < 0.6), 0.2, 0.0)  # one grain still rolling
    t = last_active_time(T, q, vmax, flux_threshold=1e-4, speed=0.05, since=0.0)
    assert t == pytest.approx(T[(T > 0.55) & (T < 0.6)][-1])
    # nothing active in these samples: the time carried from before
    assert last_active_time(T[700:], q[700:], vmax[700:], 1e-4, 0.05, since=0.59) == 0.59


@pytest.mark.parametrize("thickness", [0.125, 0.25, 0.5, 1.0, 2.0])
def test_the_same_grain_motion_is_judged_alike_at_every_system_thickness(thickness):
    # q~ is the grains' momentum over A = L_x T: the same grains give q~ = m / T. A bed at
    # rest whose grains creep (momentum noise up to 2.5e-5 in one-grain-thick q~: the bed
    # at rest of a T = 0.125 D run showed 2e-4 there) stops at every T; a grain in flight
    # (1e-3 for 0.1 s, then still) is active until 0.3 s at every T. Exact: the
    # threshold is one grain at 0.1 m/s whatever T is.
    rng = np.random.default_rng(3)
    creep = 2.5e-5 * rng.uniform(-1, 1, T.size)
    flight = np.where((T > 0.2) & (T <= 0.3), 1e-3, creep)
    still = np.zeros_like(T)  # no grain faster than settle_speed
    p = {"settle_flux_threshold": 1e-4, "system_thickness": thickness}
    assert flux_threshold(p) == pytest.approx(1e-4 / thickness, rel=1e-12)
    assert last_active_time(T, creep / thickness, still, flux_threshold(p), 0.05,
                            since=0.0) == 0.0
    assert last_active_time(T, flight / thickness, still, flux_threshold(p), 0.05,
                            since=0.0) == pytest.approx(T[T <= 0.3][-1])
    # a record made before the parameter existed is one grain thick
    assert flux_threshold({"settle_flux_threshold": 1e-4}) == 1e-4


def test_transport_dies_after_the_hold():
    assert not transport_died(0.79, 0.599, hold=0.2)
    assert transport_died(0.8, 0.599, hold=0.2)


def test_flux_known_once_its_error_is_small_enough():
    rng = np.random.default_rng(1)
    q = 0.04 * (1 + 0.3 * rng.standard_normal(T.size))  # 30 % noise per sample
    # 500 samples in the averaging window, 8 blocks: relative error ~ 0.3 / sqrt(500) = 1.3 %
    assert flux_known(T, q, 1.0, precision=0.03, min_time=0.5)
    assert not flux_known(T, q, 1.0, precision=0.003, min_time=0.5)
    assert not flux_known(T, q, 0.4, precision=0.03, min_time=0.5)  # too early
    assert not flux_known(T[:10], q[:10], 1.0, precision=0.03, min_time=0.0)  # too few
    assert not flux_known(T, q, 1.0, precision=0.0, min_time=0.5)  # off
    assert not flux_known(T, -q, 1.0, precision=0.03, min_time=0.5)  # no transport
