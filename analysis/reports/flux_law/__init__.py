"""The flux-law report (docs/flux_law.md, .csv, .json and docs/figures/flux_law*.png):
``read`` reads the flux records, ``fit`` fits the laws, ``profiles`` gives claims 5 and
6 (the momentum transfer, the solid fraction, the Bagnold focus), ``write`` writes the pages
and ``plot`` the figures.

    python -m saltation.analysis.reports.flux_law
"""
from saltation.analysis.reports.flux_law.read import (  # noqa: F401
    DEFAULT_GRAINS, DEPLETION, DEPLETION_THETAS, FIELD, FIELD_SALTATING, FIELD_SITE, LAW_SEEDS,
    SATURATED, SCALED, STATISTICS_NUMBERS, depletion_table, law_records, parameters_of, per_theta,
    pooled_errors, read_flux_records, statistics_edge)
from saltation.analysis.reports.flux_law.fit import (  # noqa: F401
    FORMULAS, LAWS, RANGES, against_laws, bootstrap_fits, compare_laws, field_linear_fit,
    field_points, fit_law, invariance_table, letter_at_onset, site_fit_over, with_edge)
from saltation.analysis.reports.flux_law.profiles import (  # noqa: F401
    focus, inflection_height, profile_bands, profile_numbers, transfer_peak)
from saltation.analysis.reports.flux_law.write import (  # noqa: F401
    CSV_COLUMNS, collect, csv_text, main, markdown)
from saltation.analysis.reports.flux_law.plot import (  # noqa: F401
    figures)
