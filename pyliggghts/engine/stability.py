"""Checks that stop a run whose numbers have broken down, before they reach any output."""

import math

from numba import njit


@njit(cache=True)
def first_non_finite(x, v, f):
    for i in range(x.shape[0]):
        for d in range(3):
            if not (math.isfinite(x[i, d]) and math.isfinite(v[i, d]) and math.isfinite(f[i, d])):
                return i
    return -1
