"""The finite-size report (docs/finite_size.md, .csv, .json and docs/figures/finite_size.png):
``read`` reads the onset searches at every box width, ``fit`` scales them with L and
gives the verdict, ``write`` writes the pages and ``plot`` the figure.

    python -m saltation.analysis.reports.finite_size config/finite_size/*.yaml
"""
from saltation.analysis.reports.finite_size.read import (  # noqa: F401
    ABOVE, DEFAULT_WIDTH, FIXED_THETAS, REFERENCES, SEARCH_CAP, cap_of, collect, decay_rates,
    is_long_cap, missing_runs, point, read_at_cap, thickness_of, width_of, with_long_caps)
from saltation.analysis.reports.finite_size.fit import (  # noqa: F401
    COST_BENCHMARK, EDGE_WINDOW, MIN_WIDTHS, RATE_SLOPES, collect_long, flux_at_threshold,
    long_caps, measured_cost, predicted_medians, rate_slope, scaling, steady_flux)
from saltation.analysis.reports.finite_size.write import (  # noqa: F401
    csv_text, main, markdown)
from saltation.analysis.reports.finite_size.plot import (  # noqa: F401
    Q_PANEL_TOP, figure)
