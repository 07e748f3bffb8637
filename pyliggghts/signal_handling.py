"""SIGINT and SIGTERM end a run at the end of the current step (as LIGGGHTS' signal handler does).

The first signal only records a request: the run notices it between two steps (the compiled loop
returns to Python often enough for that, see :mod:`pyliggghts.engine.run_monitor`), writes the
thermo line of the step it stopped at, prints its run summary and the step it stopped at, and the
deck is read no further; every output is then flushed and closed as at the end of a deck, and
the command exits with 128 + the signal's number (130, 143).  A second signal quits at once,
like LIGGGHTS' "Force quitting".

The handler itself writes nothing through Python's buffered streams: a signal can arrive in the
middle of a write to them, and the message is printed by the run instead.
"""

import os
import signal

SIGNALS = (signal.SIGINT, signal.SIGTERM)

_requested = None  # number of the first signal caught, None before
_reported = False  # whether the stop has been announced on the screen
_previous = {}


def requested():
    """The number of the signal that asked the run to stop, or None."""
    return _requested


def name():
    return signal.Signals(_requested).name if _requested is not None else None


def announce(ctx_message):
    """Print, once, LIGGGHTS' message that the signal was caught."""
    global _reported
    if _requested is None or _reported:
        return False
    _reported = True
    ctx_message("\nSIGINT/SIGTERM caught - quitting on first occasion.")
    return True


def exit_status():
    """The exit status of a process stopped by the signal (the shell's 128 + number)."""
    return 128 + _requested if _requested is not None else 0


def _handler(signum, frame):
    global _requested
    if _requested is not None:
        os.write(2, b"\nSecond SIGINT/SIGTERM caught - Force quitting.\n")
        os._exit(128 + signum)
    _requested = signum


def install():
    """Catch SIGINT and SIGTERM (only possible in the main thread; elsewhere nothing changes)."""
    global _requested, _reported
    _requested, _reported = None, False
    try:
        for sig in SIGNALS:
            _previous[sig] = signal.signal(sig, _handler)
    except ValueError:  # not the main thread
        _previous.clear()


def restore():
    """Put back the handlers that were there before ``install``."""
    global _requested, _reported
    for sig, handler in _previous.items():
        signal.signal(sig, handler)
    _previous.clear()
    _requested, _reported = None, False
