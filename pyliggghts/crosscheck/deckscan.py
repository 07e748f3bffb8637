"""A static reading of a deck: enough to truncate its runs (``--until``) and to name its outputs.

This is deliberately independent of pyliggghts' own interpreter: crosscheck is the tool that judges
that interpreter, so it must keep working when the engine is broken.  It knows how LIGGGHTS forms
logical lines (``&`` continuations, ``#`` comments outside quotes), substitutes ``$x``, ``${name}``
and ``$(formula)`` from the variables defined so far (``index``, ``loop``, ``string``, ``equal``, …
and ``-var`` values), and evaluates equal-style formulas made of numbers, operators, math
functions, ``v_name`` and the ``step``/``dt`` keywords.  Anything it cannot know statically (a
jump loop, a restart file's timestep, a formula on atom data) is reported as :class:`ScanError`
instead of being guessed.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

__all__ = [
    "LogicalLine",
    "ScanError",
    "UntilResult",
    "apply_until",
    "evaluate",
    "logical_lines",
    "output_patterns",
    "split_words",
]


class ScanError(Exception):
    """The deck uses something a static reading cannot resolve."""


@dataclass
class LogicalLine:
    text: str  # comment stripped, continuations joined
    first: int  # 0-based index of its first physical line
    last: int  # 0-based index of its last physical line


def _strip_comment(text: str) -> str:
    """Cut a ``#`` comment that is outside single, double and triple quotes."""
    i, n = 0, len(text)
    quote = None
    while i < n:
        if quote is None:
            if text.startswith('"""', i):
                quote = '"""'
                i += 3
                continue
            c = text[i]
            if c in "\"'":
                quote = c
            elif c == "#":
                return text[:i]
        elif text.startswith(quote, i):
            i += len(quote)
            quote = None
            continue
        i += 1
    return text


def logical_lines(text: str) -> list[LogicalLine]:
    """Split deck text into logical lines the way LIGGGHTS reads them."""
    physical = text.split("\n")
    out: list[LogicalLine] = []
    i = 0
    while i < len(physical):
        first = i
        joined = ""
        while True:
            raw = physical[i].rstrip()
            i += 1
            if raw.endswith("&") and i < len(physical):
                joined += raw[:-1]
                continue
            joined += raw[:-1] if raw.endswith("&") else raw
            if joined.count('"""') % 2 == 1 and i < len(physical):
                joined += "\n"
                continue
            break
        out.append(LogicalLine(_strip_comment(joined), first, i - 1))
    return out


def split_words(text: str) -> list[str]:
    """Words of a substituted line; quotes group words and are removed."""
    words: list[str] = []
    i, n = 0, len(text)
    while i < n:
        while i < n and text[i].isspace():
            i += 1
        if i >= n:
            break
        for q in ('"""', '"', "'"):
            if text.startswith(q, i):
                end = text.find(q, i + len(q))
                if end < 0:
                    raise ScanError(f"unbalanced quotes in: {text.strip()}")
                words.append(text[i + len(q) : end])
                i = end + len(q)
                break
        else:
            j = i
            while j < n and not text[j].isspace():
                j += 1
            words.append(text[i:j])
            i = j
    return words


# ---------------------------------------------------------------------------------------------
# equal-style formulas

_TOKEN = re.compile(
    r"\s*(?:(?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)|(?P<name>[A-Za-z_][A-Za-z_0-9]*(?:\[\d+\])?)"
    r"|(?P<op>\*\*|&&|\|\||==|!=|<=|>=|[-+*/^%()<>!,]))"
)

_FUNCTIONS = {
    "sqrt": (1, math.sqrt),
    "exp": (1, math.exp),
    "ln": (1, math.log),
    "log": (1, math.log10),
    "abs": (1, abs),
    "sin": (1, math.sin),
    "cos": (1, math.cos),
    "tan": (1, math.tan),
    "asin": (1, math.asin),
    "acos": (1, math.acos),
    "atan": (1, math.atan),
    "atan2": (2, math.atan2),
    "ceil": (1, math.ceil),
    "floor": (1, math.floor),
    "round": (1, lambda a: float(math.floor(a + 0.5)) if a >= 0 else float(math.ceil(a - 0.5))),
    "min": (2, min),
    "max": (2, max),
}


