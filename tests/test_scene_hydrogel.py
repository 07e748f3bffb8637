"""The hydrogel_default tutorial deck end to end, against Debian LIGGGHTS' outputs for it."""

import shutil

import numpy as np
import pytest
from conftest import DATA, copy_example, read_text_dump

from pyliggghts import run_deck

REF = DATA / "hydrogel"


def run_example_deck(tmp_path, monkeypatch, deck_path):
    work = copy_example("hydrogel", tmp_path / "hydrogel")
    shutil.copy(deck_path, work / deck_path.name)
    monkeypatch.chdir(work)
    run_deck(str(work / deck_path.name), screen=False)
    return work


def test_first_10000_steps_follow_liggghts_atom_by_atom(tmp_path, monkeypatch):
    work = run_example_deck(tmp_path, monkeypatch, REF / "traj_default" / "in.traj_default")
    # tolerances: ~10x LIGGGHTS' own spread when only its neighbour skin changes
    for step in range(1000, 10001, 1000):
        cols, ours = read_text_dump(work / "post" / f"traj_{step}.txt")
        _, ref = read_text_dump(REF / "traj_default" / f"traj_{step}.txt")
        np.testing.assert_array_equal(ours[:, 0], ref[:, 0])
        dx = np.abs(ours[:, 1:4] - ref[:, 1:4]).max()
        limit = 1e-10 if step <= 4000 else 3e-8
        assert dx <= limit, f"step {step}: max |dx| = {dx:.3g} m > {limit:g} m"
    ours = np.loadtxt(work / "post" / "piston_force_default.txt")
    ref = np.loadtxt(REF / "traj_default" / "piston_force_default.txt")
    assert ours.shape == ref.shape
    np.testing.assert_allclose(ours[:, 3], ref[:, 3], rtol=0, atol=1e-6)


@pytest.mark.slow
def test_full_cycle_piston_force_matches_liggghts(tmp_path, monkeypatch):
    work = copy_example("hydrogel", tmp_path / "hydrogel")
    monkeypatch.chdir(work)
    run_deck(str(work / "in.hydrogel_default"), screen=False)
    ours = np.loadtxt(work / "post" / "piston_force_default.txt")
    ref = np.loadtxt(REF / "piston_force_default.txt")
    assert ours.shape == ref.shape
    np.testing.assert_array_equal(ours[:, 0], ref[:, 0])
    # RMS bars per 30 000-step phase: 3x LIGGGHTS' spread against itself with skin 0.0041
    for (lo, hi), bar in zip([(0, 30000), (30000, 60000), (60000, 90000), (90000, 120000)],
                             [3e-6, 1e-5, 3e-3, 3e-3], strict=True):
        m = (ref[:, 0] > lo) & (ref[:, 0] <= hi)
        rms = np.sqrt(np.mean((ours[m, 3] - ref[m, 3]) ** 2))
        assert rms <= bar, f"steps {lo}-{hi}: RMS {rms:.3g} N > {bar:g} N"
    # the VTK dumps ParaView reads: one particle and one mesh file every 100 steps
    assert len(list((work / "post").glob("hydrogel_default_mesh*.vtk"))) == 1200


def test_multicontact_first_10000_steps_within_liggghts_spread(tmp_path, monkeypatch):
    """LIGGGHTS' multicontact deck disagrees with itself by ~1e-5 m when only its skin changes
    (tests/data/hydrogel/NOISE.md: largest |dx| 1.1e-5 m at step 1000 to 8.9e-5 m at 10 000 over
    skins 0.002-0.006); pyliggghts must stay within three times that."""
    work = run_example_deck(tmp_path, monkeypatch, REF / "traj_multicontact" / "in.traj_multicontact")
    spread = {1000: 1.7e-5, 4000: 1.9e-5, 6000: 3.4e-5, 9000: 7.1e-5, 10000: 8.9e-5}
    for step, bar in spread.items():
        _, ours = read_text_dump(work / "post" / f"traj_{step}.txt")
        _, ref = read_text_dump(REF / "traj_multicontact" / f"traj_{step}.txt")
        dx = np.abs(ours[:, 1:4] - ref[:, 1:4]).max()
        assert dx <= 3 * bar, f"step {step}: max |dx| = {dx:.3g} m > 3 x {bar:g} m"
    ours = np.loadtxt(work / "post" / "piston_force_multicontact.txt")
    ref = np.loadtxt(REF / "traj_multicontact" / "piston_force_multicontact.txt")
    rms = np.sqrt(np.mean((ours[:, 3] - ref[:, 3]) ** 2))
    assert rms <= 3 * 7e-4, f"piston force RMS {rms:.3g} N over the first 10 000 steps"
