"""The dump line of LIGGGHTS' default formats (``%d`` for integers, ``%g`` for the rest, each
value followed by a space), printed by compiled code: the same characters as C's ``printf``.

``%g`` prints six significant digits, correctly rounded from the exact binary value.  Here the
value is scaled by exact powers of ten to t in [1e5, 1e6) (at most three roundings, so t is
within 4e-10 of the exact product) and rounded to the integer nearest t; next to either end of
the range the value lies next to a power of ten, whose digits it takes whichever side of it
the exact value lies.  Where t lies too close to a half (about one value in 10^8), or the value
is beyond 1e+/-60, is not finite or is a subnormal, the row is left to Python's ``%``
(:func:`cformat.format_rows`), which converts exactly.

A block of rows is one call that releases the interpreter lock, so that a dump formatted on the
writer's thread does not hold up the time loop.
"""

import math

import numpy as np
from numba import njit

from .writer import pause_point

# exact in binary floating point up to 10^22
_POW10 = np.array([10.0**k for k in range(23)])
# the farthest t can lie from the exact scaled value (three roundings of at most 2^-53 of 1e6,
# 3.4e-10), with room to spare
_MARGIN = 1e-8
_MAX_EXPONENT = 60
INT, DOUBLE = 0, 1
# the most bytes a value takes: %d of int64 (20) or %g (13, "-1.23457e-100"), and its space
_WIDTH = 21


@njit(cache=True, inline="always")
def _scaled(a, e):
    """a * 10**e in at most three correctly rounded operations (|e| <= 66)."""
    t = a
    if e >= 0:
        while e > 22:
            t *= 1e22
            e -= 22
        return t * _POW10[e]
    e = -e
    while e > 22:
        t /= 1e22
        e -= 22
    return t / _POW10[e]


@njit(cache=True, inline="always")
def _nibbles(digits):
    """The six decimal digits of 100000 <= digits < 1000000, four bits each, the first highest
    (divisions by constants, which the compiler turns into multiplications)."""
    packed = 0
    for k in range(6):
        packed |= (digits % 10) << (4 * k)
        digits //= 10
    return packed


@njit(cache=True, inline="always")
def _digit(packed, k):
    """Digit k (0 the first) of ``_nibbles``' packing."""
    return (packed >> (4 * (5 - k))) & 15


@njit(cache=True)
def _put_int(out, pos, value):
    """%d of ``value`` at out[pos:]; returns the position after it."""
    if value >= 0:
        return _put_digits(out, pos, value)
    out[pos] = 45  # '-'
    pos += 1
    # value = 10 * head - last with head <= 0: -head fits an int64 even for the int64 minimum
    # (numba's unsigned arithmetic mixed with literals would go through floating point)
    head = value // 10
    last = value - head * 10
    if last > 0:
        head += 1
        last = 10 - last
    if head < 0:
        pos = _put_digits(out, pos, -head)
    out[pos] = 48 + last
    return pos + 1


@njit(cache=True)
def _put_digits(out, pos, value):
    """The decimal digits of value >= 0."""
    digits = 1
    probe = value
    while probe >= 10:
        probe //= 10
        digits += 1
    for k in range(digits - 1, -1, -1):
        out[pos + k] = 48 + value % 10
        value //= 10
    return pos + digits


@njit(cache=True)
def _put_g(out, pos, value):
    """%g of ``value`` at out[pos:]; returns the position after it, or -1 where the value is
    left to the exact conversion."""
    a = abs(value)
    if math.copysign(1.0, value) < 0.0:
        out[pos] = 45  # '-' (also for -0, as C prints it)
        pos += 1
    if a == 0.0:
        out[pos] = 48
        return pos + 1
    if not (1e-60 <= a < 1e60):  # also NaN and inf
        return -1
    x = int(math.floor(math.log10(a)))
    t = _scaled(a, 5 - x)
    if t < 1e5:
        x -= 1
        t = _scaled(a, 5 - x)
    elif t >= 1e6:
        x += 1
        t = _scaled(a, 5 - x)
    if not (1e5 - _MARGIN <= t <= 1e6 + _MARGIN):
        return -1
    if t <= 1e5 + _MARGIN or t >= 1e6 - _MARGIN:
        # next to a power of ten (1, 0.1, 1e5 ...): whether the exact value lies just below it or
        # not, its six digits round to that power
        digits = 100000
        if t >= 1e6 - _MARGIN:
            x += 1
    else:
        whole = math.floor(t)
        frac = t - whole
        if abs(frac - 0.5) <= _MARGIN:
            return -1
        digits = int(whole) + (1 if frac > 0.5 else 0)
        if digits == 1000000:  # rounded up to the next power of ten
            digits = 100000
            x += 1
    digits = _nibbles(digits)
    last = 5  # the last digit kept: %g drops trailing zeros
    while last > 0 and _digit(digits, last) == 0:
        last -= 1
    if -4 <= x < 6:
        if x < 0:
            out[pos] = 48
            out[pos + 1] = 46  # '.'
            pos += 2
            for _ in range(-x - 1):
                out[pos] = 48
                pos += 1
            for k in range(last + 1):
                out[pos] = 48 + _digit(digits, k)
                pos += 1
            return pos
        for k in range(x + 1):
            out[pos] = 48 + _digit(digits, k)
            pos += 1
        if last > x:
            out[pos] = 46
            pos += 1
            for k in range(x + 1, last + 1):
                out[pos] = 48 + _digit(digits, k)
                pos += 1
        return pos
    out[pos] = 48 + _digit(digits, 0)
    pos += 1
    if last > 0:
        out[pos] = 46
        pos += 1
        for k in range(1, last + 1):
            out[pos] = 48 + _digit(digits, k)
            pos += 1
    out[pos] = 101  # 'e'
    out[pos + 1] = 45 if x < 0 else 43
    pos += 2
    ax = abs(x)
    out[pos] = 48 + ax // 10
    out[pos + 1] = 48 + ax % 10
    return pos + 2


