"""Periodic boundaries against Debian LIGGGHTS 3.8 on the same decks.

``tests/data/periodic/<name>/`` holds each deck, its data and LIGGGHTS' 15-digit dump
(``dump_liggghts.txt``, made by ``liggghts -in in.<name>``; the live test checks that LIGGGHTS
still writes it):

* ``seam``: two spheres collide across the periodic x sides with friction, one of them crossing
  the side (and wrapped at a rebuild) while they touch: the contact keeps its tangential spring;
* ``settle``: 294 spheres fall on a primitive floor in a box periodic in x and y, moving across
  the sides;
* ``default``: a deck without ``boundary`` (``p p p``), atoms made by ``create_atoms single``
  (``remap yes`` and an atom outside the box, not made), touching across an edge and a corner;
* ``mixed``: ``boundary p f m``, spheres across the x sides, on primitive walls in y and z, the
  ``m`` top following them;
* ``remap``: ``read_data`` of positions outside the periodic sides, with and without image flags;
* ``multicontact``: soft spheres on a floor in a box periodic in x and y with ``fix
  multicontact/halfspace``, whose sums take the contacts across the sides: against the same
  deck with every sphere moved by half the box (no LIGGGHTS dump: on this deck pyliggghts'
  multicontact differs from LIGGGHTS' by about 1e-6 m after 600 steps with fixed boundaries too).

pyliggghts runs each deck through the compiled step and through the Python step; positions agree
to 1e-10 m, the image flags exactly, and no atom is lost.
"""

import io
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck
from pyliggghts.engine.fastloop import FastPlan
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "periodic"
DECKS = {"seam": "in.seam", "settle": "in.settle", "default": "in.default", "mixed": "in.mixed", "remap": "in.remap"}
DECK_FILES = {**DECKS, "multicontact": "in.multicontact"}


def snapshots(path):
    """{step: (box bounds lines, rows sorted by id)} of a multi-step text dump."""
    lines = Path(path).read_text().splitlines()
    out = {}
    k = 0
    while k < len(lines):
        step = int(lines[k + 1])
        natoms = int(lines[k + 3])
        rows = np.loadtxt(lines[k + 9: k + 9 + natoms], ndmin=2)
        out[step] = (lines[k + 4: k + 8], rows[np.argsort(rows[:, 0])])
        k += 9 + natoms
    return out


def run_periodic(name, work, monkeypatch, python_step, copy=True):
    if copy:
        shutil.copytree(DATA / name, work)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    sim = run_deck(str(work / DECK_FILES[name]), screen=False).sim
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    return sim, snapshots(work / "post" / "dump.txt")


def assert_agrees(ours, theirs, box_digits=None):
    assert sorted(ours) == sorted(theirs)
    for step, (want_box, want) in theirs.items():
        got_box, got = ours[step]
        assert got.shape == want.shape, step  # no atom lost across a periodic side
        np.testing.assert_array_equal(got[:, 0], want[:, 0])
        np.testing.assert_allclose(got[:, 1:4], want[:, 1:4], rtol=0, atol=1e-10, err_msg=f"x at step {step}")
        np.testing.assert_array_equal(got[:, 4:7], want[:, 4:7], err_msg=f"image flags at step {step}")
        np.testing.assert_allclose(got[:, 7:10], want[:, 7:10], rtol=0, atol=1e-8, err_msg=f"v at step {step}")
        np.testing.assert_allclose(got[:, 10:13], want[:, 10:13], rtol=1e-6, atol=1e-6,
                                   err_msg=f"omega at step {step}")
        assert got_box[0] == want_box[0], step  # ITEM: BOX BOUNDS and the boundary letters
        np.testing.assert_allclose(np.loadtxt(got_box[1:]), np.loadtxt(want_box[1:]), rtol=0, atol=1e-12)


def crossed(theirs):
    """The ids of the atoms whose image flag changed during the run."""
    steps = sorted(theirs)
    first, last = theirs[steps[0]][1], theirs[steps[-1]][1]
    return set(first[np.any(first[:, 4:7] != last[:, 4:7], axis=1), 0].astype(int))


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_two_spheres_touching_across_the_seam_keep_their_contact_as_one_crosses(tmp_path, monkeypatch,
                                                                                 python_step):
    sim, ours = run_periodic("seam", tmp_path / "run", monkeypatch, python_step)
    theirs = snapshots(DATA / "seam" / "dump_liggghts.txt")
    assert sim.boundary == ("p", "f", "f")
    assert crossed(theirs) == {2}
    # they touch (closer than the sum of the radii, 0.008 m, through the side) at dumps before
    # and after sphere 2 crossed, and the friction spun sphere 1 about x
    touching = [rows[1, 4] for _, rows in (theirs[s] for s in sorted(theirs)) if seam_distance(rows) < 0.008]
    assert 0 in touching and 1 in touching
    last = theirs[max(theirs)][1]
    assert abs(last[0, 10]) > 1.0
    assert_agrees(ours, theirs)


