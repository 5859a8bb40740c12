# SLURM cluster: snakemake --executor slurm --workflow-profile workflow/profiles/slurm
executor: slurm
jobs: 100
keep-going: true
rerun-incomplete: true
latency-wait: 60
default-resources:
  mem_mb: 2000
  runtime: 240      # minutes
  cpus_per_task: 1
