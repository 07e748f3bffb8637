"""The Interpreter: reads deck lines, expands them, splits them into words, runs the commands.

It follows LIGGGHTS' input loop (input.cpp): every logical line is echoed as read, its comment
stripped, its ``$`` references substituted (each step echoed), then split into words; the first
word names the command.  Language commands (variable, print, jump, if, ...) act on the
interpreter itself (``pyliggghts.commands.language``); all others are looked up in the registry
and handed a :class:`Command`.

The interpreter is the ``ctx`` every command handler receives:

* ``ctx.sim``                     the Simulation
* ``ctx.variables``               the variable table (:class:`Variables`)
* ``ctx.message(text)``           one line to screen and log, like LIGGGHTS' own output
* ``ctx.warning(text)``           ``WARNING: text`` to screen and log
* ``ctx.evaluate(formula)``       an equal-style formula -> float
* ``ctx.variable_value(name)``    the value of variable ``name`` -> float
* ``ctx.atom_variable(name, groupbit)``  an atom-style variable -> one float per atom
* ``ctx.current_file``, ``ctx.current_line``  where the executing command came from
"""

import os
import sys

from .. import registry, signal_handling
from ..errors import DeckError
from .command import Command
from .expression import Evaluator
from .lines import Source, split_words, strip_comment
from .substitute import substitute
from .variables import Variables

BANNER = "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0 deck language, pyliggghts {version})"


class Quit(Exception):
    """Raised by the quit command: stop reading input, end normally."""


class Interpreter:
    MAX_INCLUDE_DEPTH = 64

    def __init__(self, sim=None, screen=None, log=None, echo_screen=False, echo_log=True):
        if sim is None:
            from ..engine.simulation import Simulation

            sim = Simulation()
        self.sim = sim
        if getattr(sim, "ctx", None) is None:
            try:
                sim.ctx = self  # lets styles built as cls(sim, cmd) reach message()/warning()
            except AttributeError:
                pass
        self.screen = sys.stdout if screen is None else screen  # a text stream, or False for none
        self.logfile = None
        if log is not None and log is not False:
            self.logfile = log if hasattr(log, "write") else self._open_log(log, "w")
        self.echo_screen = echo_screen
        self.echo_log = echo_log
        self.variables = Variables()
        self.evaluator = Evaluator(self.variables, lambda: self.sim)
        self.variables.evaluator = self.evaluator
        self.variables.notify = self.message
        self.files = []  # stack of open Sources; the last one is being read
        self.label_active = False
        self.labelstr = None
        self.label_from = ("<input>", 0)  # the jump command that is looking for labelstr
        self.jump_skip = False
        self.ifthenelse_depth = 0
        self.current_file = "<input>"
        self.current_line = 0
        self.current_text = ""
        self.done = False
        self.progress = None  # a pyliggghts.io.progress.Progress, set by the command line
        registry.load_all()

    # ---- output ---------------------------------------------------------------------------
    @staticmethod
    def _open_log(path, mode):
        try:
            return open(path, mode, encoding="utf-8", errors="surrogateescape")
        except (OSError, ValueError):  # ValueError: a NUL in the name
            raise DeckError(f"Cannot open logfile {path}") from None

    def set_log(self, path, append=False):
        """``log file [append]`` / ``-log``: close the current log, open the new one."""
        self.close_log()
        if path != "none":
            self.logfile = self._open_log(path, "a" if append else "w")

    def close_log(self):
        if self.logfile is not None:
            if self.logfile not in (sys.stdout, sys.stderr):
                self.logfile.close()
            else:
                self.logfile.flush()
            self.logfile = None

    def write(self, text, screen=True, log=True):
        """Write ``text`` (newline included by the caller) to screen and/or log."""
        if screen and self.screen:
            if self.progress is not None:
                self.progress.clear()  # the progress line shares the terminal
            self.screen.write(text)
        if log and self.logfile is not None:
            self.logfile.write(text)

    def message(self, text):
        self.write(f"{text}\n")

    def warning(self, text):
        self.write(f"WARNING: {text}\n")

    def echo(self, text):
        self.write(f"{text}\n", screen=self.echo_screen, log=self.echo_log)

    def flush(self):
        for stream in (self.screen, self.logfile):
            if stream:
                stream.flush()

    # ---- values -------------------------------------------------------------------------
    def evaluate(self, formula):
        return self.evaluator.evaluate(formula)

    def variable_value(self, name):
        return self.variables.value(name)

    def substitute(self, text, echo=False):
        progress = self.echo if echo and not self.label_active else None
        return substitute(text, self, progress)

    def retrieve(self, name):
        return self.variables.retrieve(name)

    def atom_variable(self, name, groupbit=1):
        """The atom-style variable ``name`` for every atom (0 outside the group ``groupbit``)."""
        from .atom_formula import compute_atom

        return compute_atom(self.variables, lambda: self.sim, name, groupbit)

    # ---- reading input -------------------------------------------------------------------
    def run_file(self, path):
        self.push_source(Source.open(path))
        self.loop()

    def run_text(self, text, name="<stdin>"):
        self.push_source(Source(name, text))
        self.loop()

    def push_source(self, source):
        if len(self.files) >= self.MAX_INCLUDE_DEPTH:
            raise DeckError(f"Too many nested input files (include depth {self.MAX_INCLUDE_DEPTH})")
        self.files.append(source)

    def loop(self):
        """Read and execute lines until every open file is exhausted (or quit)."""
        base = len(self.files) - 1
        try:
            while len(self.files) > base and not self.done:
                source = self.files[-1]
                got = source.next_logical()
                if got is None:
                    if self.label_active:
                        # reported at the jump that started the search
                        raise DeckError("Label wasn't found in input script", *self.label_from)
                    self.files.pop()
                    continue
                text, lineno = got
                self.execute_line(text, source.name, lineno)
                if signal_handling.requested() is not None:
                    # LIGGGHTS reads no further after a SIGINT/SIGTERM
                    if signal_handling.announce(self.message):
                        self.message(f"Deck stopped by {signal_handling.name()} after {source.name}:{lineno}")
                    self.done = True
        except Quit:
            self.done = True

    def execute_line(self, text, file="<input>", line=0):
        """One line: echo, strip comment, substitute, split, execute (LIGGGHTS' parse())."""
        saved = (self.current_file, self.current_line, self.current_text)
        self.current_file, self.current_line, self.current_text = file, line, text
        try:
            if not self.label_active:
                self.echo(text)
            try:
                body = strip_comment(text)
                if not self.label_active:
                    body = self.substitute(body, echo=True)
                words = split_words(body)
            except DeckError as err:
                raise err.located(file, line) from None
            except RecursionError:
                raise DeckError("Input line too deeply nested", file, line) from None
            if not words:
                return
            name = words[0]
            if self.label_active and name != "label":
                return
            cmd = Command(name, tuple(words[1:]), file, line)
            self.dispatch(cmd, text)
        finally:
            self.current_file, self.current_line, self.current_text = saved

    def one(self, text):
        """Execute a single command string (used by if/then and the Python API)."""
        self.execute_line(text, self.current_file, self.current_line)

    def dispatch(self, cmd, text=None):
        handler = registry.COMMANDS.get(cmd.name)
        if handler is None:
            message = registry.unsupported_command_message(cmd.name)
            if message is None:
                text = text if text is not None else cmd.name
                if "\n" in text:  # a triple-quoted line: its first line names it
                    text = text.split("\n", 1)[0] + " ..."
                message = f"Unknown command: {text}"
            raise DeckError(message, cmd.file, cmd.line)
        try:
            handler(self, cmd)
        except DeckError as err:
            raise err.located(cmd.file, cmd.line) from None
        except RecursionError:
            raise DeckError("Input nested too deeply", cmd.file, cmd.line) from None

    def close(self):
        """End of run: flush the simulation's outputs, close the log."""
        closer = getattr(self.sim, "close", None)
        try:
            if callable(closer):
                closer()
        finally:
            self.flush()
            self.close_log()


