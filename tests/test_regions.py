"""Regions (block, cylinder, sphere, plane, cone, prism; side, INF, EDGE) and their random points,
against Debian LIGGGHTS 3.8: ``tests/data/regions/in.regions`` and ``in.regions_more`` count the
grid points each region holds (``group ... region``), points on the surfaces included;
``log_liggghts.txt`` and ``log_more_liggghts.txt`` are LIGGGHTS' logs."""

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


DECKS = [("in.regions", "log_liggghts.txt"), ("in.regions_more", "log_more_liggghts.txt")]


@pytest.mark.parametrize("deck, log", DECKS)
def test_regions_hold_the_grid_points_liggghts_counts(tmp_path, monkeypatch, deck, log):
    shutil.copytree(DATA, tmp_path / "r")
    monkeypatch.chdir(tmp_path / "r")
    screen = io.StringIO()
    run_deck(deck, screen=screen)
    assert counts(screen.getvalue()) == counts((DATA / log).read_text())


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("deck, log", DECKS)
def test_liggghts_still_counts_the_committed_numbers(tmp_path, deck, log):
    shutil.copytree(DATA, tmp_path / "r")
    out = subprocess.run(["liggghts", "-in", deck, "-log", "none"], cwd=tmp_path / "r", check=True,
                         capture_output=True, text=True, timeout=600).stdout
    assert counts(out) == counts((DATA / log).read_text())


def test_scalar_and_array_inside_agree_on_the_grid(tmp_path, monkeypatch):
    shutil.copytree(DATA, tmp_path / "r")
    monkeypatch.chdir(tmp_path / "r")
    grid = np.array([line.split()[4:7] for line in (DATA / "data.grid").read_text().splitlines()
                     if len(line.split()) == 7], dtype=np.float64)
    sim = run_deck("in.regions_more", screen=io.StringIO()).sim
    for reg in sim.regions.values():
        assert list(reg.inside(grid)) == [reg.inside_point(*p) for p in grid], reg.id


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
    "region r cone z 0.1 -0.1 0.5 0.2 -0.6 0.7 units box",
    "region r cone x 0 0.1 0.0 0.6 -0.7 0.5 units box",
    "region r prism -0.5 0.4 -0.4 0.5 -0.3 0.6 0.2 -0.3 0.1 units box",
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


def test_plane_has_no_bounding_box_and_keeps_its_side(run_text):
    sim, reg = _region(run_text, "region r plane 0.1 0 0 2 0 0 units box")
    assert not reg.bboxflag
    assert reg.match_point((0.1, 0.5, 0.5)) and not reg.match_point((0.0999, 0, 0))
    assert reg.match_cut((0.15, 0, 0), 0.08) and not reg.match_cut((0.25, 0, 0), 0.08)
    with pytest.raises(DeckError, match="Impossible to generate random points"):
        reg.generate_random(sim)


@pytest.mark.parametrize("line, message", [
    ("region r plane 0 0 0 0 0 0", "Illegal region plane command"),
    ("region r cone w 0 0 1 0 0 1", "Illegal region cylinder command"),
    ("region r cone z 0 0 -1 0 0 1", "Illegal radius in region cone command"),
    ("region r cone z 0 0 0 0 0 1", "Illegal radius in region cone command"),
    ("region r cone z 0 0 1 0 0.5 0.5", "Illegal cone length in region cone command"),
    ("region r prism 0 1 0 1 1 1 0 0 0", "Illegal region prism command"),
    ("region r prism INF INF 0 1 0 1 0.1 0 0", "Illegal region prism command"),
    ("region r prism 0 1 0 1 INF INF 0 0 0.1", "Illegal region prism command"),
])
def test_plane_cone_prism_refuse_what_liggghts_refuses(run_text, line, message):
    with pytest.raises(DeckError, match=message):
        _region(run_text, line)


def test_cone_with_an_edge_low_end_reaches_the_box_side(run_text):
    # LIGGGHTS 3.8 takes the box's side as hi when lo is EDGE, and along y when hi is INF
    _, reg = _region(run_text, "region r cone z 0 0 0.5 0.5 EDGE 0.2 units box")
    assert reg.hi == 1.0
    _, reg = _region(run_text, "region r cone y 0 0 0.5 0.5 0 INF units box")
    assert reg.hi == 1.0
    _, reg = _region(run_text, "region r cone x 0 0 0.5 0.5 0 INF units box")
    assert reg.hi == 1.0e20


