"""Boundaries: a shrink-wrapped box against Debian LIGGGHTS 3.8 (tests/data/shrink) and meshes inside
the shrink-wrapped box (periodic boundaries: tests/test_periodic.py)."""

import io
import re
import shutil
import subprocess
from types import SimpleNamespace

import numpy as np
import pytest
from conftest import DATA
from output_support import new_sim
from test_scene_collision import steps_of

from pyliggghts import run_deck
from pyliggghts.engine.domain import reset_box, set_initial_box
from pyliggghts.errors import DeckError

SHRINK = DATA / "shrink"


def values(text):
    """Thermo headers and lines, without the CPU column of style one (a time)."""
    out = []
    for line in text.splitlines():
        if re.match(r"^ +Step ", line):
            header = line.split()
            out.append(header)
        elif re.match(r"^ +\d+ +\d+ ", line):
            words = line.split()
            if "CPU" in header:
                del words[header.index("CPU")]
            out.append(words)
    return out


def test_shrink_wrapped_box_follows_the_atoms_as_liggghts(tmp_path, monkeypatch):
    for f in ("in.shrink", "data.shrink"):
        shutil.copy(SHRINK / f, tmp_path / f)
    monkeypatch.chdir(tmp_path)
    screen = io.StringIO()
    run_deck(str(tmp_path / "in.shrink"), screen=screen)
    ours, ref = values(screen.getvalue()), values((SHRINK / "screen_liggghts.txt").read_text())
    assert len(ref) == 2 + 21 + 2  # two headers, 21 + 2 lines; xlo..zhi and vol at 15 digits
    assert ours == ref
    # the dump's box header (ss mm fs and the bounds) and the atoms
    ours_dump = (tmp_path / "dump_shrink.txt").read_text().splitlines()
    ref_dump = (SHRINK / "dump_liggghts.txt").read_text().splitlines()
    boxes = [i for i, line in enumerate(ref_dump) if line.startswith("ITEM: BOX BOUNDS")]
    assert ref_dump[boxes[0]] == "ITEM: BOX BOUNDS ss mm fs" and len(boxes) == 22
    for i in boxes:
        assert ours_dump[i:i + 4] == ref_dump[i:i + 4]
    a, b = steps_of(tmp_path / "dump_shrink.txt"), steps_of(SHRINK / "dump_liggghts.txt")
    assert sorted(a) == sorted(b)
    for step in b:
        np.testing.assert_allclose(a[step][:, :4], b[step][:, :4], rtol=0, atol=1e-10)
    # only the fixed z side loses its atom
    assert re.findall(r"Lost 1 atom at step \d+ \(outside a fixed boundary of the box\): id (\d+)",
                      screen.getvalue()) == ["4"]


def test_shrink_wrapped_box_holds_the_meshes():
    sim = new_sim(boundary=("s", "m", "ss"))  # box (-0.01 -0.01 -0.05) to (0.11 0.11 0.1)
    set_initial_box(sim)
    small = 1e-4 * np.array([0.12, 0.12, 0.15])
    np.testing.assert_allclose(sim.box[0], [-0.01 - small[0], -0.01, -0.05 - small[2]])
    sim.atoms.add(x=np.array([[0.05, 0.05, 0.05]]), radius=np.array([0.001]), tag=np.array([1]))
    nodes = np.array([[[0.0, 0.02, 0.07], [0.08, 0.03, 0.071], [0.04, 0.2, 0.072]]])
    sim.meshes["wall"] = SimpleNamespace(nodes=nodes)
    reset_box(sim)
    lo, hi = sim.box
    np.testing.assert_allclose(lo, [0.0 - small[0], -0.01, 0.05 - small[2]], rtol=0, atol=1e-15)
    # y: the minimum bound below, the mesh's node above; z: the mesh's highest node
    np.testing.assert_allclose(hi, [0.08 + small[0], 0.2 + small[1], 0.072 + small[2]], rtol=0, atol=1e-15)


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_shrink_wrapped_box_against_liggghts_run_now(tmp_path, monkeypatch):
    """Both engines on the deck, here and now (the committed outputs stand in where LIGGGHTS is absent)."""
    for name in ("liggghts", "pyliggghts"):
        (tmp_path / name).mkdir()
        for f in ("in.shrink", "data.shrink"):
            shutil.copy(SHRINK / f, tmp_path / name / f)
    done = subprocess.run(["liggghts", "-in", "in.shrink", "-log", "none", "-echo", "none"], cwd=tmp_path / "liggghts",
                          capture_output=True, text=True, timeout=600)
    assert done.returncode == 0
    monkeypatch.chdir(tmp_path / "pyliggghts")
    screen = io.StringIO()
    run_deck("in.shrink", screen=screen)
    assert values(screen.getvalue()) == values(done.stdout)
    assert (tmp_path / "pyliggghts" / "dump_shrink.txt").read_text() == \
        (tmp_path / "liggghts" / "dump_shrink.txt").read_text()


@pytest.mark.parametrize("words, message", [
    ("f pf f", "Both sides of boundary must be periodic"),  # Debian LIGGGHTS 3.8's messages
    ("f x f", "Illegal boundary command"),
    ("f f", "Illegal boundary command"),
])
def test_boundary_words_as_liggghts_reads_them(run_text, words, message):
    with pytest.raises(DeckError) as info:
        run_text(f"boundary {words}\n")
    assert info.value.message == message


def test_two_letters_are_read_per_dimension(run_text):
    # LIGGGHTS accepts "fsx" (it reads two letters) and any pair of f, s, m
    interp = run_text("boundary fsx sm f\nregion b block 0 1 0 1 0 1 units box\ncreate_box 1 b\n")
    assert interp.sim.boundary == ("fs", "sm", "f")
    np.testing.assert_allclose(interp.sim.box[1], [1.0001, 1.0, 1.0])  # an m side starts at its minimum
    np.testing.assert_allclose(interp.sim.box[0], [0.0, -0.0001, 0.0])
