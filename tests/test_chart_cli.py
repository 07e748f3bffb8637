"""``pyliggghts chart`` end to end with a stand-in engine (an oscillator, no LIGGGHTS needed)."""

import json
import shlex
import shutil
import sys
from pathlib import Path

import pytest

from pyliggghts.chart.cli import main

DATA = Path(__file__).parent / "data" / "chart"
FAKE = DATA / "fake_engine.py"


@pytest.fixture
def case(tmp_path, monkeypatch):
    deck_dir = tmp_path / "deck"
    deck_dir.mkdir()
    shutil.copy(DATA / "in.oscillator", deck_dir)
    (deck_dir / "post").mkdir()
    wrapper = tmp_path / "bin" / "liggghts"
    wrapper.parent.mkdir()
    wrapper.write_text(
        f'#!/bin/sh\nexec {shlex.quote(sys.executable)} {shlex.quote(str(FAKE))} --scheme verlet "$@"\n')
    wrapper.chmod(0o755)
    monkeypatch.chdir(tmp_path)
    return deck_dir


def engines(case):
    return ["--liggghts", str(case.parent / "bin" / "liggghts"),
            "--pyliggghts", f"{shlex.quote(sys.executable)} {shlex.quote(str(FAKE))} --scheme euler"]


def chart(case, *args):
    rc = main([str(case / "in.oscillator"), *engines(case), "--out", "out", "--no-warmup", *args])
    data = json.loads(Path("out/chart.json").read_text()) if rc == 0 else None
    return rc, data


def runs_of(data, engine):
    rows = [r for r in data["runs"] if r["engine"] == engine]
    return {r["value"]: r for r in rows}


def test_timestep_chart_with_a_failure(case, capsys):
    rc, data = chart(case, "--vary", "timestep=1e-4,2e-4,5e-4,1e-3,4e-3", "--quantity", "post/x.txt:v_x",
                     "--scale-steps", "var:nsteps", "--repeats", "2")
    out = capsys.readouterr().out
    assert rc == 0, out
    lig, py = runs_of(data, "liggghts"), runs_of(data, "pyliggghts")
    # the reference is LIGGGHTS at the smallest time step
    assert data["quantities"][0]["reference"] == "liggghts at timestep=1e-4"
    assert lig["1e-4"]["errors"]["v_x"] == 0.0
    # the same physical time (0.02 s) at every time step: 200 steps at 1e-4, 20 at 1e-3
    assert lig["1e-4"]["last_step"] == 200 and lig["1e-3"]["last_step"] == 20
    assert lig["1e-3"]["steps_factor"] == pytest.approx(0.1)
    # velocity Verlet is second order: the error grows with dt; Euler's is larger
    e = [lig[v]["errors"]["v_x"] for v in ("2e-4", "5e-4", "1e-3")]
    assert 0 < e[0] < e[1] < e[2]
    assert py["1e-4"]["errors"]["v_x"] > 0
    assert py["2e-4"]["errors"]["v_x"] > e[0]
    # omega dt = 2.5 > 2: both schemes blow up; the energy runs away before the atom is lost
    for runs in (lig, py):
        f = runs["4e-3"]["failure"]
        assert f["reason"] == "runaway" and 0 < f["step"] < 5 and runs["4e-3"]["errors"]["v_x"] is None
        assert f["message"].endswith("then ERROR: Lost atoms: original 1 current 0 (fake_engine.py:1)")
    # two repeats per run, alternating engines; the median is charted
    assert all(len(r["wall_seconds"]) == 2 for r in data["runs"])
    assert all(r["wall"] > 0 for r in data["runs"])
    assert all(r["loop"] > 0 for r in data["runs"] if r["failure"] is None)
    assert data["machine"]["cpus"] >= 1 and data["machine"]["date"]
    assert Path("out/chart.png").stat().st_size > 10000
    assert "FAILED runaway at step" in out and "chart data: out/chart.json" in out
    # the scaled deck copies: the variable and the ave/time frequency follow the time step
    copy = Path("out/runs/liggghts/timestep_1e-3/in.oscillator").read_text()
    assert "variable dt equal 1e-3" in copy and "variable nsteps equal 20" in copy
    assert "ave/time 1 1 1 v_x" in copy  # 5 steps at 1e-4 = 0.5 steps at 1e-3: every step


