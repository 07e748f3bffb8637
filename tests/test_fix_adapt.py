"""fix adapt atom diameter, compute property/atom and atom-style variables, against Debian LIGGGHTS 3.8.

``tests/data/adapt/in.adapt`` is the growth phase of the packing tutorial without its insertion:
36 spheres in a walled block grow every 40 steps by ``variable dgrown atom ${Rgrowrate}*2.*c_rad``
(and once more at the set-up of each run, as LIGGGHTS' fix adapt does), in two runs, then relax.
``dump_liggghts.txt`` is LIGGGHTS' 15-digit dump of that deck (``liggghts -in in.adapt``; the live
test checks that LIGGGHTS still writes it); ``dump_liggghts_rebuild_every_step.txt`` LIGGGHTS'
dump of the same deck with a neighbour rebuild at every step.  pyliggghts runs both through the
compiled step and through the Python step.
"""

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest
from test_engine_mixes import snapshots

from pyliggghts import run_deck, run_deck_text
from pyliggghts.engine import verlet
from pyliggghts.errors import DeckError
from pyliggghts.styles.fix_adapt import FixAdapt

ADAPT = Path(__file__).parent / "data" / "adapt"
COLUMNS = "id x y z vx vy vz radius mass c_rad v_dgrown".split()


# in.adapt with a rebuild at every step, adapt steps included (both steps then stop an adapt
# step after its rebuild), dumped at two steps: LIGGGHTS' dump_liggghts_rebuild_every_step.txt
EVERY_STEP = (("neigh_modify\tdelay 0", "neigh_modify\tevery 1 delay 0 check no"),
              ("d all custom 500 post/dump.txt", "d all custom 2500 post/dump.txt"))


def copy_deck(work, variant=()):
    shutil.copytree(ADAPT, work)
    (work / "post").mkdir()
    text = (work / "in.adapt").read_text()
    for old, new in variant:
        assert text.count(old) == 1
        text = text.replace(old, new)
    (work / "in.adapt").write_text(text)


def run_adapt(work, monkeypatch, python_step, variant=()):
    """Run in.adapt in ``work``; returns (simulation, snapshots, adaptations made)."""
    copy_deck(work, variant)
    monkeypatch.chdir(work)
    # (by simulation: a first run compiles the kernels by running decks of its own, both steps)
    changes, python_steps = [], []
    change, step = FixAdapt.change_settings, verlet.Verlet.step

    def counted(fix):
        changes.append((fix.sim, fix.sim.ntimestep))
        change(fix)

    def python_step_of(integrator):
        python_steps.append(integrator.sim)
        step(integrator)

    monkeypatch.setattr(FixAdapt, "change_settings", counted)
    monkeypatch.setattr(verlet.Verlet, "step", python_step_of)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    sim = run_deck(str(work / "in.adapt"), screen=False).sim
    # the compiled run took no Python step; the Python one took them all
    assert sum(s is sim for s in python_steps) == (5001 if python_step else 0)
    return sim, snapshots(work / "post" / "dump.txt"), [n for s, n in changes if s is sim]


def assert_agrees(ours, theirs):
    assert sorted(ours) == sorted(theirs)
    for step, want in theirs.items():
        got = ours[step]
        np.testing.assert_array_equal(got[:, 0], want[:, 0])
        np.testing.assert_allclose(got[:, 1:4], want[:, 1:4], rtol=0, atol=1e-10, err_msg=f"x at step {step}")
        np.testing.assert_allclose(got[:, 4:7], want[:, 4:7], rtol=0, atol=1e-8, err_msg=f"v at step {step}")
        np.testing.assert_allclose(got[:, 7:], want[:, 7:], rtol=1e-12, atol=0, err_msg=f"r, m at step {step}")


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_growing_spheres_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours, changes = run_adapt(tmp_path / "run", monkeypatch, python_step)
    theirs = snapshots(ADAPT / "dump_liggghts.txt")
    # at the set-up of both runs (steps 1 and 2001), then at every multiple of 40 in them
    assert changes == [1] + list(range(40, 2001, 40)) + [2001] + list(range(2040, 4001, 40))
    assert sorted(ours) == sorted(theirs) == list(range(500, 5001, 500))
    first, last = theirs[500], theirs[5000]
    r = COLUMNS.index("radius")
    # the radii grew by the rate of each adaptation (the rate of in.adapt: 1.00329146098246)
    assert np.allclose(last[:, r] / first[:, r], 1.00329146098246 ** (102 - 13), rtol=1e-12)
    m = COLUMNS.index("mass")
    np.testing.assert_allclose(last[:, m], 2500 * 4.0 / 3.0 * math.pi * last[:, r] ** 3, rtol=1e-12)
    assert_agrees(ours, theirs)
    # the spheres touched one another and the walls while they grew
    assert sim.pair.list.pi.shape[0] > 0 and np.any(last[:, 6] > 0.0)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_growing_spheres_rebuilt_at_every_step_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours, changes = run_adapt(tmp_path / "run", monkeypatch, python_step, EVERY_STEP)
    assert len(changes) == 102
    theirs = snapshots(ADAPT / "dump_liggghts_rebuild_every_step.txt")
    assert sorted(theirs) == [2500, 5000]
    assert_agrees(ours, theirs)


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize(("variant", "name"), [((), "dump_liggghts.txt"),
                                               (EVERY_STEP, "dump_liggghts_rebuild_every_step.txt")])
