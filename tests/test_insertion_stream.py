"""fix insert/stream against Debian LIGGGHTS 3.8 on two of its tutorials (tests/data/insertion_stream/).

The decks are the tutorials' own, shortened, with a 15-digit text dump at each insertion step
(README.md there; meshGran's ``dump mesh/stl`` line is replaced by that dump, as pyliggghts has no
dump mesh/stl yet).  pyliggghts runs each deck through the compiled step; the tests check that the
atom count of every thermo line is LIGGGHTS', that every particle an insertion placed is where
LIGGGHTS placed it, with its radius, type and velocity, right after its insertion step (1e-12),
and how long the whole trajectories stay together.
"""

import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck
from pyliggghts.engine import verlet

DATA = Path(__file__).parent / "data" / "insertion_stream"
THERMO = re.compile(r"^\s*(\d+)\s+(\d+)\s+(\S+)")


def frames(path):
    """{step: rows sorted by id (id type x y z vx vy vz radius)} of a text dump."""
    lines = Path(path).read_text().splitlines()
    out = {}
    k = 0
    while k < len(lines):
        step = int(lines[k + 1])
        natoms = int(lines[k + 3])
        body = lines[k + 9: k + 9 + natoms]
        rows = np.loadtxt(body, ndmin=2).reshape(-1, 9) if body else np.zeros((0, 9))
        out[step] = rows[np.argsort(rows[:, 0])]
        k += 9 + natoms
    return out


def thermo(path, columns):
    """[(step, atoms, ke)] of the thermo lines of a log whose thermo rows have ``columns`` numbers."""
    out = []
    for line in Path(path).read_text().splitlines():
        words = line.split()
        if len(words) == columns and THERMO.match(line):
            try:
                out.append((int(words[0]), int(words[1]), float(words[2])))
            except ValueError:
                continue
    return out


def run_case(name, deck, work, monkeypatch):
    """pyliggghts on the case's deck; returns (sim, its dump, its log, the plans of its runs)."""
    shutil.copytree(DATA / name, work, ignore=shutil.ignore_patterns("post", "log.txt"))
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    plans = []
    made = verlet.FastPlan

    def recorded(sim):
        plan = made(sim)
        plans.append(plan)
        return plan

    monkeypatch.setattr(verlet, "FastPlan", recorded)
    sim = run_deck(str(work / deck), log=str(work / "log.pyliggghts"), screen=False).sim
    # the deck's own runs (a first run after installing also plans the warm-up decks it compiles with)
    plans = [p for p in plans if p.sim is sim]
    return sim, frames(work / "post" / "dump.txt"), work / "log.pyliggghts", plans


def new_rows(frame, before):
    """The rows of ``frame`` whose ids the frame ``before`` lacks."""
    known = set(before[:, 0].astype(int)) if before is not None else set()
    return frame[[int(i) not in known for i in frame[:, 0]]]


def check_insertions(ours, theirs, steps):
    """Every particle inserted at one of ``steps``, in the dump of that step: its type and radius
    exactly, its position and velocity to 1e-12.  Returns how many particles were compared."""
    compared = 0
    previous = None
    for step in sorted(theirs):
        if step in steps:
            want = new_rows(theirs[step], theirs[previous] if previous is not None else None)
            got = new_rows(ours[step], ours[previous] if previous is not None else None)
            assert len(want) > 0, step
            assert got.shape == want.shape, step
            np.testing.assert_array_equal(got[:, 0], want[:, 0], err_msg=f"ids inserted at step {step}")
            np.testing.assert_array_equal(got[:, 1], want[:, 1], err_msg=f"types inserted at step {step}")
            np.testing.assert_array_equal(got[:, 8], want[:, 8], err_msg=f"radii inserted at step {step}")
            np.testing.assert_allclose(got[:, 2:5], want[:, 2:5], rtol=0, atol=1e-12,
                                       err_msg=f"positions inserted at step {step}")
            np.testing.assert_allclose(got[:, 5:8], want[:, 5:8], rtol=0, atol=1e-12,
                                       err_msg=f"velocities inserted at step {step}")
            compared += len(want)
        previous = step
    return compared


def agreement(ours, theirs, tol=1e-10):
    """(the last dump step up to which every atom's position agrees to ``tol``, the first step
    where one does not, or None)."""
    last = None
    for step in sorted(theirs):
        want, got = theirs[step], ours[step]
        if got.shape != want.shape or not np.array_equal(got[:, 0], want[:, 0]):
            return last, step
        if want.shape[0] and np.abs(got[:, 2:5] - want[:, 2:5]).max() > tol:
            return last, step
        last = step
    return last, None


