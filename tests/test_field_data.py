"""The field fluxes and flux-law fits of data/ (Martin and Kok) as the loader reads them,
checked against what their sources say; and the Shields conversion on hand-computed cases.

The binned values are printed to 3 decimals (u*, tau: 0.5 m(m/s), 0.5 mPa of rounding) and
Q to 2, so checks that recompute a reported number allow for that rounding and no more.
"""
import numpy as np
import pytest

from saltation.analysis.reports.field import (FIELD_FLUX_FITS, FIELD_FLUXES, flux_bins,
                                           flux_fits, read_table, shields_number)
from saltation.analysis.reports.field import FIELD_THRESHOLDS

THRESHOLDS = {r["site"]: r for r in read_table(FIELD_THRESHOLDS)}
BINS = flux_bins()
FITS = flux_fits()
# the sites whose reported fit a refit of the reported bins reproduces (data/field_flux_fits.csv
# header: at Oceano the bins and the fit come from different runs of the authors' analysis)
REPRODUCED = ("Jericoacoara", "RanchoGuadalupe")


def test_every_threshold_site_is_in_both_files():
    sites = {"Jericoacoara", "RanchoGuadalupe", "Oceano"}
    assert set(THRESHOLDS) == set(BINS) == set(FITS) == sites


def test_bins_as_transcribed():
    """Rows and intervals per site as in the three source files (11, 9, 23 bins)."""
    assert {s: len(b["tau_Pa"]) for s, b in BINS.items()} == \
        {"Jericoacoara": 11, "RanchoGuadalupe": 9, "Oceano": 23}
    assert {s: int(b["bin_N"].sum()) for s, b in BINS.items()} == \
        {"Jericoacoara": 29, "RanchoGuadalupe": 16, "Oceano": 217}
    assert all(src.endswith(f" row {k}") for b in BINS.values()
               for k, src in enumerate(b["source"], 1))


@pytest.mark.parametrize("site", sorted(BINS))
def test_bins_are_physical(site):
    b = BINS[site]
    assert (b["Q_g_m_s"] >= 0).all()
    assert (b["bin_N"] >= 1).all()
    for name in ("u_star_err_m_s", "tau_err_Pa", "tau_ex_err_Pa", "z_q_err_m", "Q_err_g_m_s",
                 "Q_hat_err_Pa", "f_Q_err"):
        assert (b[name] >= 0).all(), name
    assert ((b["f_Q"] >= 0) & (b["f_Q"] <= 1)).all()
    # Binning.m sorts the intervals by tau before it cuts them into bins
    assert (np.diff(b["tau_Pa"]) > 0).all() and (np.diff(b["u_star_m_s"]) > 0).all()
    # the flux is set to 0 together with its height: no flux, no z_q; flux, a z_q
    assert ((b["Q_g_m_s"] > 0) == (b["z_q_m"] > 0)).all()
    # one d50 per site: that of the fit table
    assert (b["d50_mm"] == FITS[site]["d50_mm"]).all()


@pytest.mark.parametrize("site", sorted(BINS))
def test_tau_is_rho_air_u_star_squared(site):
    """Each interval's tau = rho_air u*^2 (DataWindowCalcs.m) with the rho_air of
    data/field_thresholds.csv, so a bin's mean tau = rho_air mean(u*^2) >= rho_air mean(u*)^2.
    Allowing exactly for the rounding of the printed values (half the last digit)."""
    b, rho = BINS[site], float(THRESHOLDS[site]["rho_air_kg_m3"])
    assert (b["tau_Pa"] + 5e-4 >= rho * (b["u_star_m_s"] - 5e-4) ** 2).all()
    # and not far above it: the spread of u* within a bin is small next to its mean
    assert np.median(b["tau_Pa"] / (rho * b["u_star_m_s"] ** 2)) == pytest.approx(1, abs=0.01)


def weighted_line(x, y, sigma):
    """Least squares of y = a + b x with weights 1/sigma^2 (Bevington and Robinson 6.12):
    a, b, sigma_a, sigma_b."""
    w = 1 / sigma**2
    delta = w.sum() * (w * x * x).sum() - (w * x).sum() ** 2
    a = ((w * x * x).sum() * (w * y).sum() - (w * x).sum() * (w * x * y).sum()) / delta
    b = (w.sum() * (w * x * y).sum() - (w * x).sum() * (w * y).sum()) / delta
    return a, b, np.sqrt((w * x * x).sum() / delta), np.sqrt(w.sum() / delta)


def refit(site):
    """The authors' linear fit (FluxLaw_Analysis.m) redone on the printed bins with mean
    f_Q >= 0.1: C, tau_it, sigma_tau_it = sigma_a / b, chi2nu with sigma_Q and C sigma_tau."""
    b = BINS[site]
    use = b["f_Q"] >= 0.1
    tau, q = b["tau_Pa"][use], b["Q_g_m_s"][use]
    sq, st = b["Q_err_g_m_s"][use], b["tau_err_Pa"][use]
    a, c, sa, _ = weighted_line(tau, q, sq)
    chi2 = (((q - a - c * tau) / np.hypot(sq, c * st)) ** 2).sum()
    return c, -a / c, sa / c, chi2 / (use.sum() - 2)


