# The onset statistics (issue 12) from whatever per-run records the statistics studies
# have so far (studies/statistics/*/records/, committed): docs/onset_statistics.csv (one
# line per run, with its study, box width and grains; the finite-size studies' runs too),
# docs/statistics/README.md (the table per theta, the fits, the band's
# edges and the field thresholds, each point with its number of runs) and the figures.
#   snakemake -s workflow/statistics.smk --cores 1        (or: make statistics-report)
# The studies themselves: make statistics (config/statistics/*.yaml).
from pathlib import Path

from saltation.analysis.reports.statistics import CONTROL as CONTROL_FOLDER, FIGURES

RECORDS = sorted(str(p) for p in Path("studies/statistics").glob("*/records/**/*.json"))
# the hysteresis control's (reports.statistics.CONTROL), read beside them
CONTROL = sorted(str(p) for p in CONTROL_FOLDER.glob("**/*.json"))
# the finite-size studies (issue 25, config/finite_size/: searches and fixed designs at
# every box width): rows of the CSV (with box_width, n_grains and study), not of the 250 D
# box's statistics
OTHERS = sorted(str(p) for p in Path("studies/finite_size").glob("*/records/**/*.json"))


rule all:
    input:
        "docs/onset_statistics.csv",


rule statistics:
    input:
        records=RECORDS,
        control=CONTROL,
        others=OTHERS,
        field="data/field_thresholds.csv",
    output:
        csv="docs/onset_statistics.csv",
        readme="docs/statistics/README.md",
        numbers="docs/statistics/numbers.json",
        **{name: f"docs/statistics/{name}.png" for name in FIGURES},
    params:
        # records of different model versions are refused unless pooled on purpose:
        # make statistics-report POOL_MODELS=1 (snakemake --config pool_models=true)
        pool_models=config.get("pool_models", False),
    log:
        "results/logs/statistics.log",
    conda:
        "envs/saltation.yaml"
    script:
        "scripts/statistics.py"