def test_insert_stream_tutorial_agrees_with_liggghts(tmp_path, monkeypatch):
    sim, ours, log, plans = run_case("insert_stream", "in.insert_stream", tmp_path / "run", monkeypatch)
    assert plans and all(p.ok for p in plans), [p.reason for p in plans]
    assert all(p.release is not None for p in plans)
    theirs = frames(DATA / "insert_stream" / "post" / "dump.txt")
    assert sorted(ours) == sorted(theirs)
    # 300 particles at steps 1, 30001 and 60001 (one insertion every 30 000 steps)
    assert [len(theirs[s]) for s in (1, 30001, 60001)] == [300, 600, 900]
    ins = sim.find_fix("ins")
    assert ins.insert_every == 30000 and ins.ninserted == 900
    want_thermo = thermo(DATA / "insert_stream" / "log.txt", 5)
    got_thermo = thermo(log, 5)
    assert len(want_thermo) > 60
    assert [(s, n) for s, n, _ in got_thermo] == [(s, n) for s, n, _ in want_thermo]
    assert check_insertions(ours, theirs, {1, 30001, 60001}) == 900
    # no contact with a wall here: the whole trajectories agree, to the last dump (LIGGGHTS' and
    # pyliggghts' numbers are the same bits), and so does the kinetic energy of every thermo line
    assert agreement(ours, theirs) == (60001, None)
    np.testing.assert_allclose([k for _, _, k in got_thermo], [k for _, _, k in want_thermo], rtol=1e-7, atol=0)


def test_mesh_gran_tutorial_agrees_with_liggghts(tmp_path, monkeypatch):
    sim, ours, log, plans = run_case("meshGran", "in.meshGran", tmp_path / "run", monkeypatch)
    # the insertion runs compiled, fix check/timestep/gran and the mesh wall with it; the run
    # after 'unfix ins' has no stream left to release
    assert len(plans) == 2 and all(p.ok for p in plans), [p.reason for p in plans]
    assert plans[0].release is not None and plans[1].release is None
    assert [f.style_name for f, _ in plans[0].step_end_calls] == ["check/timestep/gran"]
    theirs = frames(DATA / "meshGran" / "post" / "dump.txt")
    assert sorted(ours) == sorted(theirs)
    want_thermo = thermo(DATA / "meshGran" / "log.txt", 7)
    got_thermo = thermo(log, 7)
    assert len(want_thermo) >= 7
    assert [(s, n) for s, n, _ in got_thermo] == [(s, n) for s, n, _ in want_thermo]
    steps = {1 + 400 * k for k in range(10)}
    assert check_insertions(ours, theirs, steps) == 200
    # the spheres bounce on the mesh walls, whose rounding differs from LIGGGHTS' in the last bits:
    # the trajectories agree to 1e-10 m up to step 2801 (1.6e-9 m at 3201), the kinetic energy to
    # 1e-7 up to step 3000 (0.8 % at step 5000)
    last, first_off = agreement(ours, theirs)
    assert last >= 2801 and first_off is not None
    early = [(g, w) for (s, _, g), (_, _, w) in zip(got_thermo, want_thermo, strict=True) if s <= 3000]
    np.testing.assert_allclose([g for g, _ in early], [w for _, w in early], rtol=1e-7, atol=0)


@pytest.mark.parametrize("name", ["stream_uniform", "stream_gaussian"])
def test_stream_keywords_agree_with_liggghts(tmp_path, monkeypatch, name):
    # the tutorial's stream with its other keywords: insert_every with duration (the extrusion
    # from the steps), vel uniform / gaussian (the release velocities drawn at each insertion),
    # overlapcheck no, omega constant, parallel yes: two insertions of 200, steps 1 and 20001
    sim, ours, log, plans = run_case(name, "in.insert_stream", tmp_path / "run", monkeypatch)
    assert plans and all(p.ok for p in plans), [p.reason for p in plans]
    theirs = frames(DATA / name / "post" / "dump.txt")
    assert sorted(ours) == sorted(theirs) == [1, 20001]
    ins = sim.find_fix("ins")
    assert ins.insert_every == 20000 and ins.ninserted == 400
    want_thermo, got_thermo = thermo(DATA / name / "log.txt", 5), thermo(log, 5)
    assert len(want_thermo) > 20
    assert [(s, n) for s, n, _ in got_thermo] == [(s, n) for s, n, _ in want_thermo]
    assert check_insertions(ours, theirs, {1, 20001}) == 400
    # the first 200 were released by step 20001 with their drawn velocities: LIGGGHTS' too
    np.testing.assert_allclose(ours[20001][:, 2:5], theirs[20001][:, 2:5], rtol=0, atol=1e-10)
    np.testing.assert_allclose(ours[20001][:, 5:8], theirs[20001][:, 5:8], rtol=0, atol=1e-10)


def test_python_step_inserts_and_releases_as_the_compiled_step(tmp_path, monkeypatch):
    # the Python step calls the same release kernel at end_of_step: the same bits to the last dump
    _, fast, _, _ = run_case("meshGran", "in.meshGran", tmp_path / "fast", monkeypatch)
    calls = []
    made = verlet.FastPlan
    monkeypatch.setattr(verlet, "FastPlan", lambda sim: calls.append(sim) or made(sim))
    monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    work = tmp_path / "slow"
    shutil.copytree(DATA / "meshGran", work, ignore=shutil.ignore_patterns("post", "log.txt"))
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    run_deck(str(work / "in.meshGran"), screen=False)
    slow = frames(work / "post" / "dump.txt")
    assert not calls and sorted(slow) == sorted(fast) and len(fast[4801]) == 200
    for step in fast:
        assert np.array_equal(slow[step], fast[step]), step


