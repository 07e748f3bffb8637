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
