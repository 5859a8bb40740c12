# Software of every rule, for `snakemake --software-deployment-method conda`.
# Without it the rules use the Python environment Snakemake runs in (`make setup`).
# Snakemake copies this file into .snakemake/conda/, so `-e ../..` is the working
# directory: use it from the repository root (not with --directory). Not tested here
# (no conda on the development machine).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
