"""region mesh/tet against Debian LIGGGHTS 3.8: the mesh_tet tutorial and two decks of its own.

``tests/data/mesh_tet/`` holds LIGGGHTS' tutorial ``Tutorials_public/mesh_tet`` (``in.mesh_tet``
with its ``data/test.vtk``, unmodified but for a run of 100 steps instead of 1000 and a 15-digit
text dump), ``in.mesh_tet_moving`` (the tutorial with bigger atoms that move: its group made after
them, their velocities ramped, 1000 steps) and ``in.mesh_tet_turned`` (the mesh moved, scaled and
turned by region mesh/tet's own words, a side-out region too), with LIGGGHTS' dumps
(``liggghts -in DECK``; the tutorial's gzipped).  The live test checks that LIGGGHTS still writes them.
"""

import gzip
import io
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck, run_deck_text
from pyliggghts.engine.fastloop import FastPlan
from pyliggghts.errors import DeckError
from pyliggghts.styles.region_mesh_tet import tet_volumes

DATA = Path(__file__).parent / "data" / "mesh_tet"
DUMPS = {"in.mesh_tet": "dump_tutorial_liggghts.txt.gz", "in.mesh_tet_moving": "dump_moving_liggghts.txt",
         "in.mesh_tet_turned": "dump_turned_liggghts.txt"}


def snapshots(text):
    """{step: rows sorted by id} of a text dump."""
    lines = text.splitlines()
    out, k = {}, 0
    while k < len(lines):
        step, n = int(lines[k + 1]), int(lines[k + 3])
        rows = np.loadtxt(lines[k + 9:k + 9 + n], ndmin=2)
        out[step] = rows[np.argsort(rows[:, 0])]
        k += 9 + n
    return out


def liggghts_dump(deck):
    path = DATA / DUMPS[deck]
    return snapshots(gzip.decompress(path.read_bytes()).decode() if path.suffix == ".gz" else path.read_text())


def run_copy(deck, work, monkeypatch, python_step=False):
    shutil.copytree(DATA / "data", work / "data")
    shutil.copy(DATA / deck, work / deck)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    screen = io.StringIO()
    sim = run_deck(str(work / deck), screen=screen).sim
    return sim, screen.getvalue(), snapshots((work / "post" / "dump_liggghts.txt").read_text())


def assert_agrees(ours, theirs, position_tolerance):
    assert sorted(ours) == sorted(theirs)
    for step, want in theirs.items():
        got = ours[step]
        assert got.shape == want.shape, step
        np.testing.assert_array_equal(got[:, :2], want[:, :2])  # ids and types
        np.testing.assert_allclose(got[:, 2:5], want[:, 2:5], rtol=0, atol=position_tolerance, err_msg=f"x {step}")
        np.testing.assert_allclose(got[:, 5:8], want[:, 5:8], rtol=0, atol=1e-8, err_msg=f"v at step {step}")
        np.testing.assert_allclose(got[:, 8:], want[:, 8:], rtol=1e-13, atol=0, err_msg=f"radius, mass {step}")


def test_the_tutorial_creates_liggghts_atoms_and_runs_them_compiled(tmp_path, monkeypatch):
    sim, screen, ours = run_copy("in.mesh_tet", tmp_path / "run", monkeypatch)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    theirs = liggghts_dump("in.mesh_tet")
    assert len(theirs[100]) == 13121
    assert_agrees(ours, theirs, 1e-12)
    lines = screen.splitlines()
    assert lines.count("Note: Skipping empty line in VTK mesh file") == 3
    assert ("WARNING: VTK file contains other types than tetrahedra - only tets are currently supported in "
            "LIGGGHTS, other cells are discarded") in lines
    assert "Created 13121 atoms" in lines and "Lattice spacing in x,y,z = 0.05 0.05 0.05" in lines
    region = sim.regions["mesh"]
    assert region.bboxflag and len(region.nodes) == 1057
    np.testing.assert_allclose(region.extent_lo, [-0.75, -0.75, 0.0], atol=1e-12)
    np.testing.assert_allclose(region.extent_hi, [0.75, 0.75, 1.0], atol=1e-12)
    # the tetrahedra fill a cylinder of radius 0.75 and height 1, less its polygon's corners
    volume = region.volume_mc(sim, 0, False, 0.0)[0]
    assert volume == pytest.approx(region.volumes.sum()) and 0.95 * np.pi * 0.75 ** 2 < volume < np.pi * 0.75 ** 2


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_moving_atoms_created_in_the_mesh_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, _, ours = run_copy("in.mesh_tet_moving", tmp_path / "run", monkeypatch, python_step)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    theirs = liggghts_dump("in.mesh_tet_moving")
    # the atoms moved and met: the squeeze along z slowed them
    assert np.abs(theirs[1000][:, 4] - theirs[500][:, 4]).max() > 1e-3
    assert_agrees(ours, theirs, 1e-10)


