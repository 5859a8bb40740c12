"""Per-run analysis: grain profiles from the dump (MDAnalysis), wind and momentum transfer
from the HDF5 result, the flux recomputed from the dump."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis.run.profiles import analyse_run

analyse_run(snakemake.input.h5, snakemake.output[0])  # noqa: F821
