"""Figures of the quick sweep: saturated flux against theta, flux against time."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis import figures

figures.flux_vs_theta(snakemake.input.summary, snakemake.output.flux_theta)  # noqa: F821
figures.flux_vs_time(snakemake.input.runs, snakemake.output.flux_time)  # noqa: F821
