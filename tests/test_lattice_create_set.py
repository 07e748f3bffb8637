"""lattice, create_atoms, set, velocity and delete_atoms against Debian LIGGGHTS 3.8.

``tests/data/lattice/`` holds the decks and LIGGGHTS' 15-digit dumps of their atoms after the
set-up (``liggghts -in in.lattice``, ``in.set``, ``in.region``; the live test checks that
LIGGGHTS still writes them): pyliggghts must make the same atoms, with the same ids, types, positions,
velocities, radii and masses.
"""

import io
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck, run_deck_text
from pyliggghts.commands.delete_atoms import liggghts_order_after_delete
from pyliggghts.commands.lattice import Lattice
from pyliggghts.commands.set import park_hash_seeds
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "lattice"
DECKS = {"in.lattice": "dump_lattice.txt", "in.set": "dump_set.txt", "in.region": "dump_region.txt"}


def dump_rows(path):
    """The rows of a one-snapshot text dump, sorted by id."""
    lines = Path(path).read_text().splitlines()
    n = int(lines[3])
    rows = np.loadtxt(lines[9:9 + n], ndmin=2)
    return rows[np.argsort(rows[:, 0])]


def run_copy(deck, work, monkeypatch):
    shutil.copytree(DATA, work)
    monkeypatch.chdir(work)
    for dump in DECKS.values():
        (work / dump).unlink()
    screen = io.StringIO()
    run_deck(str(work / deck), screen=screen)
    return screen.getvalue(), dump_rows(work / DECKS[deck])


def assert_same_atoms(ours, theirs):
    assert ours.shape == theirs.shape
    np.testing.assert_array_equal(ours[:, :2], theirs[:, :2])  # ids and types
    np.testing.assert_allclose(ours[:, 2:5], theirs[:, 2:5], rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours[:, 5:8], theirs[:, 5:8], rtol=0, atol=1e-12)
    np.testing.assert_allclose(ours[:, 8:], theirs[:, 8:], rtol=1e-13, atol=0)


@pytest.mark.parametrize("deck", sorted(DECKS))
def test_atoms_agree_with_liggghts(deck, tmp_path, monkeypatch):
    screen, ours = run_copy(deck, tmp_path / "run", monkeypatch)
    theirs = dump_rows(DATA / DECKS[deck])
    assert_same_atoms(ours, theirs)


def test_lattice_messages_are_liggghts(tmp_path, monkeypatch):
    screen, _ = run_copy("in.lattice", tmp_path / "run", monkeypatch)
    lines = [ln for ln in screen.splitlines() if ln.startswith(("Lattice", "Created "))]
    assert lines[1:] == [
        "Lattice spacing in x,y,z = 0.424264 0.424264 0.3", "Created 160 atoms",
        "Lattice spacing in x,y,z = 0.25 0.25 0.25", "Created 1 atoms", "Created 1 atoms",
        "Lattice spacing in x,y,z = 0.2 0.4 0.2", "Created 210 atoms",
        "Lattice spacing in x,y,z = 0.4 0.4 0.4", "Created 125 atoms",
        "Lattice spacing in x,y,z = 0.45 0.3 0.3", "Created 98 atoms",
        "Lattice spacing in x,y,z = 0.201246 0.201246 0.15", "Created 315 atoms"]


def test_set_messages_are_liggghts(tmp_path, monkeypatch):
    screen, _ = run_copy("in.set", tmp_path / "run", monkeypatch)
    lines = [ln for ln in screen.splitlines() if "settings made" in ln or ln.startswith(("Deleted", "Setting atom"))]
    assert lines[:8] == ["Setting atom values ...", "  1000 settings made for density",
                         "  1000 settings made for diameter", "Setting atom values ...",
                         "  16 settings made for diameter", "  16 settings made for mass",
                         "  16 settings made for vx", "  16 settings made for omegaz"]
    assert "  270 settings made for type/fraction" in lines
    assert lines[-2:] == ["Deleted 270 atoms, new total = 730", "Deleted 209 atoms, new total = 521"]


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("deck", sorted(DECKS))
def test_liggghts_still_writes_the_committed_dumps(deck, tmp_path):
    shutil.copytree(DATA, tmp_path / "run")
    subprocess.run(["liggghts", "-in", deck, "-log", "none"], cwd=tmp_path / "run", check=True,
                   capture_output=True)
    np.testing.assert_array_equal(dump_rows(tmp_path / "run" / DECKS[deck]), dump_rows(DATA / DECKS[deck]))


