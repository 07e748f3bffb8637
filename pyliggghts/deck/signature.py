"""Signatures: what a command or style takes after its name, declared once, next to its code.

A signature lists the positional arguments and the keyword groups (a keyword and its values), each
with a type (``Float``, ``Int``, ``BigInt``, ``Word``, ``Choice``, ``ID``, ``GroupID``,
``StyleName``, ``File``, ``VarRef``), a default and a range.  ``parse`` turns the words of one
substituted deck line into a ``Params`` object with one attribute per argument and keyword::

    SIGNATURE = Signature("fix multicontact/halfspace", keywords=(
        Keyword("geometric_prefactor", Float(gt=0.0), default=1.125),
        Keyword("contact_property_cutOff", Float(gt=0.0), default=None),
        Keyword("max_penetration_ratio", Float(ge=0.0, le=1.0), default=1.0)))

    SIGNATURE.parse(("geometric_prefactor", "1.125"), cmd, error).max_penetration_ratio  # 1.0

Numbers go through ``deck/numbers.py`` (LIGGGHTS' ``Force::numeric``/``inumeric``/``bnumeric``),
references (``v_name``) through ``deck/values.py``: both read the word with ``grammar/values.lark``.
The messages are LIGGGHTS': the signature holds the wording of a missing value, an unknown keyword
and a count of words that is wrong; a range gives ``name > 0 required`` unless it names its own.
The words were split by the deck grammar (``grammar/liggghts.lark``); a signature walks them once,
with tables built when the style's module is imported, so a line costs microseconds.

An unknown keyword keeps LIGGGHTS' message and carries a note naming the keywords the style does
take, which the command line prints on the line after the error.
"""

from dataclasses import dataclass
from types import SimpleNamespace

from ..errors import DeckError
from . import numbers
from .values import var_name

_MISSING = object()


def _fmt(value):
    """A bound as LIGGGHTS' messages write it: ``0``, ``1``, ``0.5``."""
    return f"{value:g}" if isinstance(value, float) else str(value)


# ---- value types ---------------------------------------------------------------------------------

class Value:
    """One word of a deck line read into a Python value.  ``missing``: the message when the line
    ends before this value (default: the keyword's); ``when_missing(text)`` sets it."""

    meta = "word"
    missing = None

    def when_missing(self, text):
        self.missing = text
        return self

    def read(self, word):
        return word

    def describe(self):
        return self.meta


class Number(Value):
    """A number with an optional range: ``gt``/``ge`` below, ``lt``/``le`` above.

    ``message``, when given, is the whole wording of a value out of range (``{name}`` is the
    argument's name); otherwise it is ``lo <= name <= hi required`` and its one-sided forms.
    """

    reader = None

    def __init__(self, gt=None, ge=None, lt=None, le=None, message=None):
        self.gt, self.ge, self.lt, self.le, self.message = gt, ge, lt, le, message

    def read(self, word):
        return type(self).reader(word)

    def in_range(self, value):
        return not ((self.gt is not None and value <= self.gt) or (self.ge is not None and value < self.ge)
                    or (self.lt is not None and value >= self.lt) or (self.le is not None and value > self.le))

    def range_text(self, name):
        """``0 <= name <= 1``, ``name > 0``, ``name <= 1``: how LIGGGHTS' messages write a range."""
        low = (f"{_fmt(self.gt)} < " if self.gt is not None
               else f"{_fmt(self.ge)} <= " if self.ge is not None else "")
        high = (f" < {_fmt(self.lt)}" if self.lt is not None
                else f" <= {_fmt(self.le)}" if self.le is not None else "")
        if low and not high:
            return f"{name} > {_fmt(self.gt)}" if self.gt is not None else f"{name} >= {_fmt(self.ge)}"
        return f"{low}{name}{high}"

    def range_message(self, name):
        if self.message is not None:
            return self.message.format(name=name)
        return f"{self.range_text(name)} required"

    def describe(self):
        if self.gt is None and self.ge is None and self.lt is None and self.le is None:
            return self.meta
        return f"{self.meta}, {self.range_text('x')}"


class Float(Number):
    meta = "float"
    reader = staticmethod(numbers.numeric)


class Int(Number):
    meta = "int"
    reader = staticmethod(numbers.inumeric)


class BigInt(Number):
    meta = "bigint"
    reader = staticmethod(numbers.bnumeric)


class Steps(Number):
    """A step count (``run N``, ``reset_timestep N``), read as LIGGGHTS' ``ATOBIGINT`` reads it."""
    meta = "steps"
    reader = staticmethod(numbers.steps)


