"""The compiled time loop and the Python step give the same numbers to the last bit."""

import filecmp

import pytest
from conftest import copy_example

from pyliggghts import run_deck
from pyliggghts.engine.fastloop import FastPlan


def run_short_hydrogel(tmp_path, monkeypatch, name, python_loop, steps=2500, deck="in.hydrogel_default",
                       replace=None):
    work = copy_example("hydrogel", tmp_path / name)
    deck = (work / deck).read_text().replace("run             ${ts_move} upto", f"run {steps} upto\nquit")
    if replace is not None:
        assert replace[0] in deck
        deck = deck.replace(*replace)
    (work / "in.short").write_text(deck)
    monkeypatch.chdir(work)
    if python_loop:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    interp = run_deck(str(work / "in.short"), screen=False)
    return work, interp.sim


def test_compiled_loop_equals_python_step(tmp_path, monkeypatch):
    fast_dir, fast = run_short_hydrogel(tmp_path, monkeypatch, "fast", python_loop=False)
    assert FastPlan(fast).ok, FastPlan(fast).reason
    slow_dir, slow = run_short_hydrogel(tmp_path, monkeypatch, "slow", python_loop=True)
    names = sorted(p.name for p in (fast_dir / "post").iterdir())
    assert "piston_force_default.txt" in names and len(names) > 40
    for name in names:
        assert filecmp.cmp(fast_dir / "post" / name, slow_dir / "post" / name, shallow=False), name
    for field in ("x", "v", "omega", "f", "torque"):
        assert (getattr(fast.atoms, field) == getattr(slow.atoms, field)).all(), field
    assert (fast.pair.list.hist == slow.pair.list.hist).all()


def test_compiled_loop_equals_python_step_with_multicontact(tmp_path, monkeypatch):
    # the multicontact pre_force runs inside the compiled loop: same corrections, same bits
    kw = dict(steps=700, deck="in.hydrogel_multicontact")
    fast_dir, fast = run_short_hydrogel(tmp_path, monkeypatch, "fast", python_loop=False, **kw)
    assert FastPlan(fast).ok and FastPlan(fast).multicontact is not None
    slow_dir, slow = run_short_hydrogel(tmp_path, monkeypatch, "slow", python_loop=True, **kw)
    name = "piston_force_multicontact.txt"
    text = (fast_dir / "post" / name).read_text()
    assert len(text.splitlines()) > 5 and text == (slow_dir / "post" / name).read_text()
    for field in ("x", "v", "omega", "f", "torque"):
        assert (getattr(fast.atoms, field) == getattr(slow.atoms, field)).all(), field
    assert (fast.pair.list.hist == slow.pair.list.hist).all()
    assert (fast.pair.radius_add == slow.pair.radius_add).all() and fast.pair.radius_add.any()


def test_compiled_loop_equals_python_step_with_multicontact_and_two_mesh_walls(tmp_path, monkeypatch):
    # the floor as a mesh beside the piston: multicontact reads both mesh walls' contacts
    floor = ("fix wall_bottom all wall/gran model hertz tangential history surface multicontact primitive type 2 "
             "zplane 0.0\n")
    piston = "mesh   n_meshes 1   meshes piston_m"
    runs = []
    for name, python_loop in (("fast", False), ("slow", True)):
        work = copy_example("hydrogel", tmp_path / name)
        a, b = 0.2, -0.02
        (work / "meshes" / "floor.stl").write_text(
            "solid floor\n" + "".join(
                f"facet normal 0 0 1\nouter loop\n{v}endloop\nendfacet\n" for v in (
                    f"vertex {b} {b} 0\nvertex {a} {b} 0\nvertex {a} {a} 0\n",
                    f"vertex {b} {b} 0\nvertex {a} {a} 0\nvertex {b} {a} 0\n")) + "endsolid floor\n")
        deck = (work / "in.hydrogel_multicontact").read_text()
        assert floor in deck and piston in deck
        deck = deck.replace(floor, "fix floor_m all mesh/surface file meshes/floor.stl type 2\n")
        deck = deck.replace(piston, "mesh n_meshes 2 meshes piston_m floor_m")
        deck = deck.replace("run             ${ts_move} upto", "run 700 upto\nquit")
        (work / "in.short").write_text(deck)
        monkeypatch.chdir(work)
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1" if python_loop else "0")
        sim = run_deck(str(work / "in.short"), screen=False).sim
        runs.append((work, sim))
    (fast_dir, fast), (slow_dir, slow) = runs
    plan = FastPlan(fast)
    assert plan.ok and plan.multicontact is not None and len(plan.mesh_walls) == 2, plan.reason
    floor_contacts = next(c for _, c in plan.mesh_walls if c.fix_mesh.id == "floor_m")
    assert floor_contacts.radius_add.any()
    name = "piston_force_multicontact.txt"
    text = (fast_dir / "post" / name).read_text()
    assert len(text.splitlines()) > 5 and text == (slow_dir / "post" / name).read_text()
    for field in ("x", "v", "omega", "f", "torque"):
        assert (getattr(fast.atoms, field) == getattr(slow.atoms, field)).all(), field
    assert (fast.pair.radius_add == slow.pair.radius_add).all()


