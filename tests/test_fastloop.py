"""The compiled time loop and the Python step give the same numbers to the last bit."""

import filecmp

import pytest
from conftest import copy_example

from pyliggghts import run_deck
from pyliggghts.engine.fastloop import FastPlan


def run_short_hydrogel(tmp_path, monkeypatch, name, python_loop, steps=2500):
    work = copy_example("hydrogel", tmp_path / name)
    deck = (work / "in.hydrogel_default").read_text().replace("run             ${ts_move} upto",
                                                              f"run {steps} upto\nquit")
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


@pytest.mark.parametrize("line, reason", [
    ("fix mc all multicontact/halfspace", "fix multicontact/halfspace"),
])
def test_decks_with_other_fixes_take_the_python_step(tmp_path, monkeypatch, line, reason):
    from pyliggghts.deck.interpreter import Interpreter

    work = copy_example("hydrogel", tmp_path / "plan")
    monkeypatch.chdir(work)
    interp = Interpreter(screen=False)
    text = (work / "in.hydrogel_default").read_text().split("#insert the first particles")[0]
    interp.run_text(text + "\n" + line + "\n", "in.deck")
    plan = FastPlan(interp.sim)
    assert not plan.ok and reason in plan.reason
