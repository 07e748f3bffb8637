"""fix insert/rate/region against Debian LIGGGHTS 3.8 (tests/data/insertion_rate_region/in.rate_region).

120 spheres of two templates, 30 every 500 steps, into a block region above a floor; the deck
dumps with 15 digits right after each insertion step and every 500 steps after.  pyliggghts runs
it through the compiled step: the atom count of every thermo line, each inserted particle (1e-12)
and the whole trajectories, the floor contacts included (1e-10 m), are LIGGGHTS'.
"""

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from test_insertion_stream import agreement, check_insertions, frames, thermo

from pyliggghts import run_deck
from pyliggghts.engine import verlet
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "insertion_rate_region"
FIX_LINE = """nparticles 120 &
\t\tparticlerate 3000 insert_every 500 overlapcheck yes vel constant 0. 0. -0.5 region bc ntry_mc 10000"""


def copy_case(work, replace=None):
    shutil.copytree(DATA, work, ignore=shutil.ignore_patterns("post", "log.txt"))
    (work / "post").mkdir()
    if replace is not None:
        deck = (work / "in.rate_region").read_text()
        assert replace[0] in deck
        (work / "in.rate_region").write_text(deck.replace(*replace))
    return work


def test_rate_region_agrees_with_liggghts(tmp_path, monkeypatch):
    work = copy_case(tmp_path / "run")
    monkeypatch.chdir(work)
    monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    plans = []
    made = verlet.FastPlan
    monkeypatch.setattr(verlet, "FastPlan", lambda sim: plans.append(made(sim)) or plans[-1])
    sim = run_deck(str(work / "in.rate_region"), log=str(work / "log.pyliggghts"), screen=False).sim
    plans = [p for p in plans if p.sim is sim]
    assert len(plans) == 1 and plans[0].ok, plans[0].reason
    ins = sim.find_fix("ins")
    assert ins.ninsert_per == 30.0 and ins.ninserted == 120
    ours, theirs = frames(work / "post" / "dump.txt"), frames(DATA / "post" / "dump.txt")
    assert sorted(ours) == sorted(theirs)
    want, got = thermo(DATA / "log.txt", 5), thermo(work / "log.pyliggghts", 5)
    assert len(want) == 13 and [(s, n) for s, n, _ in got] == [(s, n) for s, n, _ in want]
    assert check_insertions(ours, theirs, {1, 501, 1001, 1501}) == 120
    assert agreement(ours, theirs) == (5501, None)
    np.testing.assert_allclose([k for _, _, k in got], [k for _, _, k in want], rtol=1e-7, atol=0)


@pytest.mark.parametrize("words, message", [
    # LIGGGHTS 3.8's messages for these lines (liggghts -in, one process)
    ("nparticles 120 particlerate 3000 overlapcheck yes vel constant 0. 0. -0.5 region bc ntry_mc 10000",
     "must define 'insert_every'"),
    ("nparticles 120 particlerate 3000 insert_every once region bc",
     "must not define 'particlerate' or 'massrate' for 'insert_every' = 0"),
    ("nparticles 120 particlerate 3000 insert_every 500 region bc overlapcheck yes",
     "unknown keyword or wrong keyword order"),
    ("particlerate 3000 insert_every 500 region bc", "must define either 'nparticles' or 'mass'"),
    ("nparticles 120 insert_every 500 region bc", "must define either 'massrate' or 'particlerate'"),
    ("nparticles 120 particlerate 3000 insert_every 500 region bc bogus 1", "unknown keyword or wrong keyword order"),
])
def test_bad_lines_give_liggghts_messages(tmp_path, monkeypatch, words, message):
    work = copy_case(tmp_path / "bad", (FIX_LINE, words))
    monkeypatch.chdir(work)
    with pytest.raises(DeckError) as err:
        run_deck(str(work / "in.rate_region"), screen=False)
    assert str(err.value).splitlines()[0].startswith(f"ERROR: Fix insert/rate/region (id ins): {message} (")


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_still_writes_the_committed_output(tmp_path):
    work = copy_case(tmp_path / "live")
    subprocess.run(["liggghts", "-in", "in.rate_region"], cwd=work, check=True, capture_output=True)
    assert (work / "post" / "dump.txt").read_text() == (DATA / "post" / "dump.txt").read_text()
