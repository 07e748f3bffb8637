"""Numbers in deck words, read the way LIGGGHTS' ``Force::numeric`` and ``Force::inumeric`` read them.

LIGGGHTS first checks the characters of the word (a float may hold digits, signs, '.', 'e' and 'E';
an integer digits and signs; a trailing '\\r' is dropped) and then hands it to C's ``atof`` /
``atoi``, which read the longest leading number and ignore the rest: ``-.e-5`` is 0 and
``0.04e`` is 0.04, while ``nan``, ``inf``, ``0x10`` and ``1_0`` are refused.

Where LIGGGHTS goes on with a value it cannot represent, pyliggghts refuses it: a float that
overflows to infinity (``1e999``) and an integer outside the range of the C type that LIGGGHTS
stores it in (``atoi`` of ``99999999999999999999`` is undefined in C) end the deck with an error.
"""

import math
import re

from ..errors import DeckError

FLOAT_MESSAGE = "Expected floating point parameter in input script or data file"
INT_MESSAGE = "Expected integer parameter in input script or data file"

_FLOAT_CHARS = re.compile(r"[0-9eE.+\-]*\r?")
_INT_CHARS = re.compile(r"[0-9+\-]*\r?")
INT_WORD = _INT_CHARS  # the characters Force::inumeric lets through
_ATOF = re.compile(r"\s*([+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?)")
_ATOI = re.compile(r"\s*([+-]?\d+)")

INT_MAX = 2**31 - 1  # LIGGGHTS' int
BIGINT_MAX = 2**63 - 1  # LIGGGHTS' bigint (step counts)


def atof(text):
    """C's ``atof``: the leading number of ``text``, 0.0 when there is none."""
    m = _ATOF.match(text)
    return float(m.group(1)) if m else 0.0


def atoi(text):
    """C's ``atoi``/``atol``: the leading integer of ``text``, 0 when there is none."""
    m = _ATOI.match(text)
    return int(m.group(1)) if m else 0


def numeric(word, what=None):
    """``force->numeric``: a finite float, or a DeckError (located by the command that runs)."""
    if not _FLOAT_CHARS.fullmatch(word):
        raise DeckError(FLOAT_MESSAGE)
    value = atof(word)
    if not math.isfinite(value):
        raise DeckError(f"Floating point parameter {word} is out of range"
                        + (f" for {what}" if what else ""))
    return value


def inumeric(word, lo=-INT_MAX - 1, hi=INT_MAX):
    """``force->inumeric``: an integer within [lo, hi] (a C int by default), or a DeckError."""
    if not _INT_CHARS.fullmatch(word):
        raise DeckError(INT_MESSAGE)
    value = atoi(word)
    if not lo <= value <= hi:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value


def bnumeric(word):
    """``force->bnumeric``: a 64-bit integer (LIGGGHTS' bigint), or a DeckError."""
    return inumeric(word, -BIGINT_MAX - 1, BIGINT_MAX)


_STEP_START = re.compile(r"\s*[+-]?\d")


def steps(word):
    """A step count as ``run`` and ``reset_timestep`` read it: LIGGGHTS' ``ATOBIGINT`` (C's
    ``atoll``: ``run 2000.5`` runs 2000 steps); a word that is no number at all, which ``atoll``
    would read as 0, is refused, and so is one beyond a bigint."""
    if not _FLOAT_CHARS.fullmatch(word) or not _STEP_START.match(word):
        raise DeckError(INT_MESSAGE)
    value = atoi(word)
    if abs(value) > BIGINT_MAX:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value
