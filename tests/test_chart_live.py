"""``pyliggghts chart`` on examples/collision with the real LIGGGHTS and the real pyliggghts."""

import json
import shutil
from pathlib import Path

import pytest

from pyliggghts.chart.cli import main

EXAMPLE = Path(__file__).parents[1] / "examples" / "collision"


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="liggghts not installed")
def test_collision_chart_live(tmp_path, monkeypatch, capsys):
    deck_dir = tmp_path / "collision"
    shutil.copytree(EXAMPLE, deck_dir)
    monkeypatch.chdir(tmp_path)
    rc = main([str(deck_dir / "in.collision"), "--vary", "timestep=1e-6,1e-5",
               "--measure", str(deck_dir / "measure.py"), "--exact", "restitution=0.9",
               "--check-timestep", "1000", "--no-warmup", "--threads", "1", "--out", "out"])
    out = capsys.readouterr().out
    assert rc == 0, out
    data = json.loads(Path("out/chart.json").read_text())
    runs = {(r["engine"], r["value"]): r for r in data["runs"]}
    lig, py = runs[("liggghts", "1e-6")], runs[("pyliggghts", "1e-6")]
    assert lig["failure"] is None and py["failure"] is None
    # the deck's restitution, within the model's own error at a small time step
    assert lig["errors"]["restitution"] < 1e-5
    # the rebound angle is judged against LIGGGHTS at the smallest time step: itself, exactly
    assert lig["errors"]["rebound_angle_deg"] == 0.0 and lig["reference"]
    # a ten times larger time step is less accurate, for both engines
    for engine in ("liggghts", "pyliggghts"):
        coarse = runs[(engine, "1e-5")]
        assert coarse["errors"]["restitution"] > 10 * lig["errors"]["restitution"]
        assert coarse["errors"]["rebound_angle_deg"] > 0
    # the same physics: pyliggghts' numbers are LIGGGHTS'
    for name in ("restitution", "rebound_angle_deg"):
        assert py["values"][name] == pytest.approx(lig["values"][name], rel=1e-9)
    # fix check/timestep/gran added by --check-timestep: dt = 1e-6 is 0.16 % of the Rayleigh time
    assert lig["check"]["rayleigh_percent_max"] == pytest.approx(0.158824, rel=1e-5)
    assert py["check"] == lig["check"]
    assert lig["last_step"] == 3000 and runs[("liggghts", "1e-5")]["last_step"] == 300
    assert Path("out/chart.png").exists()
    assert data["machine"]["numba_threads"] == "1"