def test_region_messages_are_liggghts(tmp_path, monkeypatch):
    """create_atoms random draws from a generator seeded by the count word (LIGGGHTS 3.8 reads
    the word after 'random' for both); porosity from a Marsaglia one; overlap walks LIGGGHTS'
    order of the atoms left by the deletions before it."""
    screen, _ = run_copy("in.region", tmp_path / "run", monkeypatch)
    lines = [ln for ln in screen.splitlines() if ln.startswith(("Created", "Deleted", "  4"))]
    assert lines == ["Created orthogonal box = (0 0 0) to (1 1 1)", "Created 912 atoms",
                     "  448 settings made for type", "  448 settings made for diameter", "Created 10007 atoms",
                     "Created 10009 atoms", "Deleted 15933 atoms, new total = 4995",
                     "Deleted 974 atoms, new total = 4021", "Created 2000 atoms",
                     "Deleted 820 atoms, new total = 5201"]


# ---- pieces ---------------------------------------------------------------------------------------
def test_lattice_round_trip_and_spacing():
    lat = Lattice("fcc", 0.3, origin=(0.1, 0.2, 0.3), orient=((1, 1, 0), (-1, 1, 0), (0, 0, 1)))
    assert (lat.xlattice, lat.zlattice) == pytest.approx((0.3 * 2 ** 0.5, 0.3))
    pts = np.random.default_rng(1).random((50, 3))
    np.testing.assert_allclose(lat.box2lattice(lat.lattice2box(pts)), pts, atol=1e-14)


def test_lattice_in_lj_units_takes_the_reduced_density():
    lat = Lattice("fcc", 0.8442, units="lj")
    assert lat.xlattice == pytest.approx((4 / 0.8442) ** (1 / 3))


def test_delete_order_is_liggghts_copy_from_the_end():
    # slots 0..5, delete 1 and 4: slot 1 takes atom 5, slot 4 is past the new count
    dlist = np.array([False, True, False, False, True, False])
    np.testing.assert_array_equal(liggghts_order_after_delete(dlist), [0, 5, 2, 3])
    # a deleted last atom is skipped: slot 0 takes atom 3 (atom 4 was deleted too)
    dlist = np.array([True, False, False, False, True])
    np.testing.assert_array_equal(liggghts_order_after_delete(dlist), [3, 1, 2])


def test_hash_seed_is_27_bits_and_depends_on_every_coordinate():
    x = np.array([[0.05, 0.05, 0.05], [0.05, 0.05, 0.15], [0.15, 0.05, 0.05]])
    seeds = park_hash_seeds(15485863, x)
    assert len(set(seeds.tolist())) == 3 and np.all((seeds > 0) & (seeds < 2**27))


HEAD = """atom_style granular
boundary f f f
units si
region reg block 0 1 0 1 0 1 units box
create_box 2 reg
"""


