"""numba's compilation of the engine's kernels, told on standard error whatever the deck's screen
is (a file, ``none``, a stream given to ``run_deck``): a first run after installing compiles for
a minute or more, and a silent minute looks like a hang.

* Before the first run of a process whose numba cache lacks the compiled time loop: one line
  saying that it compiles, and how long that took here (``ESTIMATE``); then every kernel of every
  style is compiled (``compile_all``), so that later decks, whatever their styles, find them cached.
* While numba compiles: how many kernels are done and for how long it has been compiling, on one
  rewritten line when standard error is a terminal, else a line every ``EVERY`` seconds.
* After the run that compiled: the count and the time.

The counts come from numba's own compile events (``numba_support.listen_to_compilations``): one per kernel
compiled, none for a kernel loaded from the cache.  The log gets the first and last lines.
"""

import sys
import time

from . import numba_support

EVERY = 15.0  # seconds between progress lines when standard error is not a terminal
ESTIMATE = ("every kernel of every style, once for all decks: about three minutes of CPU on a 2-core "
            "machine; cached afterwards")


def _time_loop_cached():
    """Whether numba's cache holds the compiled time loop (what a first run lacks)."""
    from .engine import fastloop

    return numba_support.is_cached(fastloop.__file__, "advance")


class _Progress:
    """A numba event listener counting the kernels compiled."""

    def __init__(self, stream=None):
        self._stream = stream  # None: the standard error of the moment (a test may swap it)
        self.count = 0
        self.reported = 0
        self.first = None
        self.last_line = 0.0
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self._stop = numba_support.listen_to_compilations(self.started, self.ended)

    @property
    def stream(self):
        return sys.stderr if self._stream is None else self._stream

    def close(self):
        self._stop()

    def started(self, ev):
        if self.first is None:
            self.first = self.last_line = time.perf_counter()

    def ended(self, ev):
        self.count += 1
        now = time.perf_counter()
        dispatcher = (ev.data or {}).get("dispatcher")
        name = getattr(getattr(dispatcher, "py_func", None), "__name__", "?")
        elapsed = now - (self.first or now)
        if self.tty:
            self.stream.write(f"\rpyliggghts: {_kernels(self.count)} compiled in {elapsed:.0f} s (last: {name})\033[K")
            self.stream.flush()
        elif now - self.last_line >= EVERY:
            self.last_line = now
            self.stream.write(f"pyliggghts: {_kernels(self.count)} compiled in {elapsed:.0f} s (last: {name})\n")
            self.stream.flush()

    def finish(self, ctx):
        """After a run: the count and time of what this run compiled, if anything."""
        if self.count == self.reported:
            return
        elapsed = time.perf_counter() - (self.first or time.perf_counter())
        text = f"pyliggghts: compiled {_kernels(self.count - self.reported)} in {elapsed:.0f} s (cached for later runs)"
        self.reported = self.count
        self.first = None
        if self.tty:
            self.stream.write("\n")
        self.stream.write(text + "\n")
        self.stream.flush()
        if ctx is not None:
            ctx.write(text + "\n", screen=False)


def _kernels(n):
    return f"{n} kernel" + ("" if n == 1 else "s")


_progress = None


def before_run(ctx):
    """At each ``run``: the first time, say whether this process compiles, and start counting."""
    global _progress
    if _progress is not None:
        return
    from .engine import verlet

    _progress = _Progress()
    if not _time_loop_cached():
        text = f"pyliggghts: compiling the engine's kernels (first run after installing: {ESTIMATE})"
        sys.stderr.write(text + "\n")
        sys.stderr.flush()
        if ctx is not None:
            ctx.write(text + "\n", screen=False)
        # every kernel of every style now, so that no later deck compiles again
        from . import compile_all

        if not compile_all.running:
            compile_all.compile_all()
    # this module says it now, on standard error: the engine's own notice (to the deck's screen) would repeat it
    verlet._compile_checked = True


def after_run(ctx):
    if _progress is not None:
        _progress.finish(ctx)
