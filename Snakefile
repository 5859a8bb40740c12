# Saltation onset study. Rules live in workflow/rules/, scripts in workflow/scripts/.
#   snakemake --cores 2 --workflow-profile workflow/profiles/default
#   snakemake --configfile config/paper.yaml --executor slurm --workflow-profile workflow/profiles/slurm
from snakemake.utils import min_version

min_version("9.0")


configfile: "config/default.yaml"


include: "workflow/rules/common.smk"
include: "workflow/rules/simulate.smk"
include: "workflow/rules/analyse.smk"


rule all:
    input:
        "results/summary.csv",
        "results/figures/flux_vs_theta.png",
        "results/figures/flux_vs_time.png",
