"""The LAMMPS input templates. Edit them to change what runs; see README."""
from pathlib import Path

DIR = Path(__file__).resolve().parent
