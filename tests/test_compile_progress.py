"""numba's compilation is told on standard error, whatever the deck's screen is."""

import io

from conftest import copy_example
from numba import njit

from pyliggghts import compile_progress, run_deck
from pyliggghts.engine import verlet


def test_the_kernels_numba_compiles_are_counted():
    stream = io.StringIO()
    progress = compile_progress._Progress(stream)
    try:
        @njit  # a fresh function: numba compiles it now (no cache)
        def twice(a):
            return 2.0 * a

        @njit
        def plus_twice(a):
            return a + twice(a)

        assert plus_twice(1.5) == 4.5
        progress.finish(None)
    finally:
        progress.close()
    assert progress.count == 2  # the kernel and its callee
    assert stream.getvalue().splitlines()[-1].startswith("pyliggghts: compiled 2 kernels in ")
    progress.finish(None)  # nothing more compiled: nothing more said
    assert len(stream.getvalue().splitlines()) == 1


def test_a_first_run_says_so_on_stderr_with_the_screen_off(tmp_path, monkeypatch, capsys):
    copy_example("collision", tmp_path)
    monkeypatch.chdir(tmp_path)
    # as in a process whose numba cache lacks the compiled time loop
    monkeypatch.setattr(compile_progress, "_progress", None)
    monkeypatch.setattr(compile_progress, "_time_loop_cached", lambda: False)
    monkeypatch.setattr(verlet, "_compile_checked", False)
    log = io.StringIO()
    try:
        run_deck("in.collision", screen=False, log=log)
    finally:
        compile_progress._progress.close()
    err = capsys.readouterr().err
    notice = "pyliggghts: compiling the engine's kernels (first run after installing: every kernel of every style"
    assert err.startswith(notice)
    assert err.count("compiling the engine's kernels") == 1  # the engine's own notice is not repeated
    assert "compiling the engine's kernels (first run" not in capsys.readouterr().out