def seam_distance(rows, length=0.1):
    """The distance of the two spheres' centres, the nearer of their images along x."""
    d = rows[0, 1:4] - rows[1, 1:4]
    d[0] -= length * round(d[0] / length)
    return float(np.sqrt(d @ d))


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_spheres_settling_in_a_box_periodic_in_x_and_y_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours = run_periodic("settle", tmp_path / "run", monkeypatch, python_step)
    theirs = snapshots(DATA / "settle" / "dump_liggghts.txt")
    assert sim.atoms.n == 294
    assert len(crossed(theirs)) > 5
    assert_agrees(ours, theirs)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_a_deck_without_boundary_is_periodic_in_x_y_z_as_in_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours = run_periodic("default", tmp_path / "run", monkeypatch, python_step)
    theirs = snapshots(DATA / "default" / "dump_liggghts.txt")
    assert sim.boundary == ("p", "p", "p")
    assert sim.atoms.n == 5  # create_atoms outside the box without remap made none
    first = theirs[0][1]
    np.testing.assert_allclose(first[3:5, 1:4], [[2.1, 2.3, 0.75], [3.5, 1.0, 1.0]], rtol=0, atol=1e-12)
    assert not first[:, 4:7].any()  # create_atoms remap yes keeps image 0
    assert crossed(theirs) == {1, 2, 3, 4, 5}
    assert_agrees(ours, theirs)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_periodic_fixed_and_minimum_shrink_wrapped_sides_together_agree_with_liggghts(tmp_path, monkeypatch,
                                                                                       python_step):
    sim, ours = run_periodic("mixed", tmp_path / "run", monkeypatch, python_step)
    theirs = snapshots(DATA / "mixed" / "dump_liggghts.txt")
    assert sim.boundary == ("p", "f", "m")
    assert theirs[0][0][0] == "ITEM: BOX BOUNDS pp ff mm"
    assert max(float(box[3].split()[1]) for box, _ in theirs.values()) > 0.05  # the top followed them up
    assert len(crossed(theirs)) == 6
    assert_agrees(ours, theirs)


def shifted_data(src, dst, length):
    """The data file ``src`` with every sphere moved by half the box along x and y (and mapped in)."""
    out, section = [], None
    for line in Path(src).read_text().splitlines():
        words = line.split()
        if line.strip() in ("Atoms", "Velocities"):
            section = line.strip()
        if section == "Atoms" and len(words) == 7:
            for k in (4, 5):
                words[k] = repr((float(words[k]) + 0.5 * length) % length)
            line = " ".join(words)
        out.append(line)
    Path(dst).write_text("\n".join(out) + "\n")


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_multicontact_sums_take_the_contacts_across_the_periodic_sides(tmp_path, monkeypatch, python_step):
    """Moved by half the box, the spheres that touched across a side touch inside it and the
    others across it: the same physics, so the same motion (to rounding)."""
    length = 0.12
    sim, ours = run_periodic("multicontact", tmp_path / "run", monkeypatch, python_step)
    assert sim.active_multicontact() is not None
    lst = sim.pair.list
    across = int((lst.pj >= sim.atoms.n).sum())
    assert across > 0 and np.count_nonzero(lst.hist[lst.pj >= sim.atoms.n, 0]) > 0  # touching through ghosts
    moved = tmp_path / "moved"
    shutil.copytree(DATA / "multicontact", moved)
    shifted_data(DATA / "multicontact" / "data.spheres", moved / "data.spheres", length)
    _, theirs = run_periodic("multicontact", moved, monkeypatch, python_step, copy=False)
    assert sorted(ours) == sorted(theirs) == [0, 500, 1000, 1500, 2000]
    for step in ours:
        a, b = ours[step][1], theirs[step][1]
        d = b[:, 1:3] - 0.5 * length - a[:, 1:3]
        d -= length * np.round(d / length)
        assert np.abs(d).max() < 1e-12, step
        np.testing.assert_allclose(b[:, 3], a[:, 3], rtol=0, atol=1e-12)
        np.testing.assert_allclose(b[:, 7:13], a[:, 7:13], rtol=1e-9, atol=1e-9)
    first, last = ours[0][1], ours[2000][1]
    assert abs(last[:, 3] - first[:, 3]).max() > 0.001  # they moved


