"""fix check/timestep/gran against LIGGGHTS' log of the same two-sphere decks, and its formulas."""

import io
import math
import re
import shutil
from pathlib import Path

import numpy as np
import pytest

from pyliggghts.crosscheck.readers import read_thermo
from pyliggghts.deck.interpreter import run_deck
from pyliggghts.errors import DeckError

DATA = Path(__file__).parent / "data" / "check_timestep"
LOCATION = re.compile(r"\s*\((\./)?src/[^)]*\)\s*$|\s*\([^()]*:\d+\)\s*$")


def checks(text):
    """The check's WARNING and ERROR lines, without LIGGGHTS' or our source location."""
    out = []
    for line in text.splitlines():
        if line.startswith(("WARNING: time", "ERROR: Fix check")):
            out.append(LOCATION.sub("", line))
    return out


@pytest.fixture
def case(tmp_path, monkeypatch):
    for name in ("in.check_timestep", "in.check_timestep_error", "data.two_types", "plane.stl"):
        shutil.copy(DATA / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def run(deck):
    screen = io.StringIO()
    error = None
    try:
        run_deck(deck, log="log.pyliggghts", screen=screen)
    except DeckError as exc:
        error = exc
    return screen.getvalue(), error


def test_warnings_and_values_match_liggghts(case):
    screen, error = run("in.check_timestep")
    assert error is None
    ref_log = DATA / "log.check_timestep.txt"
    expected = checks(ref_log.read_text())
    assert len(expected) == 2 * 6 + 4 * 2  # two warnings per check of ts, four per check of ts3
    assert checks(screen) == expected
    assert checks((case / "log.pyliggghts").read_text()) == expected
    ref_blocks = read_thermo(ref_log)
    test_blocks = read_thermo(case / "log.pyliggghts")
    assert [b.columns for b in test_blocks] == [b.columns for b in ref_blocks]
    for ref, test in zip(ref_blocks, test_blocks, strict=True):
        assert ref.rows.shape == test.rows.shape
        # printed with %20.15g: the same numbers to the last digit or one ulp of the print
        np.testing.assert_allclose(test.rows, ref.rows, rtol=1e-14, atol=0)
    # the mesh (3 m/s) sets the relative velocity during the second run: f_ts[3] = (vmax + 3) dt / skin
    second = ref_blocks[1]
    col = second.columns.index("ts[3]")
    assert second.rows[-1, col] > 3.0 * 2e-5 / 0.001


def test_error_yes_stops_the_run_like_liggghts(case):
    screen, error = run("in.check_timestep_error")
    assert error is not None
    ref_log = (DATA / "log.check_timestep_error.txt").read_text()
    expected = checks(ref_log)
    assert expected == ["ERROR: Fix check/timestep/gran (id ts): time-step is 7.458961 % of rayleigh time"]
    assert checks(str(error)) == expected
    # the run stopped at the first check (step 10): the thermo lines of steps 0 and 5 only
    ref_steps = read_thermo(DATA / "log.check_timestep_error.txt")[0].rows[:, 0]
    test_steps = read_thermo(case / "log.pyliggghts")[0].rows[:, 0]
    assert list(test_steps) == list(ref_steps) == [0.0, 5.0]


def test_formulas_by_hand(case):
    """Rayleigh and Hertz times of the deck's first check, from the manual's formulas."""
    interp_screen, _ = run("in.check_timestep")
    # type 1: r 0.005, rho 2500, Y 5e6, nu 0.45; type 2: r 0.004, rho 1500, Y 1e7, nu 0.3
    def rayleigh(r, rho, y, nu):
        return math.pi * r * math.sqrt(rho / (y / (2 * (1 + nu)))) / (0.1631 * nu + 0.8766)

    t_r = min(rayleigh(0.005, 2500, 5e6, 0.45), rayleigh(0.004, 1500, 1e7, 0.3))
    assert f"time-step is {2e-5 / t_r * 100:f} % of rayleigh time" in interp_screen
    vmax = math.hypot(0.8, 0.1)  # the fastest sphere at step 25 (no contact yet)
    v_rel = 2 * vmax

    def hertz(r, rho, y, nu):
        m = 4 / 3 * math.pi * r**3 * rho
        yeff = y / (2 * (1 - nu**2))
        return 2.87 * (m * m / (r / 2 * yeff**2 * v_rel)) ** 0.2

    t_h = min(hertz(0.005, 2500, 5e6, 0.45), hertz(0.004, 1500, 1e7, 0.3))
    assert f"time-step is {2e-5 / t_h * 100:f} % of hertz time" in interp_screen


@pytest.mark.parametrize(
    "fix, message",
    [
        ("fix ts all check/timestep/gran 10 0.1",
         "Illegal fix check/timestep/gran command, not enough arguments"),
        ("fix ts all check/timestep/gran 10 0.1 0.1 warn maybe",
         "Fix check/timestep/gran (id ts): expecting 'yes' or 'no' after 'warn'"),
        ("fix ts all check/timestep/gran 10 0.1 0.1 error",
         "Fix check/timestep/gran (id ts): not enough arguments for 'error'"),
        ("fix ts all check/timestep/gran 10 0.1 0.1 speed 3",
         "Fix check/timestep/gran (id ts): unknown keyword or wrong keyword order: speed"),
        ("fix ts all check/timestep/gran 0 0.1 0.1", "Illegal fix check/timestep/gran command"),
    ],
)
def test_keyword_errors(case, fix, message):
    text = (case / "in.check_timestep_error").read_text()
    text = re.sub(r"^fix\s+ts all check/timestep/gran.*$", fix, text, flags=re.M)
    (case / "in.bad").write_text(text)
    _, error = run("in.bad")
    assert error is not None
    assert error.message == message
    assert error.line == text.splitlines().index(fix) + 1


def test_needs_pair_gran(case):
    text = (case / "in.check_timestep_error").read_text()
    text = text.replace("pair_style\tgran model hertz tangential history\npair_coeff\t* *\n", "")
    (case / "in.nopair").write_text(text)
    _, error = run("in.nopair")
    assert error is not None
    assert error.message == "Fix check/timestep/gran can only be used together with: gran"


def test_check_every_time_syntax(case):
    text = (case / "in.check_timestep_error").read_text()
    text = text.replace("check/timestep/gran 10 0.05 0.5 error yes",
                        "check/timestep/gran check_every_time 10 0.05 0.5")
    (case / "in.every").write_text(text)
    screen, error = run("in.every")
    assert error is None
    assert checks(screen) == ["WARNING: time-step is 7.458961 % of rayleigh time"] * 5
