"""pyliggghts.LIGGGHTS: a deck driven from Python through LAMMPS' Python interface."""

import numpy as np
import pytest
from conftest import copy_example

from pyliggghts import LIGGGHTS
from pyliggghts.errors import DeckError
from pyliggghts.library import LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR, LMP_TYPE_VECTOR


def last_snapshot(path):
    """(step, {id: row}) of the last snapshot of a dump custom text file."""
    lines = path.read_text().splitlines()
    start = max(i for i, ln in enumerate(lines) if ln.startswith("ITEM: TIMESTEP"))
    step = int(lines[start + 1])
    n = int(lines[start + 3])
    rows = [ln.split() for ln in lines[start + 9:start + 9 + n]]
    return step, {int(r[0]): np.array([float(v) for v in r[1:]]) for r in rows}


@pytest.fixture
def collision(tmp_path, monkeypatch):
    copy_example("collision", tmp_path)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_positions_through_extract_atom_are_the_dumps(collision):
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        lmp.file("in.collision")
        assert lmp.get_natoms() == 4 and lmp.extract_global("ntimestep") == 3000
        assert lmp.extract_global("dt") == 1e-6 and lmp.extract_global("boxlo") == [-0.05] * 3
        x = lmp.extract_atom("x")
        tag = lmp.extract_atom("id")
        step, rows = last_snapshot(collision / "post" / "collision.txt")
        assert step == 3000 and x.shape == (4, 3)
        for i in range(4):
            # the dump prints %.15g: equal to 15 significant digits
            np.testing.assert_allclose(x[i], rows[int(tag[i])][:3], rtol=1e-14, atol=0)
        v = lmp.extract_atom("v")
        for i in range(4):
            np.testing.assert_allclose(v[i], rows[int(tag[i])][3:6], rtol=1e-14, atol=1e-300)


def test_velocities_set_through_the_view_carry_into_the_next_run(collision):
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        lmp.file("in.collision")
        x0 = lmp.extract_atom("x").copy()
        v = lmp.extract_atom("v")
        # the pairs are apart and moving away: one common velocity keeps them apart
        v[:] = (0.01, 0.0, -0.02)
        lmp.commands_list(["undump d", "dump e all custom 100 post/after.txt id x y z vx vy vz",
                           'dump_modify e format "%d %.15g %.15g %.15g %.15g %.15g %.15g" sort id', "run 100"])
        step, rows = last_snapshot(collision / "post" / "after.txt")
        assert step == 3100
        tag = lmp.extract_atom("id")
        for i in range(4):
            row = rows[int(tag[i])]
            np.testing.assert_allclose(row[3:6], (0.01, 0.0, -0.02), rtol=1e-15, atol=0)
            np.testing.assert_allclose(row[:3], x0[i] + 100 * 1e-6 * np.array([0.01, 0.0, -0.02]),
                                       rtol=0, atol=1e-15)
        # the view taken before the run reads the engine's arrays after it
        np.testing.assert_array_equal(v, lmp.extract_atom("v"))
        np.testing.assert_allclose(lmp.extract_atom("x")[0], rows[int(tag[0])][:3], rtol=1e-14, atol=1e-300)


def test_fix_external_callback_adds_forces_at_post_force(collision):
    calls = []

    def push(caller, step, nlocal, tag, x, fext):
        calls.append((caller, step, nlocal))
        fext[:] = 0.0
        fext[:, 2] = 2.0 * rmass  # 2 m/s^2 upwards on every atom

    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"]) as lmp:
        text = (collision / "in.collision").read_text().replace("run\t\t3000", "")
        lmp.commands_string(text)
        rmass = lmp.extract_atom("rmass").copy()
        lmp.extract_atom("v")[:] = 0.0  # at rest, apart: only the callback's force acts
        lmp.command("fix ext all external pf/callback 1 1")
        lmp.set_fix_external_callback("ext", push, "me")
        lmp.command("run 10")
        assert [c[1] for c in calls] == list(range(11))  # the setup (step 0), then every step
        assert calls[0][0] == "me" and calls[0][2] == 4
        np.testing.assert_allclose(lmp.extract_atom("v")[:, 2], 10 * 1e-6 * 2.0, rtol=1e-12)
        assert lmp.fix_external_get_force("ext").shape == (4, 3)


def test_computes_fixes_variables(collision):
    with LIGGGHTS(cmdargs=["-log", "none", "-screen", "none", "-var", "n", "7"]) as lmp:
        text = (collision / "in.collision").read_text().replace("run\t\t3000", "run 0")
        lmp.commands_string(text)
        lmp.commands_list(["compute k all ke", "variable e equal 2*c_k", "variable s string hello",
                           "fix at all ave/time 1 1 1 c_k c_k"])
        v = lmp.extract_atom("v")
        m = lmp.extract_atom("rmass")
        ke = 0.5 * float(np.sum(m * np.sum(v * v, axis=1)))
        assert lmp.extract_compute("k", LMP_STYLE_GLOBAL, LMP_TYPE_SCALAR) == pytest.approx(ke, rel=1e-14)
        assert lmp.extract_compute("k", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR) is None
        assert lmp.extract_variable("e") == pytest.approx(2 * ke, rel=1e-14)
        assert lmp.extract_variable("s") == "hello" and lmp.extract_variable("n") == "7"
        assert lmp.extract_variable("nothing") is None
        lmp.command("run 1")
        assert lmp.extract_fix("at", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR, 1) == pytest.approx(ke, rel=1e-12)
        assert lmp.extract_fix("at", LMP_STYLE_GLOBAL, LMP_TYPE_VECTOR).shape == (2,)
        assert lmp.extract_compute("missing") is None and lmp.extract_atom("nothing") is None


def test_errors_raise_with_the_command_count(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    lmp = LIGGGHTS(cmdargs=["-log", "none", "-screen", "none"])
    lmp.command("variable a equal 1")
    with pytest.raises(DeckError) as info:
        lmp.command("fix f all nve/sphre")
    assert str(info.value) == 'ERROR: Invalid fix style: "nve/sphre" (did you mean nve/sphere?) (<python>:2)'
    with pytest.raises(DeckError, match="Cannot open input script"):
        lmp.file("no-such-deck")
    lmp.close()
    with pytest.raises(DeckError, match="closed"):
        lmp.command("print hi")
    with pytest.raises(DeckError, match="Invalid command-line argument"):
        LIGGGHTS(cmdargs=["-in", "in.deck"])


def test_log_and_screen_flags(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with LIGGGHTS(cmdargs=["-log", "log.py", "-screen", "screen.txt", "-echo", "log"]) as lmp:
        lmp.command('print "from python"')
    assert "from python" in (tmp_path / "screen.txt").read_text()
    log = (tmp_path / "log.py").read_text()
    assert 'print "from python"' in log and log.count("from python") == 2


def test_the_driving_example_measures_each_restitution(collision):
    import subprocess
    import sys

    proc = subprocess.run([sys.executable, "drive.py"], cwd=collision, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    measured = [float(line.split()[-1]) for line in proc.stdout.splitlines() if line.startswith("restitution")]
    np.testing.assert_allclose(measured, [0.5, 0.7, 0.9], atol=1e-4)
    assert (collision / "collision_drive.png").stat().st_size > 0