@pytest.mark.parametrize("site", sorted(BINS))
def test_tau_ex_is_tau_minus_the_bins_own_fit(site):
    """tau_ex = tau - tau_it (FluxLaw_Analysis.m) with the tau_it a refit of the bins gives:
    the printed tau_ex belongs to the same run as the bins, at every site. Tolerance: 1 mPa
    (0.5 from the rounding of tau and of tau_ex each)."""
    b = BINS[site]
    _, tau_it, _, _ = refit(site)
    assert np.abs(b["tau_Pa"] - b["tau_ex_Pa"] - tau_it).max() <= 1e-3 + 1e-12


@pytest.mark.parametrize("site", REPRODUCED)
def test_fit_table_is_the_fit_of_the_bins(site):
    """The fit table's linear law comes from these bins. Tolerances: C is printed to the
    unit and tau_it to 1 mPa (0.5 each), and the rounding of the bins' tau and Q moves a
    refit by less again: C to 1.5, tau_it and its error to 1 mPa, chi2nu to 0.02."""
    c, tau_it, tau_it_err, chi2nu = refit(site)
    f = FITS[site]
    assert c == pytest.approx(f["C_lin_g_per_m_s_Pa"], abs=1.5)
    assert tau_it == pytest.approx(f["tau_it_lin_Pa"], abs=1e-3)
    assert tau_it_err == pytest.approx(f["tau_it_lin_err_Pa"], abs=1e-3)
    assert chi2nu == pytest.approx(f["chi2nu_lin"], abs=0.02)


def test_oceano_bins_and_fit_are_from_different_runs():
    """As both data headers say: at Oceano the bins (and their tau_ex) were made with a
    tau_it of 0.093 Pa, the fit table has 0.090 +/- 0.006 Pa. Should a consistent pair of
    files replace them, this test fails: update the headers and REPRODUCED."""
    _, tau_it, _, _ = refit("Oceano")
    assert tau_it == pytest.approx(0.0934, abs=1e-3)
    assert abs(tau_it - FITS["Oceano"]["tau_it_lin_Pa"]) > 2e-3


# No test compares the fits' tau_it with those of data/field_thresholds.csv: they are not
# the same quantity (a flux-law intercept of 30-min means against the impact threshold from
# the saltation activity of 1-min intervals), the authors list them separately
# (PrimaryTable.csv: tau_it and tauth_flux), and at Jericoacoara they differ by 1.6 times
# their combined error (0.135 +/- 0.015 against 0.111 +/- 0.002 Pa).


@pytest.mark.parametrize("site", sorted(FITS))
def test_fits_are_physical(site):
    f = FITS[site]
    for name in ("C_lin_g_per_m_s_Pa", "C_lin_err", "tau_it_lin_Pa", "tau_it_lin_err_Pa",
                 "chi2nu_lin", "C_32_g_per_m2_Pa", "C_32_err", "tau_it_32_Pa",
                 "tau_it_32_err_Pa", "chi2nu_32"):
        assert f[name] > 0, name
    # ThreeHalvesFluxFit.m searches tau_it on 0 - 0.2 Pa and C on 0 - 600
    assert f["tau_it_32_Pa"] < 0.2 and f["C_32_g_per_m2_Pa"] < 600
    assert f["source"].startswith("AnalysisData/FluxLaw/StressFluxTable.csv@2cf684d row ")


def test_shields_exact_case():
    """(2001 - 1) kg/m^3 * 10 m/s^2 * 1e-4 m = 2 Pa, so 0.1 Pa is theta = 0.05. Tolerance
    1e-12 relative: four floating-point operations (1e-4 is not exact in binary) err by a
    few 1e-16."""
    assert shields_number(0.1, 2001.0, 1.0, 10.0, 1e-4) == pytest.approx(0.05, rel=1e-12)


def test_shields_jericoacoara_impact_threshold_by_hand():
    """tau_it = 0.111 Pa, d50 = 0.526 mm, rho_air = 1.16, rho_s = 2650 kg/m^3, g = 9.81 m/s^2:
    9.81 * 0.000526 = 0.00516006; * 2648.84 = 13.66817333 Pa; 0.111 / 13.66817333 =
    0.0081210560, by hand to 8 significant digits: tolerance 1e-7 relative."""
    r = THRESHOLDS["Jericoacoara"]
    theta = shields_number(float(r["tau_it_Pa"]), float(r["rho_grain_kg_m3"]),
                           float(r["rho_air_kg_m3"]), 9.81, float(r["d50_mm"]) * 1e-3)
    assert theta == pytest.approx(0.0081210560, rel=1e-7)


def test_shields_arrays_and_bad_input():
    b = BINS["Oceano"]
    theta = shields_number(b["tau_Pa"], 2650.0, 1.22, 9.81, b["d50_mm"][0] * 1e-3)
    assert isinstance(theta, np.ndarray) and theta.shape == b["tau_Pa"].shape
    assert theta == pytest.approx(b["tau_Pa"] / ((2650.0 - 1.22) * 9.81 * 0.40e-3), rel=1e-12)
    assert isinstance(shields_number(0.1, 2650.0, 1.2, 9.81, 2e-4), float)
    for bad in ((0.1, 1.0, 1.2, 9.81, 2e-4), (0.1, 2650.0, 1.2, 9.81, 0.0),
                (0.1, 2650.0, 1.2, 0.0, 2e-4)):
        with pytest.raises(ValueError):
            shields_number(*bad)


def test_loader_refuses_a_table_without_its_columns(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("# a header\nsite,tau_Pa\nOceano,0.1\n")
    with pytest.raises(ValueError, match="missing columns"):
        flux_bins(bad)
    with pytest.raises(ValueError, match="missing columns"):
        flux_fits(bad)
    assert FIELD_FLUXES.exists() and FIELD_FLUX_FITS.exists()