class Word(Value):
    meta = "word"


class ID(Word):
    """The ID of a fix, compute, dump or region; LIGGGHTS allows letters, digits and '_'."""
    meta = "ID"


class GroupID(Word):
    meta = "group-ID"


class StyleName(Word):
    meta = "style"


class File(Word):
    meta = "file"


class VarRef(Value):
    """``v_name``: a reference to a variable (the grammar's ``var_name`` rule); the value is the
    variable's name."""

    meta = "v_name"

    def __init__(self, message=None):
        self.message = message

    def read(self, word):
        name = var_name(word)
        if not name:
            raise DeckError(self.message or f"Expected a variable reference (v_name), got {word}")
        return name


class Choice(Value):
    """One word of a fixed set; ``message`` when another word comes (``{word}``, ``{choices}``,
    ``{keyword}``: the keyword or argument it belongs to)."""

    def __init__(self, *words, message=None):
        self.words = words
        self.message = message

    @property
    def meta(self):
        return "|".join(self.words)

    def read(self, word, name=""):
        if word not in self.words:
            raise DeckError((self.message or "expecting one of {choices}, got '{word}'")
                            .format(word=word, choices=", ".join(self.words), keyword=name))
        return word


YES_NO = Choice("yes", "no")


class Plain(str):
    """A message LIGGGHTS raises with ``error->all`` alone, without the style's prefix
    (``Illegal fix property/global command, not enough arguments``)."""

    def format(self, *args, **kwargs):
        return Plain(str.format(self, *args, **kwargs))


def _raise(error, text):
    return DeckError(text) if isinstance(text, Plain) else error(text)


# ---- arguments and keywords -------------------------------------------------------------------------

@dataclass(frozen=True)
class Arg:
    """A positional argument; ``attr`` is its attribute in the parsed object (default: name)."""

    name: str
    type: Value = Word()
    doc: str = ""
    attr: str = None
    missing: str = None  # the message when the line ends before it (default: Messages.too_few)

    @property
    def key(self):
        return self.attr or self.name


@dataclass(frozen=True)
class Keyword:
    """A keyword and the values after it.

    ``values``: one Value, a tuple of them (``scale type ratio``), or ``()`` for a keyword alone
    (then the attribute is True when it is there); with ``rest``, the words after them, which no
    other keyword may follow, come as one more value, a tuple of words.  ``values`` may also be a
    function ``values(params, tail)`` of what the line read so far and of the words after the
    keyword: it returns the tuple of Values (a count that depends on them: ``meshes id1 id2``
    after ``n_meshes 2``), or a message when the keyword may not come here; its values are then
    read one by one, a missing one reported with its own message.  ``repeat``: ``"last"`` keeps the last
    occurrence, ``"list"`` keeps all of them, in deck order (the attribute is then a list).
    """

    name: str
    values: object = Word()
    default: object = None
    doc: str = ""
    attr: str = None
    repeat: str = "last"
    meta: tuple = ()
    rest: bool = False  # the keyword takes every word after its values too (``run every N cmd ...``)
    requires: tuple = ()  # (keyword, message): the keyword must have come before this one
    missing: str = None  # the message when the line lacks its values (default: Messages.missing)

    @property
    def key(self):
        return self.attr or self.name

    @property
    def types(self):
        if callable(self.values) and not isinstance(self.values, Value):
            return ()
        return self.values if isinstance(self.values, tuple) else (self.values,)

    @property
    def dependent(self):
        return callable(self.values) and not isinstance(self.values, Value)

    def initial(self):
        if self.repeat == "list":
            return []
        return False if not self.types and not self.dependent else self.default

    def describe(self):
        """The values' types; several values are named by their metas (``dx: float; ...``)."""
        if self.dependent:
            return " ".join(self.meta)
        types = [t.describe() for t in self.types]
        if len(types) > 1 and len(self.meta) == len(types):
            return "; ".join(f"{m}: {t}" if m != t else m for m, t in zip(self.meta, types, strict=True))
        return "; ".join(types)

    def metas(self):
        return self.meta or tuple(t.describe().split(",")[0] for t in self.types)


class Params(SimpleNamespace):
    """The parsed arguments of one line: one attribute per argument and keyword; ``given``, the
    keywords the line named, and ``sequence``, (keyword, value) in the line's order (for keywords
    whose order acts, as ``move``/``rotate``/``scale`` of a mesh)."""


