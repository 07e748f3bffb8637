"""C printf formats applied the way LIGGGHTS applies them, without Python loops over atoms, and
LIGGGHTS' checked number parsing (``force->inumeric``/``numeric``).

LIGGGHTS writes every number with ``fprintf``.  Python's ``%`` operator implements the same
conversions (``%d %g %e %f %s`` with flags, width and precision) and, for finite values, prints the
same characters.  It rejects C's length modifiers except a single ``l``/``h``/``L``, so
:func:`to_python` removes them (``%ld``, ``%lld``, ``%lg`` are all legal in a deck).

Bulk output is formatted with one ``%`` operation per chunk of rows: the line format repeated for
the rows of the chunk, applied to the flattened tuple of values.  The loop over values then runs in
C inside ``str.__mod__``.  A chunk holds about ``CHUNK_VALUES`` values: one ``%`` operation holds
the interpreter lock from start to end, and dumps are formatted on a second thread while the time
loop runs, so the loop waits at most one chunk (a fraction of a millisecond) when it returns.
"""

import itertools
import re

from ..deck import numbers
from ..errors import DeckError
from .writer import pause_point

# conversion specification: flags, width, precision, length modifier, conversion
_SPEC = re.compile(r"%([-+ #0]*)(\*|\d+)?(\.(?:\*|\d*))?(hh|h|ll|l|L|q|j|z|t)?([diouxXeEfFgGcsaA%])")

CHUNK_VALUES = 64


def to_python(fmt):
    """The C format ``fmt`` as a Python %-format (length modifiers dropped)."""

    def repl(m):
        flags, width, prec, _length, conv = m.groups()
        if conv == "%":
            return "%%"
        if conv in "aA":  # hexadecimal floats have no % equivalent; %g is the closest reading
            conv = "g"
        return "%" + flags + (width or "") + (prec or "") + conv

    return _SPEC.sub(repl, fmt)


MAX_FIELD = 4096  # widest field and longest precision pyliggghts prints


def check_format(fmt, what="format"):
    """Refuse a format that C's printf would turn into garbage (``%.nang``, a ``*`` width) or
    into a field of gigabytes (``%.99999999999999999999g``): LIGGGHTS hands it to fprintf as it is."""
    if "%" in _SPEC.sub("", fmt):
        raise DeckError(f"Invalid {what} '{fmt}': not a C printf format")
    for m in _SPEC.finditer(fmt):
        flags, width, prec, _length, conv = m.groups()
        sizes = [width or "0", (prec or ".")[1:] or "0"]
        if "*" in sizes:
            raise DeckError(f"Invalid {what} '{fmt}': '*' widths are not supported")
        if any(int(size) > MAX_FIELD for size in sizes):
            raise DeckError(f"Invalid {what} '{fmt}': width and precision above {MAX_FIELD} are not supported")
        sample = {"s": "x", "c": 65}.get(conv, 1 if conv in "diouxX" else 1.0)
        try:
            to_python(m.group(0)) % (() if conv == "%" else (sample,))
        except (ValueError, TypeError, OverflowError):
            raise DeckError(f"Invalid {what} '{fmt}'") from None


def conversions(fmt):
    """The conversion characters of the C format ``fmt`` (``%%`` excluded), in order."""
    return [m.group(5) for m in _SPEC.finditer(fmt) if m.group(5) != "%"]


def cformat(fmt, *values):
    """``sprintf(fmt, values...)`` for one call."""
    return to_python(fmt) % values


def typed_column(column, integer):
    """A numpy column as the values C would print: int64 (C's truncating cast, as
    ``static_cast<int>``) or float64."""
    return column.astype("int64" if integer else "float64", copy=False)


# rows turned into Python values at a time: a whole 100 000-atom snapshot as Python objects would
# hold about 30 MB at once
BLOCK_ROWS = 4096


def format_rows(line_format, columns, nrows):
    """Format ``nrows`` rows; ``columns`` are numpy arrays or lists, one per column.

    ``line_format`` is the Python format of one whole row, newline included.
    Returns an iterator of text chunks (join or write them in order).
    """
    if nrows == 0:
        return
    ncols = len(columns)
    if ncols == 0:
        yield line_format * nrows
        return
    rows = max(1, CHUNK_VALUES // ncols)
    block = rows * max(1, BLOCK_ROWS // rows)
    full = line_format * rows
    for b0 in range(0, nrows, block):
        b1 = min(b0 + block, nrows)
        cols = [c[b0:b1].tolist() if hasattr(c, "tolist") else c[b0:b1] for c in columns]
        for start in range(0, b1 - b0, rows):
            stop = min(start + rows, b1 - b0)
            fmt = full if stop - start == rows else line_format * (stop - start)
            values = tuple(itertools.chain.from_iterable(zip(*(col[start:stop] for col in cols), strict=True)))
            pause_point()
            yield fmt % values




def inumeric(cmd, text):
    """``force->inumeric`` (see :mod:`pyliggghts.deck.numbers`), located at ``cmd``."""
    try:
        return numbers.inumeric(text)
    except DeckError as err:
        raise cmd.error(err.message) from None


def numeric(cmd, text):
    """``force->numeric`` (see :mod:`pyliggghts.deck.numbers`), located at ``cmd``."""
    try:
        return numbers.numeric(text)
    except DeckError as err:
        raise cmd.error(err.message) from None

