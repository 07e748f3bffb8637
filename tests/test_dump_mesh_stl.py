"""dump mesh/stl against the STL files Debian LIGGGHTS 3.8 writes for the same decks.

``tests/data/mesh_stl/in.meshGran`` dumps the meshes of the meshGran tutorial (all of them as ASCII
STL, the chute alone as binary STL), ``in.movingMeshGran`` the bucket of the movingMeshGran tutorial
while fix move/mesh moves it along a line and then turns it.  ``liggghts_<deck>/`` holds the files
LIGGGHTS wrote (``liggghts -in in.<deck>``; the live test checks that it still writes them).  Each
file is read back with meshio, as ParaView would read it.
"""

import re
import shutil
import subprocess
from pathlib import Path

import meshio
import numpy as np
import pytest

from pyliggghts import run_deck, run_deck_text
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "mesh_stl"
NUMBER = r"(-?[0-9.]+(?:e[+-]?[0-9]+)?|-?inf|-?nan)"
SKELETON = re.compile(NUMBER)


def run(deck, work, monkeypatch, python_step=False):
    work.mkdir()
    shutil.copytree(DATA / "meshes", work / "meshes")
    shutil.copy(DATA / f"in.{deck}", work)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    run_deck(str(work / f"in.{deck}"), screen=False)
    return work / "post"


def facets(path):
    """The corners (n, 3, 3) of an STL file's triangles, in the file's order, read by meshio."""
    mesh = meshio.read(path, file_format="stl")
    return mesh.points[mesh.cells_dict["triangle"]]


def ascii_normals(path):
    return np.array([[float(w) for w in line.split()[2:]] for line in Path(path).read_text().splitlines()
                     if line.startswith("  facet normal")])


def assert_same_stl(ours, theirs):
    """Same facets in the same order: corners to 1e-6 relative (1e-12 m for coordinates that are
    zero but for rounding), normals alike; an ASCII file has LIGGGHTS' lines but for the numbers."""
    got, want = facets(ours), facets(theirs)
    assert got.shape == want.shape and got.shape[0] > 0
    np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-12)
    if theirs.read_bytes().startswith(b"solid"):
        ours_text, theirs_text = ours.read_text(), theirs.read_text()
        assert SKELETON.sub("#", ours_text) == SKELETON.sub("#", theirs_text)
        np.testing.assert_allclose(ascii_normals(ours), ascii_normals(theirs), rtol=1e-6, atol=1e-12)
    else:
        assert ours.read_bytes()[:84] == theirs.read_bytes()[:84]  # title and triangle count
        assert len(ours.read_bytes()) == len(theirs.read_bytes())


def test_meshgran_meshes_as_liggghts_writes_them(tmp_path, monkeypatch):
    post = run("meshGran", tmp_path / "run", monkeypatch)
    theirs = DATA / "liggghts_meshGran"
    assert sorted(p.name for p in post.iterdir()) == sorted(p.name for p in theirs.iterdir())
    for path in sorted(theirs.iterdir()):
        assert_same_stl(post / path.name, path)
    # every mesh/surface by default (chute then insertion face, 92 + 2), the chute alone when named
    assert facets(post / "dump0.stl").shape[0] == 94
    assert facets(post / "cad0.stl").shape[0] == 92
    # (float32 against 6 printed digits)
    np.testing.assert_allclose(facets(post / "cad300.stl"), facets(post / "dump300.stl")[:92], rtol=1e-5, atol=1e-12)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_moving_bucket_as_liggghts_writes_it(tmp_path, monkeypatch, python_step):
    post = run("movingMeshGran", tmp_path / "run", monkeypatch, python_step)
    theirs = DATA / "liggghts_movingMeshGran"
    assert sorted(p.name for p in post.iterdir()) == sorted(p.name for p in theirs.iterdir())
    for path in sorted(theirs.iterdir()):
        assert_same_stl(post / path.name, path)
    # the bucket moved along (-0.5, 0, -0.3) m/s from step 500 to 1500 (steps of 5e-5 s), then turned about y
    start, moved, turned = (facets(post / f"dump{s}.stl") for s in (0, 1000, 3000))
    np.testing.assert_allclose(moved - start, np.broadcast_to([-0.0125, 0.0, -0.0075], start.shape), atol=1e-12)
    assert np.abs(turned - moved).max() > 0.01


def test_a_star_is_required_and_unknown_words_are_refused(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shutil.copytree(DATA / "meshes", tmp_path / "meshes")
    head = """units si
boundary f f f
region reg block -1 1 -1 1 -1 1 units box
create_box 1 reg
fix cad all mesh/surface file meshes/insertion_face.stl type 1
"""
    with pytest.raises(DeckError, match="You should use a filename like 'dump\\*.stl'"):
        run_deck_text(head + "dump d all mesh/stl 10 one.stl\ntimestep 1e-5\nrun 0\n", screen=False)
    with pytest.raises(DeckError, match="Illegal dump mesh/stl command, unknown keyword or mesh"):
        run_deck_text(head + "dump d all mesh/stl 10 d*.stl nomesh\n", screen=False)
    with pytest.raises(DeckError, match="Illegal dump mesh/stl command, region ID does not exist"):
        run_deck_text(head + "dump d all mesh/stl 10 d*.stl region nowhere\n", screen=False)


def test_region_keeps_the_triangles_whose_centre_is_inside(tmp_path, monkeypatch):
    post = tmp_path / "post"
    run_dir = tmp_path / "run"
    run_dir.mkdir()
    shutil.copytree(DATA / "meshes", run_dir / "meshes")
    monkeypatch.chdir(run_dir)
    run_deck_text(f"""units si
boundary f f f
region reg block -0.01 0.51 -0.06 0.01 -1.22 0.01 units box
create_box 1 reg
region upper block -1 1 -1 1 -0.5 1 units box
fix cad all mesh/surface file meshes/mesh.stl type 1 scale 0.001 rotate axis 1. 0. 0. angle -90.
dump all all mesh/stl 10 {post}/all*.stl
dump up all mesh/stl 10 {post}/up*.stl region upper
timestep 1e-5
run 0
""", screen=False)
    every, upper = facets(post / "all0.stl"), facets(post / "up0.stl")
    inside = every.mean(axis=1)[:, 2] >= -0.5
    assert 0 < upper.shape[0] == inside.sum() < every.shape[0]
    np.testing.assert_array_equal(upper, every[inside])


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("deck", ["meshGran", "movingMeshGran"])
def test_liggghts_still_writes_the_committed_files(tmp_path, deck):
    work = tmp_path / "ref"
    work.mkdir()
    shutil.copytree(DATA / "meshes", work / "meshes")
    shutil.copy(DATA / f"in.{deck}", work)
    (work / "post").mkdir()
    subprocess.run(["liggghts", "-in", f"in.{deck}", "-log", "none", "-echo", "none"], cwd=work, check=True,
                   capture_output=True)
    theirs = DATA / f"liggghts_{deck}"
    assert sorted(p.name for p in (work / "post").iterdir()) == sorted(p.name for p in theirs.iterdir())
    for path in theirs.iterdir():
        assert (work / "post" / path.name).read_bytes() == path.read_bytes()
