"""``$`` substitution, done when a line executes and before it is split into words.

LIGGGHTS' rules: ``$x`` (one character name), ``${name}`` and ``$(formula)`` are replaced outside
quotes; the replacement text is not scanned again.  ``$(formula:format)`` (current LAMMPS) formats
the immediate value with a C-style ``%e``/``%f``/``%g`` format instead of the default ``%.20g``.
"""

import re

from ..errors import DeckError

_FORMAT = re.compile(r"%[-+ 0#]*[0-9]*(\.[0-9]*)?[efgEFG]")


def format_immediate(value, fmt=None):
    if fmt is None:
        return "%.20g" % value  # noqa: UP031 -- C printf semantics
    if not _FORMAT.fullmatch(fmt):
        raise DeckError("Incorrect conversion in format string")
    if any(int(n) > 4096 for n in re.findall(r"\d+", fmt)):
        # C would print a field of that many characters; Python refuses or runs out of memory
        raise DeckError(f"Format {fmt}: width and precision above 4096 are not supported")
    return fmt % value  # noqa: UP031 -- C printf semantics


def substitute(text, variables, progress=None):
    """Expand ``$`` references in ``text`` outside quotes.

    ``variables`` provides ``retrieve(name)`` -> str or None and ``evaluate(formula)`` -> float.
    ``progress(line)`` is called after each substitution with the partly expanded line, which is
    what LIGGGHTS echoes.
    """
    if "$" not in text:
        return text
    out = []
    i = 0
    n = len(text)
    quote = None  # the quote we are inside: '"', "'" or '"""'
    while i < n:
        c = text[i]
        if quote is None and c == "$":
            if i + 1 < n and text[i + 1] == "{":
                end = text.find("}", i + 2)
                if end < 0:
                    raise DeckError("Invalid variable name")
                name = text[i + 2 : end]
                beyond = end + 1
                value = variables.retrieve(name)
            elif i + 1 < n and text[i + 1] == "(":
                depth = 0
                j = i + 2
                while j < n and not (text[j] == ")" and depth == 0):
                    if text[j] == "(":
                        depth += 1
                    elif text[j] == ")":
                        depth -= 1
                    j += 1
                if j >= n:
                    raise DeckError("Invalid immediate variable")
                formula = text[i + 2 : j]
                fmt = None
                colon = formula.rfind(":")
                if colon >= 0 and formula[colon + 1 : colon + 2] == "%":
                    formula, fmt = formula[:colon], formula[colon + 1 :]
                beyond = j + 1
                value = format_immediate(variables.evaluate(formula), fmt)
                name = formula
            else:
                name = text[i + 1 : i + 2]
                beyond = i + 2
                value = variables.retrieve(name) if name else None
            if value is None:
                raise DeckError(f"Substitution for illegal variable {name}")
            out.append(value)
            i = beyond
            if progress is not None:
                progress("".join(out) + text[i:])
            continue
        if quote is None:
            if text.startswith('"""', i):
                quote = '"""'
                out.append('"""')
                i += 3
                continue
            if c in "\"'":
                quote = c
        elif quote == '"""':
            if text.startswith('"""', i):
                quote = None
                out.append('"""')
                i += 3
                continue
        elif c == quote:
            quote = None
        out.append(c)
        i += 1
    return "".join(out)