class _Formula:
    """Recursive-descent evaluator with LIGGGHTS' precedence (|| < && < ==,!= < <,> < +,- < *,/,% <
    unary -,! < ^)."""

    def __init__(self, text: str, lookup):
        self.text = text
        self.lookup = lookup  # name -> float (v_name, step, dt); raises ScanError if unknown
        self.tokens = self._tokenize(text)
        self.pos = 0

    def _tokenize(self, text):
        tokens = []
        i = 0
        while i < len(text):
            if text[i:].strip() == "":
                break
            m = _TOKEN.match(text, i)
            if not m or m.end() == i:
                raise ScanError(f"cannot evaluate formula '{text}'")
            kind = m.lastgroup
            tokens.append((kind, m.group(kind)))
            i = m.end()
        return tokens

    def peek(self):
        return self.tokens[self.pos][1] if self.pos < len(self.tokens) else None

    def take(self, expected=None):
        if self.pos >= len(self.tokens):
            raise ScanError(f"cannot evaluate formula '{self.text}'")
        tok = self.tokens[self.pos]
        if expected is not None and tok[1] != expected:
            raise ScanError(f"cannot evaluate formula '{self.text}'")
        self.pos += 1
        return tok

    def evaluate(self) -> float:
        value = self.or_()
        if self.pos != len(self.tokens):
            raise ScanError(f"cannot evaluate formula '{self.text}'")
        return value

    def or_(self):
        a = self.and_()
        while self.peek() == "||":
            self.take()
            b = self.and_()
            a = 1.0 if (a != 0 or b != 0) else 0.0
        return a

    def and_(self):
        a = self.eq()
        while self.peek() == "&&":
            self.take()
            b = self.eq()
            a = 1.0 if (a != 0 and b != 0) else 0.0
        return a

    def eq(self):
        a = self.cmp()
        while self.peek() in ("==", "!="):
            op = self.take()[1]
            b = self.cmp()
            a = float((a == b) if op == "==" else (a != b))
        return a

    def cmp(self):
        a = self.add()
        while self.peek() in ("<", "<=", ">", ">="):
            op = self.take()[1]
            b = self.add()
            a = float({"<": a < b, "<=": a <= b, ">": a > b, ">=": a >= b}[op])
        return a

    def add(self):
        a = self.mul()
        while self.peek() in ("+", "-"):
            op = self.take()[1]
            b = self.mul()
            a = a + b if op == "+" else a - b
        return a

    def mul(self):
        a = self.unary()
        while self.peek() in ("*", "/", "%"):
            op = self.take()[1]
            b = self.unary()
            if op == "*":
                a = a * b
            elif b == 0:
                raise ScanError(f"division by zero in formula '{self.text}'")
            elif op == "/":
                a = a / b
            else:
                a = math.fmod(a, b)
        return a

    def unary(self):
        if self.peek() == "-":
            self.take()
            return -self.unary()
        if self.peek() == "+":
            self.take()
            return self.unary()
        if self.peek() == "!":
            self.take()
            return 1.0 if self.unary() == 0 else 0.0
        return self.power()

    def power(self):
        a = self.atom()
        if self.peek() in ("^", "**"):
            self.take()
            b = self.unary()  # right associative
            return float(a**b)
        return a

    def atom(self):
        kind, value = self.take()
        if kind == "num":
            return float(value)
        if value == "(":
            v = self.or_()
            self.take(")")
            return v
        if kind == "name":
            if self.peek() == "(":
                if value not in _FUNCTIONS:
                    raise ScanError(f"cannot evaluate {value}() statically in '{self.text}'")
                nargs, fn = _FUNCTIONS[value]
                self.take("(")
                args = [self.or_()]
                while self.peek() == ",":
                    self.take()
                    args.append(self.or_())
                self.take(")")
                if len(args) != nargs:
                    raise ScanError(f"wrong number of arguments to {value}() in '{self.text}'")
                return float(fn(*args))
            if value == "PI":
                return math.pi
            return float(self.lookup(value))
        raise ScanError(f"cannot evaluate formula '{self.text}'")


