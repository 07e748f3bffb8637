"""The typed values of deck words, read through ``grammar/values.lark``.

Each start rule of the grammar is one of LIGGGHTS' readers (``float_word``: ``Force::numeric``,
``int_word``: ``Force::inumeric``, ``steps_word``: ``ATOBIGINT``, ``atof_text``/``atoi_text``:
C's ``atof``/``atoi``, ``reference``: ``v_name``, ``c_ID[i]``, ``f_ID[i]``, ``var_name``: the
``v_name`` of a command that takes a variable only); ``ValueTransformer`` runs inside the LALR
parser and turns the parse into a Python float, int, ``Ref`` or variable name.
``read(word, start)`` returns that value, or raises ``lark.exceptions.LarkError`` for a word the
rule refuses; deck/numbers.py turns that into LIGGGHTS' message.

A deck repeats its words (``0``, ``1``, ``1e-3``, the same IDs), so the values of the words read
so far are kept; a value is immutable (a number or a ``Ref``), so handing it out again is safe.
"""

from typing import NamedTuple

import lark

from .grammar import VALUE_RULES, values_parser


class Ref(NamedTuple):
    """A reference word: ``kind`` ``"v"``, ``"c"`` or ``"f"``; ``name`` the text between ``x_`` and
    the first ``[``; ``index`` the number in the brackets (C's ``atoi``), ``None`` without brackets;
    ``word`` the word itself, as LIGGGHTS writes it back (a file's column titles)."""

    kind: str
    name: str
    index: int | None = None
    word: str = ""


class ValueTransformer(lark.Transformer):
    """A parse of ``values.lark`` into its Python value (applied by the LALR parser as it reduces)."""

    @staticmethod
    def FLOAT(token):  # noqa: N802 -- lark calls a terminal's callback by the terminal's name
        return float(token)

    @staticmethod
    def INT(token):  # noqa: N802
        return int(token)

    TEXT_FLOAT = FLOAT
    TEXT_INT = INT

    @staticmethod
    def number(children):
        return children[0]

    @staticmethod
    def float_zero(children):
        return 0.0

    @staticmethod
    def int_zero(children):
        return 0

    @staticmethod
    def atof_text(children):
        return children[-1]

    atoi_text = atof_text

    @staticmethod
    def reference(children):
        kind = str(children[0])[0]
        name, index = "", None
        for tok in children[1:]:
            if tok.type == "REF_NAME":
                name = str(tok)
            else:
                index = read(str(tok)[1:-1], "atoi_text")
        return Ref(kind, name, index, "".join(children))

    @staticmethod
    def var_name(children):
        return str(children[1]) if len(children) > 1 else ""


_SEEN = {start: {} for start in VALUE_RULES}
_REFUSED = object()
_KEEP = 100_000  # words kept per rule; a deck has far fewer distinct ones


def read(word, start):
    """The value of ``word`` under the grammar's rule ``start``; a ``LarkError`` if it refuses it."""
    seen = _SEEN[start]
    value = seen.get(word)
    if value is None:
        try:
            value = values_parser().parse(word, start=start)
        except lark.exceptions.LarkError:
            value = _REFUSED
        if len(seen) < _KEEP:
            seen[word] = value
    if value is _REFUSED:
        raise lark.exceptions.LarkError(f"{word!r} is not a {start}")
    return value


def reference(word):
    """``word`` as a ``Ref`` (``v_name``, ``c_ID``, ``c_ID[i]``, ``f_ID``, ``f_ID[i]``), or ``None`` when it is
    no reference (another prefix, or text after the closing bracket)."""
    try:
        return read(word, "reference")
    except lark.exceptions.LarkError:
        return None


def var_name(word):
    """The name in ``v_name`` (all the text after ``v_``, as LIGGGHTS takes it), or ``None`` when
    ``word`` does not start with ``v_``."""
    try:
        return read(word, "var_name")
    except lark.exceptions.LarkError:
        return None
