"""The analysis of runs and studies, by job:

- ``run``: one run (its dump read with MDAnalysis, its profiles, its HDF5 result and
  summary, a study's table and figures of single runs, the movie, the comparison of
  studies);
- ``survival``: the statistics over many runs (per-run records, the share alive and its
  theta_50, lifetimes, ignition and decay rates, the adaptive onset search);
- ``reports``: one generated page per study (docs/*.md, .csv, .json and figures).
"""
