"""Onset of aeolian saltation: LAMMPS discrete elements driven by a feedback wind."""
import os

# One run is one core (parallelism is across runs, docs/benchmarks/): numpy's and scipy's
# OpenBLAS threads would otherwise spin on the other core while a run waits for them,
# measured as 8 % of the CPU time of a run (perf, benchmarks/overhead.py's states).
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

__version__ = "0.1.0"
