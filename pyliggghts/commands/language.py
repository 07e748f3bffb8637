"""LIGGGHTS' input-language commands (input.cpp): they act on the interpreter, not the engine.

clear, echo, if, include, jump, label, log, next, partition, print, quit, shell, variable.
"""

import os

from ..deck.interpreter import Quit
from ..deck.lines import Source
from ..deck.signature import Arg, Choice, File, Keyword, Messages, Signature, Value, Variants, Word
from ..deck.variables import VARIABLE
from ..errors import DeckError
from ..io.output_files import OutputFiles
from ..registry import command


def _files(ctx):
    """Where the deck's files are made: the simulation's (a dry run's makes none); the language
    also runs on a simulation without one."""
    return getattr(ctx.sim, "files", None) or OutputFiles()


def _illegal(name):
    return f"Illegal {name} command"


def _words(name, *args, most=None, rest=None):
    """A command of a few words, each wrong count LIGGGHTS' 'Illegal <name> command'."""
    text = _illegal(name)
    most = len(args) + (1 if rest else 0) if most is None else most
    return Signature(name, args=args, rest=rest, most=most, messages=Messages.wrong_count(text))


@command("clear", _words("clear"))
def clear(ctx, cmd, params):
    reset = getattr(ctx.sim, "clear", None)
    if callable(reset):
        reset()


ECHO_MODES = {"none": (False, False), "screen": (True, False), "log": (False, True), "both": (True, True)}


@command("echo", _words("echo", Arg("style", Choice(*ECHO_MODES, message=_illegal("echo")))))
def echo(ctx, cmd, params):
    ctx.echo_screen, ctx.echo_log = ECHO_MODES[params.style]


def _run_commands(ctx, commands, cmd):
    if not commands or any(c == "" for c in commands):
        raise cmd.illegal()
    ctx.ifthenelse_depth += 1
    try:
        for text in commands:
            ctx.one(text)
    finally:
        ctx.ifthenelse_depth -= 1


# Input::ifthenelse: the test, 'then' and its commands, then any elif/else clauses; 'then' is
# looked at once the test was evaluated (an error in the test comes first, as in LIGGGHTS)
IF = Signature("if", args=(Arg("boolean", doc="substituted again, then evaluated"), Arg("then", doc="the word then")),
               rest=Arg("command", Word(), attr="words", missing=_illegal("if"),
                        doc="commands, then elif boolean f1 f2 ..., else e1 e2 ..."),
               messages=Messages(too_few=_illegal("if")),
               syntax="if boolean then t1 t2 ... elif boolean f1 f2 ... elif boolean f1 f2 ... else e1 e2 ...")


@command("if", IF)
def if_(ctx, cmd, params):
    # the test may have been quoted, so it is substituted again here
    btest = _boolean(ctx, ctx.substitute(params.boolean))
    if params.then != "then":
        raise cmd.illegal()
    for kind, test, commands in _clauses(params.words, cmd):
        if kind == "elif":  # each test is evaluated only when its turn comes
            btest = _boolean(ctx, ctx.substitute(test))
        elif kind == "else":
            btest = 1.0
        if btest != 0.0:
            _run_commands(ctx, commands, cmd)
            return


def _clauses(words, cmd):
    """The clauses of an if line in turn, each (then|elif|else, the elif's test, its commands);
    a clause that lacks its words is illegal when its turn comes, as LIGGGHTS finds it."""
    end = _clause_end(words, 0)
    yield "then", None, list(words[:end])
    while end < len(words):
        if end + 2 > len(words):
            raise cmd.illegal()
        kind = words[end]
        test, first = (words[end + 1], end + 2) if kind == "elif" else (None, end + 1)
        end = _clause_end(words, first)
        yield kind, test, list(words[first:end])


def _clause_end(words, first):
    end = first
    while end < len(words) and words[end] not in ("elif", "else"):
        end += 1
    return end


