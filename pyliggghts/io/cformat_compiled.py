"""LIGGGHTS' default number formats printed by compiled code, the same characters as C's
``printf``: the dump line of ``dump custom`` (``%d`` for integers, ``%g`` for the rest, each value
followed by a space) and the ASCII arrays of the VTK dumps (``%d``, ``%g``, ``%.11g``).

``%.Pg`` prints P significant digits, correctly rounded from the exact binary value.  Here the
value is scaled by exact powers of ten to t in [10^(P-1), 10^P) (at most four roundings, so t is
within 4.4e-16 * 10^P of the exact product) and rounded to the integer nearest t; next to
either end of the range the value lies next to a power of ten, whose digits it takes whichever
side of it the exact value lies.  Where t lies too close to a half (within 1e-14 * 10^P: about
one value in 10^8 at P = 6), or the value is beyond 1e+/-60, is not finite or is a subnormal,
it is left to Python's ``%``, which converts exactly.

Each call releases the interpreter lock, so that a dump formatted on the writer's thread does
not hold up the time loop.
"""

import math

import numpy as np
from numba import njit

from .writer import pause_point

# exact in binary floating point up to 10^22
_POW10 = np.array([10.0**k for k in range(23)])
# how close (relative to 10^precision) t may come to a half before the exact conversion takes
# over: t lies within four roundings of at most 2^-53 (4.4e-16) of the exact scaled value
_MARGIN = 1e-14
MAX_PRECISION = 12
INT, DOUBLE = 0, 1
# the most bytes a value takes, and its space: %d of int64 (20), %.12g below 1e+/-60 (18,
# "-1.23456789012e-59")
_WIDTH = 21


@njit(cache=True)
def _scaled(a, e):
    """a * 10**e in at most four correctly rounded operations (|e| <= 88)."""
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


@njit(cache=True)
def _nibbles(digits, prec):
    """The ``prec`` decimal digits of ``digits``, four bits each, the first highest (divisions
    by constants, which the compiler turns into multiplications)."""
    packed = 0
    for k in range(prec):
        packed |= (digits % 10) << (4 * k)
        digits //= 10
    return packed


@njit(cache=True)
def _digit(packed, prec, k):
    """Digit k (0 the first) of ``_nibbles``' packing."""
    return (packed >> (4 * (prec - 1 - k))) & 15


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
def _put_g(out, pos, value, prec):
    """%.<prec>g of ``value`` (1 <= prec <= MAX_PRECISION) at out[pos:]; returns the position
    after it, or -1 where the value is left to the exact conversion."""
    a = abs(value)
    if math.copysign(1.0, value) < 0.0:
        out[pos] = 45  # '-' (also for -0, as C prints it)
        pos += 1
    if a == 0.0:
        out[pos] = 48
        return pos + 1
    if not (1e-60 <= a < 1e60):  # also NaN and inf
        return -1
    low = _POW10[prec - 1]
    high = _POW10[prec]
    margin = _MARGIN * high
    x = int(math.floor(math.log10(a)))
    t = _scaled(a, prec - 1 - x)
    if t < low:
        x -= 1
        t = _scaled(a, prec - 1 - x)
    elif t >= high:
        x += 1
        t = _scaled(a, prec - 1 - x)
    if not (low - margin <= t <= high + margin):
        return -1
    if t <= low + margin or t >= high - margin:
        # next to a power of ten (1, 0.1, 1e5 ...): whether the exact value lies just below it or
        # not, its digits round to that power
        digits = int(low)
        if t >= high - margin:
            x += 1
    else:
        whole = math.floor(t)
        frac = t - whole
        if abs(frac - 0.5) <= margin:
            return -1
        digits = int(whole) + (1 if frac > 0.5 else 0)
        if digits == int(high):  # rounded up to the next power of ten
            digits = int(low)
            x += 1
    digits = _nibbles(digits, prec)
    last = prec - 1  # the last digit kept: %g drops trailing zeros
    while last > 0 and _digit(digits, prec, last) == 0:
        last -= 1
    if -4 <= x < prec:
        if x < 0:
            out[pos] = 48
            out[pos + 1] = 46  # '.'
            pos += 2
            for _ in range(-x - 1):
                out[pos] = 48
                pos += 1
            for k in range(last + 1):
                out[pos] = 48 + _digit(digits, prec, k)
                pos += 1
            return pos
        for k in range(x + 1):
            out[pos] = 48 + _digit(digits, prec, k)
            pos += 1
        if last > x:
            out[pos] = 46
            pos += 1
            for k in range(x + 1, last + 1):
                out[pos] = 48 + _digit(digits, prec, k)
                pos += 1
        return pos
    out[pos] = 48 + _digit(digits, prec, 0)
    pos += 1
    if last > 0:
        out[pos] = 46
        pos += 1
        for k in range(1, last + 1):
            out[pos] = 48 + _digit(digits, prec, k)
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
                pos = _put_g(out, pos, doubles[r, slot[c]], 6)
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


@njit(cache=True, nogil=True)
def format_values(ints, doubles, prec, per_line, out, skipped, at):
    """VTK's layout of a flat array: each value as "%d " (``ints``, when ``doubles`` is empty) or
    "%.<prec>g " and a newline after every ``per_line`` values, written to ``out`` from 0 on.
    A value left to the exact conversion is not written: its index goes to ``skipped`` and the
    place its text belongs to ``at``.  Returns (the end of the text, how many were left)."""
    use_int = doubles.shape[0] == 0
    n = ints.shape[0] if use_int else doubles.shape[0]
    pos = 0
    left = 0
    for k in range(n):
        if use_int:
            pos = _put_int(out, pos, ints[k])
            out[pos] = 32
            pos += 1
        else:
            end = _put_g(out, pos, doubles[k], prec)
            if end < 0:
                skipped[left] = k
                at[left] = pos
                left += 1
            else:
                out[end] = 32
                pos = end + 1
        if (k + 1) % per_line == 0:
            out[pos] = 10
            pos += 1
    return pos, left


def wrapped_text(values, value_format, prec, per_line=9):
    """The bytes of a flat int64 array (``value_format`` "%d ") or float64 one ("%g " or
    "%.<prec>g ", prec given) in VTK's layout: ``per_line`` values a line, each with a space,
    and a newline after the last line."""
    values = np.ascontiguousarray(values)
    n = values.shape[0]
    is_int = values.dtype.kind in "iu"
    if not is_int and not 1 <= prec <= MAX_PRECISION:
        raise ValueError(f"%.{prec}g is not printed by compiled code")
    ints = values.astype(np.int64, copy=False) if is_int else np.zeros(0, np.int64)
    doubles = np.zeros(0) if is_int else values.astype(np.float64, copy=False)
    out = np.empty(n * _WIDTH + n // per_line + 1, dtype=np.uint8)
    skipped = np.empty(n, dtype=np.int64)
    at = np.empty(n, dtype=np.int64)
    pause_point()
    end, left = format_values(ints, doubles, prec, per_line, out, skipped, at)
    if left == 0:
        return out[:end].tobytes() + b"\n"
    parts = []
    written = 0
    for k in range(left):
        parts.append(out[written:at[k]].tobytes())
        parts.append((value_format % values[skipped[k]].item()).encode())
        written = at[k]
    parts.append(out[written:end].tobytes())
    return b"".join(parts) + b"\n"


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
