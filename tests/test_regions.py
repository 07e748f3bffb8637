"""Regions (block, cylinder, sphere; side, INF, EDGE) and their random points, against Debian
LIGGGHTS 3.8: ``tests/data/regions/in.regions`` counts the grid points each region holds
(``group ... region``), points on the surfaces included; ``log_liggghts.txt`` is LIGGGHTS' log."""

import io
import math
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck
from pyliggghts.engine.random_park import RanPark
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "regions"
COUNTS = re.compile(r"^counts (.*)$", re.M)


def counts(text):
    return COUNTS.findall(text)[-1]


def test_regions_hold_the_grid_points_liggghts_counts(tmp_path, monkeypatch):
    shutil.copytree(DATA, tmp_path / "r")
    monkeypatch.chdir(tmp_path / "r")
    screen = io.StringIO()
    run_deck("in.regions", screen=screen)
    assert counts(screen.getvalue()) == counts((DATA / "log_liggghts.txt").read_text())


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_still_counts_the_committed_numbers(tmp_path):
    shutil.copytree(DATA, tmp_path / "r")
    out = subprocess.run(["liggghts", "-in", "in.regions", "-log", "none"], cwd=tmp_path / "r", check=True,
                         capture_output=True, text=True, timeout=600).stdout
    assert counts(out) == counts((DATA / "log_liggghts.txt").read_text())


def test_ran_park_is_the_minimal_standard_generator():
    # Park & Miller (1988): from seed 1, the 10000th state is 1043618065
    rng = RanPark(1)
    for _ in range(10000):
        rng.uniform()
    assert rng.seed == 1043618065
    rng.reset(15485863)
    assert rng.uniform() == 16807 * 15485863 % 2147483647 / 2147483647


def _region(run_text, line, box="region box block -1 1 -1 1 -1 1 units box\ncreate_box 1 box\n"):
    interp = run_text("atom_style granular\nunits si\n" + box + line + "\n")
    return interp.sim, interp.sim.regions[line.split()[1]]


@pytest.mark.parametrize("line", [
    "region r block -0.5 0.5 -0.2 0.6 0 0.3 units box",
    "region r cylinder y 0.1 -0.2 0.4 -0.5 0.5 units box",
    "region r sphere 0.1 0 -0.1 0.45 units box",
])
def test_random_points_keep_clear_of_the_surface_by_the_cut(run_text, line):
    sim, reg = _region(run_text, line)
    cut = 0.08
    pts = np.array([reg.generate_random_shrinkby_cut(sim, cut) for _ in range(300)])
    assert reg.match(pts).all()
    # every point moved by less than the cut in any direction stays inside
    for d in np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 1] / np.sqrt(3)]):
        assert reg.match(pts + 0.999 * cut * d).all() and reg.match(pts - 0.999 * cut * d).all()
    assert not reg.match_cut(pts[0], 1e-12)


def test_monte_carlo_volume_of_a_sphere(run_text):
    sim, reg = _region(run_text, "region r sphere 0 0 0 0.5 units box")
    vol, local = reg.volume_mc(sim, 200000, False, 0.0)
    assert vol == local
    assert abs(vol - 4.0 / 3.0 * math.pi * 0.125) < 0.01
    # the volume a centre 0.1 from the surface may take
    vol_cut, _ = reg.volume_mc(sim, 200000, True, 0.1)
    assert abs(vol_cut - vol) < 0.01  # LIGGGHTS' global volume ignores the cut; its local one did not


def test_region_seed_must_be_a_prime_above_10000(run_text):
    with pytest.raises(DeckError, match="random seed value is > 10000 and a prime number"):
        _region(run_text, "region r block 0 1 0 1 0 1 seed 12345 units box")
    sim, reg = _region(run_text, "region r block 0 1 0 1 0 1 seed 32452843 units box")
    assert reg.random.seed == 32452843


def test_create_box_needs_a_bounding_box(run_text):
    with pytest.raises(DeckError, match="Create_box region does not support a bounding box"):
        run_text("atom_style granular\nunits si\nregion r cylinder z 0 0 0.5 0 1 side out units box\ncreate_box 1 r\n")


def test_units_lattice_without_a_lattice_is_box_units(run_text):
    interp = run_text("atom_style granular\nunits si\nregion b block 0 1 0 2 0 3\ncreate_box 1 b\n")
    assert "Created orthogonal box = (0 0 0) to (1 2 3)" in interp.screen_text
