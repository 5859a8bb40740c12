"""The flux-law analysis (analysis/reports/flux_law/, issue 26) on synthetic records whose answer
is known: the laws' fits, the bootstrap, the comparison, bed depletion, the profile
measures of claims 5 and 6, the focus and the field-site units."""
import math

import numpy as np
import pytest

from saltation import parameters, physics
from saltation.analysis.reports import flux_law as fl

THETAS = [0.015, 0.02, 0.03, 0.05, 0.07, 0.1, 0.15, 0.2, 0.3, 0.45]


def _record(theta, seed, q, alive=True, profiles=None, bed=None, **par):
    p = parameters.defaults() | par
    return {"law": "normal", "start": "flux", "scene": "plain", "theta": theta, "seed": seed,
            "outcome": "alive" if alive else "died", "q_sat": q if alive else 0.0,
            "q_sat_err": 0.01 * q, "wall_time": 3600.0, "parameters": p,
            "profiles": profiles, "bed": bed}


@pytest.mark.parametrize("name, truth", [("letter", (0.002, 1.5, 0.012)),
                                         ("linear", (0.25, 0.011)),
                                         ("three_halves", (1.6, 0.013))])
def test_each_law_is_recovered_from_exact_data(name, truth):
    # exact data, 1 % errors: the fit returns the parameters to 1e-6 (the optimiser's
    # tolerance, far below any error that matters) with chi^2 ~ 0 and residuals ~ 0
    th = np.array(THETAS)
    q = fl.LAWS[name][0](th, *truth)
    fit = fl.fit_law(name, th, q, 0.01 * q)
    assert list(fit["params"].values()) == pytest.approx(truth, rel=1e-6)
    assert fit["chi2"] < 1e-8 and max(map(abs, fit["residuals"])) < 1e-8
    assert fit["aic"] == pytest.approx(2 * len(truth), abs=1e-6)


def test_the_comparison_prefers_the_law_that_made_the_data():
    # data of the linear law with 2 % Gaussian errors, 10 points: the three-halves law (the
    # curvature differs by a factor 5 over the range) is rejected by a delta AIC far above
    # 10; the letter's law, with a third parameter, can bend towards a line over the
    # range but must not beat the truth by more than the noise allows (2 units)
    rng = np.random.default_rng(3)
    th = np.array(THETAS)
    q = fl.fit._linear(th, 0.25, 0.011)
    pts = [{"theta": t, "q": float(x * (1 + 0.02 * rng.standard_normal())), "q_err": 0.02 * x}
           for t, x in zip(th, q)]
    (rows,) = [fl.compare_laws(pts, [(0.0, 1.0)])]
    by = {r["law"]: r for r in rows}
    assert by["three_halves"]["delta_aic"] > 10
    assert by["linear"]["delta_aic"] <= 2.0 and by["letter"]["aic"] > by["linear"]["aic"] - 2


def test_the_bootstrap_interval_covers_the_truth():
    # 8 seeds per theta with 5 % scatter around the three-halves law: the 95 % intervals of
    # C and theta_t contain the truth and are narrower than 20 % of it (the scatter of a
    # mean of 8 at 5 % is 1.8 %: an interval of a few per cent)
    rng = np.random.default_rng(11)
    records = [_record(t, s, float(fl.fit._three_halves(t, 1.6, 0.013) * (1 + 0.05 *
                                                                      rng.standard_normal())))
               for t in THETAS for s in range(1, 9)]
    pts = fl.per_theta(records)
    boot = fl.bootstrap_fits(pts, "three_halves", n=300)
    (lo, hi), (tlo, thi) = boot["C"], boot["theta_t"]
    assert lo < 1.6 < hi and hi - lo < 0.2 * 1.6
    assert tlo < 0.013 < thi


def test_per_theta_averages_the_live_seeds_and_counts_the_dead():
    rs = [_record(0.015, 1, 0.002), _record(0.015, 2, 0.004), _record(0.015, 3, 0, alive=False),
          _record(0.02, 1, 0.005)]
    a, b = fl.per_theta(rs)
    assert (a["runs"], a["alive"], a["q"]) == (3, 2, pytest.approx(0.003))
    assert a["q_err"] == pytest.approx(np.std([0.002, 0.004], ddof=1) / math.sqrt(2))
    # one live seed: its own block error
    assert (b["alive"], b["q_err"]) == (1, pytest.approx(0.01 * 0.005))
    assert a["cpu_h"] == pytest.approx(3.0)


