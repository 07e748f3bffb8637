"""LIGGGHTS' input-language commands (input.cpp): they act on the interpreter, not the engine.

clear, echo, if, include, jump, label, log, next, partition, print, quit, shell, variable.
"""

import os

from ..deck.interpreter import Quit
from ..deck.lines import Source
from ..deck.signature import Arg, Choice, File, Keyword, Messages, Signature, Word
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
    return Signature(name, args=args, rest=rest, most=most, messages=Messages(too_few=text, too_many=text))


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


@command("if")
def if_(ctx, cmd):
    args = cmd.args
    if len(args) < 3:
        raise cmd.illegal()
    # the test may have been quoted, so it is substituted again here
    test = ctx.substitute(args[0])
    btest = _boolean(ctx, test)
    if args[1] != "then":
        raise cmd.illegal()
    first = iarg = 2
    while iarg < len(args) and args[iarg] not in ("elif", "else"):
        iarg += 1
    if btest != 0.0:
        _run_commands(ctx, list(args[first:iarg]), cmd)
        return
    while iarg < len(args):
        if iarg + 2 > len(args):
            raise cmd.illegal()
        if args[iarg] == "elif":
            btest = _boolean(ctx, ctx.substitute(args[iarg + 1]))
            first = iarg + 2
        else:
            btest = 1.0
            first = iarg + 1
        iarg = first
        while iarg < len(args) and args[iarg] not in ("elif", "else"):
            iarg += 1
        if btest != 0.0:
            _run_commands(ctx, list(args[first:iarg]), cmd)
            return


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


@command("partition")
def partition(ctx, cmd):
    # one partition: "partition yes 1 cmd ..." runs the command, "partition no 1 ..." does not
    args = cmd.args
    if len(args) < 3 or args[0] not in ("yes", "no"):
        raise cmd.illegal()
    lo, hi = _bounds(args[1], 1, cmd)
    inside = lo <= 1 <= hi
    if inside == (args[0] == "yes"):
        # LIGGGHTS runs the rest of the line as read (quotes, $ and comment still in it)
        raw = ctx.current_text.split(None, 3)
        ctx.one(raw[3] if len(raw) == 4 else " ".join(args[2:]))


def _bounds(text, nmax, cmd):
    try:
        if "*" not in text:
            v = int(text)
            return v, v
        lo, hi = text.split("*", 1)
        return (int(lo) if lo else 1), (int(hi) if hi else nmax)
    except ValueError:
        raise cmd.illegal() from None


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


@command("shell")
def shell(ctx, cmd):
    args = cmd.args
    if not args:
        raise cmd.illegal()
    sub = args[0]
    if sub == "cd":
        if len(args) != 2:
            raise cmd.error("Illegal shell cd command")
        try:
            os.chdir(args[1])
        except (OSError, ValueError):  # ValueError: a NUL in the name
            ctx.warning(f"Shell command 'cd {args[1]}' failed")
    elif sub == "mkdir":
        if len(args) < 2:
            raise cmd.error("Illegal shell mkdir command")
        for d in args[1:]:
            try:
                _files(ctx).mkdir(d, 0o750)
            except (OSError, ValueError):  # ValueError: a NUL in the name
                pass  # LIGGGHTS ignores mkdir's result (the directory may exist)
    elif sub == "mv":
        if len(args) != 3:
            raise cmd.error("Illegal shell mv command")
        try:
            _files(ctx).rename(args[1], args[2])
        except (OSError, ValueError):  # ValueError: a NUL in the name
            pass
    elif sub in ("rm", "rmdir"):
        if len(args) < 2:
            raise cmd.error(f"Illegal shell {sub} command")
        for p in args[1:]:
            try:
                (_files(ctx).remove if sub == "rm" else _files(ctx).rmdir)(p)
            except (OSError, ValueError):  # ValueError: a NUL in the name
                pass
    elif sub == "putenv":
        if len(args) < 2:
            raise cmd.error("Illegal shell putenv command")
        for item in args[1:]:
            key, _, value = item.partition("=")
            try:
                os.environ[key] = value
            except ValueError:  # an empty name or a NUL: putenv() would fail as well
                pass
    else:
        ctx.flush()
        _files(ctx).shell(" ".join(args))


@command("variable")
def variable(ctx, cmd):
    try:
        ctx.variables.set(list(cmd.args))
    except DeckError as err:
        raise err.located(cmd.file, cmd.line) from None
