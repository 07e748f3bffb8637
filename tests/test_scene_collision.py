"""Two-sphere Hertz collisions (head-on and oblique) against Debian LIGGGHTS' dumps of the same decks."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
from conftest import DATA

from pyliggghts import run_deck

COLLISION = DATA / "collision"


def steps_of(path):
    """A one-file text dump with many steps -> {step: array sorted by id}."""
    out = {}
    lines = path.read_text().splitlines()
    k = 0
    while k < len(lines):
        if lines[k] == "ITEM: TIMESTEP":
            step = int(lines[k + 1])
            n = int(lines[k + 3])
            rows = np.array([[float(v) for v in line.split()] for line in lines[k + 9:k + 9 + n]])
            out[step] = rows[np.argsort(rows[:, 0])]
            k += 9 + n
        else:
            k += 1
    return out


@pytest.mark.parametrize("deck, dump", [("in.collision", "dump_headon.txt"),
                                         ("in.collision_oblique", "dump_oblique.txt")])
def test_collision_follows_liggghts(tmp_path, monkeypatch, deck, dump):
    for f in COLLISION.iterdir():
        shutil.copy(f, tmp_path / f.name)
    (tmp_path / "post").mkdir()
    monkeypatch.chdir(tmp_path)
    run_deck(str(tmp_path / deck), screen=False)
    ours, ref = steps_of(tmp_path / "post" / dump), steps_of(COLLISION / dump)
    assert sorted(ours) == sorted(ref) == list(range(0, 3001, 100))
    for step in ref:
        np.testing.assert_allclose(ours[step][:, 1:4], ref[step][:, 1:4], rtol=0, atol=1e-12, err_msg=f"x {step}")
        np.testing.assert_allclose(ours[step][:, 4:], ref[step][:, 4:], rtol=1e-9, atol=1e-9, err_msg=f"v {step}")


def test_second_run_loads_compiled_kernels_from_the_cache(tmp_path):
    for f in COLLISION.iterdir():
        shutil.copy(f, tmp_path / f.name)
    (tmp_path / "post").mkdir()
    probe = ("import sys, pyliggghts\n"
             "from pyliggghts.engine import fastloop\n"
             "pyliggghts.run_deck('in.collision', screen=False)\n"
             "s = fastloop.advance.stats\n"
             "print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))\n")
    for _ in range(2):  # the first run may compile (and fill the cache), the second must not
        done = subprocess.run([sys.executable, "-c", probe], cwd=tmp_path, capture_output=True, text=True,
                              check=True)
    hits, misses = (int(v) for v in done.stdout.split()[-2:])
    assert hits >= 1 and misses == 0
