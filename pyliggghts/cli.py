"""``pyliggghts``: the command line of ``liggghts``, flag for flag.

    pyliggghts -in in.deck [-var NAME VALUE ...] [-log FILE|none] [-echo none|screen|log|both]
               [-screen FILE|none] [-progress none|auto|always] [-h]
    pyliggghts --list-styles
    pyliggghts --help-style "fix multicontact/halfspace"

Without ``-in`` the deck is read from standard input.  ``-package omp N`` (``-pk``) runs ``package
omp N`` before the deck, as in LAMMPS, and ``-suffix omp`` runs ``package omp *`` as LIGGGHTS does;
``-suffix``, ``-partition``, ``-nocite``, ``-cuda`` and ``-reorder`` are otherwise accepted and
ignored with a warning.
"""

import ctypes
import gc
import os
import sys

from . import __version__, signal_handling
from .errors import DeckError

# Every flag and tool, in the order ``-h`` and the README list them: (spellings, meaning).  The
# README's table is made from these lists too (``readme_tables``; tests/test_cli.py compares).
FLAGS = [
    (("-in FILE", "-i FILE"), "read the deck from FILE (without it, from standard input)"),
    (("-var NAME VALUE ...", "-v"), "define an index-style variable; several values allowed; the deck cannot "
                                    "redefine it"),
    (("-log FILE|none", "-l"), "log file (default log.liggghts)"),
    (("-echo none|screen|log|both", "-e"), "echo deck lines (default: to the log only)"),
    (("-screen FILE|none", "-sc"), "screen output to FILE, or nowhere"),
    (("-progress none|auto|always",), "steps/s and estimated end of long runs on standard error (auto: when "
                                      "it is a terminal; never in the log)"),
    (("-h", "-help"), "print this list of flags and tools"),
    (("-suffix X", "-sf X"), "accepted with a warning (no accelerated styles); -sf omp also runs "
                              "package omp *, as LIGGGHTS does"),
    (("-partition ...", "-p"), "accepted, ignored with a warning (one partition only)"),
    (("-nocite", "-nc"), "accepted, ignored with a warning"),
    (("-package omp N ...", "-pk"), "run package omp N ... before the deck: the threads of the run (0 or *: "
                                    "every core)"),
    (("-cuda X", "-c X"), "accepted, ignored with a warning"),
    (("-reorder A B", "-ro A B"), "accepted, ignored with a warning"),
    (("--dry-run",), "read the whole deck, integrate nothing, write no file, report every error "
                     "(docs/dry-run.md)"),
    (("--list-styles",), "every command and style pyliggghts knows"),
    (("--help-style \"fix NAME\"",), "the syntax, keywords, defaults and ranges of a style (fix, compute, "
                                      "dump, pair_style) or a command, from its signature"),
    (("--version",), "the version"),
]
TOOLS = [
    (("pyliggghts crosscheck DECK ...",), "run a deck through LIGGGHTS and pyliggghts and compare what they "
                                          "write (docs/crosscheck.md)"),
    (("pyliggghts chart DECK --vary ...",), "error against wall time over time steps, skins or a variable, "
                                            "both engines (docs/stability.md)"),
    (("pyliggghts vtk DUMP... --dt DT",), "dump custom text files to VTK files and a .vtk.series time index "
                                          "for ParaView"),
    (("pyliggghts compile",), "compile every kernel of every style once (what the first run does)"),
    (("pyliggghts check DECK ...",), "the dry run of a deck, as -in DECK --dry-run (docs/dry-run.md)"),
]


def _help_rows(rows):
    width = max(len(", ".join(spellings)) for spellings, _ in rows) + 2
    return "".join(f"  {', '.join(spellings):<{width}}{meaning}\n" for spellings, meaning in rows)


