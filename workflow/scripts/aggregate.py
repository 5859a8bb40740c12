"""Study numbers: onset brackets, theta_t per scene, the flux and settle-time fits,
the Bagnold focus. Written to results/study.json (heights in m)."""
import sys

sys.stderr = open(snakemake.log[0], "w")  # noqa: F821 (set by Snakemake)
import json
import math

from saltation import parameters
from saltation.atomic import write_text
from saltation.output import strict_json
from saltation.provenance import versions
from saltation.analysis.run.aggregate import study_numbers
from saltation.analysis.run.results import read_summary
from saltation.readers import read_profiles

rows = read_summary(snakemake.input.summary)  # noqa: F821
profiles = [read_profiles(path) for path in snakemake.input.profiles]  # noqa: F821
p = parameters.resolve(snakemake.config["parameters"])  # noqa: F821
numbers = study_numbers(rows, profiles, p["diameter"])
numbers["units"] = {"theta": "1", "q": "q / (rho_s sqrt((s-1) g D^3))", "t_s": "s",
                    "t0": "s", "focus height": "m above h0"}
numbers["config"] = snakemake.config  # noqa: F821
numbers["versions"] = versions()  # the model version, the source commit, the packages
if not math.isfinite(numbers["theta_c"]):
    plain = numbers["branches"].get("plain from rest", [])
    alive = [p["sustained"] > 0.5 for p in plain]
    numbers["theta_c_note"] = (
        "no plain runs from rest in this study" if not plain else
        "transport lived at every theta run: theta_c lies below the lowest" if all(alive) else
        "transport died at every theta run: theta_c lies above the highest" if not any(alive)
        else "the sweep does not bracket the onset")
out = snakemake.output[0]  # noqa: F821
# strict JSON: NaN as null (a value not measured), as every parser reads it
write_text(out, json.dumps(strict_json(numbers), indent=1, allow_nan=False))
