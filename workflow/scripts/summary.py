"""One row per (theta, scene, seed) run: saturated flux with error, settle time, health."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
import csv
import os

from saltation.analysis.results import summarise

rows = [summarise(path) for path in snakemake.input]  # noqa: F821 (set by Snakemake)
rows.sort(key=lambda r: (r["scene"], r["theta"], r["seed"]))
out = snakemake.output[0]  # noqa: F821
tmp = out + ".partial"
with open(tmp, "w", newline="") as fh:
    w = csv.DictWriter(fh, fieldnames=list(rows[0]))
    w.writeheader()
    w.writerows(rows)
os.replace(tmp, out)
