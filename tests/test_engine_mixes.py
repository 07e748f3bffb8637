"""Mixes of styles that the compiled step takes, against Debian LIGGGHTS 3.8 on the same deck.

``tests/data/mixes/<name>/`` holds the deck, its data and LIGGGHTS' 15-digit dump
(``dump_liggghts.txt``, made by ``liggghts -in in.mix``; the live test checks that LIGGGHTS still
writes it).  pyliggghts runs each deck through the compiled step and through the Python step.
"""

import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck
from pyliggghts.engine.fastloop import FastPlan

MIXES = Path(__file__).parent / "data" / "mixes"


def snapshots(path):
    """{step: array sorted by id} of a multi-step text dump."""
    lines = Path(path).read_text().splitlines()
    out = {}
    k = 0
    while k < len(lines):
        step = int(lines[k + 1])
        natoms = int(lines[k + 3])
        rows = np.loadtxt(lines[k + 9: k + 9 + natoms], ndmin=2)
        out[step] = rows[np.argsort(rows[:, 0])]
        k += 9 + natoms
    return out


def run_mix(name, work, monkeypatch, python_step):
    shutil.copytree(MIXES / name, work)
    (work / "post").mkdir()
    monkeypatch.chdir(work)
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    sim = run_deck(str(work / "in.mix"), screen=False).sim
    return sim, snapshots(work / "post" / "dump.txt")


def assert_agrees(ours, theirs):
    assert sorted(ours) == sorted(theirs)
    for step, want in theirs.items():
        got = ours[step]
        assert got.shape == want.shape, step
        np.testing.assert_array_equal(got[:, 0], want[:, 0])
        np.testing.assert_allclose(got[:, 1:4], want[:, 1:4], rtol=0, atol=1e-10, err_msg=f"x at step {step}")
        np.testing.assert_allclose(got[:, 4:7], want[:, 4:7], rtol=0, atol=1e-8, err_msg=f"v at step {step}")
        # spins amplify rounding most (a mesh turned by quaternions against ours differs by 1e-16)
        np.testing.assert_allclose(got[:, 7:10], want[:, 7:10], rtol=1e-6, atol=1e-6, err_msg=f"omega at step {step}")


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_hertz_pair_style_with_a_hooke_wall_and_fix_viscous_agree_with_liggghts(tmp_path, monkeypatch,
                                                                                 python_step):
    sim, ours = run_mix("hooke_wall", tmp_path / "run", monkeypatch, python_step)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    assert sim.pair.model.normal == "hertz" and sim.find_fix("floor").model.normal == "hooke"
    theirs = snapshots(MIXES / "hooke_wall" / "dump_liggghts.txt")
    # the floor bounced sphere 1 (its velocity turned upwards at some snapshot) and the drag acted
    assert any(rows[0, 6] > 0.0 for rows in theirs.values())
    assert_agrees(ours, theirs)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_hooke_pair_style_with_hertz_mesh_and_primitive_walls_agree_with_liggghts(tmp_path, monkeypatch,
                                                                                   python_step):
    sim, ours = run_mix("hertz_walls", tmp_path / "run", monkeypatch, python_step)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    floor, side = sim.find_fix("bottom"), sim.find_fix("side")
    assert (sim.pair.model.normal, floor.model.normal, side.model.normal) == ("hooke", "hertz", "hertz")
    assert sim.pair.model.settings["ktToKnUser"] and side.model.settings["limitForce"]
    assert (floor.model.tangential, side.model.tangential) == ("no_history", "history")
    # each wall carries its own law: the Hertz walls read no characteristic velocity
    assert sim.pair.char_vel == 2.0 and floor.char_vel == 0.0 and side.char_vel == 0.0
    theirs = snapshots(MIXES / "hertz_walls" / "dump_liggghts.txt")
    # sphere 1 bounced on the mesh floor, sphere 3 on the floor and off the side wall
    assert any(rows[0, 6] > 0.0 for rows in theirs.values())
    assert any(rows[2, 4] < 0.0 for step, rows in theirs.items() if step > 5000)
    assert_agrees(ours, theirs)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_two_mesh_walls_one_moving_linearly_one_turning_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours = run_mix("moving_meshes", tmp_path / "run", monkeypatch, python_step)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    assert len(plan.mesh_walls) == 2 and len(plan.motions) == 2
    theirs = snapshots(MIXES / "moving_meshes" / "dump_liggghts.txt")
    # the paddle swept the spheres round the z axis: their angle about it fell by more than 0.3 rad
    first, last = theirs[min(theirs)], theirs[max(theirs)]
    turned = np.arctan2(first[:, 2], first[:, 1]) - np.arctan2(last[:, 2], last[:, 1])
    assert np.all(turned < -0.3) or np.all(turned > 0.3)
    assert_agrees(ours, theirs)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
def test_six_mesh_walls_three_of_them_moving_agree_with_liggghts(tmp_path, monkeypatch, python_step):
    sim, ours = run_mix("six_meshes", tmp_path / "run", monkeypatch, python_step)
    plan = FastPlan(sim)
    assert plan.ok, plan.reason
    assert len(plan.mesh_walls) == 6 and len(plan.motions) == 3
    theirs = snapshots(MIXES / "six_meshes" / "dump_liggghts.txt")
    # every sphere met a side plate: each one's velocity along x or y changed sign
    signs = np.sign(np.stack([rows[:, 4:6] for _, rows in sorted(theirs.items())]))
    assert np.all(np.any(signs[1:] != signs[:1], axis=(0, 2)))
    assert_agrees(ours, theirs)


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("name", ["hooke_wall", "hertz_walls", "moving_meshes", "six_meshes"])
def test_liggghts_still_writes_the_committed_dump(tmp_path, name):
    work = tmp_path / name
    shutil.copytree(MIXES / name, work)
    (work / "post").mkdir()
    subprocess.run(["liggghts", "-in", "in.mix", "-log", "none", "-echo", "none"], cwd=work, check=True,
                   capture_output=True, timeout=600)
    assert (work / "post" / "dump.txt").read_text() == (MIXES / name / "dump_liggghts.txt").read_text()
