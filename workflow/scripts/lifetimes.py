"""One row per lifetime run (a saturated state continued at a theta): the table
analysis/survival/records.py reads as the saltating starts."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis.run.results import summarise, write_summary

write_summary([summarise(p) for p in snakemake.input.runs], snakemake.output[0])  # noqa: F821
