"""No deck ends in a traceback, a signal or a hang: the fuzzer's fixed CI set, and the minimal decks
of the failures it and the reliability issue found (tests/data/fuzz)."""

import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import deck_fuzzer as fz
import pytest

FUZZ = Path(__file__).parent / "data" / "fuzz"


def expected():
    rows = []
    for line in (FUZZ / "expected.txt").read_text().splitlines():
        if line.startswith("#"):
            continue
        parts = [p.strip() for p in line.split(" | ")]
        rows.append((parts[0], parts[1], len(parts) > 2 and parts[2] == "liggghts"))
    return rows


@pytest.fixture(scope="module")
def warm_seeds():
    """Every seed deck once, unchanged, in one worker: numba's cache is filled before any mutant
    runs under the hang detector."""
    return fz.run_mutants(fz.warm_items(), workers=1, hang_seconds=3600)


def test_seed_decks_end_cleanly_or_with_a_located_error(warm_seeds):
    outcomes = Counter(o for o, _ in warm_seeds.values())
    assert set(outcomes) <= {"clean", "error"}, warm_seeds
    assert outcomes["clean"] >= 10  # the engine decks do run


def test_ci_mutants(warm_seeds):
    outcomes = fz.run_mutants(fz.mutant_set(fz.CI_SEED, fz.CI_COUNT), workers=2)
    assert len(outcomes) == fz.CI_COUNT
    bugs = {i: o for i, o in outcomes.items() if fz.is_bug(o[0])}
    assert not bugs, "\n".join(f"mutant {i}: {o} {e[-400:]}" for i, (o, e) in bugs.items())
    counts = Counter(o for o, _ in outcomes.values())
    # the set exercises both endings, not only decks that fail at their first line
    assert counts["clean"] > 20 and counts["error"] > 100, counts


def test_mutants_are_reproducible_and_varied():
    decks = fz.seed_decks()
    assert fz.mutant(7, 3, decks) == fz.mutant(7, 3, decks)
    names = Counter(n for i in range(300) for n in fz.mutant(fz.CI_SEED, i, decks)[3])
    assert {op.__name__ for op in fz.MUTATIONS} <= set(names)
    damaged = [n for n in names if "(" in n]  # data files and meshes damaged
    assert any("data" in n for n in damaged) and any(".stl" in n for n in damaged)
    assert not any(b"shell" in line.split()[:1] for _, _, lines in decks for line in lines if line.split())


@pytest.mark.parametrize("status,stdout,stderr,want", [
    (0, "ok\n", "", "clean"),
    (1, "", "ERROR: Illegal run command (in.x:3)\n", "error"),
    (1, "", "ERROR: Cannot open input script x\n", "unlocated"),
    (1, "", 'Traceback (most recent call last):\n  File "x"\nValueError\n', "traceback"),
    (2, "", "", "exit 2"),
])
def test_classify(status, stdout, stderr, want):
    assert fz.classify(status, stdout, stderr) == want
    assert fz.is_bug(want) == (want not in ("clean", "error"))


def test_a_worker_that_stops_answering_is_a_hang(warm_seeds):
    """The hang detector itself: a deck that runs longer than the limit is killed and reported."""
    folder, name, lines = next(d for d in fz.seed_decks() if d[1] == "in.hydrogel_multicontact")
    outcomes = fz.run_mutants([(0, folder, name, b"\n".join(lines), {})], workers=1, hang_seconds=0.01)
    assert outcomes[0][0] == "hang"


@pytest.mark.parametrize("deck,line,_", expected(), ids=[row[0] for row in expected()])
def test_regression_deck(tmp_path, deck, line, _):
    shutil.copy(FUZZ / deck, tmp_path / deck)
    (tmp_path / "post").mkdir()
    run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", deck, "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=900)
    assert "Traceback" not in run.stderr
    if line == "clean":  # the deck runs to its end
        assert run.returncode == 0 and run.stderr == "", run.stderr
        return
    assert run.returncode == 1, run.stderr
    assert run.stderr.splitlines()[-1] == line


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("deck,line", [(d, m) for d, m, same in expected() if same])
def test_regression_deck_message_is_liggghts(tmp_path, deck, line):
    shutil.copy(FUZZ / deck, tmp_path / deck)
    (tmp_path / "post").mkdir()
    cmd = ["liggghts", "-in", deck, "-log", "none", "-echo", "none"]
    if shutil.which("stdbuf"):  # an MPI abort drops buffered output
        cmd = ["stdbuf", "-o0", "-e0", *cmd]
    run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace", timeout=120)
    theirs = next(x for x in (run.stdout + run.stderr).splitlines() if x.startswith("ERROR"))
    assert theirs.rsplit(" (", 1)[0] == line.rsplit(" (", 1)[0]