def evaluate(text: str, lookup=None) -> float:
    """Evaluate an equal-style formula; ``lookup(name)`` answers ``v_x``, ``step``, ``dt``."""

    def no_names(name):
        raise ScanError(f"cannot evaluate '{name}' statically")

    return _Formula(text, lookup or no_names).evaluate()


def _format_number(value: float) -> str:
    # LIGGGHTS prints an evaluated equal-style variable with %.15g
    return f"{value:.15g}"


# ---------------------------------------------------------------------------------------------
# variables and substitution


@dataclass
class _Variable:
    style: str
    value: str  # text for index-like styles, the formula for equal


@dataclass
class Scope:
    """What a static reading knows at one point of the deck."""

    variables: dict[str, _Variable] = field(default_factory=dict)
    step: int = 0
    dt: float | None = None

    @classmethod
    def from_vars(cls, pairs) -> Scope:
        scope = cls()
        for name, value in pairs:
            scope.variables[name] = _Variable("index", str(value))
        return scope

    def value_of(self, name: str, depth: int = 0) -> str:
        var = self.variables.get(name)
        if var is None:
            raise ScanError(f"variable '{name}' is not defined (statically)")
        if var.style == "equal":
            if depth > 50:
                raise ScanError(f"variable '{name}' refers to itself")
            return _format_number(self.evaluate(var.value, depth + 1))
        if var.style == "unknown":
            raise ScanError(f"variable '{name}' cannot be known statically")
        return var.value

    def evaluate(self, formula: str, depth: int = 0) -> float:
        def lookup(name):
            if name.startswith("v_"):
                return float(self.value_of(name[2:], depth + 1))
            if name == "step":
                return float(self.step)
            if name == "dt" and self.dt is not None:
                return self.dt
            raise ScanError(f"cannot evaluate '{name}' statically in '{formula}'")

        return evaluate(formula, lookup)

    def substitute(self, text: str) -> str:
        """Replace ``$x``, ``${name}`` and ``$(formula)`` as LIGGGHTS 3.8 does: not inside quotes."""
        out = []
        i, n = 0, len(text)
        in_double = in_single = False
        while i < n:
            c = text[i]
            if c == "$" and not in_double and not in_single:
                if i + 1 >= n:
                    raise ScanError("'$' at the end of a line")
                nxt = text[i + 1]
                if nxt == "{":
                    end = text.find("}", i + 2)
                    if end < 0:
                        raise ScanError(f"invalid variable name in: {text.strip()}")
                    out.append(self.value_of(text[i + 2 : end]))
                    i = end + 1
                    continue
                if nxt == "(":
                    depth, j = 0, i + 2
                    while j < n and not (text[j] == ")" and depth == 0):
                        depth += {"(": 1, ")": -1}.get(text[j], 0)
                        j += 1
                    if j >= n:
                        raise ScanError(f"invalid immediate variable in: {text.strip()}")
                    # LIGGGHTS prints an immediate value with %.20g
                    out.append(f"{self.evaluate(text[i + 2 : j]):.20g}")
                    i = j + 1
                    continue
                out.append(self.value_of(nxt))
                i += 2
                continue
            if c == '"':
                in_double = not in_double
            elif c == "'":
                in_single = not in_single
            out.append(c)
            i += 1
        return "".join(out)

    def define(self, words: list[str]) -> None:
        """Apply a ``variable`` command (already split into words, the command name excluded)."""
        if len(words) < 2:
            return
        name, style, args = words[0], words[1], words[2:]
        existing = self.variables.get(name)
        if style == "delete":
            self.variables.pop(name, None)
        elif style in ("index", "world", "universe", "uloop"):
            # these styles cannot be redefined: a -var value (or an earlier definition) wins
            if existing is None and args:
                self.variables[name] = _Variable("index", args[0])
        elif style == "loop":
            if existing is None and args:
                first = "1"
                if len(args) >= 2 and args[1] != "pad":
                    first = args[0]
                self.variables[name] = _Variable("index", first)
        elif style == "string":
            if args:
                self.variables[name] = _Variable("string", args[0])
        elif style == "equal":
            if args:
                self.variables[name] = _Variable("equal", " ".join(args))
        else:
            self.variables[name] = _Variable("unknown", "")


# ---------------------------------------------------------------------------------------------
# --until