@pytest.mark.parametrize("nums, extra, keywords", [
    ("7 4 28", "", ""),  # windows cut by the outputs every 100 steps (91 98 | 105 112)
    ("2 5 10", " f_piston_m[4]", " ave running off 2"),
    ("3 3 9", "", " ave window 2"),
])
def test_compiled_loop_ave_time_blocks_equal_python_step(tmp_path, monkeypatch, nums, extra, keywords):
    # the compiled loop hands fix ave/time its recorded samples a block at a time
    old = "ave/time 1 100 100 f_piston_m[1] f_piston_m[2] f_piston_m[3]"
    line = f"ave/time {nums} f_piston_m[1] f_piston_m[2] f_piston_m[3]{extra}{keywords}"
    runs = []
    for name, python_loop in (("fast", False), ("slow", True)):
        work, _ = run_short_hydrogel(tmp_path, monkeypatch, name, python_loop, steps=700, replace=(old, line))
        runs.append((work / "post" / "piston_force_default.txt").read_text())
    assert len(runs[0].splitlines()) > 20
    assert runs[0] == runs[1]


def test_compiled_loop_with_check_timestep_gran_equals_python_step(tmp_path, monkeypatch):
    # fix check/timestep/gran estimates in Python after every nevery-th step, between two calls
    # of the compiled loop (here between two outputs): the same numbers in thermo's columns
    old = "thermo_style\tcustom step atoms ke"
    kw = dict(steps=700, replace=(old, "fix ts all check/timestep/gran 50 0.1 0.1\n"
                                       "thermo_style\tcustom step atoms ke f_ts[1] f_ts[2] f_ts[3]"))
    fast_dir, fast = run_short_hydrogel(tmp_path, monkeypatch, "fast", python_loop=False, **kw)
    plan = FastPlan(fast)
    assert plan.ok and [f.style_name for f, _ in plan.step_end_calls] == ["check/timestep/gran"], plan.reason
    slow_dir, slow = run_short_hydrogel(tmp_path, monkeypatch, "slow", python_loop=True, **kw)
    ts_fast, ts_slow = fast.find_fix("ts"), slow.find_fix("ts")
    assert ts_fast.fraction_hertz > 0 and ts_fast.fraction_rayleigh > 0
    for name in ("fraction_rayleigh", "fraction_hertz", "fraction_skin", "v_rel_max"):
        assert getattr(ts_fast, name) == getattr(ts_slow, name), name
    for field in ("x", "v", "omega", "f", "torque"):
        assert (getattr(fast.atoms, field) == getattr(slow.atoms, field)).all(), field


@pytest.mark.parametrize("python_loop", [False, True])
def test_an_atom_going_non_finite_mid_run_is_named_at_its_step(run_text, monkeypatch, python_loop):
    # atom 3 moves 1e307 m a step and overflows to inf at step 18, between two outputs: the
    # compiled loop finds it in the pass that ends one step and starts the next
    from test_engine_contacts import data_file, deck

    from pyliggghts.errors import SimulationError

    if python_loop:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    atoms = [(k, 1, 0.002, 1000, 0.01 * k - 0.03, 0.0, 0.0) for k in range(1, 6)]
    vel = [(k, 1e150 if k == 3 else 0.0, 0, 0, 0, 0, 0) for k in range(1, 6)]
    body = "neigh_modify delay 1000\ntimestep 1e157\nthermo 25\nrun 50\n"
    with pytest.raises(SimulationError) as err:
        run_text(deck(body), {"data.spheres": data_file(atoms, vel)})
    assert str(err.value).startswith("ERROR: Non-finite position, velocity or force of atom 3 at step 18 ")