def _boolean(ctx, text):
    if text.startswith("property_"):
        # LIGGGHTS: true if a fix property/global of that name exists
        if len(text) < 11:
            raise DeckError("Illegal if command, length of argument too short")
        find = getattr(ctx.sim, "property_global", None)
        return 1.0 if callable(find) and find(text[9:]) is not None else 0.0
    return ctx.evaluator.evaluate_boolean(text)


@command("include", _words("include", Arg("file", File())))
def include(ctx, cmd, params):
    if ctx.ifthenelse_depth:
        raise cmd.error("Cannot use include command within an if command")
    ctx.push_source(Source.open(params.file))


@command("jump", _words("jump", Arg("file", File(), doc="a deck, or SELF"), most=2,
                        rest=Arg("label", Word(), doc="where reading goes on")))
def jump(ctx, cmd, params):
    if ctx.jump_skip:
        ctx.jump_skip = False
        return
    target = params.file
    if not ctx.files:
        raise cmd.error("Jump command outside an input file")
    if target == "SELF":
        source = ctx.files[-1]
        if source.name == "<stdin>":
            raise cmd.error("jump SELF is not allowed when using stdin, use -in instead")
        # LIGGGHTS rewinds the open file and reads it again from the start
        source.rewind()
    else:
        ctx.files[-1] = Source.open(target)
    if params.label:
        ctx.label_active = True
        ctx.labelstr = params.label[0]
        ctx.label_from = (cmd.file, cmd.line)


@command("label", _words("label", Arg("ID", Word())))
def label(ctx, cmd, params):
    if ctx.label_active and ctx.labelstr == params.ID:
        ctx.label_active = False


@command("log", _words("log", Arg("file", File(), doc="or none"), most=2,
                       rest=Arg("append", Choice("append", message=_illegal("log")))))
def log(ctx, cmd, params):
    ctx.set_log(params.file, bool(params.append))


NEXT = Signature("next", rest=Arg("variables", Word(), missing=_illegal("next"),
                                 doc="variables of one style, each moved to its next value"))


@command("next", NEXT)
def next_(ctx, cmd, params):
    if ctx.variables.next(params.variables):
        ctx.jump_skip = True


class PartitionRange(Value):
    """Universe::bounds of partition's N: ``N``, ``*``, ``N*``, ``*N`` or ``M*N`` (one partition
    here: ``*`` ends at 1); the value is (lo, hi)."""

    meta = "N|M*N"

    def read(self, word):
        try:
            if "*" not in word:
                return int(word), int(word)
            lo, hi = word.split("*", 1)
            return (int(lo) if lo else 1), (int(hi) if hi else 1)
        except ValueError:
            raise DeckError(_illegal("partition")) from None


PARTITION = Signature("partition", messages=Messages(too_few=_illegal("partition")), args=(
    Arg("style", Choice("yes", "no", message=_illegal("partition")), doc="run the command inside N, or outside"),
    Arg("N", PartitionRange(), attr="bounds", doc="the partitions")),
    rest=Arg("command", Word(), attr="words", missing=_illegal("partition"), doc="the rest of the line, as read"))


@command("partition", PARTITION)
def partition(ctx, cmd, params):
    # one partition: "partition yes 1 cmd ..." runs the command, "partition no 1 ..." does not
    lo, hi = params.bounds
    if (lo <= 1 <= hi) == (params.style == "yes"):
        # LIGGGHTS runs the rest of the line as read (quotes, $ and comment still in it)
        raw = ctx.current_text.split(None, 3)
        ctx.one(raw[3] if len(raw) == 4 else " ".join(params.words))


