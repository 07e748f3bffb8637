"""Deck mistakes around fix multicontact/halfspace and ``surface multicontact``, through the CLI.

Each bad deck must stop with ``ERROR: <LIGGGHTS' message> (<deck>:<line>)`` on standard error,
exit status 1 and no traceback.  Where LIGGGHTS 3.8 has the case, the same deck goes through
Debian's ``liggghts`` and its message must be ours; ``contact_property_cutOff`` and
``max_penetration_ratio`` exist only in pyliggghts (LIGGGHTS 3.8 rejects both as unknown
keywords, which is checked too).
"""

import shutil
import subprocess
import sys

import pytest

DATA = """LIGGGHTS data file

 2  atoms

 2  atom types

 -0.05 0.05 xlo xhi
 -0.05 0.05 ylo yhi
 0.0 0.1 zlo zhi

Atoms

1 1 0.02 1000 0 0 0.0099
2 1 0.02 1000 0 0 0.0297
"""

LINES = {
    "Y": "fix m1 all property/global youngsModulus peratomtype 5e6 5e6",
    "NU": "fix m2 all property/global poissonsRatio peratomtype 0.3 0.3",
    "PAIR": "pair_style gran model hertz tangential history surface multicontact\npair_coeff * *",
    "WALL": "fix w all wall/gran model hertz tangential history surface multicontact primitive type 2 zplane 0.0",
    "MC": "fix mc all multicontact/halfspace",
}

TEMPLATE = """atom_style sphere
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
read_data two.data
neighbor 0.002 bin
neigh_modify delay 0
{Y}
{NU}
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.9 0.9 0.9
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
{PAIR}
timestep 1e-5
{WALL}
{MC}
fix integr all nve/sphere
run 1
"""

MC = LINES["MC"]
PREFIX = "Fix multicontact/halfspace (id mc): "


def deck(**changes):
    lines = dict(LINES, **changes)
    text = TEMPLATE.format(**lines)
    return "\n".join(line for line in text.splitlines() if line.strip()) + "\n"


def line_of(text, start):
    return next(k for k, line in enumerate(text.splitlines(), 1) if line.startswith(start))


# name: (changes to the good deck, message, command whose line the message names, LIGGGHTS has it)
CASES = {
    "fix_without_granular_pair_style": (
        dict(PAIR=""), PREFIX + "Please use a granular pair style before using this fix", "fix mc", True),
    "pair_style_without_surface_multicontact": (
        dict(PAIR="pair_style gran model hertz tangential history\npair_coeff * *"),
        PREFIX + "Surface model is not multicontact", "fix mc", True),
    "wall_without_surface_multicontact": (
        dict(WALL="fix w all wall/gran model hertz tangential history primitive type 2 zplane 0.0"),
        PREFIX + "Surface model of wall is not multicontact", "fix mc", True),
    "surface_multicontact_without_the_fix": (
        dict(MC=""), "No suitable multicontact fix found.", "pair_style", True),
    "wall_surface_multicontact_without_the_fix": (
        dict(MC="", PAIR="pair_style gran model hertz tangential history\npair_coeff * *"),
        "No suitable multicontact fix found.", "fix w ", True),
    "missing_youngs_modulus": (
        dict(Y=""), "Could not locate a fix/property storing value(s) for youngsModulus as requested by "
        "multicontact/halfspace.", "fix mc", True),
    "missing_poissons_ratio": (
        dict(NU=""), "Could not locate a fix/property storing value(s) for poissonsRatio as requested by "
        "multicontact/halfspace.", "fix mc", True),
    "unknown_keyword": (
        dict(MC=MC + " foo 1"), PREFIX + "unknown keyword or wrong keyword order: foo", "fix mc", True),
    "gamma_zero": (
        dict(MC=MC + " geometric_prefactor 0"), PREFIX + "geometric_prefactor > 0 required", "fix mc", True),
    "gamma_negative": (
        dict(MC=MC + " geometric_prefactor -1.5"), PREFIX + "geometric_prefactor > 0 required", "fix mc", True),
    "cutoff_zero": (
        dict(MC=MC + " contact_property_cutOff 0"), PREFIX + "contact_property_cutOff > 0 required", "fix mc",
        False),
    "cutoff_negative": (
        dict(MC=MC + " contact_property_cutOff -0.01"), PREFIX + "contact_property_cutOff > 0 required",
        "fix mc", False),
    "mpr_negative": (
        dict(MC=MC + " max_penetration_ratio -0.1"), PREFIX + "0 <= max_penetration_ratio <= 1 required",
        "fix mc", False),
    "mpr_above_one": (
        dict(MC=MC + " max_penetration_ratio 1.5"), PREFIX + "0 <= max_penetration_ratio <= 1 required",
        "fix mc", False),
}

