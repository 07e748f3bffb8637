"""Numbers in deck words, read the way LIGGGHTS' ``Force::numeric`` and ``Force::inumeric`` read them.

LIGGGHTS first checks the characters of the word (a float may hold digits, signs, '.', 'e' and 'E';
an integer digits and signs; a trailing '\\r' is dropped) and then hands it to C's ``atof`` /
``atoi``, which read the longest leading number and ignore the rest: ``-.e-5`` is 0 and
``0.04e`` is 0.04, while ``nan``, ``inf``, ``0x10`` and ``1_0`` are refused.

Where LIGGGHTS goes on with a value it cannot represent, pyliggghts refuses it: a float that
overflows to infinity (``1e999``) and an integer outside the range of the C type that LIGGGHTS
stores it in (``atoi`` of ``99999999999999999999`` is undefined in C) end the deck with an error.

The words are read through the lark grammar of values (``grammar/values.lark``, ``deck/values.py``):
the grammar checks the characters and finds the leading number, its Transformer gives the value;
this module adds the ranges and LIGGGHTS' messages.
"""

import math

from lark.exceptions import LarkError

from ..errors import DeckError
from .values import read

FLOAT_MESSAGE = "Expected floating point parameter in input script or data file"
INT_MESSAGE = "Expected integer parameter in input script or data file"

INT_MAX = 2**31 - 1  # LIGGGHTS' int
BIGINT_MAX = 2**63 - 1  # LIGGGHTS' bigint (step counts)


def atof(text):
    """C's ``atof``: the leading number of ``text``, 0.0 when there is none."""
    return read(text, "atof_text")


def atoi(text):
    """C's ``atoi``/``atol``: the leading integer of ``text``, 0 when there is none."""
    return read(text, "atoi_text")


def int_word(word):
    """The value of ``word`` as ``Force::inumeric`` reads it, before any range, or ``None`` when
    its characters are not an integer's (digits and signs)."""
    try:
        return read(word, "int_word")
    except LarkError:
        return None


def numeric(word, what=None):
    """``force->numeric``: a finite float, or a DeckError (located by the command that runs)."""
    try:
        value = read(word, "float_word")
    except LarkError:
        raise DeckError(FLOAT_MESSAGE) from None
    if not math.isfinite(value):
        raise DeckError(f"Floating point parameter {word} is out of range"
                        + (f" for {what}" if what else ""))
    return value


def inumeric(word, lo=-INT_MAX - 1, hi=INT_MAX):
    """``force->inumeric``: an integer within [lo, hi] (a C int by default), or a DeckError."""
    try:
        value = read(word, "int_word")
    except LarkError:
        raise DeckError(INT_MESSAGE) from None
    if not lo <= value <= hi:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value


def bnumeric(word):
    """``force->bnumeric``: a 64-bit integer (LIGGGHTS' bigint), or a DeckError."""
    return inumeric(word, -BIGINT_MAX - 1, BIGINT_MAX)


def steps(word):
    """A step count as ``run`` and ``reset_timestep`` read it: LIGGGHTS' ``ATOBIGINT`` (C's
    ``atoll``: ``run 2000.5`` runs 2000 steps); a word that is no number at all, which ``atoll``
    would read as 0, is refused, and so is one beyond a bigint."""
    try:
        value = read(word, "steps_word")
    except LarkError:
        raise DeckError(INT_MESSAGE) from None
    if abs(value) > BIGINT_MAX:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value
