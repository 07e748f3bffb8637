"""Where the multicontact model breaks down: examples/multicontact_stability/in.layer.

A single layer of 36 soft spheres squeezed between the floor and a mesh piston, with
geometric_prefactor 2: the correction of each pole grows with the load on the opposite pole until
no fixed point is left, and the standard model runs away (LIGGGHTS 3.8 stops there with
"sidata.deltan < 0!").  pyliggghts must stop at the same step with its own clear error, without a
traceback and without a NaN in anything it wrote before; with max_penetration_ratio 0.1 the same
compression must run to its end.  docs/multicontact_stability.md has the numbers.
"""

import re
import subprocess
import sys

import numpy as np
from conftest import EXAMPLES, copy_example

REFERENCE = EXAMPLES / "multicontact_stability" / "reference"
STEPS = 2000  # piston travel 4 mm; the standard model runs away after ~3.1 mm
RUNAWAY = re.compile(r"ERROR: Multicontact runaway at step (\d+): the corrected radius of atom (\d+) is off by "
                     r"(\S+) times its radius \(.*\) \(in\.layer:(\d+)\)$")


def run_layer(tmp_path, *variables):
    work = copy_example("multicontact_stability", tmp_path / "layer")
    for old in (work / "post").iterdir():
        old.unlink()
    args = [sys.executable, "-m", "pyliggghts", "-in", "in.layer", "-log", "none", "-var", "steps", str(STEPS)]
    for name, value in variables:
        args += ["-var", name, value]
    run = subprocess.run(args, cwd=work, capture_output=True, text=True)
    return work, run


def assert_outputs_finite(work, tag="run"):
    dumps = sorted((work / "post").glob(f"dump_{tag}.*.txt"), key=lambda p: int(p.name.split(".")[1]))
    assert dumps
    for dump in dumps:
        text = dump.read_text()
        assert "nan" not in text.lower() and "inf" not in text.lower(), dump.name
        lines = text.splitlines()
        start = next(k for k, line in enumerate(lines) if line.startswith("ITEM: ATOMS")) + 1
        assert np.all(np.isfinite(np.loadtxt(lines[start:], ndmin=2))), dump.name
    force = np.loadtxt(work / "post" / f"piston_force_{tag}.txt")
    assert np.all(np.isfinite(force))
    return [int(p.name.split(".")[1]) for p in dumps], force


def test_standard_model_stops_where_liggghts_does(tmp_path):
    work, run = run_layer(tmp_path)
    assert run.returncode == 1, run.stdout[-2000:] + run.stderr
    assert "Traceback" not in run.stdout + run.stderr
    errors = [line for line in run.stderr.splitlines() if line.startswith("ERROR")]
    assert len(errors) == 1, run.stderr
    found = RUNAWAY.match(errors[0])
    assert found, errors[0]
    step, atom, ratio, line = (int(found[1]), int(found[2]), float(found[3]), int(found[4]))
    deck = (work / "in.layer").read_text().splitlines()
    assert deck[line - 1].startswith("run ")
    assert 1 <= atom <= 36 and ratio >= 1.0
    # LIGGGHTS 3.8 on the same deck (reference/make_reference.sh): its last force sample is the
    # one of step 1560, then "sidata.deltan < 0!" before the next sample at step 1580
    ref = np.loadtxt(REFERENCE / "piston_force_liggghts_standard.txt")
    assert ref[-1, 0] == 1560
    assert ref[-1, 0] < step < ref[-1, 0] + 20
    # everything written before the error is finite, and follows LIGGGHTS up to there
    dumped, force = assert_outputs_finite(work)
    assert dumped == [0, 500, 1000, 1500]
    assert force[-1, 0] == 1560
    np.testing.assert_array_equal(force[:, 0], ref[:, 0])
    loaded = np.abs(ref[:, 3]) > 0.05
    np.testing.assert_allclose(force[loaded, 3], ref[loaded, 3], rtol=1e-3)


def test_max_penetration_ratio_finishes_the_same_compression(tmp_path):
    work, run = run_layer(tmp_path, ("mpr", "0.1"))
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr
    assert "ERROR" not in run.stdout + run.stderr
    dumped, force = assert_outputs_finite(work)
    assert dumped == [0, 500, 1000, 1500, 2000]
    assert force[-1, 0] == STEPS
    # past 10 % overlap a contact is plain Hertz again: at the end the piston force is that of the
    # deck without multicontact (LIGGGHTS' reference), give or take the contacts still below 10 %
    base = np.loadtxt(REFERENCE / "piston_force_liggghts_default.txt")
    at_end = base[base[:, 0] == STEPS, 3][0]
    assert at_end < force[-1, 3] < 1.1 * at_end
    # while every overlap is below the limit it is the standard model (the same as LIGGGHTS')
    standard = np.loadtxt(REFERENCE / "piston_force_liggghts_standard.txt")
    early = standard[:, 0] <= 800
    np.testing.assert_allclose(force[:early.sum(), 3], standard[early, 3], rtol=1e-3, atol=1e-4)


def test_the_deck_without_multicontact_is_liggghts(tmp_path):
    tag = "default"
    work, run = run_layer(tmp_path, ("surf", "default"), ("tag", tag))
    assert run.returncode == 0, run.stderr
    _, force = assert_outputs_finite(work, tag)
    ref = np.loadtxt(REFERENCE / f"piston_force_liggghts_{tag}.txt")
    n = len(force)
    assert force[-1, 0] == STEPS
    np.testing.assert_allclose(force[:, 3], ref[:n, 3], rtol=1e-5, atol=1e-6)
