"""Atoms that leave a fixed boundary, against Debian LIGGGHTS 3.8 on the same deck (tests/data/lost):
the trajectory and the atom counts, LIGGGHTS' thermo_modify lost ignore|warn|error, and the
warning that says which atoms were lost and when."""

import io
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
from conftest import DATA
from test_scene_collision import steps_of

from pyliggghts import run_deck
from pyliggghts.errors import DeckError

LOST = DATA / "lost"
EVENT = re.compile(r"^WARNING: Lost (\d+) atoms? at step (\d+) \(outside a fixed boundary of the box\): ids? (.*)$")


def deck_with(tmp_path, modify=None):
    for name in ("in.lost", "data.lost"):
        shutil.copy(LOST / name, tmp_path / name)
    deck = tmp_path / "in.lost"
    if modify is not None:
        deck.write_text(deck.read_text().replace("thermo\t\t100\n", f"thermo\t\t100\nthermo_modify\tlost {modify}\n"))
    return deck


def run_here(tmp_path, monkeypatch, modify=None):
    deck = deck_with(tmp_path, modify)
    monkeypatch.chdir(tmp_path)
    screen = io.StringIO()
    run_deck(str(deck), screen=screen)
    return screen.getvalue()


def thermo_rows(text):
    return [line.split() for line in text.splitlines() if re.match(r"^ +\d+ +\d+ +\S+ $", line)]


def liggghts_message(path, kind):
    """LIGGGHTS' lost-atoms lines of that kind, without its source location."""
    return [line.rsplit(" (", 1)[0] for line in (LOST / path).read_text().splitlines()
            if line.startswith(f"{kind}: Lost atoms")]


def assert_same_trajectory(ours_path, ref_path):
    ours, ref = steps_of(ours_path), steps_of(ref_path)
    assert sorted(ours) == sorted(ref)
    for step in ref:
        assert ours[step].shape == ref[step].shape, f"atom count at step {step}"
        np.testing.assert_array_equal(ours[step][:, 0], ref[step][:, 0])
        np.testing.assert_allclose(ours[step][:, 1:4], ref[step][:, 1:4], rtol=0, atol=1e-10, err_msg=f"x {step}")


def test_default_goes_on_as_liggghts_and_says_which_atoms_and_when(tmp_path, monkeypatch):
    screen = run_here(tmp_path, monkeypatch)
    assert_same_trajectory(tmp_path / "dump_lost.txt", LOST / "dump_default.txt")
    assert thermo_rows(screen) == thermo_rows((LOST / "screen_default.txt").read_text())
    events = [EVENT.match(line).groups() for line in screen.splitlines() if EVENT.match(line)]
    assert [(n, ids) for n, _, ids in events] == [("1", "3"), ("1", "4")]
    # each loss falls between the last LIGGGHTS dump that still holds the atom and the first without it
    ref = steps_of(LOST / "dump_default.txt")
    for (_, step, ids) in events:
        tag = float(ids)
        held = [s for s in sorted(ref) if tag in ref[s][:, 0]]
        assert held[-1] < int(step) <= held[-1] + 100
    assert not liggghts_message("screen_default.txt", "WARNING")  # LIGGGHTS itself says nothing


def test_explicit_ignore_is_silent(tmp_path, monkeypatch):
    screen = run_here(tmp_path, monkeypatch, "ignore")
    assert "Lost" not in screen
    assert_same_trajectory(tmp_path / "dump_lost.txt", LOST / "dump_default.txt")


def test_warn_prints_liggghts_warning_once(tmp_path, monkeypatch):
    screen = run_here(tmp_path, monkeypatch, "warn")
    ours = [line for line in screen.splitlines() if line.startswith("WARNING: Lost atoms")]
    assert ours == liggghts_message("screen_warn.txt", "WARNING") == ["WARNING: Lost atoms: original 3 current 3"]
    # ... at the thermo line where LIGGGHTS prints it: after step 900's line, before step 1000's
    lines = screen.splitlines()
    at = lines.index(ours[0])
    assert lines[at - 2].split()[:2] == ["900", "4"] and lines[at + 1].split()[:2] == ["1000", "3"]
    assert EVENT.match(lines[at - 1])
    assert thermo_rows(screen) == thermo_rows((LOST / "screen_warn.txt").read_text())
    assert len([line for line in lines if EVENT.match(line)]) == 2


def test_error_stops_at_the_thermo_line_with_liggghts_message(tmp_path, monkeypatch):
    with pytest.raises(DeckError) as info:
        run_here(tmp_path, monkeypatch, "error")
    (theirs,) = liggghts_message("screen_error.txt", "ERROR")
    assert f"ERROR: {info.value.message}" == theirs == "ERROR: Lost atoms: original 3 current 3"
    assert info.value.line == (tmp_path / "in.lost").read_text().splitlines().index("run\t\t2000") + 1
    # the dumps up to that step are written, as LIGGGHTS writes them before its thermo line
    assert_same_trajectory(tmp_path / "dump_lost.txt", LOST / "dump_error.txt")


def test_error_through_the_command_line(tmp_path):
    deck = deck_with(tmp_path, "error")
    proc = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", deck.name, "-log", "none"], cwd=tmp_path,
                          capture_output=True, text=True)
    assert proc.returncode == 1
    # the run command's line
    assert proc.stderr.strip().splitlines()[-1] == "ERROR: Lost atoms: original 3 current 3 (in.lost:26)"
    assert "Traceback" not in proc.stderr
    assert "WARNING: Lost 1 atom at step 1000 (outside a fixed boundary of the box): id 3" in proc.stdout


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("modify", [None, "error"])
def test_against_liggghts_run_now(tmp_path, monkeypatch, modify):
    """Both engines on the deck, here and now (the committed outputs stand in where LIGGGHTS is absent)."""
    theirs_dir = tmp_path / "liggghts"
    theirs_dir.mkdir()
    deck = deck_with(theirs_dir, modify)
    done = subprocess.run(["liggghts", "-in", deck.name, "-log", "none", "-echo", "none"], cwd=theirs_dir,
                          capture_output=True, text=True, errors="replace", timeout=600)
    ours_dir = tmp_path / "pyliggghts"
    ours_dir.mkdir()
    if modify == "error":
        with pytest.raises(DeckError) as info:
            run_here(ours_dir, monkeypatch, modify)
        (theirs,) = [line.rsplit(" (", 1)[0] for line in done.stdout.splitlines() if line.startswith("ERROR:")]
        assert theirs == f"ERROR: {info.value.message}"
    else:
        assert done.returncode == 0
        screen = run_here(ours_dir, monkeypatch, modify)
        assert thermo_rows(screen) == thermo_rows(done.stdout)
    assert_same_trajectory(ours_dir / "dump_lost.txt", theirs_dir / "dump_lost.txt")