def test_liggghts_still_writes_the_committed_dump(tmp_path, variant, name):
    work = tmp_path / "ref"
    copy_deck(work, variant)
    subprocess.run(["liggghts", "-in", "in.adapt", "-log", "none", "-echo", "none"], cwd=work, check=True,
                   capture_output=True)
    assert (work / "post" / "dump.txt").read_text() == (ADAPT / name).read_text()


# ---- small decks -----------------------------------------------------------------------------------

HEAD = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data data.spheres
fix m1 all property/global youngsModulus peratomtype 5.e6
fix m2 all property/global poissonsRatio peratomtype 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 1 0.3
fix m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style gran model hertz tangential history
pair_coeff * *
timestep 0.00001
fix integr all nve/sphere
"""


def deck(tmp_path, monkeypatch, text):
    shutil.copy(ADAPT / "data.spheres", tmp_path)
    monkeypatch.chdir(tmp_path)
    return run_deck_text(HEAD + text, screen=False)


def test_equal_style_diameter_scale_and_group(tmp_path, monkeypatch):
    interp = deck(tmp_path, monkeypatch, """
group low id 1:9
variable d equal 0.01
variable half equal 0.5
fix big low adapt 0 atom diameter v_d
fix small all adapt 0 atom diameter v_half scale yes reset yes
run 0
""")
    a = interp.sim.atoms
    low = (a.tag >= 1) & (a.tag <= 9)
    # the group's atoms got 0.01, then everyone half of its diameter; mass at constant density
    np.testing.assert_allclose(a.radius[low], 0.0025, rtol=1e-15)
    np.testing.assert_allclose(a.radius[~low], np.where(a.tag[~low] % 3, 0.0015, 0.002), rtol=1e-15)
    np.testing.assert_allclose(a.rmass, 2500 * 4.0 / 3.0 * math.pi * a.radius ** 3, rtol=1e-14)


def test_compute_property_atom_and_atom_variables_in_a_dump(tmp_path, monkeypatch):
    deck(tmp_path, monkeypatch, """