def test_depletion_ratio_and_surface():
    bed = {"time_s": [0, 0.1, 0.2], "h_grain_D": [3.0, 2.5, 2.2], "h0_D": [3, 2.5, 2.2]}
    deep_bed = {"time_s": [0, 0.1, 0.2], "h_grain_D": [6.0, 5.9, 5.9], "h0_D": [6, 6, 6]}
    ref = [_record(0.3, s, q, bed=bed) for s, q in ((1, 0.30), (2, 0.34))]
    deep = {1000: [_record(0.3, s, q, bed=deep_bed) for s, q in ((1, 0.36), (2, 0.40))]}
    t500, t1000 = fl.depletion_table(ref, deep, [0.3])
    assert (t500["n_grains"], t500["ratio"]) == (500, pytest.approx(1.0))
    assert t1000["ratio"] == pytest.approx(0.38 / 0.32)
    e = math.hypot(0.02 / 0.38, 0.02 / 0.32) * 0.38 / 0.32  # SEMs of two seeds 0.04 apart
    assert t1000["ratio_err"] == pytest.approx(e)
    assert (t500["surface_start_D"], t500["surface_lowest_D"]) == (3.0, 2.2)
    assert t1000["surface_lowest_D"] == 5.9


def test_the_inflection_of_ln_c_is_found_where_its_curvature_turns_and_not_in_noise():
    # 8 seeds of ln c = -0.5 y + 2 tanh((y - 8)/2) on slabs of D/2, each with 3 % noise per
    # slab (a seed profile's scatter at these heights): the seed-mean curvature changes sign
    # at y = 8 D; found within 1 D (half a slab, the 1.5 D smoothing and the noise). A pure
    # exponential with the same noise has no inflection: its curvature is noise, which the
    # two-standard-error rule does not read as a sign (the single-seed rule found one every
    # few D); one seed is not enough to tell
    rng = np.random.default_rng(8)
    y = np.arange(0.25, 30, 0.5)

    def seeds(lnc, n=8):
        return [0.5 * np.exp(lnc + 0.03 * rng.standard_normal(y.size)) for _ in range(n)]

    bent = -0.5 * y + 2 * np.tanh((y - 8) / 2)
    assert fl.inflection_height(y, seeds(bent)) == pytest.approx(8.0, abs=1.0)
    assert math.isnan(fl.inflection_height(y, seeds(-0.3 * y)))
    assert math.isnan(fl.inflection_height(y, seeds(bent, n=1)))


def test_the_transfer_peak_is_an_interior_maximum_above_one_diameter():
    y = np.arange(0.25, 20, 0.5)
    # a maximum at 3 D on slab centres D/2 apart: found within half a slab
    assert fl.transfer_peak(y, np.exp(-((y - 3.0) / 1.5) ** 2) + 0.5 * np.exp(-y)) == \
        pytest.approx(3.0, abs=0.26)
    assert math.isnan(fl.transfer_peak(y, np.exp(-y)))  # falls all the way: no peak


def test_the_focus_is_where_the_wind_profiles_cross():
    # profiles u = U_f + a ln(y / y_f) with a growing with theta all pass through (y_f, U_f):
    # y_f = 10 D = 2 mm for the default grains; seeds add a small scatter to a
    D = parameters.defaults()["diameter"]
    rng = np.random.default_rng(5)
    y = np.arange(0.25, 40, 0.5)
    records = []
    for t in (0.03, 0.05, 0.1):
        u_star = physics.u_star_from_theta(t, parameters.defaults())
        for s in range(1, 5):
            a = 0.5 * t / 0.03 * (1 + 0.02 * rng.standard_normal())
            u = 3.0 + a * np.log(y / 10.0)
            records.append(_record(t, s, 0.01, profiles={"wind_heights_D": y.tolist(),
                                                         "u_over_u_star": (u / u_star).tolist()}))
    f = fl.focus(records, 0.02, D, fl.read._u_star_of, n_boot=100)
    assert f["n_pairs"] == 3
    assert f["height_mm"] == pytest.approx(10 * D * 1e3, rel=0.02)
    assert f["low_mm"] <= f["height_mm"] <= f["high_mm"]