FIX_LINE = """fix\t\tins nve_group insert/stream seed 32452867 distributiontemplate pdd1 nparticles 5000 &
\t\tvel constant 0. -0.5 -2. particlerate 1000 &
\t\toverlapcheck yes insertion_face ins_mesh extrude_length 0.6"""
BEGIN = ("fix ins nve_group insert/stream seed 32452867 distributiontemplate pdd1 nparticles 5000 "
         "vel constant 0. -0.5 -2. ")


@pytest.mark.parametrize("tail, message", [
    # LIGGGHTS 3.8's messages for these lines of the tutorial (liggghts -in, one process)
    ("particlerate 1000 overlapcheck yes extrude_length 0.6", "must define an insertion face"),
    ("insertion_face ins_mesh particlerate 1000 extrude_length 0.6", "unknown keyword or wrong keyword order"),
    ("particlerate 1000 insertion_face nomesh extrude_length 0.6", "Could not find fix mesh/surface id you provided"),
    ("particlerate 1000 insertion_face ins_mesh extrude_length 0.6 insert_every 100",
     "unknown keyword or wrong keyword order"),
    ("particlerate 1000 insertion_face ins_mesh extrude_length 0.06", "'extrude_length' is too small"),
    ("particlerate 1000 insertion_face ins_mesh extrude_length 0.6 ntry_mc 999", "ntry_mc must be > 1000"),
    ("particlerate 1000 insertion_face ins_mesh extrude_length -1", "invalid extrude_length"),
    ("particlerate 1000 insertion_face ins_mesh extrude_length 0.6 parallel maybe",
     "expecting 'yes' or 'no' for 'parallel'"),
])
def test_bad_lines_give_liggghts_messages(tmp_path, monkeypatch, tail, message):
    from pyliggghts.errors import DeckError

    work = tmp_path / "bad"
    shutil.copytree(DATA / "insert_stream", work, ignore=shutil.ignore_patterns("post", "log.txt"))
    (work / "post").mkdir()
    deck = (work / "in.insert_stream").read_text()
    assert FIX_LINE in deck
    (work / "in.bad").write_text(deck.replace(FIX_LINE, BEGIN + tail).replace("run\t\t60100", "run 10"))
    monkeypatch.chdir(work)
    with pytest.raises(DeckError) as err:
        run_deck(str(work / "in.bad"), screen=False)
    assert str(err.value).splitlines()[0].startswith(f"ERROR: Fix insert/stream (id ins): {message} (")


class _Mesh:
    def __init__(self, nodes):
        self.nodes = np.asarray(nodes, dtype=np.float64)


def test_compiled_monte_carlo_draws_as_the_generators_do():
    # calc_ins_fraction's compiled points leave both generators where the same number of
    # face.random_point() and uniform() calls leave them, and count the same points inside
    from pyliggghts.engine.insertion_face import SMALL_DMBRDR, InsertionFace, count_inside
    from pyliggghts.engine.random_park import RanPark

    tris = [[(0, 0, 1), (1, 0, 1), (0, 2, 1)], [(1, 0, 1), (1, 2, 1), (0, 2, 1)], [(1, 0, 1), (3, 0, 1), (1, 2, 1)]]
    normal, length, lo, hi = (0.0, 0.0, 1.0), 0.5, (0.0, 0.0, 0.0), (2.0, 2.0, 2.0)
    compiled = InsertionFace(_Mesh(tris), RanPark)
    stepped = InsertionFace(_Mesh(tris), RanPark)
    fix_a, fix_b = RanPark(32452867), RanPark(32452867)
    inside = count_inside(compiled, fix_a, 5000, normal, length, lo, hi)
    count = 0
    for _ in range(5000):
        p = stepped.random_point()
        r = -1.0 * (fix_b.uniform() * length)
        q = [p[d] + normal[d] * r for d in range(3)]
        count += all(lo[d] - SMALL_DMBRDR <= q[d] < hi[d] + SMALL_DMBRDR for d in range(3))
    assert 0 < inside < 5000 and inside == count
    assert (compiled.random.seed, fix_a.seed) == (stepped.random.seed, fix_b.seed)
    assert compiled.random.uniform() == stepped.random.uniform()


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_still_writes_the_committed_output(tmp_path):
    # the live check: LIGGGHTS run again on the committed decks writes the committed dumps
    for name, deck in (("insert_stream", "in.insert_stream"), ("meshGran", "in.meshGran"),
                       ("stream_uniform", "in.insert_stream"), ("stream_gaussian", "in.insert_stream")):
        work = tmp_path / name
        shutil.copytree(DATA / name, work, ignore=shutil.ignore_patterns("post", "log.txt"))
        (work / "post").mkdir()
        subprocess.run(["liggghts", "-in", deck], cwd=work, check=True, capture_output=True)
        assert (work / "post" / "dump.txt").read_text() == (DATA / name / "post" / "dump.txt").read_text()