@njit(cache=True, nogil=True)
def format_block(ints, doubles, kind, slot, lo, hi, out, ends):
    """Rows lo..hi-1 as "%d "/"%g " per column and a newline, written to ``out`` from 0 on.

    Column c prints ints[r, slot[c]] when kind[c] is INT, else doubles[r, slot[c]].  ``ends[r -
    lo]`` is where row r's text ends in ``out``; a row with a value left to the exact
    conversion is not written (its end is its start) and -1 - that end is stored instead.
    Returns the number of such rows.
    """
    pos = 0
    left = 0
    for r in range(lo, hi):
        start = pos
        ok = True
        for c in range(kind.shape[0]):
            if kind[c] == INT:
                pos = _put_int(out, pos, ints[r, slot[c]])
            else:
                pos = _put_g(out, pos, doubles[r, slot[c]])
                if pos < 0:
                    ok = False
                    break
            out[pos] = 32
            pos += 1
        if ok:
            out[pos] = 10
            pos += 1
            ends[r - lo] = pos
        else:
            pos = start
            ends[r - lo] = -1 - pos
            left += 1
    return left


def row_bytes(ncols):
    """The most bytes a row of ``ncols`` values takes."""
    return ncols * _WIDTH + 1


def is_default(formats, is_int):
    """Whether every column prints with the format this module writes: ``%d`` for an integer
    column, ``%g`` for a floating one."""
    return all(f == ("%d" if i else "%g") for f, i in zip(formats, is_int, strict=True))


# rows formatted per call: a 10-column block is about 1 MB of text
BLOCK_ROWS = 4096


def write_rows(fp, columns, is_int, line_format):
    """Write the rows of ``columns`` (int64 or float64 arrays) to the binary file ``fp`` as
    ``line_format`` (the Python form of "%d "/"%g " per column and a newline) prints them."""
    nrows = len(columns[0]) if columns else 0
    if nrows == 0:
        return
    ints = _stacked([c for c, i in zip(columns, is_int, strict=True) if i], nrows, np.int64)
    doubles = _stacked([c for c, i in zip(columns, is_int, strict=True) if not i], nrows, np.float64)
    kind = np.array([INT if i else DOUBLE for i in is_int], dtype=np.int64)
    slot = np.empty(len(is_int), dtype=np.int64)
    counts = [0, 0]
    for c, i in enumerate(is_int):
        slot[c] = counts[i]
        counts[i] += 1
    out = np.empty(row_bytes(len(columns)) * BLOCK_ROWS, dtype=np.uint8)
    ends = np.empty(BLOCK_ROWS, dtype=np.int64)
    for lo in range(0, nrows, BLOCK_ROWS):
        hi = min(lo + BLOCK_ROWS, nrows)
        pause_point()
        left = format_block(ints, doubles, kind, slot, lo, hi, out, ends)
        if left == 0:
            fp.write(out[:ends[hi - lo - 1]])
            continue
        written = 0
        for r in np.flatnonzero(ends[:hi - lo] < 0):
            at = -1 - ends[r]
            fp.write(out[written:at])
            fp.write((line_format % tuple(c[lo + r].item() for c in columns)).encode())
            written = at
        last = ends[hi - lo - 1]
        fp.write(out[written:last if last >= 0 else -1 - last])


def _stacked(columns, nrows, dtype):
    if not columns:
        return np.zeros((nrows, 0), dtype=dtype)
    return np.ascontiguousarray(np.stack(columns, axis=1), dtype=dtype)
