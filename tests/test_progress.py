"""Progress of long runs: on a terminal only (standard error), never in the log or on stdout."""

import io
import os
import select
import signal
import sys
import time

import pytest
from test_interruption import DECK, start

from pyliggghts import cli
from pyliggghts.io.progress import Progress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_a_terminal_gets_one_line_rewritten_in_place_after_the_delay():
    term = Terminal()
    p = Progress("auto", stream=term)
    p.update(100, 0, 1000, Progress.DELAY / 2, 50.0)
    assert term.getvalue() == ""  # a short run shows nothing
    p.update(500, 0, 1000, Progress.DELAY + 1, 50.0)
    text = term.getvalue()
    assert text.startswith("\rpyliggghts: step 500 of 0..1000 (50 %), 50 steps/s, ends in 0:10 (at ")
    assert text.endswith("\x1b[K") and "\n" not in text
    p.clear()
    assert term.getvalue().endswith("\r\x1b[K") and not p.shown


@pytest.mark.parametrize("mode,tty,shown", [("auto", False, False), ("none", True, False), ("always", False, True)])
def test_modes(mode, tty, shown):
    stream = Terminal() if tty else io.StringIO()
    Progress(mode, stream=stream).update(10, 0, 100, 60.0, 1.0)
    assert bool(stream.getvalue()) == shown
    if shown:  # not a terminal: whole lines
        assert stream.getvalue().endswith("\n") and "\r" not in stream.getvalue()


def test_the_estimate():
    line = Progress("always", stream=io.StringIO()).line(3000, 1000, 11000, 3725.0, 0.5, now=0.0)
    assert "step 3000 of 1000..11000 (20 %), 0.5 steps/s, ends in 4:26:40" in line and "ran 1:02:05" in line


def test_screen_output_erases_the_line_first(tmp_path, monkeypatch):
    from pyliggghts.deck.interpreter import Interpreter

    term = Terminal()
    screen = io.StringIO()
    interp = Interpreter(screen=screen)
    interp.progress = Progress("always", stream=term)
    interp.progress.tty = True
    interp.progress.update(1, 0, 10, 100.0, 1.0)
    interp.message("thermo line")
    assert term.getvalue().endswith("\r\x1b[K") and screen.getvalue() == "thermo line\n"


def test_bad_mode_is_refused(capsys):
    assert cli.main(["-progress", "sometimes", "-in", "x"]) == 1
    assert "ERROR: Illegal -progress command-line argument" in capsys.readouterr().err


def test_a_running_deck_on_a_terminal(tmp_path):
    """A real run with standard error on a pseudo-terminal: the progress line arrives there and
    neither on stdout nor in the log; the run is then stopped by SIGINT."""
    master, slave = os.openpty()
    try:
        proc, seen = start(tmp_path, [sys.executable, "-m", "pyliggghts"], stderr=slave)
        got, out = b"", b""
        fd = proc.stdout.fileno()
        deadline = time.monotonic() + 600  # far above the delay: only a broken progress reaches it
        while b"steps/s" not in got and time.monotonic() < deadline:
            # stdout is read too, so that the thermo lines never fill its pipe
            for ready in select.select([master, fd], [], [], 1.0)[0]:
                if ready == master:
                    got += os.read(master, 65536)
                else:
                    out += os.read(fd, 65536)
        proc.send_signal(signal.SIGINT)
        rest, _ = proc.communicate(timeout=600)
    finally:
        os.close(slave)
        os.close(master)
    assert proc.returncode == 130
    assert b"\rpyliggghts: step " in got and b"steps/s, ends in " in got
    out = "".join(seen) + out.decode() + rest
    log = (tmp_path / "log.long").read_text()
    assert "steps/s" not in out and "steps/s" not in log
    assert DECK.splitlines()[0] in log
