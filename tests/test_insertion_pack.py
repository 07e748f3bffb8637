"""fix insert/pack (with fix particletemplate/sphere and fix particledistribution/discrete) against
Debian LIGGGHTS 3.8 on the same decks.

``tests/data/insertion/<name>/`` holds the deck, LIGGGHTS' log (``log_liggghts.txt``) and its
15-digit text dump (``dump_liggghts.txt.gz``, written by ``liggghts -in in.<name>``, then gzipped;
the live test checks that LIGGGHTS still writes it).  The decks are the tutorials
contactModels/in.newModels (one insertion of 1800 spheres in a cylinder), cohesion/in.noCohesion
and hysteresis/in.noHysteresis (250 spheres every 3000 steps) as LIGGGHTS ships them, with
shorter runs and their VTK dump replaced by a text dump right after each insertion;
blockTwoTemplates, two templates of two types filling a block to a volume fraction, topped up
every 2000 steps, with uniform random velocities; and sphereThreeTypes, three templates by number
fractions into a sphere region to a mass, from step 101 every 1500 steps, gaussian velocities, an
angular velocity, counts per template drawn uncorrelated and particles sticking out (all_in no).
"""

import gzip
import re
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck, run_deck_text
from pyliggghts.engine.fastloop import FastPlan
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "insertion"


def snapshots(text):
    """{step: rows sorted by id} of a multi-step text dump (id type x y z vx vy vz radius [omega])."""
    lines = text.splitlines()
    out = {}
    k = 0
    while k < len(lines):
        step = int(lines[k + 1])
        natoms = int(lines[k + 3])
        ncol = len(lines[k + 8].split()) - 2  # ITEM: ATOMS id type ...
        rows = np.loadtxt(lines[k + 9: k + 9 + natoms], ndmin=2).reshape(-1, ncol)
        out[step] = rows[np.argsort(rows[:, 0])]
        k += 9 + natoms
    return out


def liggghts_dump(name):
    return gzip.decompress((DATA / name / "dump_liggghts.txt.gz").read_bytes()).decode()


def thermo_rows(log_text):
    """(step, atoms) of every thermo line of a log: the lines of numbers between a ``Step Atoms``
    header and the run's ``Loop time`` (insertion messages come among them)."""
    rows = []
    on = False
    for line in log_text.splitlines():
        words = line.split()
        if words[:2] == ["Step", "Atoms"]:
            on = True
        elif line.startswith("Loop time"):
            on = False
        elif on and len(words) >= 2 and re.fullmatch(r"\d+", words[0]) and re.fullmatch(r"\d+", words[1]):
            rows.append((int(words[0]), int(words[1])))
    return rows


def insertion_lines(log_text):
    return [line for line in log_text.splitlines() if line.startswith(("INFO: Particle insertion", " - a total"))]


def build_counts(log_text):
    """The ``Neighbor list builds`` of each run's summary: an insertion step forces one."""
    return [int(line.split()[-1]) for line in log_text.splitlines() if line.startswith("Neighbor list builds")]


def run_case(name, work, monkeypatch, python_step=False):
    shutil.copytree(DATA / name, work)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    sim = run_deck(str(work / f"in.{name}"), log=str(work / "log.txt"), screen=False).sim
    return sim, snapshots((work / "post" / "dump.txt").read_text()), (work / "log.txt").read_text()


def assert_same_insertions(name, sim, ours, log, trajectory_steps):
    theirs = snapshots(liggghts_dump(name))
    their_log = (DATA / name / "log_liggghts.txt").read_text()
    assert sorted(ours) == sorted(theirs)
    # the atom count of every thermo line, and LIGGGHTS' lines about each insertion
    assert len(thermo_rows(their_log)) >= 4 and len(insertion_lines(their_log)) >= 3
    assert thermo_rows(log) == thermo_rows(their_log)
    assert insertion_lines(log) == insertion_lines(their_log)
    assert build_counts(log) == build_counts(their_log)
    seen = set()
    for step in sorted(theirs):
        got, want = ours[step], theirs[step]
        np.testing.assert_array_equal(got[:, :2], want[:, :2], err_msg=f"ids and types at step {step}")
        # the particles of the insertion of this step: the same places, sizes and velocities
        new = ~np.isin(want[:, 0], list(seen))
        if step in trajectory_steps:
            tol_x, tol_v = 1e-10, 1e-7
        else:
            tol_x = tol_v = 1e-12
            assert new.any()
        np.testing.assert_allclose(got[new, 2:5], want[new, 2:5], rtol=0, atol=tol_x, err_msg=f"x at {step}")
        np.testing.assert_allclose(got[new, 5:8], want[new, 5:8], rtol=0, atol=tol_v, err_msg=f"v at {step}")
        np.testing.assert_array_equal(got[:, 8], want[:, 8], err_msg=f"radius at step {step}")
        if want.shape[1] > 9:
            np.testing.assert_allclose(got[new, 9:], want[new, 9:], rtol=0, atol=tol_v, err_msg=f"omega at {step}")
        # and the atoms inserted before, which moved since
        np.testing.assert_allclose(got[:, 2:5], want[:, 2:5], rtol=0, atol=1e-10, err_msg=f"x at step {step}")
        np.testing.assert_allclose(got[:, 5:8], want[:, 5:8], rtol=0, atol=1e-7, err_msg=f"v at step {step}")
        seen.update(want[:, 0].tolist())
    assert sim.atoms.n == len(theirs[max(theirs)])


