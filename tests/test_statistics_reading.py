"""The onset statistics read right (issue 23): ignition and decay apart, theta_50 against
the cap, the tests with their power (analysis/survival/models.py, the report's use of
them), and docs/results.md quoting only numbers that docs/statistics/numbers.json holds.

Tolerances are stated beside each check: sampling checks use fixed seeds (so they are
deterministic) and bounds of about three standard errors of the estimate."""
import json
import math
import re
from pathlib import Path

import numpy as np
import pytest
from scipy import stats

from saltation.analysis import survival
from saltation.analysis.survival import models

ROOT = Path(__file__).resolve().parents[1]


def _row(theta, seed, lifetime, alive=False, start="rest", law="normal", q=0.0, cap=10.0):
    return {"law": law, "start": start, "scene": "plain", "theta": theta, "seed": seed,
            "outcome": "alive" if alive else "died", "lifetime": cap if alive else lifetime,
            "cap": cap, "q_sat": q, "q_sat_err": 1e-4 if alive else 0.0, "wall_time": 1.0,
            "perturbations": None, "model": 2}


# --- ignition ---------------------------------------------------------------------------

def test_the_ignition_rule_is_transport_past_the_ignition_time():
    # a start that dies at 0.4 s never ignited; one that dies at 0.8 s (past 0.75 s) did,
    # and so did one alive at the cap; a saltating state has no ignition to judge
    assert models.IGNITION_TIME == 0.75
    assert models.ignited(_row(0.012, 1, 0.4)) is False
    assert models.ignited(_row(0.012, 2, 0.8)) is True
    assert models.ignited(_row(0.012, 3, 0, alive=True)) is True
    assert models.ignited(_row(0.012, 4, 0.3, start="saltating")) is None
    # the time is a parameter: at 1 s the death at 0.8 s is a failed ignition
    assert models.ignited(_row(0.012, 2, 0.8), t_ign=1.0) is False


def test_the_committed_records_put_the_ignition_time_in_a_gap():
    # the rule sorts every committed start the same for any ignition time in the gap
    # between the two groups of death times: the gap must contain 0.75 s for both laws
    rows = [r for r in survival.read_records([ROOT / "studies/statistics"], pool_models=True)
            if r["scene"] == "plain"]
    gap = models.ignition_gap(rows)
    for law in ("normal", "letter"):
        assert gap[law]["last_failed"] < models.IGNITION_TIME < gap[law]["first_ignited_death"]


def test_the_ignition_table_counts_failed_and_ignited_deaths():
    rows = [_row(0.012, 1, 0.1), _row(0.012, 2, 0.3), _row(0.012, 3, 2.0),
            _row(0.012, 4, 4.0), _row(0.012, 5, 0, alive=True)]
    (t,) = models.ignition_table(rows)
    assert (t["runs"], t["ignited"], t["alive"], t["failed"], t["ignited_deaths"]) == (5, 3, 1,
                                                                                       2, 2)
    assert t["failed_mean"] == pytest.approx(0.2, abs=1e-12)
    assert t["ignited_death_mean"] == pytest.approx(3.0, abs=1e-12)
    # the standard error of the mean of 2 and 4: std(ddof=1) / sqrt(2) = 1
    assert t["ignited_death_err"] == pytest.approx(1.0, rel=1e-12)
    assert (t["share_low"], t["share_high"]) == survival.wilson_interval(3, 5)[1:]


def test_the_csv_gets_an_ignited_column():
    rows = [_row(0.012, 1, 0.1) | {"ignited": False},
            _row(0.012, 2, 0, alive=True) | {"ignited": True},
            _row(0.012, 3, 0.5, start="saltating") | {"ignited": None}]
    lines = survival.csv_text(rows, extra=("ignited",)).splitlines()
    assert lines[0].endswith(",model,ignited")
    assert [line.rsplit(",", 1)[1] for line in lines[1:]] == ["0", "1", ""]
    # without extra columns the table is as before (the model version last)
    assert survival.csv_text(rows).splitlines()[0].endswith(",model")


# --- the decay --------------------------------------------------------------------------

def test_delay_hazard_is_deaths_over_time_lived_after_the_first_death():
    # deaths at 1, 2 and 4 s, one run alive at the cap of 10 s: the delay is the first
    # death, 1 s; the time lived after it 0 + 1 + 3 + 9 = 13 s; the deaths after the one
    # that fixed the delay 2: the rate 2/13 per s, its 95 % interval chi2_{0.025}(4)/26 -
    # chi2_{0.975}(6)/26
    f = models.delay_hazard([1.0, 2.0, 4.0, 10.0], [True, True, True, False])
    assert (f["delay"], f["deaths"], f["deaths_after_delay"], f["exposure"]) == (1.0, 3, 2,
                                                                                  13.0)
    assert f["rate"] == pytest.approx(2 / 13, rel=1e-12)
    assert f["rate_low"] == pytest.approx(stats.chi2.ppf(0.025, 4) / 26, rel=1e-12)
    assert f["rate_high"] == pytest.approx(stats.chi2.ppf(0.975, 6) / 26, rel=1e-12)
    assert f["mean"] == pytest.approx(1 + 13 / 2, rel=1e-12)
    # the joint likelihood's maximum (for comparing lifetime models) is at 3/13
    assert f["nll"] == pytest.approx(-(3 * math.log(3 / 13) - 3), rel=1e-12)