@dataclass
class UntilResult:
    """What :func:`apply_until` did to one deck (and the files it includes)."""

    until: int
    files: dict[Path, str]  # rewritten text of every file that changed
    changes: list[str]  # human-readable, one per changed run command
    dropped: int = 0
    final_step: int = 0  # step the rewritten deck ends at

    def summary(self) -> str:
        if not self.changes and not self.dropped:
            return (
                f"--until {self.until}: the deck ends at step {self.final_step} "
                f"(not after {self.until}); nothing changed"
            )
        parts = list(self.changes)
        if self.dropped:
            parts.append(f"dropped {self.dropped} later run{'s' if self.dropped != 1 else ''}")
        return f"--until {self.until}: " + ", ".join(parts)


_RUN_KEYWORDS = {"upto", "start", "stop", "pre", "post", "every"}


def _control_flow_error(cmd: str, path: Path, lineno: int) -> ScanError:
    return ScanError(
        f"--until cannot truncate a deck that uses '{cmd}' ({path.name}:{lineno}): "
        "its run count is not known without running it"
    )


def apply_until(deck: Path, until: int, vars_=(), cwd: Path | None = None) -> UntilResult:
    """Truncate every ``run`` so the cumulative step never exceeds ``until``; drop later runs.

    ``deck`` is read (and included files are resolved) relative to ``cwd`` (default: the deck's
    folder), the way LIGGGHTS resolves them from its working directory.  Returns the rewritten file
    texts; the caller writes them.  Line numbers are kept: a truncated run stays on its line, a
    dropped run becomes a comment, continuation lines become empty.
    """
    if until < 0:
        raise ScanError("--until must be >= 0")
    deck = Path(deck)
    cwd = Path(cwd) if cwd is not None else deck.parent
    scope = Scope.from_vars(vars_)
    result = UntilResult(until=until, files={}, changes=[])
    entered: set[Path] = set()

    def walk(path: Path):
        real = path.resolve()
        repeated = real in entered
        entered.add(real)
        try:
            text = real.read_text(encoding="utf-8", errors="surrogateescape")
        except OSError as exc:
            raise ScanError(f"cannot open {path}: {exc.strerror}") from None
        physical = text.split("\n")
        changed = False
        for line in logical_lines(text):
            if not line.text.strip():
                continue
            lineno = line.first + 1
            try:
                words = split_words(scope.substitute(line.text))
            except ScanError as exc:
                # a line we cannot expand matters only if it is a command that moves the step
                first_word = line.text.split()[0] if line.text.split() else ""
                if first_word in ("run", "reset_timestep", "include", "variable"):
                    if first_word == "variable":
                        name = line.text.split()[1] if len(line.text.split()) > 1 else ""
                        scope.variables[name] = _Variable("unknown", "")
                        continue
                    raise ScanError(f"{exc} ({path.name}:{lineno})") from None
                continue
            if not words:
                continue
            cmd, args = words[0], words[1:]
            if cmd == "variable":
                scope.define(args)
            elif cmd == "timestep" and args:
                try:
                    scope.dt = float(args[0])
                except ValueError:
                    pass
            elif cmd == "reset_timestep" and args:
                scope.step = _integer(args[0], path, lineno)
            elif cmd == "clear":
                scope.step = 0
            elif cmd in ("read_restart", "rerun"):
                raise ScanError(f"--until cannot know the timestep after '{cmd}' ({path.name}:{lineno})")
            elif cmd in ("jump", "next"):
                raise _control_flow_error(cmd, path, lineno)
            elif cmd == "if" and any(
                w.split()[:1] and w.split()[0] in ("run", "jump", "include", "reset_timestep")
                for w in args[1:]
            ):
                raise _control_flow_error("if ... then run/jump", path, lineno)
            elif cmd == "include" and args:
                walk(cwd / args[0])
            elif cmd == "run":
                if repeated:
                    raise ScanError(
                        f"--until cannot truncate a run in a file read twice ({path.name}:{lineno})"
                    )
                if not args:
                    continue
                n = _integer(args[0], path, lineno)
                upto = "upto" in args[1:]
                end = n if upto else scope.step + n
                original = " ".join(line.text.split())
                if scope.step >= until:
                    physical[line.first] = f"# run dropped by crosscheck --until {until}: {original}"
                    for k in range(line.first + 1, line.last + 1):
                        physical[k] = ""
                    result.dropped += 1
                    changed = True
                elif end > until:
                    new_n = until if upto else until - scope.step
                    rest = _rest_of_run(line.text)
                    new_text = f"run {new_n}{(' ' + rest) if rest else ''}"
                    indent = physical[line.first][
                        : len(physical[line.first]) - len(physical[line.first].lstrip())
                    ]
                    physical[line.first] = indent + new_text
                    for k in range(line.first + 1, line.last + 1):
                        physical[k] = ""
                    expanded = " ".join(words)
                    shown = f"'{original}'"
                    if expanded != original:
                        shown += f" (= '{expanded}')"
                    result.changes.append(
                        f"truncated {shown} at {path.name}:{lineno} to '{' '.join(new_text.split())}'"
                    )
                    scope.step = until
                    changed = True
                else:
                    scope.step = end
        if changed:
            result.files[real] = "\n".join(physical)

    walk(deck)
    result.final_step = scope.step
    return result


