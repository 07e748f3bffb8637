"""``package omp N`` (and ``-package``/``-pk``, ``-suffix omp``) set the threads of the runs; without
them a small deck runs on one thread (engine/threads.py, ``run_threads``)."""

import io
import shutil
import subprocess

import numba
import pytest
from conftest import DATA

from pyliggghts import cli, run_deck
from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError
from pyliggghts.numba_support import thread_limit


def collision_deck(tmp_path, monkeypatch, head=""):
    shutil.copy(DATA / "collision" / "data.headon", tmp_path)
    text = (DATA / "collision" / "in.collision").read_text().replace("run\t\t3000", "run\t\t200")
    (tmp_path / "in.deck").write_text(head + text)
    monkeypatch.chdir(tmp_path)
    return "in.deck"


@pytest.fixture
def no_thread_setting(monkeypatch):
    monkeypatch.delenv("NUMBA_NUM_THREADS", raising=False)
    monkeypatch.delenv("OMP_NUM_THREADS", raising=False)
    yield
    numba.set_num_threads(thread_limit())


def test_package_omp_sets_the_threads_of_the_run(tmp_path, monkeypatch, no_thread_setting):
    for asked in (1, 2):
        deck = collision_deck(tmp_path, monkeypatch, f"package omp {asked}\n")
        numba.set_num_threads(thread_limit())
        run_deck(deck, screen=io.StringIO())
        assert numba.get_num_threads() == min(asked, thread_limit())


def test_a_small_deck_runs_on_one_thread_by_default(tmp_path, monkeypatch, no_thread_setting):
    deck = collision_deck(tmp_path, monkeypatch)
    numba.set_num_threads(thread_limit())
    run_deck(deck, screen=io.StringIO())
    assert numba.get_num_threads() == 1


def test_more_threads_than_numba_has_are_capped_with_a_warning(tmp_path, monkeypatch, no_thread_setting):
    limit = thread_limit()
    deck = collision_deck(tmp_path, monkeypatch, f"package omp {limit + 3}\n")
    screen = io.StringIO()
    run_deck(deck, screen=screen)
    assert numba.get_num_threads() == limit
    assert f"WARNING: package omp {limit + 3}: numba runs at most {limit} threads" in screen.getvalue()


def test_package_omp_star_or_zero_asks_for_omp_num_threads(monkeypatch, no_thread_setting):
    monkeypatch.setenv("OMP_NUM_THREADS", "1")
    for word in ("*", "0"):
        interp = Interpreter(screen=io.StringIO())
        interp.one(f"package omp {word}")
        assert interp.sim.package_threads == 1


def errors_of(lines):
    out = []
    for text in lines:
        interp = Interpreter(screen=io.StringIO())
        try:
            for line in text.split("\n"):
                interp.one(line)
        except DeckError as err:
            out.append(str(err).split(" (")[0])
        else:
            out.append(None)
    return out


LIGGGHTS_CASES = ["package", "region b block 0 1 0 1 0 1\ncreate_box 1 b\npackage omp 2", "package foo 2"]


def test_bad_package_lines_get_liggghts_messages():
    assert errors_of(LIGGGHTS_CASES) == ["ERROR: Illegal package command",
                                         "ERROR: Package command after simulation box is defined",
                                         "ERROR: Illegal package command"]
    assert errors_of(["package omp -1", "package omp 2 neigh maybe", "package gpu 1"]) == [
        "ERROR: Illegal number of OpenMP threads requested", "ERROR: Illegal package omp command",
        "ERROR: Package gpu is not available in pyliggghts"]


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="Debian's liggghts is not installed")
def test_liggghts_says_the_same_of_those_lines(tmp_path):
    for text, ours in zip(LIGGGHTS_CASES, errors_of(LIGGGHTS_CASES), strict=True):
        (tmp_path / "in.bad").write_text("atom_style granular\nunits si\n" + text + "\n")
        run = subprocess.run(["liggghts", "-in", "in.bad", "-log", "none"], cwd=tmp_path, capture_output=True,
                             stdin=subprocess.DEVNULL)
        # (LIGGGHTS' second copy of the message may carry stray bytes)
        text_out = (run.stdout + run.stderr).decode("utf-8", errors="replace")
        line = next(ln for ln in text_out.splitlines() if ln.startswith("ERROR"))
        assert line.startswith(ours + " ("), (text, line)


def test_the_command_line_flags_run_package(capsys, tmp_path, monkeypatch, no_thread_setting):
    deck = collision_deck(tmp_path, monkeypatch)
    for flags, threads in ((["-pk", "omp", "2"], 2), (["-package", "omp", "1"], 1), (["-sf", "omp"], None)):
        numba.set_num_threads(1)
        status = cli.main(["-in", deck, "-log", "none", *flags])
        out = capsys.readouterr().out
        assert status == 0
        assert numba.get_num_threads() == min(threads or thread_limit(), thread_limit())
        assert ("WARNING: -suffix" in out) == (flags[0] == "-sf")
    assert cli.main(["-in", deck, "-log", "none", "-pk"]) == 1
