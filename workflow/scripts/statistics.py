"""The onset statistics from the per-run records (workflow/statistics.smk)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis.reports.statistics import FIGURES, build

out = snakemake.output  # noqa: F821
build(snakemake.input.records, snakemake.input.field, out.csv, out.readme,  # noqa: F821
      out.numbers, {name: out[name] for name in FIGURES},  # noqa: F821
      pool_models=bool(snakemake.params.pool_models),  # noqa: F821
      others=snakemake.input.others)  # noqa: F821