@pytest.mark.parametrize("lines, message", [
    ("lattice fcc 0.3 orient x 1 1 0", "Lattice orient vectors are not orthogonal"),
    ("lattice fcc 0.3 orient z 0 0 -1", "Lattice orient vectors are not right-handed"),
    ("lattice sc 0.3 a1 1 0 0", "Invalid option in lattice command for non-custom style"),
    ("lattice custom 0.3 a1 1 0 0", "No basis atoms in lattice"),
    ("lattice sc 0.3 origin 1 0 0", "Illegal lattice command"),
    ("lattice sq 0.3", "Lattice style incompatible with simulation dimension"),
    ("lattice sc -1", "Illegal lattice command"),
    ("lattice none 1 2", "Illegal lattice command"),
    ("create_atoms 1 box", "Cannot create atoms with undefined lattice"),
    ("create_atoms 3 single 0 0 0", "Invalid atom type in create_atoms command"),
    ("lattice sc 0.5\ncreate_atoms 1 box basis 2 1", "Invalid basis setting in create_atoms command"),
    ("create_atoms 1 single 0.5 0.5 0.5 all_in 0.1",
     "Illegal create_atoms command, 'all_in' can only be used together with region"),
    ("create_atoms 1 random 100 15485863 NULL",
     "Random number generation: It is required that the random seed value is > 10000"),
    ("set group all diameter 1", "Set command with no atoms existing"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset group all diameter -1", "Invalid diameter in set command"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset group all density 0", "Invalid density in set command"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset group all charge 1", "Cannot set this attribute for this atom style"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset group nogroup type 1", "Could not find set group ID"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset type 3 type 1", "Numeric index is out of bounds"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset atom 1 image 1 0 0",
     "Cannot set non-zero image flag for non-periodic dimension"),
    ("create_atoms 1 single 0.5 0.5 0.5\nvelocity all create 1.0 15485863", "Illegal velocity command"),
    ("create_atoms 1 single 0.5 0.5 0.5\nvelocity all set 1 0 0 mom maybe", "Illegal velocity command"),
    ("create_atoms 1 single 0.5 0.5 0.5\nvelocity all zero spin", "Illegal velocity command"),
    ("velocity all set 1 0 0", "Velocity command with no atoms existing"),
    ("create_atoms 1 single 0.5 0.5 0.5\nvelocity all set 1 0 0 rigid none", "Fix ID for velocity does not exist"),
    ("create_atoms 1 single 0.5 0.5 0.5\nfix g all gravity 9.81 vector 0 0 -1\nvelocity all zero linear rigid g",
     "Velocity rigid used with non-rigid fix-ID"),
    ("create_atoms 1 single 0.5 0.5 0.5\ndelete_atoms group none", "Could not find delete_atoms group ID"),
    ("create_atoms 1 single 0.5 0.5 0.5\ndelete_atoms all", "Illegal delete_atoms command"),
    ("create_atoms 1 region nowhere", "Create_atoms region ID does not exist"),
    ("create_atoms 1 single 0.5 0.5 0.5\nset region nowhere type 1", "Set region ID does not exist"),
    ("create_atoms 1 single 0.5 0.5 0.5\ndelete_atoms region nowhere", "Could not find delete_atoms region ID"),
    ("create_atoms 1 single 0.5 0.5 0.5\npair_style gran model hertz tangential history\n"
     "delete_atoms overlap 2.5 all all", "Delete_atoms cutoff > neighbor cutoff"),
    ("create_atoms 1 single 0.5 0.5 0.5\ndelete_atoms overlap 0.5 all all",
     "Delete_atoms requires a pair style be defined"),
])
def test_liggghts_messages(lines, message):
    with pytest.raises(DeckError) as err:
        run_deck_text(HEAD + lines + "\n", screen=False)
    assert message in str(err.value)


def test_a_region_after_a_lattice_is_in_box_units_unless_it_says_lattice():
    """LIGGGHTS 3.8's regions default to box units: a unit block after 'lattice sc 0.5' holds
    3 x 3 x 3 lattice points (27 atoms in LIGGGHTS), and 'units lattice' makes it 0.5 wide (8)."""
    head = HEAD.replace("block 0 1 0 1 0 1", "block 0 4 0 4 0 4") + "lattice sc 0.5\n"
    box = run_deck_text(head + "region r block 0 1 0 1 0 1\ncreate_atoms 1 region r\n", screen=False).sim
    lat = run_deck_text(head + "region r block 0 1 0 1 0 1 units lattice\ncreate_atoms 1 region r\n",
                        screen=False).sim
    assert (box.atoms.n, lat.atoms.n) == (27, 8)
