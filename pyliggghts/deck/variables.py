"""The variable table: LIGGGHTS' ``variable`` command, ``next`` and retrieval for ``$`` and ``v_``."""

import os
import re

from ..errors import DeckError
from .signature import Arg, Choice, Messages, Signature, Variants, Word

ILLEGAL = "Illegal variable command"
_NAME = re.compile(r"[A-Za-z0-9_]*\Z")
# styles whose second definition is silently ignored (the value set first, e.g. by -var, wins)
KEEP_FIRST = {"index", "loop", "world", "universe", "uloop", "file", "atomfile"}
# styles that may be redefined, as long as the style stays the same
REDEFINABLE = {"string", "getenv", "equal", "atom", "format"}


def _style(style, *values, rest=None, doc=""):
    """The words of one variable style, each wrong count LIGGGHTS' 'Illegal variable command'."""
    args = (Arg("name", Word(), doc="letters, digits and _"), Arg("style", Choice(style), doc=doc)) + values
    return Signature("variable", args=args, rest=rest, most=None if rest else len(args),
                     messages=Messages.wrong_count(ILLEGAL))


def _listed(name, doc, missing=ILLEGAL):
    return Arg(name, Word(), attr="values", missing=missing, doc=doc)


# Variable::set: the style chooses the words after the name; the values are read once the
# table shows whether the variable exists (a second index or loop definition is ignored whole)
VARIABLE = Variants("variable", at=1, missing=ILLEGAL, unknown=ILLEGAL, head=(Arg("name", Word()),), table={
    "delete": _style("delete", doc="removes the variable"),
    "index": _style("index", rest=_listed("value", "one value after another, by next")),
    "loop": _style("loop", rest=_listed("N", "N, or N1 N2, then pad", missing=None)),
    "world": _style("world", rest=_listed("value", "one per partition")),
    "universe": _style("universe", rest=_listed("value", "one value after another, by next")),
    "uloop": _style("uloop", rest=_listed("N", "N, then pad")),
    "string": _style("string", Arg("value", Word())),
    "getenv": _style("getenv", Arg("value", Word(), doc="the name of an environment variable")),
    "file": _style("file", rest=_listed("file", "one value per non-blank line")),
    "atomfile": _style("atomfile", rest=_listed("file", "refused: no values can be read")),
    "format": _style("format", Arg("variable", Word(), doc="an equal-style variable"), Arg("format", Word())),
    "equal": _style("equal", Arg("formula", Word())),
    "atom": _style("atom", Arg("formula", Word())),
})


def _values(params):
    """The words after the style, as a list."""
    if hasattr(params, "values"):
        return list(params.values)
    return [getattr(params, a.key) for a in VARIABLE.table[params.variant].args[2:]]


class Variable:
    __slots__ = ("name", "style", "values", "which", "num", "pad", "reader")

    def __init__(self, name, style, values, num=None, which=0, pad=0, reader=None):
        self.name = name
        self.style = style
        self.values = list(values)
        self.num = len(self.values) if num is None else num
        self.which = which
        self.pad = pad
        self.reader = reader


class FileReader:
    """Reads the values of a file-style variable one non-blank line at a time."""

    def __init__(self, path):
        try:
            with open(path, encoding="utf-8", errors="surrogateescape") as fh:
                self.lines = fh.read().split("\n")
        except (OSError, ValueError):  # ValueError: a NUL in the name
            raise DeckError(f"Cannot open file variable file {path}") from None
        self.pos = 0

    def read_scalar(self):
        while self.pos < len(self.lines):
            text = self.lines[self.pos].split("#", 1)[0]
            self.pos += 1
            words = text.split()
            if words:
                # LIGGGHTS keeps the leading blanks of the line in front of the first word
                return text[: text.index(words[0]) + len(words[0])]
        return None


def _inumeric(text):
    """LIGGGHTS' force->inumeric: an integer or an error naming the text."""
    if not re.fullmatch(r"[+-]?[0-9]+", text):
        raise DeckError(f"Expected integer parameter instead of '{text}' in input script or data file")
    return int(text)


