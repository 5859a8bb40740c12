# Saltation onset study. Rules live in workflow/rules/, scripts in workflow/scripts/.
#   snakemake --workflow-profile workflow/profiles/default                 (quick sweep)
#   snakemake --configfile config/paper.yaml --workflow-profile workflow/profiles/slurm
#   snakemake --report results/report.html                                 (after a run)
from pathlib import Path

from snakemake.utils import min_version

min_version("9.0")


# The quick sweep unless a config is given. (A `configfile:` directive would be merged
# key by key under a --configfile, so a study would inherit keys it does not set.)
if not config:
    import yaml

    with open(Path(workflow.basedir) / "config" / "default.yaml") as fh:
        config.update(yaml.safe_load(fh))


report: "workflow/report/workflow.rst"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"


rule all:
    input:
        "results/summary.csv",
        "results/study.json",
        list(figure_outputs().values()),
        ["results/lifetimes.csv"] if LIFE else [],