_PRINT = "Illegal print command: "
_PRINT_YES_NO = Choice("yes", "no", message=_PRINT + "'{keyword}' must be yes or no, not '{word}'")
PRINT = Signature("print", args=(Arg("text", doc="substituted once more when printed"),), messages=Messages(
    too_few=_illegal("print"), missing=_PRINT + "missing value after '{keyword}'",
    unknown=_PRINT + "unknown keyword '{word}'"), keywords=(
    Keyword("file", File(), repeat="list", doc="write the text to a new file"),
    Keyword("append", File(), repeat="list", doc="append the text to a file"),
    Keyword("screen", _PRINT_YES_NO, default="yes"),
    Keyword("newline", _PRINT_YES_NO, default="yes"),
))


@command("print", PRINT)
def print_(ctx, cmd, params):
    text = ctx.substitute(params.text)
    files = [(path, "w" if key == "file" else "a") for key, path in params.sequence if key in ("file", "append")]
    screen = params.screen == "yes"
    end = "\n" if params.newline == "yes" else ""
    handles = []
    for path, mode in files:
        try:
            handles.append(_files(ctx).open(path, mode, encoding="utf-8", errors="surrogateescape"))
        except (OSError, ValueError):  # ValueError: a NUL in the name
            raise cmd.error(f"Cannot open print file {path}") from None
    if screen:
        ctx.write(text + end)
    for fh in handles:
        with fh:
            fh.write(text + end)


@command("quit", _words("quit"))
def quit_(ctx, cmd, params):
    raise Quit()


def _shell(sub, *args, most=None, rest=None):
    """One sub-command of shell, each wrong count LIGGGHTS' 'Illegal shell <sub> command'."""
    text = f"Illegal shell {sub} command"
    if rest is not None:
        rest = Arg(rest[0], File(), attr="paths", missing=text, doc=rest[1])
    return Signature("shell", args=(Arg("sub", Choice(sub)),) + args, rest=rest, most=most,
                     messages=Messages.wrong_count(text))


# Input::shell: its own sub-commands; any other line goes to the system's shell
SHELL = Variants("shell", at=0, missing=_illegal("shell"), table={
    "cd": _shell("cd", Arg("dir", File(), attr="paths"), most=2),
    "mkdir": _shell("mkdir", rest=("dir", "made with mode 750; one that exists is no error")),
    "mv": _shell("mv", Arg("old", File()), Arg("new", File()), most=3),
    "rm": _shell("rm", rest=("file", "removed; one that is not there is no error")),
    "rmdir": _shell("rmdir", rest=("dir", "removed; one that is not there is no error")),
    "putenv": _shell("putenv", rest=("var=value", "set in the environment of the run")),
}, default=Signature("shell", rest=Arg("word", Word(), attr="words", doc="the line, run by the system's shell")))


@command("shell", SHELL)
def shell(ctx, cmd, params):
    sub = params.variant
    if sub == "cd":
        try:
            os.chdir(params.paths)
        except (OSError, ValueError):  # ValueError: a NUL in the name
            ctx.warning(f"Shell command 'cd {params.paths}' failed")
    elif sub == "mv":
        try:
            _files(ctx).rename(params.old, params.new)
        except (OSError, ValueError):  # ValueError: a NUL in the name
            pass
    elif sub in ("mkdir", "rm", "rmdir"):
        files = _files(ctx)
        act = {"mkdir": lambda d: files.mkdir(d, 0o750), "rm": files.remove, "rmdir": files.rmdir}[sub]
        for path in params.paths:
            try:
                act(path)
            except (OSError, ValueError):  # ValueError: a NUL in the name; LIGGGHTS ignores the result
                pass
    elif sub == "putenv":
        for item in params.paths:
            key, _, value = item.partition("=")
            try:
                os.environ[key] = value
            except ValueError:  # an empty name or a NUL: putenv() would fail as well
                pass
    else:
        ctx.flush()
        _files(ctx).shell(" ".join(params.words))


@command("variable", VARIABLE, parses=False)
def variable(ctx, cmd):
    """The variable table reads the words through VARIABLE (``-var`` defines its variables so too)."""
    try:
        ctx.variables.set(list(cmd.args))
    except DeckError as err:
        raise err.located(cmd.file, cmd.line) from None
