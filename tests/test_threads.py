"""One thread or two: the same output, bit for bit (the pair contacts and the multicontact sums
run on the threads; the force sums and everything else run on one)."""

import filecmp
import os
import subprocess
import sys

import pytest
from conftest import copy_example


@pytest.mark.parametrize("deck", ["in.hydrogel_default", "in.hydrogel_multicontact"])
def test_one_and_two_threads_write_identical_files(tmp_path, deck):
    steps = 1500 if deck.endswith("default") else 300
    outs = []
    for threads in (1, 2):
        work = copy_example("hydrogel", tmp_path / f"t{threads}")
        text = (work / deck).read_text().replace("run             ${ts_move} upto", f"run {steps} upto\nquit")
        (work / "in.short").write_text(text)
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.short", "-log", "none", "-screen", "none"],
                       cwd=work, env=env, check=True)
        outs.append(work / "post")
    names = sorted(p.name for p in outs[0].iterdir())
    assert any(n.startswith("piston_force") for n in names)
    for name in names:
        assert filecmp.cmp(outs[0] / name, outs[1] / name, shallow=False), name


def test_a_large_box_runs_its_atom_loops_on_the_threads_with_the_same_bits(tmp_path):
    # above PARALLEL_MIN_ATOMS the integration, force sums and displacement check run per atom on
    # the threads: one thread or two must still write the same dump
    import importlib.util
    from pathlib import Path

    from pyliggghts.engine.integrate import PARALLEL_MIN_ATOMS

    root = Path(__file__).parent.parent / "benchmarks"
    spec = importlib.util.spec_from_file_location("make_scenes", root / "make_scenes.py")
    scenes = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(scenes)
    n = PARALLEL_MIN_ATOMS + 2000
    outs = []
    for threads in (1, 2):
        work = scenes.make_box(n, tmp_path / f"t{threads}")
        (work / "post").mkdir(exist_ok=True)
        env = dict(os.environ, NUMBA_NUM_THREADS=str(threads))
        subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.box", "-var", "nsteps", "300", "-log",
                        "none", "-screen", "none"], cwd=work, env=env, check=True)
        outs.append((work / "post" / "final.dump").read_bytes())
    assert len(outs[0].splitlines()) > n and outs[0] == outs[1]
