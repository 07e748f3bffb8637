"""Checks that stop a run whose numbers have broken down, before they reach any output."""

import math

import numpy as np
from numba import njit

EXPONENT = 0x7FF0000000000000  # the exponent bits of a float64: all set only for inf and NaN


@njit(cache=True)
def _any_non_finite(a):
    # branch-free and over integers, so the compiler spreads it over vector lanes; the atom is
    # looked for only when something is wrong
    bits = a.reshape(-1).view(np.int64)
    worst = 0
    for k in range(bits.shape[0]):
        worst = max(worst, bits[k] & EXPONENT)
    return worst == EXPONENT


@njit(cache=True)
def first_non_finite(x, v, f):
    """The first atom with a non-finite position, velocity or force, or -1."""
    if not (_any_non_finite(x) or _any_non_finite(v) or _any_non_finite(f)):
        return -1
    for i in range(x.shape[0]):
        for d in range(3):
            if not (math.isfinite(x[i, d]) and math.isfinite(v[i, d]) and math.isfinite(f[i, d])):
                return i
    return -1
