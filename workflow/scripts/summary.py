"""One row per run (from rest and continued): saturated flux with error, settle time, health."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis.run.results import summarise, write_summary

paths = list(snakemake.input.runs) + list(snakemake.input.continuation)  # noqa: F821
write_summary([summarise(p) for p in paths], snakemake.output[0])  # noqa: F821
