"""The output commands through the interpreter, and a whole deck through pyliggghts whose output
files are compared with LIGGGHTS' (tests/data/output/e2e/in.output_data is in.output reading its
atoms from a data file; LIGGGHTS writes the same files for both)."""

import io
import os
import re
import shutil

import numpy as np
import pytest
from output_support import DATA, OUT

from pyliggghts import run_deck
from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError

SETUP = """units si
atom_style granular
region box block -0.01 0.11 -0.01 0.11 -0.05 0.1 units box
create_box 2 box
"""


@pytest.fixture
def interp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    it = Interpreter(screen=io.StringIO(), log=None)
    for line in SETUP.strip().split("\n"):
        it.one(line)
    return it


def test_thermo_commands(interp):
    sim = interp.sim
    interp.one("thermo 100")
    assert sim.thermo.style == "one" and sim.thermo.every == 100
    interp.one("thermo_modify norm yes")
    interp.one("thermo_style custom step atoms ke")
    assert "WARNING: New thermo_style command, previous thermo_modify settings will be lost" in \
        interp.screen.getvalue()
    assert sim.thermo.style == "custom" and sim.thermo.every == 100 and not sim.thermo.normuserflag
    assert sim.thermo.lostflag == "ignore" and not sim.thermo.lostflag_user
    interp.one("thermo_modify lost ignore")
    assert sim.thermo.lostflag == "ignore" and sim.thermo.lostflag_user
    interp.one("thermo_modify lost error")
    assert sim.thermo.lostflag == "error"
    interp.one("thermo v_period")
    assert sim.thermo.every_variable == "period"
    for line, message in [("thermo", "Illegal thermo command"), ("thermo -1", "Illegal thermo command"),
                          ("thermo_style", "Illegal thermo_style command"),
                          ("thermo_modify", "Illegal thermo_modify command")]:
        with pytest.raises(DeckError) as err:
            interp.one(line)
        assert err.value.message == message


def test_thermo_style_needs_a_box(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    it = Interpreter(screen=io.StringIO(), log=None)
    with pytest.raises(DeckError, match="Thermo_style command before simulation box is defined"):
        it.one("thermo_style custom step")


def test_dump_commands(interp, tmp_path):
    sim = interp.sim
    interp.one("dump d1 all custom 10 post/d*.txt id x y z")
    assert (tmp_path / "post").is_dir()  # LIGGGHTS creates the dump's folders
    interp.one("dump_modify d1 every 5 sort id")
    assert sim.dumps[0].every == 5 and sim.dumps[0].sort_key == "id"
    interp.one("dump d2 all custom/vtk 10 post/p*.vtk id type")
    interp.one("undump d1")
    assert [d.id for d in sim.dumps] == ["d2"]
    for line, message in [
        ("dump d3 all nosuchstyle 10 f.txt id", "Invalid dump style: nosuchstyle"),
        ("dump d3 nogroup nosuchstyle 10 f.txt id", "Could not find dump group ID"),
        ("dump d2 all custom 10 f.txt id", "Reuse of dump ID"),
        ("dump_modify d9 every 5", "Cound not find dump_modify ID"),
        ("undump d9", "Could not find undump ID"),
        ("undump", "Illegal undump command"),
    ]:
        with pytest.raises(DeckError) as err:
            interp.one(line)
        assert err.value.message == message, line


def test_compute_commands(interp):
    sim = interp.sim
    interp.one("compute rke all erotate/sphere")
    interp.one("compute kec all ke")
    assert sorted(sim.computes) == ["kec", "rke"]
    interp.one("compute_modify kec dynamic yes extra 2")
    assert sim.computes["kec"].dynamic is True and sim.computes["kec"].extra_dof == 2
    interp.one("compute_modify thermo_temp dynamic yes")
    assert ("WARNING: Changing thermo_temp compute object. This object is deprecated and will be removed "
            "in the future.") in interp.screen.getvalue()
    interp.one("uncompute kec")
    assert sorted(sim.computes) == ["rke"]
    for line, message in [
        ("compute rke all ke", "Reuse of compute ID"),
        ("compute x all nosuchstyle", "Invalid compute style: nosuchstyle"),
        ("compute x nogroup ke", "Could not find compute group ID"),
        ("compute x all", "Illegal compute command"),
        ("compute_modify nothing dynamic yes", "Could not find compute_modify ID"),
        ("compute_modify rke dynamic maybe", "Illegal compute_modify command"),
        ("compute_modify rke colour red", "Illegal compute_modify command"),
        ("uncompute nothing", "Could not find compute ID to delete"),
    ]:
        with pytest.raises(DeckError) as err:
            interp.one(line)
        assert err.value.message == message, line


def same_layout(ours, ref, rtol=1e-6, atol=1e-9):
    """Equal line by line, words by words; numbers may differ within the tolerance."""
    a, b = ours.split("\n"), ref.split("\n")
    assert len(a) == len(b)
    for la, lb in zip(a, b, strict=True):
        if la == lb:
            continue
        wa, wb = la.split(" "), lb.split(" ")
        assert len(wa) == len(wb), (la, lb)
        for x, y in zip(wa, wb, strict=True):
            if x != y:
                np.testing.assert_allclose(float(x), float(y), rtol=rtol, atol=atol, err_msg=f"{la!r} {lb!r}")


@pytest.fixture(scope="module")
def deck_run(tmp_path_factory):
    work = tmp_path_factory.mktemp("e2e")
    shutil.copytree(DATA / "meshes", work / "meshes")
    for f in (DATA / "e2e").iterdir():
        shutil.copy(f, work / f.name)
    (work / "post").mkdir()
    screen = io.StringIO()
    cwd = os.getcwd()
    os.chdir(work)
    try:
        run_deck("in.output_data", screen=screen)
    finally:
        os.chdir(cwd)
    return work, screen.getvalue()


TEXT_FILES = ["dump50.liggghts", "dump100.liggghts", "dump200.liggghts", "dump300.liggghts", "single.txt",
              "fmt000001.txt", "fmt000100.txt", "fmt000300.txt", "label.txt", "force.txt", "run.txt",
              "window.txt", "part100.vtk", "part300.vtk", "partboundingBox_300.vtk", "one.vtk",
              "one_boundingBox.vtk", "mesh100.vtk", "mesh300.vtk"]


@pytest.mark.parametrize("name", TEXT_FILES)
def test_deck_outputs_have_liggghts_layout(deck_run, name):
    work, _ = deck_run
    same_layout((work / "post" / name).read_text(), (OUT / name).read_text())


def test_deck_thermo_lines_have_liggghts_layout(deck_run):
    _, screen = deck_run
    ref = (OUT / "log.txt").read_text()
    pattern = re.compile(r"^( +Step .*|\s+\d+ +4 .*)$", re.M)
    same_layout("\n".join(pattern.findall(screen)), "\n".join(pattern.findall(ref)))


def test_deck_vector_mode_rows(deck_run):
    work, _ = deck_run
    same_layout((work / "post" / "vec.txt").read_text(), (OUT / "vec.txt").read_text())
