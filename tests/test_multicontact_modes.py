"""The limits of fix multicontact/halfspace's keywords on the tutorial deck, and its breakdown.

- max_penetration_ratio 0 is the base contact law: the multicontact deck then writes what the
  default deck writes;
- max_penetration_ratio 1 is the standard model: the same numbers as without the keyword;
- a contact_property_cutOff beyond every partner that can touch changes no number;
- a geometric prefactor far too large makes the corrections run away: the run stops with an
  ERROR naming the step and the atom, and nothing non-finite reaches a file.
"""

import math
import subprocess
import sys

import numpy as np
from conftest import copy_example

STEPS = 400
MC_LINE = "fix mc all multicontact/halfspace geometric_prefactor 1.125"


def run_variant(tmp_path, name, deck, edit=lambda text: text, check=True):
    work = copy_example("hydrogel", tmp_path / name)
    text = (work / deck).read_text().replace("run             ${ts_move} upto", f"run {STEPS} upto\nquit")
    (work / "in.variant").write_text(edit(text))
    done = subprocess.run([sys.executable, "-m", "pyliggghts", "-in", "in.variant", "-log", "none"],
                          cwd=work, capture_output=True, text=True)
    if check:
        assert done.returncode == 0, done.stderr
    return work, done


def force(work, deck):
    name = "default" if deck.endswith("default") else "multicontact"
    return np.loadtxt(work / "post" / f"piston_force_{name}.txt")


def test_max_penetration_ratio_0_is_the_base_law(tmp_path):
    base, _ = run_variant(tmp_path, "base", "in.hydrogel_default")
    off, _ = run_variant(tmp_path, "off", "in.hydrogel_multicontact",
                         lambda t: t.replace(MC_LINE, MC_LINE + " max_penetration_ratio 0"))
    np.testing.assert_array_equal(force(base, "default"), force(off, "multicontact"))


def test_max_penetration_ratio_1_is_the_standard_model(tmp_path):
    std, _ = run_variant(tmp_path, "std", "in.hydrogel_multicontact")
    one, _ = run_variant(tmp_path, "one", "in.hydrogel_multicontact",
                         lambda t: t.replace(MC_LINE, "fix mc all multicontact/halfspace max_penetration_ratio 1 "
                                             "geometric_prefactor 1.125"))
    a, b = force(std, "mc"), force(one, "mc")
    np.testing.assert_array_equal(a, b)
    # and the model is on: it moves the piston force away from the base law
    base, _ = run_variant(tmp_path, "base", "in.hydrogel_default")
    assert np.abs(a[:, 3] - force(base, "default")[:, 3]).max() > 1e-6


def test_a_cutoff_beyond_every_reachable_partner_changes_nothing(tmp_path):
    # partners farther than 5 cm (2.5 diameters) can neither touch nor carry a load within one
    # step, so widening the lists to them adds receivers whose corrections are never used
    std, _ = run_variant(tmp_path, "std", "in.hydrogel_multicontact")
    wide, _ = run_variant(tmp_path, "wide", "in.hydrogel_multicontact",
                          lambda t: t.replace(MC_LINE, MC_LINE + " contact_property_cutOff 0.05"))
    np.testing.assert_array_equal(force(std, "mc"), force(wide, "mc"))


def test_runaway_corrections_stop_with_an_error_naming_step_and_atom(tmp_path):
    work, done = run_variant(tmp_path, "runaway", "in.hydrogel_multicontact",
                             lambda t: t.replace("geometric_prefactor 1.125", "geometric_prefactor 2000"),
                             check=False)
    assert done.returncode == 1
    assert "Traceback" not in done.stderr
    line = [s for s in done.stderr.splitlines() if s.startswith("ERROR:")][-1]
    assert "Multicontact runaway at step" in line and "atom" in line and "(in.variant:" in line
    # what was written before the error is complete and finite
    lines = (work / "post" / "piston_force_multicontact.txt").read_text().splitlines()
    assert lines[0].startswith("# Time-averaged data for fix piston_force")
    values = [float(v) for line in lines if not line.startswith("#") for v in line.split()]
    assert all(math.isfinite(v) for v in values)
    for vtk in (work / "post").glob("*.vtk"):
        assert "nan" not in vtk.read_text().lower()
