"""ramp(), vdisplace(), swiggle() and cwiggle() during a run (against Debian LIGGGHTS' screen), the
run command's start/stop keywords, and LIGGGHTS' error when those formulas are used between runs."""

import io
import re
import shutil
import subprocess

import pytest
from conftest import DATA

from pyliggghts import run_deck
from pyliggghts.errors import DeckError

RUN_BOUNDS = DATA / "run_bounds"
THERMO_OR_PRINT = re.compile(r"^( +Step | *\d+ +-?\d+ |R )")


def printed_values(text):
    """The thermo headers and lines and the deck's own prints, in order."""
    return [line for line in text.splitlines() if THERMO_OR_PRINT.match(line)]


def run_copy(tmp_path, monkeypatch, extra=""):
    for f in RUN_BOUNDS.iterdir():
        shutil.copy(f, tmp_path / f.name)
    deck = tmp_path / "in.ramp"
    deck.write_text(deck.read_text() + extra)
    monkeypatch.chdir(tmp_path)
    screen = io.StringIO()
    run_deck(str(deck), screen=screen)
    return screen.getvalue()


def test_time_functions_print_what_liggghts_prints(tmp_path, monkeypatch):
    ours = printed_values(run_copy(tmp_path, monkeypatch))
    ref = printed_values((RUN_BOUNDS / "screen_liggghts.txt").read_text())
    assert len(ref) == 32  # 6 headers, 22 thermo lines, 4 prints between the parts of run every
    assert ours == ref


def test_ramp_between_runs_is_liggghts_error(tmp_path, monkeypatch):
    with pytest.raises(DeckError) as info:
        run_copy(tmp_path, monkeypatch, "print ${r}\n")
    assert info.value.message == "Cannot use ramp in variable formula between runs"
    assert info.value.line == 30


@pytest.mark.parametrize("line, message", [
    ("run 100 start 50", "Run command start value is after start of run"),
    ("run 100 stop 50", "Run command stop value is before end of run"),
    ("run 100 upto stop 99", "Run command stop value is before end of run"),
    ("run 100 start -1", "Invalid run command start/stop value"),
])
def test_start_stop_errors_are_liggghts(run_text, line, message):
    # the messages of Debian LIGGGHTS 3.8 for the same lines
    deck = "units si\nregion b block 0 1 0 1 0 1 units box\ncreate_box 1 b\n" + line + "\n"
    with pytest.raises(DeckError) as info:
        run_text(deck)
    assert info.value.message == message


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_time_functions_against_liggghts_run_now(tmp_path, monkeypatch):
    """Both engines on the deck, here and now (the committed screen stands in where LIGGGHTS is absent)."""
    theirs = tmp_path / "liggghts"
    theirs.mkdir()
    for f in RUN_BOUNDS.iterdir():
        shutil.copy(f, theirs / f.name)
    done = subprocess.run(["liggghts", "-in", "in.ramp", "-log", "none", "-echo", "none"], cwd=theirs,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0
    ours = tmp_path / "pyliggghts"
    ours.mkdir()
    assert printed_values(run_copy(ours, monkeypatch)) == printed_values(done.stdout)