def test_the_decay_rate_has_the_bias_of_a_count_over_an_exposure_given_the_delay():
    # 4000 samples of 15 runs, delay 0.5 s then rate 0.3 /s, cap 10 s (5.8 % censored):
    # given the delay, 14 deaths over a Gamma(14) exposure, so the estimate's mean is
    # r 14/13 (+7.7 %); found within 2 % of that (Monte Carlo error 0.5 %, censoring ~1 %).
    # Counting the death that fixed the delay too (deaths / exposure) would be r 15/13,
    # 7 % higher, outside the tolerance; the 95 % interval covers the truth in 95 +- 2 %
    rng = np.random.default_rng(2)
    rates, hits = [], 0
    for _ in range(4000):
        t = 0.5 + rng.exponential(1 / 0.3, 15)
        f = models.delay_hazard(np.minimum(t, 10.0), t < 10.0)
        rates.append(f["rate"])
        hits += f["rate_low"] <= 0.3 <= f["rate_high"]
    assert np.mean(rates) == pytest.approx(0.3 * 14 / 13, rel=0.02)
    assert hits / 4000 == pytest.approx(0.95, abs=0.02)


def test_weibull_fit_recovers_the_shape_with_censoring_and_a_late_entry():
    # 2000 Weibull lifetimes (k = 2, scale 3 s) censored at 5 s, and the same known to live
    # past 1 s (drawn conditional on it): k is known to about 2 % here; 8 % allowed
    rng = np.random.default_rng(1)
    life = 3.0 * rng.weibull(2.0, 2000)
    f = models.weibull_fit(np.minimum(life, 5.0), life < 5.0)
    assert f["k"] == pytest.approx(2.0, rel=0.08) and f["scale"] == pytest.approx(3.0, rel=0.05)
    late = 3.0 * ((1 / 3.0) ** 2 + rng.exponential(1.0, 2000)) ** 0.5
    f = models.weibull_fit(np.minimum(late, 5.0), late < 5.0, entry=1.0)
    assert f["k"] == pytest.approx(2.0, rel=0.08)


def test_one_weibull_shape_is_rejected_only_where_the_shapes_differ():
    # three theta of 100 lifetimes each: shapes 1, 1, 3 are told apart (p far below 1e-6
    # for this draw); shapes 1.5 at all three are not (p = 0.77 for this fixed draw; under
    # the null p is uniform, 0.05 is the bar)
    rng = np.random.default_rng(2)

    def sample(k):
        life = rng.weibull(k, 100)
        return np.minimum(life, 3.0), life < 3.0, 0.0
    assert models.weibull_shape_test([sample(1), sample(1), sample(3)])["p_value"] < 1e-6
    same = models.weibull_shape_test([sample(1.5), sample(1.5), sample(1.5)])
    assert same["p_value"] > 0.05 and same["k_common"] == pytest.approx(1.5, rel=0.1)


def test_the_lifetime_model_choice_finds_a_delay_where_there_is_one():
    # three theta of 40 runs each, a delay of 1 s then rates 1, 0.5, 0.25 per s, cap 10 s:
    # a Weibull world cannot match how well the delay fits (p_weibull at its floor of
    # 1/31 for 30 samples), the delay world can (p_delay far from 0)
    rng = np.random.default_rng(4)
    samples = []
    for rate in (1.0, 0.5, 0.25):
        life = 1.0 + rng.exponential(1 / rate, 40)
        samples.append((np.minimum(life, 10), life < 10, np.full(40, 10.0), 0.0))
    c = models.decay_model_choice(samples, sims=30)
    assert c["delta"] > 0 and c["p_weibull"] <= 2 / 31 and c["p_delay"] > 0.1


def test_rate_ratio_recovers_a_factor_of_two():
    # per theta the deaths of b in b's exposure at twice a's rate (expected counts): the
    # ratio is 2 exactly and its interval excludes 1; equal rates give ratio 1 and p = 1
    a = [(40, 100.0), (20, 100.0)]
    b = [(80, 100.0), (40, 100.0)]
    r = models.rate_ratio(a, b)
    assert r["ratio"] == pytest.approx(2.0, rel=1e-6) and r["low"] > 1 and r["p_value"] < 1e-4
    same = models.rate_ratio(a, a)
    assert same["ratio"] == pytest.approx(1.0, rel=1e-6) and same["p_value"] == pytest.approx(1.0)
    assert same["low"] < 1 < same["high"]


