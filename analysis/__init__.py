"""Analysis of runs: dumps read with MDAnalysis, HDF5 results."""