@dataclass(frozen=True)
class Messages:
    """LIGGGHTS' wording for the ways a line's shape is wrong (``{keyword}``, ``{word}`` fill in).

    ``too_few``: fewer words than the positional arguments; ``missing``: a keyword without all
    its values; ``unknown``: a word where a keyword should be, or a keyword out of order;
    ``too_many``: more words than ``Signature(most=…)`` allows, counted before any is read.
    ``unknown`` may be a function of the word (a message with hints).
    """

    too_few: str = "not enough arguments"
    missing: str = "not enough arguments for keyword '{keyword}'"
    unknown: str = "unknown keyword or wrong keyword order: {word}"
    too_many: str = "too many arguments"

    @classmethod
    def wrong_count(cls, text):
        """One message for too few and too many words (LIGGGHTS' 'Illegal <name> command')."""
        return cls(too_few=text, too_many=text)


class Signature:
    """The syntax of one command or style: positional ``args``, then ``keywords``.

    ``order``: ``"any"`` (the keywords in any order) or ``"fixed"`` (each at most once, in the
    declared order, as LIGGGHTS reads ``model … tangential …``).  ``syntax`` is the line that
    ``--help-style`` prints first.
    """

    def __init__(self, name, args=(), keywords=(), order="any", messages=Messages(), syntax=None, refused=(),
                 rest=None, most=None, sequential=False, stop_short=False, series=None, loose=None):
        self.name = name
        # loose: an Arg that every word which is none of the keywords is read as, wherever it
        # comes among them (dump mesh/vtk's mesh IDs and properties around 'output')
        self.loose = loose
        # series: an Arg read again and again after the positional ones, while its type accepts
        # the word (fix ave/time's values c_ID, f_ID[2], v_name before its keywords)
        self.series = series
        # stop_short: read as the first part of a Chain, a keyword whose values the line lacks
        # ends this part (the next part reports it) instead of being an error
        self.stop_short = stop_short
        # sequential: the positional words are read one by one, a missing one reported when its
        # turn comes (as fix mesh/surface reads 'file' before it counts); else counted first
        self.sequential = sequential
        self.most = most
        self.args = tuple(args)
        self.rest = rest  # an Arg: every word after the positional ones, each of its type (no keywords)
        self.keywords = tuple(keywords)
        self.by_name = {k.name: i for i, k in enumerate(self.keywords)}
        self.order = order
        self.messages = messages
        self.syntax = syntax
        self.refused = tuple(refused)  # LIGGGHTS' keywords of this style that pyliggghts lacks

    def parse_partial(self, words, cmd=None, error=None):
        """Params of the words up to the first that is none of the keywords (or, ``stop_short``,
        a keyword whose values the line lacks), and the number of words read: the rest is another
        part's."""
        try:
            return self._parse(tuple(words), error or DeckError, partial=True)
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) if cmd is not None else err from None

    def parse(self, words, cmd=None, error=None, counted=None):
        """The Params of ``words`` (the words after the style name), or a DeckError located at
        ``cmd``'s line; ``error(text)`` makes the style's error (its prefix) from a message.
        ``counted()``, when given, runs once the count of words passed, before any is read: the
        checks of the state that LIGGGHTS makes there (``create_box`` after a box)."""
        try:
            return self._parse(tuple(words), error or DeckError, counted)[0]
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) if cmd is not None else err from None

    def _parse(self, words, error, counted=None, partial=False):
        if self.sequential:
            for k, arg in enumerate(self.args[:len(words)]):
                self._value(arg.name, arg.type, words[k], error)
        if len(words) < len(self.args):
            raise _raise(error, self.args[len(words)].missing or self.messages.too_few)
        if self.most is not None and len(words) > self.most:
            raise _raise(error, self.messages.too_many)
        if counted is not None:
            counted()
        out = Params(given=[], sequence=[])
        for arg, word in zip(self.args, words, strict=False):
            setattr(out, arg.key, self._value(arg.name, arg.type, word, error))
        if self.rest is not None:
            tail = words[len(self.args):]
            if not tail and self.rest.missing:
                raise _raise(error, self.rest.missing)
            setattr(out, self.rest.key, [self._value(self.rest.name, self.rest.type, w, error) for w in tail])
            return out, len(words)
        for k in self.keywords:
            setattr(out, k.key, k.initial())
        if self.loose is not None:
            setattr(out, self.loose.key, [])
        i, last = len(self.args), -1
        if self.series is not None:
            start = i
            while i < len(words) and self.series.type.accepts(words[i]):
                i += 1
            setattr(out, self.series.key, [self._value(self.series.name, self.series.type, w, error)
                                           for w in words[start:i]])
        while i < len(words):
            word = words[i]
            index = self.by_name.get(word)
            if index is None and word in self.refused:
                raise self.unknown(word, error, f"{word} is a LIGGGHTS keyword of {self.name} that pyliggghts "
                                                "does not support yet")
            if index is None and self.loose is not None:
                getattr(out, self.loose.key).append(self._value(self.loose.name, self.loose.type, word, error))
                i += 1
                continue
            if index is None or (self.order == "fixed" and index <= last):
                if partial:
                    break
                raise self.unknown(word, error)
            k = self.keywords[index]
            if partial and self.stop_short and not k.dependent and i + 1 + len(k.types) > len(words):
                break
            if k.requires and k.requires[0] not in out.given:
                raise _raise(error, k.requires[1])
            last = index
            i = self._keyword(k, words, i + 1, out, error)
        return out, i

    def _keyword(self, k, words, i, out, error):
        if k.dependent:
            types = k.values(out, words[i:])
            if isinstance(types, str):
                raise _raise(error, types)
            for n, t in enumerate(types):  # one by one, each with its own message when it lacks
                if i + n >= len(words):
                    raise _raise(error, (t.missing or self.messages.missing).format(keyword=k.name))
                self._value(k.name, t, words[i + n], error)
        else:
            types = k.types
        if i + len(types) > len(words):
            raise _raise(error, (k.missing or self.messages.missing).format(keyword=k.name))
        got = tuple(self._value(k.name, t, w, error) for t, w in zip(types, words[i:i + len(types)], strict=True))
        if k.rest:
            got += (words[i + len(types):],)
            types = words[i:]  # the line ends with this keyword
        value = True if not got and not k.dependent else got[0] if len(got) == 1 and not k.dependent else got
        if k.repeat == "list":
            getattr(out, k.key).append(value)
        else:
            setattr(out, k.key, value)
        out.given.append(k.name)
        out.sequence.append((k.name, value))
        return i + len(types)

    @staticmethod
    def _value(name, kind, word, error):
        try:
            value = kind.read(word, name) if isinstance(kind, Choice) else kind.read(word)
        except DeckError as err:
            # a number's own message is LIGGGHTS' Force::numeric's, without the style's prefix
            if isinstance(kind, Number):
                raise
            raise _raise(error, err.message) from None
        if isinstance(kind, Number) and not kind.in_range(value):
            raise _raise(error, kind.range_message(name))
        return value

    def unknown(self, word, error, text=None):
        unknown = self.messages.unknown
        err = _raise(error, text or (unknown(word) if callable(unknown) else unknown.format(word=word)))
        if self.keywords:
            err.note = f"{self.name} takes: " + ", ".join(k.name for k in self.keywords)
        return err

    # ---- help ---------------------------------------------------------------------------------
    def usage(self):
        if self.syntax:
            return self.syntax
        head = self.name.split(" ", 1)
        if head[0] in ("fix", "compute", "dump") and len(head) == 2:  # LIGGGHTS' manual's form
            head = [head[0], "ID group-ID", head[1]]
        parts = head + [_literal(a) for a in self.args] + ([f"{self.rest.name} ..."] if self.rest else [])
        if self.series:
            parts.append(f"{self.series.name}1 {self.series.name}2 ...")
        if self.loose:
            parts.append(f"{self.loose.name} ...")
        for k in self.keywords:
            parts.append("[" + " ".join((k.name,) + k.metas()) + "]")
        return " ".join(parts)

    def help_lines(self):
        lines = [self.usage(), ""]
        if self.args:
            lines.append("arguments:")
        for a in self.args + tuple(x for x in (self.rest, self.series, self.loose) if x):
            lines += _entry(a.name, a.type.describe(), a.doc)
        if self.keywords:
            lines.append("keywords (" + ("in this order" if self.order == "fixed" else "in any order") + "):")
        for k in self.keywords:
            values = k.describe() or "alone"
            if k.repeat == "list":
                values += "; may repeat"
            elif k.types or k.dependent:
                values += f"; default {_fmt_default(k.default)}"
            lines += _entry(k.name, values, k.doc)
        if self.refused:
            lines.append("LIGGGHTS keywords refused: " + ", ".join(self.refused))
        return lines