def test_unscaled_run_variable_is_refused(case, capsys):
    rc, _ = chart(case, "--vary", "timestep=1e-4,2e-4", "--quantity", "post/x.txt:v_x")
    assert rc == 2
    assert "--scale-steps var:NAME" in capsys.readouterr().err


def test_until_is_scaled_with_the_time_step(case):
    rc, data = chart(case, "--vary", "timestep=1e-4,5e-4", "--quantity", "post/x.txt:v_x",
                     "--scale-steps", "var:nsteps", "--until", "100", "--engines", "liggghts")
    assert rc == 0
    lig = runs_of(data, "liggghts")
    assert lig["1e-4"]["last_step"] == 100 and lig["5e-4"]["last_step"] == 20


def test_measure_script_and_exact_value(case, tmp_path):
    script = tmp_path / "final_x.py"
    script.write_text(
        "from pathlib import Path\n"
        "def measure(outputs, dt):\n"
        "    last = Path(outputs['post/final.txt']).read_text().split()\n"
        "    return {'x_end': float(last[-2])}\n")
    rc, data = chart(case, "--vary", "timestep=1e-4,5e-4", "--measure", str(script), "--exact", "x_end=1.0",
                     "--scale-steps", "var:nsteps", "--engines", "liggghts")
    assert rc == 0
    q = data["quantities"][0]
    assert q["name"] == "x_end" and q["kind"] == "number" and q["reference"] == "exact value 1"
    lig = runs_of(data, "liggghts")
    # after exactly two periods x is back at 1, up to the integration error
    assert 0 < lig["1e-4"]["errors"]["x_end"] < lig["5e-4"]["errors"]["x_end"] < 0.1
    assert lig["1e-4"]["values"]["x_end"] == pytest.approx(1.0, abs=1e-3)


def test_vary_a_variable_and_replot(case, capsys):
    rc, data = chart(case, "--vary", "var:nsteps=200,100", "--quantity", "thermo:KinEng", "--engines", "liggghts")
    assert rc == 0
    lig = runs_of(data, "liggghts")
    # the deck's 'variable nsteps equal 200' is rewritten (a -var would clash with it)
    assert lig["100"]["last_step"] == 100 and lig["200"]["last_step"] == 200
    assert "var:nsteps" not in data["vary"]["name"] and data["vary"]["name"] == "nsteps"
    # the reference is the first value; the shorter run covers half of its time: incomplete, not judged
    assert lig["100"]["failure"]["reason"] == "incomplete"
    capsys.readouterr()
    assert main(["--replot", "out/chart.json", "--figure", "again.png"]) == 0
    assert Path("again.png").stat().st_size > 10000


def test_failed_reference_run_is_an_error(case, capsys):
    rc, _ = chart(case, "--vary", "timestep=4e-3,5e-3", "--quantity", "post/x.txt:v_x",
                  "--scale-steps", "var:nsteps")
    assert rc == 2
    assert "the reference run (liggghts at timestep=4e-3) failed" in capsys.readouterr().err


@pytest.mark.parametrize("args, message", [
    ([], "give DECK and --vary"),
    (["--vary", "timestep=1e-4"], "nothing to judge"),
    (["--vary", "skin=0.1", "--quantity", "x:1", "--scale-steps", "var:nsteps"], "applies to --vary timestep"),
    (["--vary", "timestep=1e-4", "--quantity", "x:1", "--engines", "lammps"], "unknown engine 'lammps'"),
    (["--vary", "timestep=1e-4", "--quantity", "x", "--engines", "liggghts"], "expected FILE:COLUMN"),
])
def test_usage_errors(case, capsys, args, message):
    argv = [str(case / "in.oscillator"), *engines(case), "--out", "out", "--no-warmup", *args]
    if not args:
        argv = ["--out", "out"]
    assert main(argv) == 2
    assert message in capsys.readouterr().err