def test_new_models_inserts_1800_spheres_in_a_cylinder_as_liggghts(tmp_path, monkeypatch):
    sim, ours, log = run_case("newModels", tmp_path / "run", monkeypatch)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    assert len(ours[1]) == 1800
    # inside the cylinder, whole (all_in yes): radius 0.045 - 0.0025 about the axis; inserted at
    # -0.5 m/s, then the step's second half under gravity
    x = ours[1][:, 2:5]
    assert np.all(np.hypot(x[:, 0], x[:, 1]) <= 0.045 - 0.0025)
    np.testing.assert_allclose(ours[1][:, 7], -0.5 - 0.5 * 9.81 * 1e-5, rtol=0, atol=1e-15)
    assert_same_insertions("newModels", sim, ours, log, trajectory_steps={1001, 3001})


@pytest.mark.parametrize("name", ["noCohesion", "noHysteresis"])
def test_insertion_every_3000_steps_to_250_particles_in_region_as_liggghts(tmp_path, monkeypatch, name):
    sim, ours, log = run_case(name, tmp_path / "run", monkeypatch)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    assert [len(ours[s]) for s in sorted(ours)] == [250, 500, 750, 1000, 1000]
    # the inserted atoms joined the fix's group (nve_group, empty when it was made) and moved
    assert np.all(sim.atoms.mask & sim.groups["nve_group"])
    assert_same_insertions(name, sim, ours, log, trajectory_steps={12001})
    assert sim.find_fix("ins") is None  # unfixed before the last run


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_two_templates_fill_a_block_to_a_volume_fraction_as_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours, log = run_case("blockTwoTemplates", tmp_path / "run", monkeypatch, python_step)
    if not python_step:
        plan = FastPlan(sim)
        assert plan.ok, plan.reason
    first = ours[1]
    # both templates, each with its type, radius and density; velocities drawn about (0, 0, -0.1)
    assert set(first[:, 1]) == {1.0, 2.0}
    assert np.all(first[first[:, 1] == 1, 8] == 0.004) and np.all(first[first[:, 1] == 2, 8] == 0.006)
    assert np.ptp(first[:, 5]) > 0.05 and np.all(np.abs(first[:, 7] + 0.1) <= 0.02)
    ins = sim.find_fix("ins")
    assert ins.vector(1) == 233.0
    # step 2001 inserted nothing (the region was full enough), step 4001 topped it up
    assert [len(ours[s]) for s in sorted(ours)] == [219, 219, 233]
    assert_same_insertions("blockTwoTemplates", sim, ours, log, trajectory_steps={2001})


def test_three_templates_by_number_into_a_sphere_to_a_mass_with_gaussian_velocities_as_liggghts(tmp_path,
                                                                                              monkeypatch):
    sim, ours, log = run_case("sphereThreeTypes", tmp_path / "run", monkeypatch)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    first = ours[101]
    # the first insertion waited for its start step; all three types, spun at (1, 2, 3) rad/s,
    # velocities spread about (0, 0, -0.2)
    assert set(first[:, 1]) == {1.0, 2.0, 3.0}
    assert np.std(first[:, 5]) > 0.02 and abs(np.mean(first[:, 7]) + 0.2) < 0.02
    np.testing.assert_allclose(first[:, 9:12], [[1.0, 2.0, 3.0]] * len(first), rtol=0, atol=1e-3)
    assert [len(ours[s]) for s in sorted(ours)] == [180, 190, 213]
    assert_same_insertions("sphereThreeTypes", sim, ours, log, trajectory_steps=set())


def test_the_largest_template_comes_first_and_tags_follow_the_largest(tmp_path, monkeypatch):
    _, ours, _ = run_case("blockTwoTemplates", tmp_path / "run", monkeypatch)
    first = ours[1]
    # LIGGGHTS places the largest expected volume first: the type 2 spheres get the first tags
    ntype2 = int(np.sum(first[:, 1] == 2))
    assert np.all(first[:ntype2, 1] == 2) and np.all(first[ntype2:, 1] == 1)
    later = ours[4001]
    np.testing.assert_array_equal(later[:, 0], np.arange(1, 234))