def test_a_moved_scaled_turned_mesh_and_its_side_out_agree_with_liggghts(tmp_path, monkeypatch):
    sim, screen, ours = run_copy("in.mesh_tet_turned", tmp_path / "run", monkeypatch)
    theirs = liggghts_dump("in.mesh_tet_turned")
    assert "488 atoms in group out" in screen.splitlines()
    assert_agrees(ours, theirs, 1e-12)


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("deck", sorted(DUMPS))
def test_liggghts_still_writes_the_committed_dumps(deck, tmp_path):
    work = tmp_path / "run"
    shutil.copytree(DATA, work)
    (work / "post").mkdir()
    subprocess.run(["liggghts", "-in", deck, "-log", "none"], cwd=work, check=True, capture_output=True)
    fresh = snapshots((work / "post" / "dump_liggghts.txt").read_text())
    committed = liggghts_dump(deck)
    assert sorted(fresh) == sorted(committed)
    for step in committed:
        np.testing.assert_array_equal(fresh[step], committed[step])


# ---- pieces ---------------------------------------------------------------------------------------
def test_tet_volume_is_liggghts_sign_convention():
    o, ex, ey, ez = (np.array([v], dtype=float) for v in ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1)))
    assert tet_volumes(o, ex, ey, ez)[0] == pytest.approx(1.0 / 6.0)
    assert tet_volumes(ez, ex, ey, o)[0] == pytest.approx(-1.0 / 6.0)


HEAD = """atom_style granular
boundary m m m
units si
region reg block -1 1 -1 1 -0.05 1.05 units box
create_box 1 reg
"""


def run_mesh_line(tmp_path, monkeypatch, line):
    shutil.copytree(DATA / "data", tmp_path / "data")
    monkeypatch.chdir(tmp_path)
    return run_deck_text(HEAD + line + "\n", screen=False).sim


def test_centroids_are_inside_and_points_off_the_mesh_are_not(tmp_path, monkeypatch):
    sim = run_mesh_line(tmp_path, monkeypatch, "region m mesh/tet file data/test.vtk scale 1 move 0 0 0 "
                                               "rotate 0 0 0 units box")
    region = sim.regions["m"]
    assert region.match(region.nodes.mean(axis=1)).all()
    assert not region.match(np.array([[0.9, 0.9, 0.5], [0.0, 0.0, 1.02], [0.0, 0.0, -0.01]])).any()
    # every tetrahedron's nodes were put in LIGGGHTS' positive orientation
    assert (region.volumes > 0.0).all()


def test_random_points_lie_in_the_mesh_and_take_four_draws_each(tmp_path, monkeypatch):
    sim = run_mesh_line(tmp_path, monkeypatch, "region m mesh/tet file data/test.vtk scale 1 move 0 0 0 "
                                               "rotate 0 0 0 units box")
    region = sim.regions["m"]
    assert region.random.seed == 3012211
    points = np.array([region.generate_random(sim) for _ in range(200)])
    assert region.match(points).sum() >= 199  # a point may fall on a face between two tetrahedra
    from pyliggghts.engine.random_park import RanPark

    rng = RanPark(3012211)
    for _ in range(4 * 200):
        rng.uniform()
    assert region.random.seed == rng.seed
    # the points fill the cylinder: their mean height is about half of it
    assert abs(points[:, 2].mean() - 0.5) < 0.1


@pytest.mark.parametrize("line, message", [
    ("region m mesh/tet file data/test.vtk scale 1 move 0 0 0", "Illegal region mesh/tet command"),
    ("region m mesh/tet file data/test.vtk scale 1 shift 0 0 0 rotate 0 0 0",
     "Illegal region mesh/tet command, expecting keyword 'move'"),
    ("region m mesh/tet file data/test.vtk scale 1 move 0 0 0 rotate 0 0 0 units lattice",
     "Lattice scaling not implemented for region mesh/tet, please use 'units box'"),
    ("region m mesh/tet file data/test.vtk scale 2 move 0 0 0 rotate 0 0 0 units box",
     "VTK mesh file is incompatible with simulation box: One or more vertices outside simulation box"),
    ("region m mesh/tet file data/none.vtk scale 1 move 0 0 0 rotate 0 0 0 units box",
     "Cannot open mesh file data/none.vtk"),
])
def test_liggghts_messages(tmp_path, monkeypatch, line, message):
    with pytest.raises(DeckError) as err:
        run_mesh_line(tmp_path, monkeypatch, line)
    assert message in str(err.value)