def test_field_points_are_in_grams_per_metre_second_and_pascal():
    par = {"diameter": 4e-4, "air_density": 1.22}
    rs = [_record(0.02, 1, 0.01, **par), _record(0.02, 2, 0.03, **par)]
    (p,) = fl.field_points(rs)
    full = parameters.resolve(par)
    u = physics.u_star_from_theta(0.02, full)
    assert p["tau_Pa"] == pytest.approx(1.22 * u * u, rel=1e-12)
    # by hand: q~ = 0.02 is 0.02 rho_s sqrt((rho_s/rho_a - 1) g d^3) = 0.02 x 2650 x
    # sqrt(2171.1 x 9.81 x 6.4e-11) kg/(m s) = 61.9 g/(m s) (to the 3 digits written)
    assert p["Q_g_m_s"] == pytest.approx(61.9, rel=1e-3)


def test_the_law_takes_each_theta_from_the_deepest_bed_with_enough_runs():
    ref = [_record(t, s, 0.1) for t in (0.1, 0.3, 0.45) for s in range(1, 9)]
    deep = {1000: [_record(t, s, 0.2, n_grains=1000) for t in (0.3, 0.45) for s in range(1, 9)]
            + [_record(0.1, s, 0.2, n_grains=1000) for s in range(1, 5)],
            2000: [_record(0.45, s, 0.3, n_grains=2000) for s in range(1, 5)]}
    records, grains = fl.law_records(ref, deep, min_runs=8)
    # 0.1: the 1000-grain bed has 4 runs only, so the default's; 0.45: 2000 has 4, so 1000's
    assert grains == {0.1: 500, 0.3: 1000, 0.45: 1000}
    assert len(records) == 24
    assert {r["parameters"]["n_grains"] for r in records if r["theta"] == 0.45} == {1000}
    # a theta only a deeper bed ran, with too few runs, is left out
    _, grains = fl.law_records(ref, {1000: [_record(0.7, 1, 0.5, n_grains=1000)]})
    assert 0.7 not in grains


def test_the_field_linear_law_is_recovered_and_needs_three_sustained_points():
    def point(tau, runs=4, alive=4, err=0.5):
        return {"tau_Pa": tau, "Q_g_m_s": 150.0 * (tau - 0.1), "Q_err_g_m_s": err,
                "runs": runs, "alive": alive}
    fit = fl.field_linear_fit([point(0.15), point(0.2), point(0.3), point(0.12, alive=1)])
    # exact data: C and tau_it to rounding; the point where one run of four lives is left out
    assert fit["n_points"] == 3
    assert fit["C"] == pytest.approx(150.0, rel=1e-9)
    assert fit["tau_it_Pa"] == pytest.approx(0.1, rel=1e-9)
    # the errors of exact data are those of the weights alone: C's from the tau lever arm
    tau = np.array([0.15, 0.2, 0.3])
    assert fit["C_err"] == pytest.approx(0.5 / math.sqrt(np.sum((tau - tau.mean()) ** 2)))
    assert fl.field_linear_fit([point(0.15), point(0.2)]) == {}


def test_the_field_linear_law_errors_follow_the_covariance_and_a_falling_law_is_refused():
    # noisy points: tau_it's variance is (var_a + 2 tau_it cov_ab + tau_it^2 var_b) / b^2
    # with the covariance of intercept a and slope b scaled by chi^2 / dof (> 1 here)
    tau = np.array([0.15, 0.2, 0.25, 0.3])
    q = 150.0 * (tau - 0.1) + np.array([0.8, -0.9, 0.7, -0.4])
    err = np.array([0.5, 0.5, 0.6, 0.7])
    pts = [{"tau_Pa": t, "Q_g_m_s": y, "Q_err_g_m_s": e, "runs": 4, "alive": 4}
           for t, y, e in zip(tau, q, err)]
    fit = fl.field_linear_fit(pts)
    w = 1 / err ** 2
    X = np.column_stack([np.ones(4), tau])
    cov = np.linalg.inv(X.T @ (X * w[:, None]))
    a, b = cov @ (X.T @ (w * q))
    chi2 = float(np.sum(w * (q - a - b * tau) ** 2))
    assert chi2 / 2 > 1  # the scaling is exercised
    cov *= chi2 / 2
    t0 = -a / b
    var = (cov[0, 0] + 2 * t0 * cov[0, 1] + t0 ** 2 * cov[1, 1]) / b ** 2
    assert fit["tau_it_Pa"] == pytest.approx(t0)
    assert fit["tau_it_err_Pa"] == pytest.approx(math.sqrt(var), rel=1e-9)
    assert fit["C_err"] == pytest.approx(math.sqrt(cov[1, 1]), rel=1e-9)
    assert fit["tau_it_err_site_rule_Pa"] == pytest.approx(math.sqrt(cov[0, 0]) / b, rel=1e-9)
    # a flux that falls with the stress has no threshold to give; a lone live run is no point
    falling = [p | {"Q_g_m_s": 50.0 - 100 * p["tau_Pa"]} for p in pts]
    assert fl.field_linear_fit(falling) == {}
    assert fl.field_linear_fit([p | {"runs": 1, "alive": 1} for p in pts]) == {}