group top id 31:36
compute p top property/atom id mass diameter z
compute one all property/atom radius
variable vol atom 4.0/3.0*PI*c_one^3
variable zz atom c_p[4]*(z>0.02)+v_vol*0
dump d all custom 1 dump.txt id c_p[1] c_p[2] c_p[3] c_one v_vol v_zz
dump_modify d format "%d %.15g %.15g %.15g %.15g %.15g %.15g" sort id
run 0
""")
    rows = snapshots(tmp_path / "dump.txt")[0]
    data = np.loadtxt(ADAPT / "data.spheres", skiprows=11)
    top = data[:, 0] > 30
    np.testing.assert_array_equal(rows[:, 1], np.where(top, data[:, 0], 0.0))
    r = data[:, 2] / 2
    np.testing.assert_allclose(rows[:, 2], np.where(top, 2500 * 4.0 / 3.0 * math.pi * r ** 3, 0.0), rtol=1e-14)
    np.testing.assert_array_equal(rows[:, 3], np.where(top, data[:, 2], 0.0))
    np.testing.assert_array_equal(rows[:, 4], r)
    np.testing.assert_allclose(rows[:, 5], 4.0 / 3.0 * math.pi * r ** 3, rtol=1e-13)  # printed with 15 digits
    np.testing.assert_array_equal(rows[:, 6], np.where(top & (data[:, 6] > 0.02), data[:, 6], 0.0))


@pytest.mark.parametrize(("line", "message"), [
    ("fix g all adapt 40", "Illegal fix adapt command"),
    ("fix g all adapt -1 atom diameter v_d", "Illegal fix adapt command"),
    ("fix g all adapt 40 atom diameter d", "Illegal fix adapt command"),
    ("fix g all adapt 40 atom radius v_d", "Illegal fix adapt command"),
    ("fix g all adapt 40 atom diameter v_d scale maybe", "Illegal fix adapt command"),
    ("fix g all adapt 40 reset no atom diameter v_d", "Illegal fix adapt command"),
    ("fix g all adapt 40 pair gran coeff * * v_d", "fix adapt pair is not supported by pyliggghts yet"),
])
def test_bad_lines(tmp_path, monkeypatch, line, message):
    with pytest.raises(DeckError, match=message):
        deck(tmp_path, monkeypatch, "variable d equal 0.01\n" + line + "\n")


@pytest.mark.parametrize(("text", "message"), [
    ("fix g all adapt 40 atom diameter v_nothing", "Variable name for fix adapt does not exist"),
    ("variable s string 0.01\nfix g all adapt 40 atom diameter v_s", "Variable for fix adapt is invalid style"),
    ("variable d equal 0.01\nfix g all adapt 40 atom charge v_d", "Fix adapt requires atom attribute charge"),
    ("variable d equal 0.01\nfix g all adapt 40 kspace v_d", "Fix adapt kspace style does not exist"),
    ("variable d atom 1/(id-3)\nfix g all adapt 40 atom diameter v_d", "Divide by 0 in variable formula"),
])
def test_errors_at_the_run(tmp_path, monkeypatch, text, message):
    with pytest.raises(DeckError, match=message):
        deck(tmp_path, monkeypatch, text + "\nrun 0\n")


def test_divide_by_zero_outside_the_group_is_no_error(tmp_path, monkeypatch):
    interp = deck(tmp_path, monkeypatch, """
group rest id 4:36
variable d atom 0.002/(id-3)
fix g rest adapt 0 atom diameter v_d
run 0
""")
    a = interp.sim.atoms
    rest = a.tag > 3
    np.testing.assert_allclose(a.radius[rest], 0.001 / (a.tag[rest] - 3), rtol=1e-15)


@pytest.mark.parametrize(("line", "message"), [
    ("compute p all property/atom", "Illegal compute property/atom command"),
    ("compute p all property/atom radius colour", "Invalid keyword in compute property/atom command"),
    ("compute p all property/atom q", "Compute property/atom for atom property that isn't allocated"),
])
def test_compute_property_atom_bad_lines(tmp_path, monkeypatch, line, message):
    with pytest.raises(DeckError, match=message):
        deck(tmp_path, monkeypatch, line + "\n")


def test_an_atom_style_variable_of_one_atom_in_an_equal_style_formula(tmp_path, monkeypatch):
    interp = deck(tmp_path, monkeypatch, """
compute rad all property/atom radius
variable d atom 2*c_rad
variable three equal v_d[3]*1000
variable none equal v_d[99]
variable e equal 1
""")
    assert interp.variables.compute_equal("three") == 8.0  # atom 3 has a diameter of 0.008
    assert interp.variables.compute_equal("none") == 0.0
    with pytest.raises(DeckError, match="Mismatched variable in variable formula"):
        interp.evaluate("v_e[1]")


def test_the_compiled_step_refuses_an_adapt_after_the_multicontact_fix():
    from pyliggghts.engine.fastloop import FastPlan

    plan = FastPlan.__new__(FastPlan)  # the plan's bookkeeping alone
    plan.python_pre_force, plan.multicontact = [], None
    assert plan.add_python_pre_force("adapt") is None and plan.python_pre_force == ["adapt"]
    # the loop computes the multicontact corrections after Python's pre_force: deck order only so
    plan.multicontact = "multicontact"
    assert plan.add_python_pre_force("adapt") == "a fix with a Python pre_force after the multicontact fix"