HELP = (f"pyliggghts {__version__}: runs LIGGGHTS 3.8 input decks.\n\n"
        "Usage: pyliggghts [options] [-in FILE]    (the deck is read from stdin without -in)\n\n"
        "Options (the same as liggghts'):\n" + _help_rows(FLAGS) +
        "\nTools (each has its own -h):\n" + _help_rows(TOOLS))


def readme_tables():
    """The README's tables of flags and tools (Markdown), made from ``FLAGS`` and ``TOOLS``."""

    def cell(spellings):
        return ", ".join("`" + s.replace("|", "\\|") + "`" for s in spellings)

    lines = ["| flag | meaning |", "|---|---|"]
    lines += [f"| {cell(sp)} | {meaning} |" for sp, meaning in FLAGS]
    lines += ["", "| tool | what it does |", "|---|---|"]
    lines += [f"| {cell(sp)} | {meaning} |" for sp, meaning in TOOLS]
    return "\n".join(lines) + "\n"


# flags accepted for compatibility: name -> (aliases, number of values, warning)
IGNORED = {
    "-suffix": (("-sf",), 1, "-suffix: pyliggghts has no accelerated styles (-suffix omp runs package omp *, "
                             "which sets the threads)"),
    "-partition": (("-p",), None, "-partition has no effect in pyliggghts (one partition only)"),
    "-nocite": (("-nc",), 0, "-nocite has no effect in pyliggghts"),
    "-cuda": (("-c",), 1, "-cuda has no effect in pyliggghts"),
    "-reorder": (("-ro",), 2, "-reorder has no effect in pyliggghts"),
}
ALIASES = {"-i": "-in", "-v": "-var", "-l": "-log", "-e": "-echo", "-sc": "-screen", "-help": "-h",
           "-pk": "-package"}
for _flag, (_aliases, _n, _w) in IGNORED.items():
    for _a in _aliases:
        ALIASES[_a] = _flag


class Options:
    def __init__(self):
        self.infile = None
        self.variables = []  # (name, [values])
        self.log = "log.liggghts"
        self.echo = None
        self.screen = None  # None = stdout
        self.progress = "auto"
        self.help = False
        self.list_styles = False
        self.help_style = None
        self.dry_run = False
        self.version = False
        self.warnings = []
        self.commands = []  # deck commands the flags stand for, run before the deck


def _values(argv, i):
    """The values after flag i, up to the next flag: their end."""
    j = i + 1
    while j < len(argv) and not argv[j].startswith("-"):
        j += 1
    return j


def _help_style_words(argv, i, bad):
    """``--help-style "fix NAME"`` or ``--help-style fix NAME``: the next index and the text."""
    from .registry import HELP_CATEGORY

    if i + 1 >= len(argv):
        raise bad
    text = argv[i + 1]
    if text in HELP_CATEGORY and i + 2 < len(argv):
        return i + 3, f"{text} {argv[i + 2]}"
    return i + 2, text


def parse_args(argv):
    """Parse argv as liggghts does; raise DeckError('Invalid command-line argument') on misuse."""
    opts = Options()
    bad = DeckError("Invalid command-line argument")
    i = 0
    n = len(argv)
    while i < n:
        flag = ALIASES.get(argv[i], argv[i])
        if flag == "--list-styles":
            opts.list_styles = True
            i += 1
        elif flag == "--help-style":
            i, opts.help_style = _help_style_words(argv, i, bad)
        elif flag == "--dry-run":
            opts.dry_run = True
            i += 1
        elif flag == "--version":
            opts.version = True
            i += 1
        elif flag == "-h":
            opts.help = True
            i += 1
        elif flag == "-progress":
            if i + 1 >= n or argv[i + 1] not in ("none", "auto", "always"):
                raise DeckError("Illegal -progress command-line argument: none, auto or always expected")
            opts.progress = argv[i + 1]
            i += 2
        elif flag in ("-in", "-log", "-screen", "-echo"):
            if i + 1 >= n:
                raise bad
            value = argv[i + 1]
            if flag == "-in":
                opts.infile = value
            elif flag == "-log":
                opts.log = value
            elif flag == "-screen":
                opts.screen = value
            else:
                if value not in ("none", "screen", "log", "both"):
                    raise DeckError("Illegal echo command")
                opts.echo = value
            i += 2
        elif flag == "-var":
            if i + 2 >= n:
                raise bad
            j = i + 3
            while j < n and not argv[j].startswith("-"):
                j += 1
            opts.variables.append((argv[i + 1], argv[i + 2 : j]))
            i = j
        elif flag == "-package":
            j = _values(argv, i)
            if j == i + 1:
                raise bad
            opts.commands.append(" ".join(["package", *argv[i + 1:j]]))
            i = j
        elif flag in IGNORED:
            _, count, warning = IGNORED[flag]
            opts.warnings.append(warning)
            if flag == "-suffix" and i + 1 < n and argv[i + 1] == "omp":
                opts.commands.append("package omp *")
            if count is None:  # all following values up to the next flag
                i = _values(argv, i)
            else:
                if i + count >= n:
                    raise bad
                i += 1 + count
        else:
            raise bad
    return opts