# --- theta_50 against the cap -----------------------------------------------------------

def test_theta50_against_the_cap_is_where_the_mean_lifetime_is_T_over_ln2():
    # memoryless lifetimes of mean tau = 0.1 exp((theta - 0.01) / 0.001) s, 400 runs per
    # theta on a 0.0005 grid, censored at 20 s: half live past T where tau = T / ln 2, at
    # theta = 0.01 + 0.001 ln(10 T / ln 2). The share alive, exp(-T / tau), is not a
    # logistic in theta (it is skewed): the logistic midpoint lies up to ~0.25 of the
    # scale 0.001 above that theta (3e-4 allowed); but the whole curve moves by
    # 0.001 ln(T2 / T1) between two T, and so does the midpoint (to the ~5e-5 of 400 runs
    # per theta; 1.5e-4 allowed)
    rng = np.random.default_rng(6)
    theta = np.repeat(np.arange(0.010, 0.0181, 0.0005), 400)
    life = 0.1 * np.exp((theta - 0.01) / 0.001) * rng.exponential(1.0, theta.size)
    caps = np.full(theta.size, 20.0)
    out = models.theta50_vs_cap(theta, np.minimum(life, caps), caps)
    assert [x["cap"] for x in out] == [1.0, 2.0, 5.0, 10.0, 20.0]
    for x in out:
        exact = 0.01 + 0.001 * math.log(10 * x["cap"] / math.log(2))
        assert 0 <= x["theta_50"] - exact <= 3e-4, x["cap"]
        assert x["theta_50"] - out[0]["theta_50"] == pytest.approx(0.001 * math.log(x["cap"]),
                                                                   abs=1.5e-4), x["cap"]
    # runs with a shorter cap are left out of the longer T
    caps[::2] = 5.0
    out = models.theta50_vs_cap(theta, np.minimum(life, caps), caps)
    assert [x["runs"] for x in out][-2:] == [theta.size // 2] * 2


def test_theta_at_median_of_the_two_fitted_laws():
    # the power law's theta_50(T) tends to theta_c; the exponential law's is b ln(T / a')
    fit = {"t0": 1.0, "theta_c": 0.02, "p": 2.0, "k": 1.0,
           "exponential": {"a": 0.01, "b": 0.002, "k": 1.0}}
    assert models.theta_at_median(1e6, "power", fit) == pytest.approx(0.02, abs=1e-4)
    assert models.theta_at_median(1.0, "power", fit) < models.theta_at_median(10.0, "power", fit)
    # k = 1: the median is ln 2 times the mean, a exp(theta / b) ln 2 = T
    expected = 0.002 * math.log(10.0 / (0.01 * math.log(2)))
    assert models.theta_at_median(10.0, "exponential", fit) == pytest.approx(expected, rel=1e-9)


# --- the hysteresis as a test -----------------------------------------------------------

def _logistic_sample(rng, mid, width, thetas, runs):
    theta = np.repeat(thetas, runs)
    return theta, rng.random(theta.size) < 1 / (1 + np.exp(-(theta - mid) / width))


def test_start_term_test_finds_a_shift_and_its_interval():
    # rest at theta_50 = 0.0145, the saltating state 0.001 lower, width 0.0008, 100 runs per
    # theta: delta is known to ~1.5e-4; 4.5e-4 allowed; p tiny, interval holds -0.001
    rng = np.random.default_rng(9)
    thetas = np.arange(0.011, 0.0181, 0.001)
    a = _logistic_sample(rng, 0.0145, 0.0008, thetas, 100)
    b = _logistic_sample(rng, 0.0135, 0.0008, thetas, 100)
    h = models.start_term_test(np.r_[a[0], b[0]], np.r_[a[1], b[1]],
                               np.r_[np.zeros(a[0].size), np.ones(b[0].size)])
    assert h["delta"] == pytest.approx(-0.001, abs=4.5e-4)
    assert h["p_value"] < 1e-4 and h["low"] < -0.001 < h["high"]
    assert h["theta_50"] == pytest.approx(0.0145, abs=3e-4)


def test_start_term_power_by_simulation_meets_the_expected_data():
    # the design of the statistics (20 runs at 6 theta, both starts), a shift of 0.0005:
    # the simulated power (100 samples, Monte Carlo error ~0.05) and the expected-data
    # noncentrality's agree within 0.15; the runs for 90 % follow from the noncentrality
    design = [(v, s, 20) for v in np.arange(0.011, 0.0161, 0.001) for s in (0, 1)]
    p = models.start_term_power(0.0145, 0.0008, -0.0005, design, sims=100)
    assert abs(p["power"] - p["expected_power"]) < 0.15
    lam_90 = 10.507  # ncx2.sf(3.841, 1, lam) = 0.9
    assert p["factor_for_target"] * p["noncentrality"] == pytest.approx(lam_90, rel=1e-3)
    assert p["runs_for_target"] == math.ceil(20 * p["factor_for_target"])


# --- the divergence's power ---------------------------------------------------------------

def test_the_quick_likelihood_and_its_gradient_are_fit_divergences():
    # survival_models._Sample's -log L equals survival's to round-off (1e-9 relative), its
    # gradient the finite differences (1e-5 relative: steps of 1e-6)
    rng = np.random.default_rng(3)
    theta = np.repeat(np.arange(0.006, 0.0125, 0.001), 20)
    life = 0.05 * np.exp(theta / 0.002) * rng.weibull(1.4, theta.size)
    t, died = np.minimum(life, 10.0), life < 10.0
    s = models._Sample(theta, t, died)
    x = np.array([0.3, math.log(0.004), 0.4, 0.2])
    xe = np.array([-4.0, 0.5, 0.2])
    with np.errstate(all="ignore"):
        v, g = s.power_nll(x)
        ve, ge = s.exponential_nll(xe)
        num = [(s.power_nll(x + h)[0] - s.power_nll(x - h)[0]) / 2e-6 for h in np.eye(4) * 1e-6]
        nume = [(s.exponential_nll(xe + h)[0] - s.exponential_nll(xe - h)[0]) / 2e-6
                for h in np.eye(3) * 1e-6]
    assert v == pytest.approx(survival.lifetimes._neg_log_likelihood(x, theta, t, died, s.floor), rel=1e-9)
    assert ve == pytest.approx(survival.lifetimes._exponential_nll(xe, theta, t, died), rel=1e-9)
    np.testing.assert_allclose(g, num, rtol=1e-5)
    np.testing.assert_allclose(ge, nume, rtol=1e-5)
    # the quick statistic is fit_divergence's (to 1e-4: both converge to 1e-6 or better)
    fit = survival.fit_divergence(theta, t, died, bootstrap=0)
    assert models._fast_delta_aic(theta, t, died, fit) == pytest.approx(fit["delta_aic"], abs=1e-4)


def test_pooled_power_counts_alternative_samples_beyond_the_null_percentile():
    # null deltas 0 ... 99 (95th percentile 94.05); alternatives 90 ... 109: those above
    # it, 95 ... 109, are 15 of 20
    out = models.pooled_power(np.arange(100.0), [np.arange(90.0, 110.0)], resamples=200)
    assert out["critical"] == pytest.approx(94.05, abs=1e-9)
    assert out["powers"][0]["power"] == pytest.approx(0.75, abs=1e-12)
    assert 0 < out["powers"][0]["power_err"] < 0.2


def test_divergence_power_of_a_steep_divergence_is_high():
    # a mean lifetime that diverges just above the grid (theta_c = 0.0135, 20 runs per
    # theta, a cap of 100 s) is told from the exponential growth fitted to it in most
    # samples; 12 samples of each keep this quick (power known to ~0.15)
    rng = np.random.default_rng(11)
    theta = np.repeat(np.arange(0.006, 0.0135, 0.001), 20)
    life = survival.weibull_scale(survival.divergence_model(theta, 0.1, 0.0135, 1.5), 1.4) \
        * rng.weibull(1.4, theta.size)
    fit = survival.fit_divergence(theta, np.minimum(life, 100), life < 100, bootstrap=0)
    th, caps = models.design(np.unique(theta), 20, 100.0)
    out = models.divergence_power(fit, th, caps, sims=12, observed=fit["delta_aic"])
    assert out["power"] >= 0.75 and out["p_value"] <= 2 / 13
    assert len(out["null"]) == len(out["alt"]) == 12 and (out["cap"], out["runs"]) == (100.0, 20)


# --- claim 1 --------------------------------------------------------------------------------

def test_onset_shape_tells_a_square_root_from_a_line():
    # fluxes exactly 0.02 sqrt(theta - 0.011) at 0.013 - 0.016 (errors 2e-5, a sixtieth of
    # the flux): the square root from 0.011 fits (chi2 ~ 0); a line must start near 0.008,
    # below 0.011 where none lived: held at 0.011 it misses by many errors (chi2 ~ 300).
    # Exactly linear fluxes: the line fits
    theta = np.array([0.013, 0.014, 0.015, 0.016])
    err = np.full(4, 2e-5)
    s = models.onset_shape(theta, 0.02 * np.sqrt(theta - 0.011), err, 0.011)
    assert s["sqrt"]["fits_from_below"] and not s["jump_needed"]
    assert s["sqrt"]["theta_c"] == pytest.approx(0.011, abs=2e-5)
    assert s["linear"]["held"] and s["linear"]["p_held"] < 1e-6
    lin = models.onset_shape(theta, 0.5 * (theta - 0.012), err, 0.011)
    assert lin["linear"]["theta_c"] == pytest.approx(0.012, abs=2e-5)
    assert lin["linear"]["fits_from_below"]
    # a flux that stays flat far above zero: no continuous onset from 0.011 fits, a jump
    flat = models.onset_shape(theta, np.full(4, 0.002), err, 0.011)
    assert flat["jump_needed"]


def test_flight_speed_sum_is_the_flux_in_grains_times_speed():
    # q~ = 0.001 in the default box (250 D long, one D thick, D = 0.2 mm, quartz in air):
    # sum v_x = q~ 6 (L_x / D) sqrt((s - 1) g D) / pi = 0.001 * 1500 * 2.1037 / pi m/s
    p = {"grain_density": 2650.0, "air_density": 1.174, "diameter": 2e-4, "gravity": 9.81,
         "box_width": 250.0}
    expected = 0.001 * 1500 * math.sqrt((2650 / 1.174 - 1) * 9.81 * 2e-4) / math.pi
    assert models.flight_speed_sum(0.001, p) == pytest.approx(expected, rel=1e-12)
    assert models.flight_speed_sum(0.001, p | {"system_thickness": 2.0}) == pytest.approx(
        2 * expected, rel=1e-12)


# --- the report ------------------------------------------------------------------------------

def test_the_report_holds_ignition_decay_cap_and_tests(monkeypatch):
    # a small study of both starts (deaths at 4 theta in the saltating state, so the
    # lifetime fit and its power run, with few samples to stay quick)
    from saltation.analysis.reports import statistics as report

    import functools

    monkeypatch.setattr(report.fit, "POWER_SIMS", 4)
    monkeypatch.setattr(report.fit, "DECAY_SIMS", 5)
    monkeypatch.setattr(report.fit, "POWER_DESIGNS", ((30.0, 4),))
    # the older fits are not what this test is about: few bootstrap resamples, and the
    # lifetime fit (a second each) a fixed law of the kind it gives
    for name in ("fit_share", "share_gap"):
        monkeypatch.setattr(survival, name,
                            functools.partial(getattr(survival, name), bootstrap=4))
    law = {"t0": 1.0, "theta_c": 0.02, "p": 1.5, "k": 1.2, "delta_aic": -1.0,
           "exponential": {"a": 0.05, "b": 0.002, "k": 1.2, "neg_log_likelihood": 0.0}}
    law |= {f"{n}_{e}": law[n] for n in ("t0", "theta_c", "p", "k") for e in ("low", "high")}
    monkeypatch.setattr(survival, "fit_divergence", lambda *a, **k: law)
    rng = np.random.default_rng(12)
    rows = []
    for theta in (0.011, 0.012, 0.013, 0.014, 0.015):
        for seed in range(1, 9):
            ign = rng.random() < (theta - 0.010) / 0.005
            life = rng.exponential(2 * math.exp((theta - 0.011) / 0.0015)) + 0.8
            rows.append(_row(theta, seed, life if ign else 0.2, alive=ign and life > 10,
                             q=0.002))
            life = rng.exponential(2 * math.exp((theta - 0.011) / 0.0015)) + 0.2
            rows.append(_row(theta, seed, life, alive=life > 10, start="saltating", q=0.002))
    num = report.numbers(rows, design={"normal": {"from_theta": 0.02, "duration": 2.0}})
    assert {"ignition", "cap", "hysteresis_test", "claim1", "flux_all"} <= set(num)
    assert [x["cap"] for x in num["cap"]["normal/rest"]] == [1.0, 2.0, 5.0, 10.0]
    assert set(num["cap"]) == {"normal/rest", "normal/ignited", "normal/saltating"}
    assert {t["kind"] for t in num["ignition"]["decay"]} == {"ignited", "saltating"}
    assert "p_value" in num["hysteresis_test"]["normal"]
    d = num["groups"]["normal/saltating"]["divergence_power"]
    assert [x["design"] for x in d["designs"]] == ["run", "30 s, 4 runs"]
    assert num["groups"]["normal/saltating"]["divergence_test"]["p_value"] == d["p_value"]
    text = report.page(rows, num)
    for heading in ("## Ignition and decay apart", "## theta_50 against the cap",
                    "## Each test with its power"):
        assert heading in text


# --- docs/results.md quotes only numbers the generated tables hold --------------------------

# the sections of docs/results.md whose numbers must come from docs/statistics/numbers.json
CHECKED = ("## The onset as statistics", "## The claims, one by one")
ONE_SEED = re.compile(r"one[- ]seed|a seed per point|single seed", re.IGNORECASE)
# numbers in prose that are no result: the confidence level and the power asked for
NOT_RESULTS = {"95 %", "90 %"}
COUNTS = ("alive", "ignited", "deaths", "died", "failed", "ignited_deaths", "restarted",
          "saltating_past_period")
TOTALS = ("runs", "kicks", "saltating_runs")


def _sentences(text: str) -> list[str]:
    text = re.sub(r"!\[[^]]*\]\([^)]*\)|\]\([^)]*\)", "", text)  # links, figures
    text = re.sub(r"`[^`]*`", "", text)  # code: file names, commands
    return [s for s in re.split(r"(?<=[.;:])\s+(?=[A-Z*(])", text) if not ONE_SEED.search(s)]


def _between(md: str, start: str, end: str = "\n## ") -> str:
    """The text of md from the first ``start`` to the next ``end`` after it (a section of
    docs/results.md: to the next heading of its level by default)."""
    i = md.index(start)
    return md[i:md.index(end, i + 1)]


def _checked_text(md: str) -> list[str]:
    """The sentences of the checked sections, claims 1-3 only of the claims (claims 4-8 are
    the one-seed study's), without those about the one-seed study."""
    parts = []
    for head in CHECKED:
        start = md.index(head)
        end = md.find("\n## ", start + 1)
        part = md[start:end if end > 0 else None]
        if head.startswith("## The claims"):
            part = part[:part.index("\n4. ")]
        parts.append(part)
    return _sentences("\n".join(parts))


def _values(num):
    """Every number of numbers.json, and the (count, total) pairs of its tables."""
    values, pairs = [], set()

    def walk(x):
        if isinstance(x, dict):
            for a in COUNTS:
                for b in TOTALS:
                    if isinstance(x.get(a), int) and isinstance(x.get(b), int):
                        pairs.add((x[a], x[b]))
            for v in x.values():
                walk(v)
        elif isinstance(x, list):
            for v in x:
                walk(v)
        elif isinstance(x, (int, float)) and not isinstance(x, bool):
            values.append(float(x))
    walk(num)
    return np.array(values), pairs


# a sentence that names a generated benchmark table may quote that table's numbers
CITED = re.compile(r"docs/benchmarks/[\w.]+?\.md")


def _cited_numbers(sentence: str, root: Path) -> np.ndarray:
    """The numbers of the benchmark files (docs/benchmarks/NAME.md) a sentence names."""
    found = []
    for name in CITED.findall(sentence):
        text = (root / name).read_text()
        found += [abs(float(x)) for x in re.findall(r"(?<![\w.])\d+(?:\.\d+)?", text)]
    return np.array(found)


def quoted_but_missing(md: str, num: dict, root: Path = ROOT, sentences=None) -> list[str]:
    """The numbers the checked sentences of ``md`` quote that ``num`` does not hold: a
    decimal must be some value of num (or its magnitude, or 100 times it for a
    percentage) rounded to the decimals quoted; "k/n" a (count, total) pair of one of its
    tables; "N %" 100 times some value, rounded. A sentence that names a generated
    benchmark table (docs/benchmarks/NAME.md, under ``root``) may also quote the numbers
    printed there, as printed."""
    values, pairs = _values(num)
    missing = []
    for sentence in _checked_text(md) if sentences is None else sentences:
        cited = _cited_numbers(sentence, root)
        mags = np.r_[np.abs(values), cited]
        for k, n in re.findall(r"(?<![\w.])(?<!\^\()(\d+)/(\d+)(?![\w.])", sentence):
            if (int(k), int(n)) not in pairs:
                missing.append(f"{k}/{n} in: {sentence[:80]}")
        clean = re.sub(r"(?<![\w.])\d+/\d+(?![\w.])", "", sentence)
        for m in re.finditer(r"(?<![\w.^])([-+]?\d+(?:\.\d+)?)(?![\w^]|\.\d)( ?%)?", clean):
            text, percent = m.group(1), m.group(2)
            if percent and f"{text} %" in NOT_RESULTS:
                continue
            if "." not in text and not percent:
                continue  # an integer: a count, a cap, a claim's number
            q = abs(float(text))
            tol = 0.5 * 10.0 ** -(len(text.split(".")[1]) if "." in text else 0) * (1 + 1e-9)
            found = np.any(np.abs(mags - q) <= tol) or (
                percent is not None and np.any(np.abs(100 * np.abs(values) - q) <= tol))
            if not found:
                missing.append(f"{m.group(0)} in: {sentence[:80]}")
    return missing


def test_a_sentence_citing_a_benchmark_table_may_quote_its_numbers(tmp_path):
    # the cited file's 0.37 and 4.5 are allowed in that sentence only; 0.38 is in neither
    (tmp_path / "docs/benchmarks").mkdir(parents=True)
    (tmp_path / "docs/benchmarks/b.md").write_text("| x | 0.37 | 4.5 |\n")
    md = ("## The onset as statistics\n\nClipped 0.37 and 4.5 (docs/benchmarks/b.md). "
          "Also 0.37 here. And 0.38 (docs/benchmarks/b.md).\n\n## The claims, one by one\n\n"
          "1. **A.**\n4. **B.**\n")
    got = [m.split(" in:")[0] for m in quoted_but_missing(md, {"a": 1.0}, tmp_path)]
    assert got == ["0.37", "0.38"]


def test_quoted_but_missing_finds_a_number_that_is_not_in_the_tables():
    # 0.0145 (0.01453 rounded), 6/20, 84 % (0.84) and 0.014 are in the tables; 95 % is the
    # confidence level; the one-seed sentence and claim 4 are not checked; 0.0146, 7/20 and
    # 17 % are quoted but not held
    num = {"a": 0.01453, "t": [{"theta": 0.014, "alive": 6, "runs": 20}], "p": 0.84}
    md = ("## The onset as statistics\n\nHalf live at 0.0145, 6/20 at 0.014; power 84 %, "
          "95 % intervals. The one-seed study said 0.0125.\n\n## The claims, one by one\n\n"
          "1. **A.** It is 0.0146, 7/20 and 17 %.\n4. **B.** 0.333\n")
    assert [m.split(" in:")[0] for m in quoted_but_missing(md, num)] == ["7/20", "0.0146",
                                                                        "17 %"]


def test_results_md_quotes_only_numbers_the_generated_tables_hold():
    # docs/results.md's statistics section and claims 1-3 against the numbers.json the
    # report made (make statistics-report): a number quoted there and in none of the
    # generated tables is a sentence to fix (or the report to regenerate)
    md = (ROOT / "docs/results.md").read_text()
    num = json.loads((ROOT / "docs/statistics/numbers.json").read_text())
    missing = quoted_but_missing(md, num)
    assert not missing, "docs/results.md quotes numbers numbers.json does not hold:\n" + \
        "\n".join(missing)


def _printed_numbers(*paths) -> list[float]:
    """The numbers printed in the files (a data table's without its # header of sources)."""
    found = []
    for path in paths:
        text = "\n".join(line for line in (ROOT / path).read_text().splitlines()
                         if not line.startswith("#"))
        found += [float(x) for x in re.findall(r"(?<![\w.])\d+(?:\.\d+)?(?:e-?\d+)?", text)]
    return found


def test_claims_4_to_7_and_the_field_comparison_quote_only_the_flux_law_report():
    # claims 4-7 and "Comparison with measurements" of docs/results.md against what
    # make flux-law-report printed (docs/flux_law.md; docs/claim7.md for the first claim-7
    # test), the data tables it reads and the
    # statistics' numbers: a number in none of them is a sentence to fix (or the report to
    # regenerate after new records). Integers are not checked, nor is a one-digit
    # decimal held to more than its rounding: the check catches a changed or mistyped
    # number of two digits or more.
    md = (ROOT / "docs/results.md").read_text()
    claims = _between(md, "\n4. **q_s", "\n8. **")
    field = _between(md, "## Comparison with measurements")
    num = json.loads((ROOT / "docs/statistics/numbers.json").read_text())
    num["printed"] = _printed_numbers("docs/flux_law.md", "docs/claim7.md",
                                      "data/flux_laws.csv", "data/field_thresholds.csv",
                                      "data/field_flux_fits.csv")
    missing = quoted_but_missing(md, num, sentences=_sentences(claims + "\n" + field))
    assert not missing, "docs/results.md quotes numbers docs/flux_law.md does not hold:\n" + \
        "\n".join(missing)


def test_claim_8_and_what_sets_the_onset_quote_only_the_sensitivity_report():
    # claim 8 and "What sets the onset" (with "Why our onset is not the letter's") of
    # docs/results.md against what make sensitivity-report printed (docs/sensitivity.md,
    # .csv), the field numbers of docs/flux_law.md and the statistics' numbers: a number in
    # none of them is a sentence to fix, or the report to regenerate after new records. As
    # above, integers are not checked and a one-digit decimal only to its rounding.
    md = (ROOT / "docs/results.md").read_text()
    claim8 = _between(md, "\n8. **")
    section = _between(md, "## What sets the onset")
    num = json.loads((ROOT / "docs/statistics/numbers.json").read_text())
    num["printed"] = _printed_numbers("docs/sensitivity.md", "docs/sensitivity.csv",
                                      "docs/flux_law.md")
    missing = quoted_but_missing(md, num, sentences=_sentences(claim8 + "\n" + section))
    assert not missing, ("docs/results.md quotes numbers docs/sensitivity.md does not "
                         "hold:\n" + "\n".join(missing))


def test_the_hysteresis_control_is_tested_against_the_own_state_and_the_starts_from_rest():
    # outcomes drawn from logistics of width 0.0007: the normal law's own saltating state
    # and its starts from rest at theta_50 = 0.0140, the control's states at 0.0160; 40 runs
    # per theta at 0.012-0.018: the control's delta against both is +0.0020 within 0.0006
    # (about three standard errors of a theta_50 difference at this design) and resolved
    from saltation.analysis.reports import statistics as report

    rng = np.random.default_rng(4)

    def draw(t50, start, n=40):
        out = []
        for theta in (0.012, 0.013, 0.014, 0.015, 0.016, 0.017, 0.018):
            p = 1 / (1 + math.exp(-(theta - t50) / 0.0007))
            out += [_row(theta, s, 1.0, alive=bool(rng.random() < p), start=start)
                    for s in range(n)]
        return out

    rows = draw(0.0140, "saltating") + draw(0.0140, "rest")
    control = draw(0.0160, "saltating")
    res = report.control_result(rows, control, {"from_theta": 0.03, "duration": 2.0})
    assert res["runs"] == len(control) and res["made"]["from_theta"] == 0.03
    for name in ("vs_own_state", "vs_rest"):
        assert res[name]["delta"] == pytest.approx(0.0020, abs=0.0006)
        assert res[name]["resolved"] and res[name]["low"] > 0
    assert res["profile"]["theta_50"] == pytest.approx(0.0160, abs=0.0005)
    assert report.control_result(rows, [], {}) == {}


def test_samples_of_different_caps_are_read_at_the_shortest_and_one_group_has_one_cap():
    # a run that died at 7 s of a 10 s cap carried transport at 5 s, the shorter cap of the
    # other sample; one that died at 3 s did not; one alive at its 5 s cap did
    from saltation.analysis.reports import statistics as report

    sel = [_row(0.014, 1, 7.0), _row(0.014, 2, 3.0), _row(0.014, 3, 0, alive=True, cap=5.0)]
    assert report.alive_at_common_cap(sel) == [True, False, True]
    # the starts from rest of one law with two caps: no share alive "at the cap"
    rows = [_row(0.014, 1, 0, alive=True), _row(0.015, 2, 1.0, cap=5.0)]
    with pytest.raises(ValueError, match="caps of \\[5.0, 10.0\\] s"):
        report.numbers(rows)


def test_the_calibrated_rate_ratio_finds_a_factor_of_three_and_not_equal_rates():
    # 6 theta x 20 runs of each kind, delays 1 s (a) and 0.3 s (b), rate 0.2 /s for a and
    # 0.6 /s (ratio 3) or 0.2 /s (ratio 1) for b, cap 10 s: the simulated p-value (200
    # samples of equal rates) is at its floor for the factor of three and not small for
    # equal rates (this fixed draw: far above 0.05); the observed ratio is rate_ratio's
    rng = np.random.default_rng(6)

    def kind(delay, rate, n=20):
        t = delay + rng.exponential(1 / rate, n)
        return np.minimum(t, 10.0), t < 10.0, np.full(n, 10.0), 0.0

    a = [kind(1.0, 0.2) for _ in range(6)]
    strong = models.rate_ratio_calibrated(a, [kind(0.3, 0.6) for _ in range(6)], sims=200)
    assert strong["ratio"] == pytest.approx(3.0, rel=0.35)
    assert strong["p_value_simulated"] <= 2 / 201 and strong["sims"] == 200
    equal = models.rate_ratio_calibrated(a, [kind(0.3, 0.2) for _ in range(6)], sims=200)
    assert equal["p_value_simulated"] > 0.2
    fits = [models.delay_hazard(t, d, e) for t, d, _, e in a]
    plain = models.rate_ratio([(f["deaths_after_delay"], f["exposure"]) for f in fits],
                              [(f["deaths_after_delay"], f["exposure"]) for f in fits])
    assert plain["ratio"] == pytest.approx(1.0) and plain["lr"] == pytest.approx(0.0, abs=1e-9)


def test_the_box_width_section_quotes_only_the_finite_size_report():
    # "The onset against the box width" of docs/results.md against what make
    # finite-size-report printed (docs/finite_size.md, .csv) and the cost benchmark it
    # cites, nothing else: a number in neither is a sentence to fix, or the report to
    # regenerate after new records. (Against the statistics' thousands of numbers as well
    # a mistyped four-decimal theta would often be found by chance.) As above, integers are
    # not checked and a one-digit decimal only to its rounding.
    md = (ROOT / "docs/results.md").read_text()
    section = _between(md, "## The onset against the box width")
    assert section, "docs/results.md has no section 'The onset against the box width'"
    own = ("docs/finite_size.md", "docs/finite_size.csv", "docs/benchmarks/box_cost.md",
           "docs/finite_size_flux.md")  # make finite-size-flux (the runs' flux over time)
    # the sentences that set the onset against the letter's and the field's thresholds may
    # quote those too (docs/sensitivity.md and docs/flux_law.md print them)
    sentences = _sentences(section)
    outside = [t for t in sentences if "letter's" in t or "field" in t]
    num = {"printed": _printed_numbers(*own)}
    missing = quoted_but_missing(md, num, sentences=[t for t in sentences if t not in outside])
    num = {"printed": _printed_numbers(*own, "docs/sensitivity.md", "docs/flux_law.md")}
    missing += quoted_but_missing(md, num, sentences=outside)
    assert not missing, ("docs/results.md quotes numbers docs/finite_size.md does not "
                         "hold:\n" + "\n".join(missing))