def _literal(arg):
    """An argument as the syntax line shows it: a word it must be, or its name."""
    if isinstance(arg.type, Choice) and len(arg.type.words) == 1:
        return arg.type.words[0]
    return arg.name


def _entry(name, what, doc):
    return [f"  {name:<24} {what}"] + ([f"  {'':<24}   {doc}"] if doc else [])


def _fmt_default(value):
    if value is None:
        return "none"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, tuple):
        return " ".join(_fmt(v) for v in value)
    return _fmt(value)


class Variants:
    """Signatures chosen by one word of the line (``at``: its index among the words after the
    style's name), as ``fix property/global``'s data style or ``fix external``'s mode choose
    what follows.  ``unknown`` is the message for a word that chooses none (``{word}``), or a
    function of that word."""

    def __init__(self, name, at, table, unknown=None, missing=None, syntax=None, least=None, default=None, head=()):
        self.name, self.at, self.table, self.least = name, at, dict(table), least
        self.head = tuple(head)  # Args read in turn before the choice (fix move/mesh's 'mesh ID')
        self.default = default  # the signature when the word chooses none (else: ``unknown``)
        self.unknown_message, self.missing, self.syntax = unknown, missing, syntax

    @property
    def keywords(self):
        seen = {}
        for sig in self.signatures():
            for k in sig.keywords:
                seen.setdefault(k.name, k)
        return tuple(seen.values())

    @property
    def refused(self):
        return tuple(dict.fromkeys(r for sig in self.signatures() for r in sig.refused))

    def parse_partial(self, words, cmd=None, error=None):
        """Params of the words up to the first that is none of the keywords (or, ``stop_short``,
        a keyword whose values the line lacks), and the number of words read: the rest is another
        part's."""
        try:
            return self._parse(tuple(words), error or DeckError, partial=True)
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) if cmd is not None else err from None

    def parse(self, words, cmd=None, error=None, counted=None):
        error = error or DeckError
        try:
            words = tuple(words)
            for k, arg in enumerate(self.head):
                if k >= len(words):
                    raise _raise(error, arg.missing or self.missing or Messages.too_few)
                Signature._value(arg.name, arg.type, words[k], error)
            if len(words) <= self.at or (self.least is not None and len(words) < self.least):
                raise _raise(error, self.missing or Messages.too_few)
            sig = self.table.get(words[self.at], self.default)
            if sig is None:
                unknown, word = self.unknown_message, words[self.at]
                raise _raise(error, unknown(word) if callable(unknown) else unknown.format(word=word))
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) if cmd is not None else err from None
        params = sig.parse(words, cmd, error, counted)
        params.variant = words[self.at]
        return params

    def usage(self):
        return self.syntax or "\n".join(sig.usage() for sig in self.signatures())

    def signatures(self):
        return tuple(dict.fromkeys(tuple(self.table.values()) + ((self.default,) if self.default else ())))

    def help_lines(self):
        lines = []
        for sig in self.signatures():
            lines += sig.help_lines() + [""]
        return lines[:-1]


