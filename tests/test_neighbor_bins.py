"""LIGGGHTS' refusal of neighbour bins far narrower than the cutoff (Neighbor::setup_bins): the
check/timestep deck with its second sphere's diameter raised until the pair cutoff is 200 times the
box (0.1 m): 19 m runs, 21 m stops, in both engines.  The fuzzer's mutant with a diameter of 1e20
once ended in a ZeroDivisionError of the mesh wall's set-up."""

import io
import shutil
import subprocess

import pytest
from conftest import DATA

from pyliggghts import run_deck
from pyliggghts.errors import DeckError

MESSAGE = "Cannot use neighbor bins - box size << cutoff"


def deck_with_diameter(tmp_path, diameter):
    for name in ("in.check_timestep", "plane.stl"):
        shutil.copy(DATA / "check_timestep" / name, tmp_path)
    text = (DATA / "check_timestep" / "data.two_types").read_text()
    (tmp_path / "data.two_types").write_text(text.replace("\n2 2 0.008 1500 ", f"\n2 2 {diameter} 1500 "))
    return tmp_path / "in.check_timestep"


@pytest.mark.parametrize("diameter", ["19", "21", "99999999999999999999"])
def test_bins_narrower_than_the_cutoff_are_refused_as_in_liggghts(tmp_path, monkeypatch, diameter):
    deck = deck_with_diameter(tmp_path, diameter)
    monkeypatch.chdir(tmp_path)
    if float(diameter) < 20.0:
        run_deck(str(deck), screen=io.StringIO())
        return
    with pytest.raises(DeckError) as info:
        run_deck(str(deck), screen=io.StringIO())
    assert str(info.value).startswith(f"ERROR: {MESSAGE} ({deck}:")


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="Debian's liggghts is not installed")
@pytest.mark.parametrize("diameter", ["19", "21"])
def test_liggghts_draws_the_line_at_the_same_place(tmp_path, diameter):
    deck_with_diameter(tmp_path, diameter)
    run = subprocess.run(["liggghts", "-in", "in.check_timestep", "-log", "none"], cwd=tmp_path,
                         capture_output=True, stdin=subprocess.DEVNULL)
    out = (run.stdout + run.stderr).decode("utf-8", errors="replace")
    assert (f"ERROR: {MESSAGE}" in out) == (float(diameter) > 20.0)
