"""The onset statistics' report (docs/statistics/, docs/onset_statistics.csv) from the
per-run records: ``read`` reads the records and the study configs, ``fit`` makes the
numbers (numbers.json), ``write`` writes the page, the CSV and the figures.

    python -m saltation.analysis.reports.statistics studies/statistics/*/records
"""
from saltation.analysis.reports.statistics.read import (  # noqa: F401
    CONTROL, CSV_EXTRA, other_studies, status)
from saltation.analysis.reports.statistics.fit import (  # noqa: F401
    alive_at_common_cap, control_result, numbers, restarts, survivors_jump)
from saltation.analysis.reports.statistics.write import FIGURES, build, main, page  # noqa: F401
