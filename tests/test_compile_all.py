"""Compile once for all decks: after ``pyliggghts compile`` on an empty cache, decks of other
mixes of styles start from the cache and compile nothing."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

from pyliggghts import compile_all

ROOT = Path(__file__).parent.parent


def test_the_compile_decks_take_the_compiled_step_where_their_styles_have_one(tmp_path, monkeypatch):
    from pyliggghts.engine import fastloop

    reasons = []
    plan_init = fastloop.FastPlan.__init__

    def record(plan, sim):
        plan_init(plan, sim)
        reasons.append(plan.reason)

    monkeypatch.setattr(fastloop.FastPlan, "__init__", record)
    monkeypatch.chdir(tmp_path)
    compile_all.compile_all()
    # each deck once through the compiled step, once through the Python step (no plan made)
    assert reasons == [None] * len(compile_all.DECKS)
    assert os.getcwd() == str(tmp_path) and "PYLIGGGHTS_PYTHON_LOOP" not in os.environ


def test_after_compile_no_deck_compiles_again(tmp_path):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    env.pop("PYLIGGGHTS_PYTHON_LOOP", None)
    first = subprocess.run([sys.executable, "-m", "pyliggghts", "compile"], cwd=tmp_path, env=env,
                           capture_output=True, text=True)
    assert first.returncode == 0, first.stderr
    assert "compiled" in first.stderr  # an empty cache: it did compile
    decks = [(ROOT / "examples" / "collision", "in.collision"),
             (ROOT / "tests" / "data" / "mixes" / "hooke_wall", "in.mix"),
             (ROOT / "tests" / "data" / "mixes" / "moving_meshes", "in.mix")]
    for folder, deck in decks:
        work = tmp_path / folder.name
        shutil.copytree(folder, work, ignore=shutil.ignore_patterns("post"))
        (work / "post").mkdir()
        run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", deck, "-log", "none", "-screen", "none"],
                             cwd=work, env=env, capture_output=True, text=True)
        assert run.returncode == 0, run.stderr
        assert "compil" not in run.stderr, (folder.name, run.stderr)
        assert (work / "post").iterdir(), folder.name