def _open_screen(opts):
    if opts.screen is None:
        return sys.stdout
    if opts.screen == "none":
        return False
    try:
        return open(opts.screen, "w", encoding="utf-8", errors="surrogateescape")
    except (OSError, ValueError):  # ValueError: a NUL in the name
        raise DeckError(f"Cannot open screen file {opts.screen}") from None


SUBCOMMANDS = {"crosscheck": "pyliggghts.crosscheck.cli", "chart": "pyliggghts.chart.cli",
               "vtk": "pyliggghts.io.dump_to_vtk", "compile": "pyliggghts.compile_all",
               "check": "pyliggghts.deck.dry_run"}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    # tools built on the engine: `pyliggghts crosscheck DECK …`, `pyliggghts chart DECK …`,
    # `pyliggghts vtk DUMP… --dt DT`
    if argv and argv[0] in SUBCOMMANDS:
        import importlib

        return importlib.import_module(SUBCOMMANDS[argv[0]]).main(argv[1:])
    for stream in (sys.stdout, sys.stderr):
        # deck bytes that are not UTF-8 pass through to the screen unchanged, as in LIGGGHTS
        reconfigure = getattr(stream, "reconfigure", None)
        if reconfigure is not None:
            try:
                reconfigure(errors="surrogateescape")
            except (ValueError, OSError):
                pass
    try:
        opts = parse_args(argv)
    except DeckError as err:
        print(err, file=sys.stderr)
        return 1
    if opts.help:
        sys.stdout.write(HELP)
        return 0
    if opts.version:
        print(f"pyliggghts {__version__}")
        return 0
    if opts.help_style is not None:
        return _print_help_style(opts.help_style)
    if opts.list_styles:
        from . import registry

        print("\n".join(registry.listing()))
        print("tools (pyliggghts TOOL -h): " + ", ".join(sp[0].split()[1] for sp, _ in TOOLS))
        return 0
    if opts.dry_run:
        from .deck.dry_run import dry_run

        return dry_run(opts)
    return run(opts)


def _print_help_style(text):
    from . import registry

    try:
        signature = registry.signature_of(text)
    except DeckError as err:
        print(err, file=sys.stderr)
        return 1
    print("\n".join(signature.help_lines()))
    return 0


def console_main():
    """The ``pyliggghts`` command: ``main()``, then an exit that skips the interpreter's last
    garbage collection.

    At exit Python collects every object still alive; numba's compiler and type registries are
    about 120 000 of them by the time a deck's kernels are loaded, and the collection took 0.4 s
    of a 2.2 s start-up deck here (a script that loads one cached kernel: 1.8 s, 1.4 s without
    it).  Everything the run wrote is closed by then; frozen objects are not collected, the rest
    of the exit (atexit, flushing the standard streams) runs as before.
    """
    status = main()
    gc.freeze()
    return status


