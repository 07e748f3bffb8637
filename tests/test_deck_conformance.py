"""Conformance: the project's own decks give the same screen transcript as Debian's LIGGGHTS.

The expected transcripts in tests/conformance/expected/ were produced by
``python tests/conformance/generate.py`` from the ``liggghts`` binary; the live test reruns
LIGGGHTS to show those files are still what it prints.
"""

import shutil
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "conformance"))

import harness  # noqa: E402

DECKS = harness.deck_names()


def _diff(theirs, ours):
    import difflib

    return "\n".join(difflib.unified_diff(theirs, ours, "liggghts", "pyliggghts", lineterm=""))


def test_there_are_decks_and_expected_outputs():
    assert len(DECKS) >= 20
    for name in DECKS:
        assert (harness.EXPECTED / f"{name}.out").exists(), name


@pytest.mark.parametrize("name", DECKS)
def test_pyliggghts_matches_recorded_liggghts(name, tmp_path):
    theirs = harness.expected(name)
    ours, status = harness.transcript_pyliggghts(name, tmp_path)
    assert harness.same(theirs, ours), _diff(theirs, ours)
    failed = any(line.startswith("ERROR: ") for line in theirs)
    assert status == (1 if failed else 0)


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("name", DECKS)
def test_live_liggghts_matches_recorded_and_pyliggghts(name, tmp_path):
    live = harness.transcript_liggghts(name, tmp_path / "liggghts")
    assert live == harness.expected(name), _diff(harness.expected(name), live)
    ours, _ = harness.transcript_pyliggghts(name, tmp_path / "pyliggghts")
    assert harness.same(live, ours), _diff(live, ours)
