"""``pyliggghts``: the command line of ``liggghts``, flag for flag.

    pyliggghts -in in.deck [-var NAME VALUE ...] [-log FILE|none] [-echo none|screen|log|both]
               [-screen FILE|none] [-progress none|auto|always] [-h]
    pyliggghts --list-styles

Without ``-in`` the deck is read from standard input.  ``-suffix``, ``-partition``, ``-nocite``,
``-package`` and ``-cuda`` are accepted and ignored with a warning.
"""

import ctypes
import gc
import os
import sys

from . import __version__, signal_handling
from .errors import DeckError

HELP = f"""\
pyliggghts {__version__}: runs LIGGGHTS 3.8 input decks.

Usage: pyliggghts [options] [-in FILE]    (the deck is read from stdin without -in)

Options (the same as liggghts'):
  -in FILE, -i FILE               read the deck from FILE
  -var NAME VALUE ..., -v         define an index-style variable (several values allowed)
  -log FILE|none, -l              log file (default log.liggghts)
  -echo none|screen|log|both, -e  echo deck lines (default: log)
  -screen FILE|none, -sc          screen output to FILE, or nowhere
  -progress none|auto|always      steps/s and estimated end of long runs on standard error
                                  (auto: when it is a terminal; never in the log)
  -h, -help                       this help
  -suffix X, -sf X                accepted, ignored (no accelerated styles)
  -partition ..., -p              accepted, ignored (one partition only)
  -nocite, -nc                    accepted, ignored
  --list-styles                   print every command and style pyliggghts knows
  --version                       print the version
"""

# flags accepted for compatibility: name -> (aliases, number of values, warning)
IGNORED = {
    "-suffix": (("-sf",), 1, "-suffix has no effect in pyliggghts (no accelerated styles)"),
    "-partition": (("-p",), None, "-partition has no effect in pyliggghts (one partition only)"),
    "-nocite": (("-nc",), 0, "-nocite has no effect in pyliggghts"),
    "-package": (("-pk",), None, "-package has no effect in pyliggghts"),
    "-cuda": (("-c",), 1, "-cuda has no effect in pyliggghts"),
    "-reorder": (("-ro",), 2, "-reorder has no effect in pyliggghts"),
}
ALIASES = {"-i": "-in", "-v": "-var", "-l": "-log", "-e": "-echo", "-sc": "-screen", "-help": "-h"}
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
        self.version = False
        self.warnings = []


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
        elif flag in IGNORED:
            _, count, warning = IGNORED[flag]
            opts.warnings.append(warning)
            if count is None:  # all following values up to the next flag
                j = i + 1
                while j < n and not argv[j].startswith("-"):
                    j += 1
                i = j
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


SUBCOMMANDS = {"crosscheck": "pyliggghts.crosscheck.cli", "chart": "pyliggghts.chart.cli"}


def main(argv=None):
    argv = sys.argv[1:] if argv is None else list(argv)
    # tools built on the engine: `pyliggghts crosscheck DECK …`, `pyliggghts chart DECK …`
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
    if opts.list_styles:
        from . import registry

        print("\n".join(registry.listing()))
        return 0
    return run(opts)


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
    """Import numba's array functions and its cffi typing with what no kernel needs out of sight,
    and take numba's objects out of the garbage collector's rounds, when numba is not loaded yet.

    numba imports SciPy, when it is installed, only to find BLAS for ``np.dot`` and
    ``np.linalg`` inside compiled code (0.3 s of a run's start-up here), cffi with its C parser to
    type cffi functions (25 ms and 1.5 MB before the first kernel loads), and PyYAML to read a
    ``.numba_config.yaml`` (24 ms), which is only hidden where the folder has no such file.  No
    kernel of the engine calls the first two, so the command line hides them for those imports;
    all can be imported normally afterwards.

    The objects numba made by then live as long as the process.  Frozen, they are no longer
    traversed by each full collection of the start-up (two of 30-80 ms each while the deck's
    kernels load, one of 17-39 ms instead).
    """
    if "numba" in sys.modules:
        return
    hidden = [name for name in ("scipy", "cffi") if name not in sys.modules]
    if "yaml" not in sys.modules and not os.path.exists(".numba_config.yaml"):
        hidden.append("yaml")
    for name in hidden:
        sys.modules[name] = None  # makes "import scipy" fail at once
    try:
        import numba.core.typing.cffi_utils  # noqa: F401
        import numba.np.arraymath  # noqa: F401
    finally:
        for name in hidden:
            del sys.modules[name]
    gc.freeze()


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
