"""Logical lines of a deck: reading, comment stripping and word splitting.

LIGGGHTS reads a line, joins it with the next one while it ends in ``&``, strips the ``#`` comment
(outside quotes), substitutes variables and only then splits the result into words.  Reading and
splitting live here; substitution is in :mod:`pyliggghts.deck.substitute`.
"""

import lark

from ..errors import DeckError
from .grammar import deck_parser


class Source:
    """One open deck file (or stdin text), read line by line like LIGGGHTS' ``fgets`` loop."""

    def __init__(self, name, text):
        self.name = name
        lines = text.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        self.lines = lines
        self.pos = 0  # index of the next physical line

    @classmethod
    def open(cls, path, missing="Cannot open input script {}"):
        try:
            with open(path, encoding="utf-8", errors="surrogateescape") as fh:
                text = fh.read()
        except (OSError, ValueError):  # ValueError: a NUL in the name
            raise DeckError(missing.format(path)) from None
        return cls(path, text)

    def rewind(self):
        self.pos = 0

    def next_logical(self):
        """Return ``(text, first_line_number)`` of the next logical line, or None at end of file.

        Trailing whitespace is dropped; a line ending in ``&`` is joined with the next line (the
        ``&`` itself is removed, the text before it is kept as is).  A line that opens a triple
        quote (an odd number of ``\"\"\"``) continues up to the line that closes it, joined with
        newlines, as in current LAMMPS.
        """
        if self.pos >= len(self.lines):
            return None
        first = self.pos + 1
        text = ""
        while True:
            if self.pos >= len(self.lines):
                # the last line ended in &: nothing left to continue with
                raise DeckError("Unexpected end of input script after '&' continuation", self.name, first)
            raw = self.lines[self.pos]
            self.pos += 1
            stripped = raw.rstrip(" \t\n\v\f\r")
            if stripped.endswith("&"):
                text += stripped[:-1]
                continue
            text += stripped
            if text.count('"""') % 2 == 1 and self.pos < len(self.lines):
                text += "\n"
                continue
            break
        return text, first


def strip_comment(text):
    """Drop the ``#`` comment of a logical line; a ``#`` inside quotes is kept."""
    if "#" not in text:
        return text
    tree = deck_parser().parse(text, start="strip")
    return "".join(tok for tok in tree.children if tok.type != "COMMENT")


def split_words(text):
    """Split an expanded line into words; quotes group words and are removed.

    Raises DeckError with LIGGGHTS' wording on an unbalanced quote or a closing quote glued to
    the next word.
    """
    try:
        tree = deck_parser().parse(text, start="words")
    except lark.exceptions.UnexpectedCharacters:
        raise DeckError("Unbalanced quotes in input line") from None
    except lark.exceptions.UnexpectedToken as err:
        if err.token.type == "OPEN_QUOTE":
            raise DeckError("Unbalanced quotes in input line") from None
        raise DeckError("Input line quote not followed by whitespace") from None
    except lark.exceptions.UnexpectedInput:
        raise DeckError("Unbalanced quotes in input line") from None
    words = []
    for node in tree.children:
        tok = node.children[0]
        if node.data == "triple":
            words.append(str(tok)[3:-3])
        elif node.data in ("double", "single"):
            words.append(str(tok)[1:-1])
        else:
            words.append(str(tok))
    return words