# ---- the lines LIGGGHTS refuses --------------------------------------------------------------------

HEAD = """units si
atom_style granular
boundary m m m
newton off
communicate single vel yes
region reg block -0.05 0.05 -0.05 0.05 0. 0.15 units box
create_box 1 reg
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.95
fix m4 all property/global coefficientFriction peratomtypepair 1 0.05
pair_style gran model hertz tangential history
pair_coeff * *
timestep 0.00001
region bc cylinder z 0. 0. 0.045 0.00 0.15 units box
fix pts1 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius constant 0.0025
fix pdd1 all particledistribution/discrete 15485867 1 pts1 1.0
"""


def error_of(lines):
    with pytest.raises(DeckError) as err:
        run_deck_text(HEAD + lines, screen=False)
    return err.value.message


@pytest.mark.parametrize("line, message", [
    ("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once region bc "
     "particles_in_region 10 vel constant 0 0 0",
     "Fix insert/pack (id ins): unknown keyword"),
    ("fix ins all insert/pack seed 32452843 insert_every once region bc particles_in_region 10",
     "Fix insert/pack (id ins): have to define a 'distributiontemplate'"),
    ("fix ins all insert/pack sed 32452843 distributiontemplate pdd1 insert_every once",
     "Fix insert/pack (id ins): expecting keyword 'seed'"),
    ("fix ins all insert/pack seed 32452843 distributiontemplate pts1 insert_every once",
     "Fix insert/pack (id ins): Fix insert requires you to define a valid ID for a fix of type "
     "particledistribution/discrete"),
    ("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 vel linear 0 0 0",
     "Fix insert/pack (id ins): expecting keyword 'constant' or 'uniform' or 'gaussian' after keyword 'vel'"),
    ("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 region nowhere",
     "Fix insert/pack (id ins): region ID does not exist"),
    ("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 region bc ntry_mc 100",
     "Fix insert/pack (id ins): ntry_mc must be > 1000"),
    ("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 region bc volumefraction_region 1.5",
     "Fix insert/pack (id ins): Invalid volumefraction"),
    ("fix ins all insert/pack seed 15485867 distributiontemplate pdd1 region bc",
     "Fix insert/pack, ID ins: Random number generation: It is required that all the random seeds"),
    ("fix t2 all particletemplate/sphere 15485863 atom_type 1 radius constant 0.0025",
     "Fix particletemplate/sphere (id t2): have to define 'density'"),
    ("fix t2 all particletemplate/sphere 15485863 atom_type 1 density constant 2500 radius gaussian 1 2",
     "Fix particletemplate/sphere (id t2): invalid radius random style"),
    ("fix t2 all particletemplate/sphere 15485863 density constant 2500 radius constant -1",
     "Illegal fix particletemplate/sphere command, radius must be >= 0"),
    ("fix d2 all particledistribution/discrete 15485867 2 pts1 1.0",
     "Fix particledistribution/discrete (id d2): # of templates does not match # of arguments"),
    ("fix d2 all particledistribution/discrete 15485867 1 pdd1 1.0",
     "Fix particledistribution/discrete (id d2): fix is not of type particletemplate"),
    ("fix t2 all particletemplate/sphere 12345 density constant 2500 radius constant 0.001",
     "Random number generation: It is required that the random seed value is > 10000 and a prime number."),
])
def test_bad_lines_get_liggghts_messages(line, message):
    assert error_of(line).startswith(message)


def test_a_deck_without_insertion_region_is_refused_at_the_run():
    message = error_of("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once "
                       "particles_in_region 10\nrun 1\n")
    assert message == "Fix insert/pack (id ins): must define an insertion region"


def test_exactly_one_target_is_required():
    message = error_of("fix ins all insert/pack seed 32452843 distributiontemplate pdd1 insert_every once "
                       "region bc ntry_mc 1000\nrun 1\n")
    assert message.startswith("Fix insert/pack (id ins): must define exactly one keyword out of")


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("name", ["newModels", "noCohesion", "noHysteresis", "blockTwoTemplates", "sphereThreeTypes"])
def test_liggghts_still_writes_the_committed_dump(tmp_path, name):
    work = tmp_path / name
    shutil.copytree(DATA / name, work)
    (work / "post").mkdir()
    subprocess.run(["liggghts", "-in", f"in.{name}", "-log", "none", "-echo", "none"], cwd=work, check=True,
                   capture_output=True, timeout=600)
    assert (work / "post" / "dump.txt").read_text() == liggghts_dump(name)
