"""The per-run record of one run (analysis/survival/records.py): rule record_rest (a run from
rest), record_saltating (a lifetime run) or record_flux (a run from rest as a sample of
the saturated flux)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
from saltation.analysis.survival import write_record

start = snakemake.rule.removeprefix("record_")  # noqa: F821
write_record(snakemake.input[0], start, snakemake.output[0],  # noqa: F821
             snakemake.input.get("start"))  # noqa: F821