def _integer(word: str, path: Path, lineno: int) -> int:
    try:
        value = float(word)
    except ValueError:
        raise ScanError(f"'{word}' is not a number ({path.name}:{lineno})") from None
    if value != int(value):
        raise ScanError(f"'{word}' is not an integer ({path.name}:{lineno})")
    return int(value)


def _rest_of_run(text: str) -> str:
    """The original text after ``run N`` (keywords kept verbatim, quotes and all)."""
    stripped = text.strip()
    m = re.match(r"run\s+(\S+)\s*(.*)$", stripped, re.DOTALL)
    return m.group(2).strip() if m else ""


# ---------------------------------------------------------------------------------------------
# outputs named by a deck


_OUTPUT_FIX_STYLES = ("ave/", "print")


def output_patterns(deck: Path, vars_=(), cwd: Path | None = None) -> tuple[list[str], set[str]]:
    """Glob patterns (relative to ``cwd``) of files the deck writes, and the input files it names.

    Used to leave a previous run's outputs out of a scratch copy.  Unknown variables become ``*``;
    ``*`` and ``%`` in dump names become ``*``.
    """
    deck = Path(deck)
    cwd = Path(cwd) if cwd is not None else deck.parent
    scope = Scope.from_vars(vars_)
    patterns: list[str] = []
    inputs: set[str] = set()
    seen: set[Path] = set()

    def loose_substitute(text):
        try:
            return scope.substitute(text)
        except ScanError:
            return re.sub(r"\$(\{[^}]*\}|\([^)]*\)|\w)", "*", text)

    def walk(path: Path):
        real = path.resolve()
        if real in seen:
            return
        seen.add(real)
        try:
            text = real.read_text(encoding="utf-8", errors="surrogateescape")
        except OSError:
            return
        for line in logical_lines(text):
            try:
                words = split_words(loose_substitute(line.text))
            except ScanError:
                continue
            if not words:
                continue
            cmd, args = words[0], words[1:]
            outs: list[str] = []
            if cmd == "variable":
                try:
                    scope.define(args)
                except ScanError:
                    pass
            elif cmd == "dump" and len(args) >= 5:
                outs.append(args[4])
            elif cmd in ("write_dump",) and len(args) >= 3:
                outs.append(args[2])
            elif cmd in ("log", "write_restart", "write_data") and args:
                outs.append(args[0])
            elif cmd == "restart" and len(args) >= 2:
                outs.extend(args[1:3])
            elif cmd == "print":
                outs.extend(_after_keywords(args, ("file", "append")))
            elif cmd == "fix" and len(args) >= 3 and args[2].startswith(_OUTPUT_FIX_STYLES):
                outs.extend(_after_keywords(args[3:], ("file", "append")))
            elif cmd == "include" and args:
                inputs.add(args[0])
                walk(cwd / args[0])
            else:
                inputs.update(w for w in args if "/" in w or "." in w)
            for out in outs:
                if out in ("none", "NULL", "screen"):
                    continue
                patterns.append(out.replace("%", "*"))

    walk(deck)
    return patterns, inputs


def _after_keywords(args: list[str], keywords) -> list[str]:
    return [args[i + 1] for i in range(len(args) - 1) if args[i] in keywords]