def run_deck(path, variables=None, log="none", screen=None, echo=None, sim=None):
    """See :func:`pyliggghts.run_deck`."""
    if not isinstance(path, (str, os.PathLike)):
        raise DeckError(f"run_deck takes the path of a deck, not {type(path).__name__} "
                        "(a deck's text goes to run_deck_text)")
    path = os.fspath(path)
    if "\n" in path or not os.path.isfile(path):
        hint = " (a deck's text goes to run_deck_text)" if "\n" in path else ""
        raise DeckError(f"Cannot open input script {path.splitlines()[0] if path else path}{hint}")
    return _run(lambda interp: interp.run_file(path), variables, log, screen, echo, sim)


def run_deck_text(text, variables=None, log="none", screen=None, echo=None, sim=None, name="<string>"):
    """See :func:`pyliggghts.run_deck_text`."""
    if not isinstance(text, str):
        raise DeckError(f"run_deck_text takes a deck's text as str, not {type(text).__name__}")
    return _run(lambda interp: interp.run_text(text, name), variables, log, screen, echo, sim)


def _run(read, variables, log, screen, echo, sim):
    interp = Interpreter(sim=sim, screen=screen, log=None if log == "none" else log)
    try:
        if echo is not None:
            if echo not in ("none", "screen", "log", "both"):
                raise DeckError("Illegal echo command")
            interp.echo_screen = echo in ("screen", "both")
            interp.echo_log = echo in ("log", "both")
        if not isinstance(variables or {}, dict):
            raise DeckError("variables must be a dict of {name: value or [values]}")
        for name, values in (variables or {}).items():
            if isinstance(values, (str, int, float)):
                values = [values]
            if not isinstance(name, str) or not isinstance(values, (list, tuple)) or not all(
                    isinstance(v, (str, int, float)) for v in values):
                raise DeckError(f"Variable {name!r}: a value or a list of values expected")
            interp.variables.set_index(name, [str(v) for v in values])
        read(interp)
    finally:
        interp.close()
    return interp
