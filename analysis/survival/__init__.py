"""Transport as statistics over many runs: which runs are alive at the cap, for how long
the others lived, and where the share alive crosses one half.

- ``records``: one small JSON per run and how a study reads them back (its table of runs);
- ``share``: the share alive with theta (logistic fit, theta_50 and its interval, the fit check);
- ``lifetimes``: lifetimes censored at the cap (Kaplan-Meier, the divergence fit);
- ``models``: ignition and decay as two rates, and the hysteresis tests built on them;
- ``onset_search``: the adaptive search for theta_50 (``python -m
  saltation.analysis.survival.onset_search run CONFIG``);
- ``figures``: the statistics' figures.

The names of ``records``, ``share`` and ``lifetimes`` are importable from here
(``survival.read_records``, ``survival.fit_share``).
"""
from saltation.analysis.survival.records import (  # noqa: F401
    COLUMNS,
    BOX_COLUMNS,
    record,
    wind_summary,
    perturbation_outcomes,
    write_record,
    study_of,
    record_files,
    read_records,
    survivors_flux_above,
    sustained,
    edge_of_records,
    csv_text,
    markdown)
from saltation.analysis.survival.share import (  # noqa: F401
    wilson_interval,
    logistic_nll,
    separated,
    fit_share,
    NO_EDGE,
    profile_interval,
    logistic_fit_check,
    share_gap)
from saltation.analysis.survival.lifetimes import (  # noqa: F401
    survival_curve,
    median_lifetime,
    restricted_mean,
    per_theta,
    restart_table,
    divergence_model,
    exponential_model,
    weibull_scale,
    median_of_weibull,
    weibull_median,
    fit_divergence,
    fit_exponential)
