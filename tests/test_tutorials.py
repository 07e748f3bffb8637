"""LIGGGHTS' granular tutorials run unmodified (cut at a step, as ``pyliggghts crosscheck
--until`` cuts them) and agree with Debian LIGGGHTS 3.8 (tests/tutorials.py lists them).

Agreement, as the tutorials issue defines it: the same atom count at every thermo step, and the
kinetic energy within LIGGGHTS' own spread.  That spread is measured on LIGGGHTS: the same deck
with a neighbour skin 1.5 times larger (another order of summation, the same physics).  A
difference at step k is allowed three times the largest spread up to k, and no less than the
8 digits a thermo line prints.  The decks run through the compiled step.
"""

import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

sys.path.insert(0, str(Path(__file__).parent))

from make_reference_tutorials import cut_deck  # noqa: E402
from tutorials import TUTORIALS  # noqa: E402

from pyliggghts import run_deck  # noqa: E402
from pyliggghts.crosscheck.readers import read_thermo  # noqa: E402

PRINTED = 2e-7  # the relative precision of a thermo column (%.8g)


def thermo(path):
    """(step, atoms, ke) rows of every thermo block of a log, the set-up line of each run dropped
    where the previous run printed the same step."""
    rows = []
    for block in read_thermo(path):
        cols = list(block.columns)
        data = np.asarray(block.rows)
        step, atoms, ke = (data[:, cols.index(c)] for c in ("Step", "Atoms", "KinEng"))
        for r in zip(step, atoms, ke, strict=True):
            if rows and rows[-1][0] == r[0]:
                continue
            rows.append(r)
    return np.array(rows)


def allowed(ref, skin):
    """The kinetic energy difference allowed at each thermo step."""
    spread = np.maximum.accumulate(np.abs(skin[:, 2] - ref[:, 2]))
    return np.maximum(3.0 * spread, PRINTED * np.abs(ref[:, 2]) + 1e-300)


def run_tutorial(tut, work, monkeypatch):
    shutil.copytree(tut.data, work, ignore=shutil.ignore_patterns("log_*"))
    (work / "post").mkdir(exist_ok=True)
    cut_deck(work, tut)
    monkeypatch.chdir(work)
    monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    interp = run_deck(tut.deck, log=str(work / "log.txt"), screen=False)
    return interp, thermo(work / "log.txt")


@pytest.mark.parametrize("tut", TUTORIALS, ids=[t.name for t in TUTORIALS])
def test_tutorial_agrees_with_liggghts(tut, tmp_path, monkeypatch):
    interp, ours = run_tutorial(tut, tmp_path / tut.name, monkeypatch)
    ref = thermo(tut.data / "log_liggghts.txt")
    skin = thermo(tut.data / "log_liggghts_skin.txt")
    np.testing.assert_array_equal(ours[:, 0], ref[:, 0], err_msg="thermo steps")
    np.testing.assert_array_equal(ours[:, 1], ref[:, 1], err_msg="atom counts")
    diff = np.abs(ours[:, 2] - ref[:, 2])
    bad = np.nonzero(diff > allowed(ref, skin))[0]
    assert bad.size == 0, (f"kinetic energy outside LIGGGHTS' spread at steps {ref[bad, 0].astype(int).tolist()}: "
                           f"ours {ours[bad, 2].tolist()}, LIGGGHTS {ref[bad, 2].tolist()}")
    assert all(interp.sim.compiled_runs), f"runs that took the Python step: {interp.sim.compiled_runs}"


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("tut", TUTORIALS, ids=[t.name for t in TUTORIALS])
def test_liggghts_still_writes_the_committed_log(tut, tmp_path):
    work = tmp_path / tut.name
    shutil.copytree(tut.data, work, ignore=shutil.ignore_patterns("log_*"))
    (work / "post").mkdir(exist_ok=True)
    cut_deck(work, tut)
    subprocess.run(["liggghts", "-in", tut.deck, "-log", "log.txt"], cwd=work, check=True, capture_output=True,
                   timeout=1800)
    np.testing.assert_array_equal(thermo(work / "log.txt"), thermo(tut.data / "log_liggghts.txt"))