def test_prism_extent_spans_its_tilts(run_text):
    _, reg = _region(run_text, "region r prism 0 1 0 1 0 1 0.5 -0.25 0.3 units box")
    assert list(reg.extent_lo) == [-0.25, 0.0, 0.0] and list(reg.extent_hi) == [1.5, 1.3, 1.0]
    _, out = _region(run_text, "region r prism 0 1 0 1 0 1 0.5 -0.25 0.3 side out units box")
    assert not out.bboxflag


@pytest.mark.parametrize("line, same", [
    ("region r cone y 0.1 -0.2 0.4 0.4 -0.5 0.5 units box", "region s cylinder y 0.1 -0.2 0.4 -0.5 0.5 units box"),
    ("region r prism -0.5 0.5 -0.2 0.6 0 0.3 0 0 0 units box", "region s block -0.5 0.5 -0.2 0.6 0 0.3 units box"),
])
def test_untapered_cone_and_untilted_prism_meet_their_surfaces_as_cylinder_and_block(run_text, line, same):
    # points near and on both sides of the surface: the same answers with and without a cut
    interp = run_text("atom_style granular\nunits si\nregion box block -1 1 -1 1 -1 1 units box\n"
                      "create_box 1 box\n" + line + "\n" + same + "\n")
    reg, ref = interp.sim.regions["r"], interp.sim.regions["s"]
    rng = np.random.default_rng(5)
    pts = rng.uniform(-0.8, 0.8, size=(3000, 3))
    assert (reg.inside(pts) == ref.inside(pts)).all()
    for cut in (0.05, 0.2):
        for p in pts:
            assert reg.surface_interior(p, cut) == ref.surface_interior(p, cut), p
            assert reg.surface_exterior(p, cut) == ref.surface_exterior(p, cut), p


def _cone_surface(n):
    # region r cone z 0.1 -0.1 0.5 0.2 -0.6 0.7: its mantle and its two end discs
    t, u = np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 2 * np.pi, 4 * n))
    r, z = 0.5 + t * (0.2 - 0.5), -0.6 + t * 1.3
    mantle = np.stack([0.1 + r * np.cos(u), -0.1 + r * np.sin(u), z], axis=-1).reshape(-1, 3)
    ends = []
    for rad, zz in ((0.5, -0.6), (0.2, 0.7)):
        s = rad * t
        ends.append(np.stack([0.1 + s * np.cos(u), -0.1 + s * np.sin(u), np.full_like(s, zz)], axis=-1).reshape(-1, 3))
    return np.concatenate([mantle] + ends)


def _prism_surface(n):
    # region r prism -0.5 0.4 -0.4 0.5 -0.3 0.6 0.2 -0.3 0.1: its six faces
    o, a, b, c = (np.array(v) for v in ([-0.5, -0.4, -0.3], [0.9, 0, 0], [0.2, 0.9, 0], [-0.3, 0.1, 0.9]))
    s, t = (g.reshape(-1, 1) for g in np.meshgrid(np.linspace(0, 1, n), np.linspace(0, 1, n)))
    faces = [o + s * u + t * v + k * w for u, v, w in ((a, b, c), (a, c, b), (b, c, a)) for k in (0, 1)]
    return np.concatenate(faces)


@pytest.mark.parametrize("line, surface", [
    ("region r cone z 0.1 -0.1 0.5 0.2 -0.6 0.7 units box", _cone_surface),
    ("region r prism -0.5 0.4 -0.4 0.5 -0.3 0.6 0.2 -0.3 0.1 units box", _prism_surface),
])
def test_tapered_cone_and_tilted_prism_find_their_surfaces_within_the_cut(run_text, line, surface):
    # the surface sampled densely: its distance is at least the true one and at most h more
    _, reg = _region(run_text, line)
    samples = surface(120)
    h = 0.03
    rng = np.random.default_rng(11)
    cut = 0.1
    for p in rng.uniform(-0.9, 0.9, size=(600, 3)):
        d = np.sqrt(((samples - p) ** 2).sum(axis=1)).min()
        near = reg.surface_interior(p, cut) if reg.inside_point(*p) else reg.surface_exterior(p, cut)
        assert not near or d < cut + h, (p, d)
        assert near or d >= cut, (p, d)
