"""How far a long run is: steps per second and the estimated end, on a terminal only.

The line goes to standard error and is never written to the log, so logs stay LIGGGHTS' logs.
On a terminal it is one line rewritten in place and erased before any other screen output
(``clear``); ``-progress always`` writes it to a pipe or file too, as whole lines, less often.
Short runs show nothing: the first line comes after ``DELAY`` seconds of a run.
"""

import sys
import time

MODES = ("none", "auto", "always")


def _duration(seconds):
    seconds = int(round(seconds))
    h, rest = divmod(seconds, 3600)
    m, s = divmod(rest, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m}:{s:02d}"


class Progress:
    DELAY = 2.0  # seconds of a run before its first progress line
    EVERY_TTY = 0.5  # seconds between two updates on a terminal
    EVERY_PIPE = 10.0  # ... and elsewhere

    def __init__(self, mode="auto", stream=None):
        if mode not in MODES:
            raise ValueError(mode)
        self.stream = sys.stderr if stream is None else stream
        isatty = getattr(self.stream, "isatty", None)
        self.tty = bool(isatty and isatty())
        self.enabled = mode == "always" or (mode == "auto" and self.tty)
        self.shown = False  # a line is on the terminal now
        self.last = None

    def line(self, step, first, last, elapsed, rate, now=None):
        """The progress text of a run from step ``first`` to ``last``, at ``step``."""
        total = max(last - first, 1)
        done = step - first
        text = f"pyliggghts: step {step} of {first}..{last} ({100.0 * done / total:.0f} %)"
        if rate > 0:
            left = (last - step) / rate
            end = time.strftime("%H:%M:%S", time.localtime((time.time() if now is None else now) + left))
            text += f", {rate:.4g} steps/s, ends in {_duration(left)} (at {end}), ran {_duration(elapsed)}"
        return text

    def update(self, step, first, last, elapsed, rate):
        if not self.enabled or elapsed < self.DELAY:
            return
        now = time.monotonic()
        if self.last is not None and now - self.last < (self.EVERY_TTY if self.tty else self.EVERY_PIPE):
            return
        self.last = now
        text = self.line(step, first, last, elapsed, rate)
        try:
            if self.tty:
                self.stream.write(f"\r{text}\x1b[K")
                self.shown = True
            else:
                self.stream.write(text + "\n")
            self.stream.flush()
        except (OSError, ValueError):
            self.enabled = False  # the terminal went away: the run goes on without

    def clear(self):
        """Erase the line from the terminal (before other output, and at the end of a run)."""
        if self.shown:
            self.shown = False
            try:
                self.stream.write("\r\x1b[K")
                self.stream.flush()
            except (OSError, ValueError):
                self.enabled = False

    def end_run(self):
        self.clear()
        self.last = None
