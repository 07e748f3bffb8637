"""Bad lines in a small valid deck (tests/bad_lines): pyliggghts stops on each with LIGGGHTS' own
message and the deck line, and the dry run reports the same error on the same line.

``expected.txt`` is what Debian's LIGGGHTS printed (``python tests/bad_lines/generate.py``); the
live test reruns it.  pyliggghts keeps LIGGGHTS' wording and may name the offending word after
it (``Invalid fix style: "nve/sphre" (did you mean nve/sphere?)``).
"""

import contextlib
import io
import os
import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "bad_lines"))

import cases  # noqa: E402

from pyliggghts import cli  # noqa: E402
from pyliggghts.deck.dry_run import check_deck  # noqa: E402

EXPECTED = cases.expected()
CASES = [c for c in cases.cases() if c[0] in EXPECTED]


def same_message(ours, theirs):
    """LIGGGHTS' message, word for word, with at most a detail after it."""
    return ours == theirs or ours.startswith(theirs + ": ") or ours.startswith(theirs + " (")


def test_the_cases_are_many_and_recorded():
    assert len(CASES) >= 40
    assert {c[0] for c in CASES} == set(EXPECTED)


@pytest.mark.parametrize("name,line,text", CASES, ids=[c[0] for c in CASES])
def test_pyliggghts_stops_with_liggghts_message(name, line, text, tmp_path, monkeypatch):
    cases.prepare(tmp_path, line, text)
    monkeypatch.chdir(tmp_path)
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        status = cli.main(["-in", "in.deck", "-log", "none", "-screen", "none"])
    at, theirs = EXPECTED[name]
    # the error line (a hint, such as the keywords a style takes, may follow it)
    last = [ln for ln in err.getvalue().splitlines() if ln.startswith("ERROR: ")][-1]
    assert status == 1
    assert last.startswith("ERROR: ") and last.endswith(f" (in.deck:{at})"), last
    assert same_message(last[len("ERROR: "):-len(f" (in.deck:{at})")], theirs), (last, theirs)


@pytest.mark.parametrize("name,line,text", CASES, ids=[c[0] for c in CASES])
def test_the_dry_run_reports_it_on_the_same_line(name, line, text, tmp_path, monkeypatch):
    cases.prepare(tmp_path, line, text)
    monkeypatch.chdir(tmp_path)
    report = io.StringIO()
    interp = check_deck("in.deck", report=report, out=io.StringIO())
    at, theirs = EXPECTED[name]
    first = interp.errors[0]
    assert (first.file, first.line) == ("in.deck", at)
    assert same_message(first.message, theirs), (first.message, theirs)
    assert report.getvalue().startswith(str(first))
    assert sorted(os.listdir(tmp_path)) == ["data.two", "in.deck", "plane.stl", "post"]
    assert os.listdir(tmp_path / "post") == []


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("name,line,text", CASES, ids=[c[0] for c in CASES])
def test_live_liggghts_prints_what_was_recorded(name, line, text, tmp_path):
    assert cases.liggghts_error(tmp_path, line, text) == EXPECTED[name]
