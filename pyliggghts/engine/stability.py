"""Checks that stop a run whose numbers have broken down, before they reach any output."""

import math

import numpy as np
from numba import njit, prange

from .threads import chunk_bounds

EXPONENT = 0x7FF0000000000000  # the exponent bits of a float64: all set only for inf and NaN


@njit(cache=True)
def _worst_exponent(a, lo, hi):
    # rows lo..hi-1 of a C-contiguous (n, 3) array, branch-free and over integers, so the
    # compiler spreads it over vector lanes; the atom is looked for only when something is wrong
    bits = a.reshape(-1).view(np.int64)
    worst = 0
    for k in range(3 * lo, 3 * hi):
        worst = max(worst, bits[k] & EXPONENT)
    return worst


@njit(cache=True)
def _rows_non_finite(x, v, f, lo, hi):
    return max(_worst_exponent(x, lo, hi), _worst_exponent(v, lo, hi), _worst_exponent(f, lo, hi)) == EXPONENT


@njit(cache=True, parallel=True)
def _chunks_non_finite(x, v, f, chunks):
    bad = np.zeros(chunks, dtype=np.bool_)
    for c in prange(chunks):
        lo, hi = chunk_bounds(x.shape[0], chunks, c)
        bad[c] = _rows_non_finite(x, v, f, lo, hi)
    return bad.any()


@njit(cache=True)
def first_non_finite(x, v, f, chunks=1):
    """The first atom with a non-finite position, velocity or force, or -1."""
    if chunks > 1:
        if not _chunks_non_finite(x, v, f, chunks):
            return -1
    elif not _rows_non_finite(x, v, f, 0, x.shape[0]):
        return -1
    for i in range(x.shape[0]):
        for d in range(3):
            if not (math.isfinite(x[i, d]) and math.isfinite(v[i, d]) and math.isfinite(f[i, d])):
                return i
    return -1
