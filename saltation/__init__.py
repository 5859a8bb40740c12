"""Onset of aeolian saltation: LAMMPS discrete elements driven by a feedback wind."""
__version__ = "0.1.0"