def _load_numba():
    """numba, loaded with what no kernel needs out of sight (numba_support says what and why)."""
    from .numba_support import hide_optional_imports

    hide_optional_imports()


def _pin_mmap_threshold():
    """Keep glibc's mmap threshold at 1 MiB and its trim threshold at 4 MiB.

    glibc raises the mmap threshold to the size of each large block freed, up to 32 MB; numpy's
    arrays of that size then come from the heap, whose freed pages stay resident between the
    pieces still in use: box_100000's peak is 289 MB that way, 225 MB with these settings (2 000 steps).
    Blocks below 1 MiB stay on the heap: the multicontact sums allocate a few of 0.1-0.5 MB at
    every step, and mapping them afresh each time (glibc's initial 128 KiB) cost the multicontact
    tutorial a fifth of its time.  A pinned mmap threshold also pins the trim threshold, at
    128 KiB: the heap then shrank and grew again at every step of that deck (2 s of system time in
    8 000 steps); 4 MiB of free heap are kept instead.
    """
    try:
        libc = ctypes.CDLL("libc.so.6")
        libc.mallopt(-3, 1024 * 1024)  # M_MMAP_THRESHOLD
        libc.mallopt(-1, 4 * 1024 * 1024)  # M_TRIM_THRESHOLD
    except (OSError, AttributeError):
        pass  # not glibc


def run(opts):
    """Run the deck with SIGINT/SIGTERM caught: they end the run after the current step."""
    signal_handling.install()
    try:
        status = _run(opts)
        stopped = signal_handling.exit_status()
        return stopped if stopped and status == 0 else status
    finally:
        signal_handling.restore()


def _run(opts):
    _pin_mmap_threshold()
    _load_numba()
    from .deck.interpreter import BANNER, Interpreter
    from .io.progress import Progress

    interp = None
    screen = None
    try:
        screen = _open_screen(opts)
        log = None if opts.log == "none" else opts.log
        interp = Interpreter(screen=screen, log=log)
        interp.progress = Progress(opts.progress)
        if opts.echo is not None:
            interp.echo_screen = opts.echo in ("screen", "both")
            interp.echo_log = opts.echo in ("log", "both")
        interp.message(BANNER.format(version=__version__))
        for warning in opts.warnings:
            interp.warning(warning)
        for name, values in opts.variables:
            interp.variables.set_index(name, values)
        for text in opts.commands:
            interp.one(text)
        if opts.infile is None:
            data = sys.stdin.buffer.read() if hasattr(sys.stdin, "buffer") else sys.stdin.read()
            if isinstance(data, bytes):
                data = data.decode("utf-8", errors="surrogateescape")
            interp.run_text(data, "<stdin>")
        else:
            if not os.path.exists(opts.infile):
                raise DeckError(f"Cannot open input script {opts.infile}")
            interp.run_file(opts.infile)
    except DeckError as err:
        _report(interp, err)
        _close(interp, screen)
        return 1
    except KeyboardInterrupt:
        _close(interp, screen)
        return 130
    except BaseException:
        # an internal failure keeps its traceback, but the log and the outputs are flushed first
        _close(interp, screen)
        raise
    status = 0
    try:
        _close(interp, screen, raise_errors=True)
    except DeckError as err:
        _report(None, err)
        status = 1
    return status


def _report(interp, err):
    text = str(err)
    if interp is not None:
        interp.flush()
        if interp.logfile is not None:
            interp.logfile.write(text + "\n")
    sys.stdout.flush()
    print(text, file=sys.stderr)
    if err.note:
        print(err.note, file=sys.stderr)


def _close(interp, screen, raise_errors=False):
    try:
        if interp is not None:
            interp.close()
    except DeckError:
        if raise_errors:
            raise
    finally:
        if screen and screen is not sys.stdout:
            screen.close()


if __name__ == "__main__":
    sys.exit(console_main())
