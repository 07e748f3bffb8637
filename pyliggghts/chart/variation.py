"""What ``--vary`` changes in a copy of the deck: the time step, the neighbour skin or a variable.

The deck is read statically (the same reader ``crosscheck --until`` uses), never run.  Every change
keeps the deck's line numbers: a rewritten command stays on its first line, its continuation lines
become empty, a dropped command becomes a comment.

Varying the time step keeps the physical time of the deck by default: with ``k = dt_deck / dt``,
the literal step counts of ``run``, ``thermo``, ``dump``, ``dump_modify every``, ``fix ave/time``,
``fix print``, ``fix check/timestep/gran`` and ``restart`` are multiplied by ``k`` (rounded, at
least 1), and so are the variables named with ``--scale-steps var:NAME``.  A count that comes from
a variable is left as it is; if the deck's total run length then does not follow ``k``, the edit
stops with a message that names the variable to scale.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from ..crosscheck.deckscan import ScanError, Scope, apply_until, logical_lines, split_words

__all__ = [
    "ChartError",
    "DeckEdit",
    "Variation",
    "parse_scale_steps",
    "parse_vary",
]

HUGE = 10**15


class ChartError(Exception):
    """A usage or set-up problem of ``chart``: printed as ``ERROR: ...``, exit status 2."""


@dataclass(frozen=True)
class Variation:
    kind: str  # "timestep", "skin" or "var"
    name: str  # the variable's name for kind "var"
    values: tuple[str, ...]  # as the user wrote them

    @property
    def label(self) -> str:
        return self.name if self.kind == "var" else self.kind

    def numbers(self) -> list[float]:
        return [float(v) for v in self.values]

    def reference_value(self) -> str:
        """The value whose LIGGGHTS run is the reference: smallest dt, largest skin, first var."""
        if self.kind == "timestep":
            return min(self.values, key=float)
        if self.kind == "skin":
            return max(self.values, key=float)
        return self.values[0]


def parse_vary(text: str) -> Variation:
    """``timestep=1e-6,2e-6``, ``skin=0.001,0.002`` or ``var:NAME=v1,v2``."""
    key, sep, rest = text.partition("=")
    values = tuple(v.strip() for v in rest.split(",") if v.strip())
    if not sep or not values:
        raise ChartError(f"--vary {text}: expected timestep=V1,V2,..., skin=V1,... or var:NAME=V1,...")
    key = key.strip()
    if key in ("timestep", "dt", "skin"):
        kind = "timestep" if key == "dt" else key
        for v in values:
            try:
                number = float(v)
            except ValueError:
                raise ChartError(f"--vary {key}: '{v}' is not a number") from None
            if not number > 0 or not math.isfinite(number):
                raise ChartError(f"--vary {key}: values must be > 0 (got {v})")
        if len(set(float(v) for v in values)) != len(values):
            raise ChartError(f"--vary {key}: a value is listed twice")
        return Variation(kind, "", values)
    if key.startswith("var:") and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", key[4:]):
        if len(set(values)) != len(values):
            raise ChartError(f"--vary {key}: a value is listed twice")
        return Variation("var", key[4:], values)
    raise ChartError(f"--vary {text}: unknown quantity '{key}' (timestep, skin or var:NAME)")


def parse_scale_steps(items) -> tuple[bool, tuple[str, ...]]:
    """``--scale-steps`` words: ``none`` (keep every count), ``var:NAME`` (scale that variable)."""
    scale, names = True, []
    for item in items:
        for word in item.split(","):
            word = word.strip()
            if not word:
                continue
            if word == "none":
                scale = False
            elif word.startswith("var:") and re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", word[4:]):
                names.append(word[4:])
            else:
                raise ChartError(f"--scale-steps: '{word}' is neither 'none' nor var:NAME")
    if not scale and names:
        raise ChartError("--scale-steps: 'none' cannot be combined with var:NAME")
    return scale, tuple(names)


_INT = re.compile(r"[+-]?\d+")
_VAR_REF = re.compile(r"^\$(?:\{(\w+)\}|(\w))$")


def _is_literal_int(word: str) -> bool:
    return bool(_INT.fullmatch(word))


def _scaled(n: int, k: float) -> int:
    return max(1, int(math.floor(n * k + 0.5)))


def _replace_tokens(text: str, new: dict[int, str]) -> str:
    """Replace whitespace-separated tokens (0-based positions) of a raw line; the rest verbatim."""
    parts = re.split(r"(\s+)", text.strip())
    tokens = parts[0::2]
    for i, value in new.items():
        tokens[i] = value
    parts[0::2] = tokens
    return "".join(parts)


@dataclass
class _Line:
    first: int
    last: int
    raw: str  # logical text, comments stripped, not substituted
    words: list[str]  # substituted words (empty if the line could not be expanded)


@dataclass
class DeckEdit:
    """The edit of one deck for one value of a variation (callable on a deck copy's path)."""

    variation: Variation
    value: str
    scale_steps: bool = True
    scale_vars: tuple[str, ...] = ()
    no_dumps: bool = False
    vars_: tuple[tuple[str, str], ...] = ()
    check_timestep: int | None = None  # insert fix check/timestep/gran every N (deck) steps
    # filled in by apply()
    factor: float = 1.0  # k = dt_deck / dt
    deck_dt: float | None = None
    run_dt: float | None = None  # the edited deck's timestep
    changes: list[str] = field(default_factory=list)

    # ---- reading ---------------------------------------------------------------------------------
    def _read(self, path: Path) -> tuple[list[str], list[_Line], Scope]:
        text = path.read_text(encoding="utf-8", errors="surrogateescape")
        physical = text.split("\n")
        scope = Scope.from_vars(self.vars_)
        lines = []
        for ll in logical_lines(text):
            if not ll.text.strip():
                continue
            try:
                words = split_words(scope.substitute(ll.text))
            except ScanError:
                words = []
            if words and words[0] == "variable":
                try:
                    scope.define(words[1:])
                except ScanError:
                    pass
            elif words and words[0] == "timestep" and len(words) > 1:
                try:
                    scope.dt = float(words[1])
                except ValueError:
                    pass
            lines.append(_Line(ll.first, ll.last, ll.text, words))
        return physical, lines, scope

    @staticmethod
    def _set(physical: list[str], line: _Line, text: str) -> None:
        indent = physical[line.first][: len(physical[line.first]) - len(physical[line.first].lstrip())]
        physical[line.first] = indent + text
        for k in range(line.first + 1, line.last + 1):
            physical[k] = ""

    def _note(self, path: Path, line: _Line, new: str) -> None:
        old = " ".join(line.raw.split())
        self.changes.append(f"{path.name}:{line.first + 1}: '{old}' -> '{' '.join(new.split())}'")

    def deck_timestep(self, deck: Path) -> float | None:
        """The deck's own timestep, read statically (None if it cannot be known)."""
        return self._read(Path(deck))[2].dt

    def factor_of(self, deck: Path) -> float:
        """``k = dt_deck / dt``: by how much this value multiplies the deck's step counts."""
        if self.variation.kind != "timestep" or not self.scale_steps:
            return 1.0
        dt = self.deck_timestep(deck)
        if dt is None:
            raise ChartError(f"cannot read the timestep of {Path(deck).name} statically")
        return dt / float(self.value)

    # ---- the edit --------------------------------------------------------------------------------
    def __call__(self, path: Path) -> str:
        return self.apply(Path(path))

    def apply(self, path: Path) -> str:
        """Rewrite ``path`` in place; return a one-line summary of the changes."""
        self.changes = []
        physical, lines, scope = self._read(path)
        self.deck_dt = scope.dt
        if self.variation.kind == "timestep":
            original_steps = self._total_steps(path)
            self._edit_timestep(path, physical, lines)
        elif self.variation.kind == "skin":
            self._edit_skin(path, physical, lines)
        else:
            self._edit_var(path, physical, lines)
        if self.no_dumps:
            for line in lines:
                if line.words and line.words[0] in ("dump", "dump_modify", "undump", "write_dump"):
                    self._set(physical, line, f"# dropped by chart --no-dumps: {' '.join(line.raw.split())}")
                    self.changes.append(f"{path.name}:{line.first + 1}: dropped '{line.words[0]}'")
        if self.check_timestep:
            self._insert_check(path, physical, lines)
        path.write_text("\n".join(physical), encoding="utf-8", errors="surrogateescape")
        self.run_dt = self._read(path)[2].dt
        if self.variation.kind == "timestep" and self.scale_steps and original_steps is not None:
            self._verify_scaling(path, original_steps)
        return "; ".join(self.changes) if self.changes else "no change"

    def _total_steps(self, path: Path) -> int | None:
        try:
            return apply_until(path, HUGE, self.vars_, cwd=path.parent).final_step
        except ScanError:
            return None  # loops and the like: the scaling cannot be verified statically

    def _verify_scaling(self, path: Path, original: int) -> None:
        now = self._total_steps(path)
        if now is None:
            return
        expected = original * self.factor
        # each rounded count may be off by one step
        nruns = sum(1 for ll in logical_lines(path.read_text()) if ll.text.split()[:1] == ["run"])
        if abs(now - expected) > max(1, nruns):
            raise ChartError(
                f"at timestep {self.value} the deck runs {now} steps ({now * float(self.value):.6g} s) "
                f"instead of {expected:.0f} ({original} steps at the deck's timestep {self.deck_dt:g}): its run "
                "lengths come from variables; name them with --scale-steps var:NAME (or keep the step "
                "counts with --scale-steps none)")

    def _edit_timestep(self, path: Path, physical: list[str], lines: list[_Line]) -> None:
        new_dt = float(self.value)
        stamps = [ln for ln in lines if ln.words[:1] == ["timestep"]]
        if not stamps:
            raise ChartError(f"{path.name} has no timestep command: chart cannot vary its time step")
        if len(stamps) > 1:
            where = ", ".join(str(ln.first + 1) for ln in stamps)
            raise ChartError(f"{path.name} sets the timestep more than once (lines {where}): "
                             "chart can vary only a deck with one timestep command")
        stamp = stamps[0]
        if len(stamp.words) < 2:
            raise ChartError(f"{path.name}:{stamp.first + 1}: timestep without a value")
        try:
            self.deck_dt = float(stamp.words[1])
        except ValueError:
            raise ChartError(f"{path.name}:{stamp.first + 1}: cannot read the timestep '{stamp.words[1]}'") from None
        self.factor = self.deck_dt / new_dt
        raw_arg = stamp.raw.split()[1]
        ref = _VAR_REF.match(raw_arg)
        defined = None
        if ref:
            name = ref.group(1) or ref.group(2)
            for ln in lines:
                if ln.first >= stamp.first:
                    break
                if ln.words[:2] == ["variable", name] and len(ln.words) >= 4:
                    defined = ln
        if defined is not None:
            # the deck derives other values from this variable (a wall velocity, say): change it there
            name, vstyle = defined.words[1], defined.words[2]
            if any(n == name for n, _ in self.vars_) and vstyle in ("index", "loop", "world", "universe"):
                raise ChartError(f"the timestep comes from -var {name}: leave it out of -var to vary it")
            new = f"variable {name} {vstyle} {self.value}"
            self._note(path, defined, new)
            self._set(physical, defined, new)
        else:
            new = f"timestep {self.value}"
            self._note(path, stamp, new)
            self._set(physical, stamp, new)
        if not self.scale_steps or self.factor == 1.0:
            return
        self._scale_counts(path, physical, lines)

    def _scale_counts(self, path: Path, physical: list[str], lines: list[_Line]) -> None:
        k = self.factor
        wanted = set(self.scale_vars)
        found = set()
        for ln in lines:
            raw_words = ln.raw.split()
            if not raw_words:
                continue
            cmd = raw_words[0]
            new: dict[int, str] = {}

            def scale_at(i, words=raw_words, new=new):
                if i < len(words) and _is_literal_int(words[i]):
                    new[i] = str(_scaled(int(words[i]), k))

            if cmd == "variable" and len(raw_words) >= 4 and raw_words[1] in wanted:
                name = raw_words[1]
                found.add(name)
                if len(ln.words) < 4:
                    raise ChartError(f"{path.name}:{ln.first + 1}: cannot evaluate variable {name} statically")
                value = self._value_of(ln, path)
                text = f"variable {name} {ln.words[2]} {_scaled(round(value), k)}"
                self._note(path, ln, text)
                self._set(physical, ln, text)
                continue
            if cmd == "run":
                scale_at(1)
                for j in range(2, len(raw_words) - 1):
                    if raw_words[j] == "every":
                        scale_at(j + 1)
            elif cmd == "thermo":
                scale_at(1)
            elif cmd == "restart":
                scale_at(1)
            elif cmd == "dump" and not self.no_dumps:
                scale_at(4)
            elif cmd == "dump_modify" and not self.no_dumps:
                for j in range(2, len(raw_words) - 1):
                    if raw_words[j] == "every":
                        scale_at(j + 1)
            elif cmd == "fix" and len(raw_words) >= 4:
                fstyle = raw_words[3]
                if fstyle == "ave/time" and len(raw_words) >= 7:
                    self._scale_ave_time(raw_words, new)
                elif fstyle == "print":
                    scale_at(4)
                elif fstyle == "check/timestep/gran":
                    scale_at(5 if raw_words[4:5] == ["check_every_time"] else 4)
            new = {i: w for i, w in new.items() if w != raw_words[i]}
            if new:
                text = _replace_tokens(ln.raw, new)
                self._note(path, ln, text)
                self._set(physical, ln, text)
        missing = wanted - found
        if missing:
            raise ChartError(f"--scale-steps: the deck defines no variable {', '.join(sorted(missing))}")

    def _scale_ave_time(self, words: list[str], new: dict[int, str]) -> None:
        # Nevery Nrepeat Nfreq: the same averaging window in time, and still a valid triple
        if not all(_is_literal_int(w) for w in words[4:7]):
            return
        nevery, nrepeat, nfreq = (int(w) for w in words[4:7])
        k = self.factor
        e = _scaled(nevery, k)
        f = max(e, int(math.floor(nfreq * k / e + 0.5)) * e)
        r = max(1, min(int(math.floor(nrepeat * k + 0.5)), f // e))
        new.update({4: str(e), 5: str(r), 6: str(f)})

    def _value_of(self, line: _Line, path: Path) -> float:
        words = line.words
        vstyle = words[2]
        text = " ".join(words[3:])
        try:
            if vstyle == "equal":
                value = Scope().evaluate(text)
            else:
                value = float(words[3])
        except (ScanError, ValueError):
            raise ChartError(f"{path.name}:{line.first + 1}: cannot evaluate variable {words[1]} "
                             f"('{text}') to scale it") from None
        return value

    def _edit_skin(self, path: Path, physical: list[str], lines: list[_Line]) -> None:
        hits = [ln for ln in lines if ln.words[:1] == ["neighbor"]]
        if not hits:
            raise ChartError(f"{path.name} has no neighbor command: chart cannot vary its skin")
        for ln in hits:
            text = _replace_tokens(ln.raw, {1: self.value})
            self._note(path, ln, text)
            self._set(physical, ln, text)

    def _rewritable_definitions(self, lines: list[_Line]) -> list[_Line]:
        name = self.variation.name
        defs = [ln for ln in lines if ln.words[:2] == ["variable", name] and len(ln.words) >= 3]
        return [ln for ln in defs if ln.words[2] not in ("index", "loop", "world", "universe", "uloop", "delete")]

    def command_line_vars(self, deck: Path) -> list[tuple[str, str]]:
        """The ``-var`` this value needs (kind ``var`` on an index variable or none), read from the
        original deck before the run."""
        if self.variation.kind != "var":
            return []
        _, lines, _ = self._read(Path(deck))
        if self._rewritable_definitions(lines):
            return []
        # an index variable (or none): -var wins over the deck's definition, as in LIGGGHTS
        return [(self.variation.name, self.value)]

    def _edit_var(self, path: Path, physical: list[str], lines: list[_Line]) -> None:
        name = self.variation.name
        rewritable = self._rewritable_definitions(lines)
        if not rewritable:
            self.changes.append(f"-var {name} {self.value}")
            return
        # -var would clash with a later 'variable NAME equal ...' (LIGGGHTS: Cannot redefine variable
        # as a different style): change the first definition in the copy instead
        ln = rewritable[0]
        text = f"variable {name} {ln.words[2]} {self.value}"
        self._note(path, ln, text)
        self._set(physical, ln, text)

    def _insert_check(self, path: Path, physical: list[str], lines: list[_Line]) -> None:
        runs = [ln for ln in lines if ln.words[:1] == ["run"]]
        if not runs:
            return
        every = _scaled(self.check_timestep, self.factor) if self.scale_steps else self.check_timestep
        first = runs[0]
        fix = f"fix chart_check all check/timestep/gran {every} 0 0"
        physical[first.first] = fix + "\n" + physical[first.first]
        self.changes.append(f"{path.name}:{first.first + 1}: inserted '{fix}' before the first run")
