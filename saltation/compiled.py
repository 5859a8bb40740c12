"""The numba settings of every compiled function of the project's physics."""
from __future__ import annotations

from numba import njit

# Compiled with numpy's error model: a division by zero gives inf/nan instead of
# raising. No kernel here divides by a quantity that can be zero (heights above the
# log-law origin are at least y0 > 0, pair distances sum two radii), and without the
# check numba can keep the loops tight: the force kernel runs in half the time with
# bit-identical forces (docs/benchmarks/overhead.md).
jit = njit(cache=True, error_model="numpy")