def test_read_data_maps_positions_into_the_periodic_box_as_liggghts(tmp_path, monkeypatch):
    run_periodic("remap", tmp_path / "run", monkeypatch, python_step=False)
    assert (tmp_path / "run" / "post" / "dump.txt").read_text() == (DATA / "remap" / "dump_liggghts.txt").read_text()


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("name", sorted(DECKS))
def test_liggghts_still_writes_the_committed_dump(tmp_path, name):
    work = tmp_path / name
    shutil.copytree(DATA / name, work)
    (work / "post").mkdir()
    subprocess.run(["liggghts", "-in", DECKS[name], "-log", "none", "-echo", "none"], cwd=work, check=True,
                   capture_output=True)
    assert (work / "post" / "dump.txt").read_text() == (DATA / name / "dump_liggghts.txt").read_text()


def test_a_restart_file_written_while_two_spheres_touch_across_the_seam_continues_exactly(tmp_path, monkeypatch):
    """Split at step 6700, while the contact goes through the ghost image of sphere 2 (it crosses
    at about step 6750): the second deck's list takes the ghost rows of the file's last rebuild."""
    work = tmp_path / "seam"
    shutil.copytree(DATA / "seam", work)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    full = (work / "in.seam").read_text()
    dump = 'dump_modify\td format "%d %.15g %.15g %.15g %d %d %d %.15g %.15g %.15g %.15g %.15g %.15g" sort id\n'
    assert dump in full and "run\t\t12000\n" in full
    exact = full.replace(dump, 'dump_modify\td format "%d' + " %.17g" * 3 + " %d" * 3 + " %.17g" * 6 + '" sort id\n')
    (work / "in.full").write_text(exact)
    (work / "in.first").write_text(exact.replace("post/dump.txt", "post/first.txt")
                                   .replace("run\t\t12000\n", "run\t\t6700\nwrite_restart\tpost/w.*\n"))
    (work / "in.second").write_text(exact.replace("post/dump.txt", "post/second.txt")
                                    .replace("read_data\tdata.spheres", "read_restart\tpost/w.6700")
                                    .replace("run\t\t12000\n", "run\t\t5300\n"))
    for name in ("in.full", "in.first"):
        run_deck(str(work / name), screen=False)
    screen = io.StringIO()
    run_deck(str(work / "in.second"), screen=screen)
    assert "set up afresh" not in screen.getvalue()
    full_text = (work / "post" / "dump.txt").read_text().split("ITEM: TIMESTEP\n")[1:]
    second_text = (work / "post" / "second.txt").read_text().split("ITEM: TIMESTEP\n")[1:]
    by_step = {int(p.split("\n", 1)[0]): p for p in full_text}
    assert second_text and all(p == by_step[int(p.split("\n", 1)[0])] for p in second_text)
    assert min(int(p.split("\n", 1)[0]) for p in second_text) == 6750


def test_a_periodic_box_shorter_than_twice_the_neighbor_cutoff_is_refused(tmp_path, monkeypatch):
    """One layer of ghost images holds every partner only in a longer box (LIGGGHTS makes more)."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.short").write_text(
        "atom_style granular\nnewton off\nunits si\nregion b block 0 4 0 1.5 0 4 units box\ncreate_box 1 b\n"
        "create_atoms 1 single 1 0.5 1\nneighbor 0.1 bin\n"
        "fix m1 all property/global youngsModulus peratomtype 5e6\n"
        "fix m2 all property/global poissonsRatio peratomtype 0.45\n"
        "fix m3 all property/global coefficientRestitution peratomtypepair 1 0.8\n"
        "fix m4 all property/global coefficientFriction peratomtypepair 1 0.5\n"
        "pair_style gran model hertz tangential history\npair_coeff * *\ntimestep 1e-4\n"
        "fix i all nve/sphere\nrun 1\n")
    with pytest.raises(DeckError) as info:
        run_deck(str(tmp_path / "in.short"), screen=False)
    assert info.value.message == ("Periodic box length in y (1.5) is less than twice the neighbor cutoff (1.1): "
                                  "pyliggghts does not support a periodic box that short yet")