class Chain:
    """Signatures read one after the other, each up to the first word it does not take, the last
    one to the end of the line: ``model … tangential …`` of a granular style, then its own
    keywords, then the settings of the sub-models chosen.  A part may be a function
    ``part(params, error)`` of what the parts before it read, returning the next Signature (and
    making the checks that come between them); ``later`` says in words what such a part reads,
    for the help."""

    def __init__(self, name, parts, syntax, later=(), shown=None):
        self.name, self.parts, self.syntax, self.later = name, tuple(parts), syntax, tuple(later)
        # the signatures the help and the docs show: the parts', unless a function chooses one
        self.shown = tuple(shown) if shown is not None else tuple(p for p in self.parts if isinstance(p, Signature))
        self.refused = tuple(dict.fromkeys(r for p in self._static() for r in p.refused))

    def _static(self):
        return self.shown

    @property
    def keywords(self):
        return tuple(k for p in self._static() for k in p.keywords)

    def parse(self, words, cmd=None, error=None, counted=None):
        error = error or DeckError
        words = tuple(words)
        out, i = Params(given=[], sequence=[]), 0
        try:
            for n, part in enumerate(self.parts):
                sig = part(out, error) if not isinstance(part, Signature) else part
                last = n == len(self.parts) - 1
                got, used = sig._parse(words[i:], error, partial=not last)
                for key, value in vars(got).items():
                    if key in ("given", "sequence"):
                        getattr(out, key).extend(value)
                    else:
                        setattr(out, key, value)
                i += used
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) if cmd is not None else err from None
        return out

    def usage(self):
        return self.syntax

    def help_lines(self):
        lines = [self.syntax, ""]
        for part in self._static():
            lines += [f"{part.name}:"] + part.help_lines()[2:]
        return lines + list(self.later)
