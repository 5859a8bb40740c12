# Software of every rule, for `snakemake --software-deployment-method conda`.
# Without it the rules use the Python environment Snakemake runs in (`make setup`).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