# cases where pyliggghts is known to differ from LIGGGHTS, name: reason (marked as expected
# failures of the CLI test; none at present)
KNOWN_WRONG = {}


def cases(liggghts_only=False):
    out = []
    for name, case in CASES.items():
        if liggghts_only and not case[3]:
            continue
        wrong = name in KNOWN_WRONG and not liggghts_only
        marks = [pytest.mark.xfail(strict=True, reason=KNOWN_WRONG[name])] if wrong else []
        out.append(pytest.param(name, marks=marks, id=name))
    return out


def write(tmp_path, text):
    (tmp_path / "two.data").write_text(DATA)
    path = tmp_path / "in.bad"
    path.write_text(text)
    return path


def test_the_good_deck_runs(tmp_path):
    write(tmp_path, deck())
    run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.bad", "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert run.returncode == 0, run.stderr


@pytest.mark.parametrize("name", cases())
def test_error_through_the_cli(tmp_path, name):
    changes, message, command, _ = CASES[name]
    text = deck(**changes)
    write(tmp_path, text)
    run = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.bad", "-log", "none"], cwd=tmp_path,
                         capture_output=True, text=True)
    assert run.returncode == 1, run.stdout + run.stderr
    assert "Traceback" not in run.stderr + run.stdout
    errors = [line for line in run.stderr.splitlines() if line.startswith("ERROR")]
    assert errors == [f"ERROR: {message} (in.bad:{line_of(text, command)})"], run.stderr


def liggghts_error(tmp_path, text):
    """The message of LIGGGHTS' first ERROR line for the deck, without its source location."""
    write(tmp_path, text)
    cmd = ["liggghts", "-in", "in.bad", "-log", "none", "-echo", "none"]
    # errors raised on one process end in an MPI abort, which drops buffered screen output
    if shutil.which("stdbuf"):
        cmd = ["stdbuf", "-o0", "-e0", *cmd]
    run = subprocess.run(cmd, cwd=tmp_path, capture_output=True, text=True, errors="replace")
    for line in (run.stdout + run.stderr).splitlines():
        for head in ("ERROR: ", "ERROR on proc 0: "):
            if line.startswith(head):
                return line[len(head):].rsplit(" (", 1)[0]
    return None


@pytest.mark.parametrize("name", cases(liggghts_only=True))
@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_wording_is_liggghts(tmp_path, name):
    changes, message, _, _ = CASES[name]
    theirs = liggghts_error(tmp_path, deck(**changes))
    assert theirs == message


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("keyword", ["contact_property_cutOff 0.01", "max_penetration_ratio 0.5"])
def test_liggghts_3_8_does_not_know_the_newer_keywords(tmp_path, keyword):
    theirs = liggghts_error(tmp_path, deck(MC=f"{MC} {keyword}"))
    assert theirs == PREFIX + f"unknown keyword or wrong keyword order: {keyword.split()[0]}"


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_runs_the_good_deck(tmp_path):
    assert liggghts_error(tmp_path, deck()) is None