def test_against_laws_puts_the_seed_mean_and_each_law_at_the_same_u_star():
    from saltation.analysis.reports import field

    par = parameters.defaults()
    u = physics.u_star_from_theta(0.1, par)
    bagnold = next(x for x in field.read_table() if x["name"] == "bagnold")
    q_law = float(field.law_flux("bagnold", u, par, bagnold["constant"], bagnold["d_ref"] or None))
    # a seed mean of exactly Bagnold's flux there, in the dimensionless unit
    (row,) = fl.against_laws([{"theta": 0.1, "q": q_law / physics.flux_scale(par),
                               "q_err": 0.0}], par)
    assert row["u_star"] == pytest.approx(u)
    assert row["q_kg_m_s"] == pytest.approx(row["bagnold"], rel=1e-12)
    assert {"kawamura", "lettau"} <= set(row)


def test_invariance_is_the_ratio_of_the_live_means_weighted_over_theta():
    ref = [_record(t, s, q) for t, qs in ((0.02, (0.004, 0.006)), (0.05, (0.016, 0.018)))
           for s, q in enumerate(qs, 1)]
    scaled = [_record(t, s, 1.1 * q, diameter=4e-4) for t, qs in
              ((0.02, (0.004, 0.006)), (0.05, (0.016, 0.018)), (0.1, (0.04, 0.04)))
              for s, q in enumerate(qs, 1)]
    inv = fl.invariance_table(ref, scaled)
    # 0.1 has no reference; at both others the scaled flux is 1.1 times the reference's
    assert [x["theta"] for x in inv["rows"]] == [0.02, 0.05]
    assert [x["ratio"] for x in inv["rows"]] == [pytest.approx(1.1), pytest.approx(1.1)]
    assert inv["ratio"] == pytest.approx(1.1)
    # the relative errors of both means add in quadrature (each SEM 0.001 at 0.02)
    e = 1.1 * math.hypot(0.0011 / 0.0055, 0.001 / 0.005)
    assert inv["rows"][0]["ratio_err"] == pytest.approx(e)
    assert inv["ratio_err"] < e
    assert fl.invariance_table(ref, []) == {}


def test_the_report_says_what_is_missing_without_records(tmp_path):
    r = fl.collect(tmp_path / "none", {1000: tmp_path / "no"}, tmp_path / "f", tmp_path / "s",
                   tmp_path / "sc")
    text = fl.markdown(r)
    assert "Not yet: fewer than four theta with two live seeds" in text and "Not yet: no records" in text
    assert fl.csv_text(r).splitlines() == [",".join(fl.CSV_COLUMNS)]


def test_the_letter_law_at_the_edge_holds_theta_c_and_fits_the_other_two():
    # data of the letter's law with theta_c = 0.0146: held there, q_0 and A come back
    # exactly (two parameters, AIC 4); an unknown edge (NaN) adds no law
    laws = fl.with_edge(0.0146)
    th = np.array(THETAS)
    q = fl.fit._letter(th, 0.002, 1.5, 0.0146)
    fit = fl.fit_law("letter_at_edge", th, q, 0.01 * q, laws)
    assert list(fit["params"].values()) == pytest.approx([0.002, 1.5], rel=1e-6)
    assert fit["aic"] == pytest.approx(4.0, abs=1e-6)
    assert set(fl.with_edge(float("nan"))) == set(fl.LAWS)
    assert math.isnan(fl.statistics_edge("/nonexistent.json"))  # no report made yet