class Variables:
    """All variables of one interpreter, in definition order."""

    def __init__(self):
        self.table = {}
        self.evaluator = None  # set by the interpreter: evaluates equal-style formulas
        self._evaluating = []  # names of equal-style variables being evaluated (cycle check)
        self.notify = None  # message(text) of the interpreter, for what next prints
        self._universe_next = 1  # LIGGGHTS' shared counter file for universe/uloop variables

    # ---- the variable command -----------------------------------------------------------
    def set(self, args):
        params = VARIABLE.parse(args)
        name, style = params.name, params.variant
        rest = _values(params)
        existing = self.table.get(name)
        if style == "delete":
            self.table.pop(name, None)
            return
        if style in KEEP_FIRST:
            if existing is not None:
                return
        elif existing is not None:  # REDEFINABLE
            if existing.style != style:
                raise DeckError("Cannot redefine variable as a different style")
            del self.table[name]
        if not _NAME.match(name):
            raise DeckError("Variable name must be alphanumeric or underscore characters")

        if style in ("universe", "uloop"):
            self._universe_next = 1  # LIGGGHTS rewrites its counter file with the partition count
        if style in ("index", "universe"):
            var = Variable(name, style, rest)
        elif style == "world":
            if len(rest) != 1:  # one partition
                raise DeckError("World variable count doesn't match # of partitions")
            var = Variable(name, style, rest)
        elif style == "loop":
            var = self._loop(name, rest)
        elif style == "uloop":
            if len(rest) not in (1, 2) or (len(rest) == 2 and rest[1] != "pad"):
                raise DeckError(ILLEGAL)
            n = _inumeric(rest[0])
            if n < 1:
                raise DeckError("Universe/uloop variable count < # of partitions")
            var = Variable(name, "uloop", [], num=n, pad=len(str(n)) if len(rest) == 2 else 0)
        elif style == "file":
            if len(rest) != 1:
                raise DeckError(ILLEGAL)
            reader = FileReader(rest[0])
            value = reader.read_scalar()
            if value is None:
                raise DeckError("File variable could not read value")
            var = Variable(name, style, [value], reader=reader)
        elif style == "atomfile":
            raise DeckError("Atomfile variable could not read values")
        else:  # string getenv equal atom format
            var = Variable(name, style, rest)
        self.table[name] = var

    def _loop(self, name, rest):
        pad = len(rest) >= 2 and rest[-1] == "pad"
        nums = rest[:-1] if pad else rest
        if len(nums) == 1:
            first, last = 1, _inumeric(nums[0])
            if last <= 0:
                raise DeckError(ILLEGAL)
        elif len(nums) == 2:
            first, last = _inumeric(nums[0]), _inumeric(nums[1])
            if first > last or last < 0:
                raise DeckError(ILLEGAL)
        else:
            raise DeckError(ILLEGAL)
        return Variable(name, "loop", [], num=last, which=first - 1, pad=len(str(last)) if pad else 0)

    def set_index(self, name, values):
        """``-var NAME VALUE...`` on the command line: an index variable the deck cannot redefine."""
        self.set([name, "index", *values])

    # ---- next -------------------------------------------------------------------------------
    def next(self, names):
        """Advance the variables; return True if one of them ran out (it is then deleted)."""
        if not names:
            raise DeckError("Illegal next command")
        for n in names:
            if n not in self.table:
                raise DeckError("Invalid variable in next command")
        style0 = self.table[names[0]].style
        partitioned = {"universe", "uloop"}  # these two may be mixed in one next command
        for n in names:
            style = self.table[n].style
            if style != style0 and not (style in partitioned and style0 in partitioned):
                raise DeckError("All variables in next command must be same style")
        if style0 in ("string", "equal", "world", "getenv", "atom", "format"):
            raise DeckError("Invalid variable style with next command")
        exhausted = False
        if style0 in ("universe", "uloop"):
            # one partition takes the next free index from the shared counter, and says so
            index = self._universe_next
            self._universe_next += 1
            if self.notify is not None:
                self.notify(f"Increment via next: value {index + 1} on partition 0")
            for n in names:
                var = self.table[n]
                var.which = index
                if var.which >= var.num:
                    exhausted = True
                    del self.table[n]
            return exhausted
        for n in names:
            var = self.table[n]
            if var.style == "file":
                value = var.reader.read_scalar()
                if value is None:
                    exhausted = True
                    del self.table[n]
                else:
                    var.values[0] = value
            else:
                var.which += 1
                if var.which >= var.num:
                    exhausted = True
                    del self.table[n]
        return exhausted

    # ---- retrieval --------------------------------------------------------------------------
    def retrieve(self, name):
        """The text of a variable as ``$name`` inserts it, or None (undefined, exhausted, atom)."""
        var = self.table.get(name)
        if var is None or var.which >= var.num:
            return None
        style = var.style
        if style in ("index", "world", "universe", "string", "file"):
            return var.values[var.which]
        if style in ("loop", "uloop"):
            return f"{var.which + 1:0{var.pad}d}" if var.pad else str(var.which + 1)
        if style == "equal":
            return "%.15g" % self.compute_equal(name)  # noqa: UP031 -- C printf semantics
        if style == "getenv":
            return os.environ.get(var.values[0], "")
        if style == "format":
            return self._format(var)
        return None  # atom

    def compute_equal(self, name):
        var = self.table[name]
        if name in self._evaluating:
            raise DeckError("Variable has circular dependency")
        self._evaluating.append(name)
        try:
            return self.evaluator.evaluate(var.values[0])
        finally:
            self._evaluating.pop()

    def _format(self, var):
        from .substitute import format_immediate

        target = self.table.get(var.values[0])
        if target is None or target.style != "equal":
            raise DeckError(f"Variable {var.name}: format variable {var.values[0]} has incompatible style")
        return format_immediate(self.compute_equal(var.values[0]), var.values[1])

    def retrieve_for_formula(self, name):
        """``v_name`` inside a formula: the retrieved text, read back as a number by the caller."""
        var = self.table.get(name)
        if var is None:
            raise DeckError("Invalid variable name in variable formula")
        if var.style == "atom":
            raise DeckError("Atom-style variable in equal-style variable formula")
        text = self.retrieve(name)
        if text is None:
            raise DeckError("Invalid variable evaluation in variable formula")
        return text

    def value(self, name):
        """Float value of a variable (equal-style evaluated, others read as numbers)."""
        from .expression import atof

        return atof(self.retrieve_for_formula(name))

    def __contains__(self, name):
        return name in self.table

    def __getitem__(self, name):
        return self.table[name]
