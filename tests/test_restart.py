"""Restart files (write_restart, restart, read_restart): a run split in two by a restart file gives
the same dumps as the run that went on, to the last bit; the commands' syntax and messages; a
LIGGGHTS binary restart file is refused; a run stopped by a signal writes one."""

import io
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import DATA, EXAMPLES, copy_example

import pyliggghts
from pyliggghts import run_deck
from pyliggghts.errors import DeckError
from pyliggghts.io import restart_file

MOVING = DATA / "mixes" / "moving_meshes"
FULL = '"%d' + " %.17g" * 12 + '"'


def run_in(folder, name, text):
    """Run the deck ``text`` as ``folder/name``; returns the screen's text."""
    (folder / name).write_text(text)
    (folder / "post").mkdir(exist_ok=True)
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        screen = io.StringIO()
        run_deck(str(folder / name), screen=screen)
        return screen.getvalue()
    finally:
        os.chdir(cwd)


def frames(path):
    """The snapshots of a text dump: {step: its text}."""
    parts = Path(path).read_text().split("ITEM: TIMESTEP\n")[1:]
    return {int(p.split("\n", 1)[0]): p for p in parts}


def dump_lines(name, every, mesh=False):
    lines = (f"dump d all custom {every} post/{name}.txt id x y z vx vy vz fx fy fz omegax omegay omegaz\n"
             f"dump_modify d format {FULL} sort id\n")
    if mesh:
        lines += f"dump m all mesh/vtk {every} post/{name}_mesh*.vtk id stress stresscomponents vel\n"
    return lines


def assert_same_from(folder, full, second, first_step, mesh=False):
    a = frames(folder / "post" / f"{full}.txt")
    b = frames(folder / "post" / f"{second}.txt")
    assert min(b) == first_step and sorted(b) == [s for s in sorted(a) if s >= first_step]
    for step in b:
        assert b[step] == a[step], f"step {step} differs"
        if mesh:
            ours = (folder / "post" / f"{second}_mesh{step}.vtk").read_bytes()
            assert ours == (folder / "post" / f"{full}_mesh{step}.vtk").read_bytes(), f"mesh at step {step}"


# ---- the split runs, bit for bit ------------------------------------------------------------------

def hydrogel_decks():
    """The hydrogel multicontact deck, shortened: its first ``run 1``, then 2000 steps."""
    src = (EXAMPLES / "hydrogel" / "in.hydrogel_multicontact").read_text()
    head = src.split("run\t\t1\n")[0]
    assert "read_data data/input.data" in head and "fix mc all multicontact/halfspace" in head
    full = head + "restart 1000 post/r.*\nrun 1\n" + dump_lines("full", 250, mesh=True) + "run 2000\n"
    second = (head.replace("read_data data/input.data", "read_restart post/r.1000")
              + dump_lines("second", 250, mesh=True) + "run 1001\n")
    return full, second


def test_restart_of_the_multicontact_hydrogel_continues_exactly(tmp_path):
    folder = copy_example("hydrogel", tmp_path / "hg")
    full, second = hydrogel_decks()
    run_in(folder, "in.full", full)
    assert (folder / "post" / "r.1000").exists() and (folder / "post" / "r.2000").exists()
    forces_full = (folder / "post" / "piston_force_multicontact.txt").read_text().splitlines()
    screen = run_in(folder, "in.second", second)
    assert "Resetting per-atom state of Fix piston Style wall/gran from restart file info" in screen
    assert "Resetting global state of Fix piston_m Style mesh/surface/stress from restart file info" in screen
    assert "set up afresh" not in screen
    assert_same_from(folder, "full", "second", 1000, mesh=True)
    # the piston force the second deck averages from step 1001 on is the first deck's too
    forces_second = (folder / "post" / "piston_force_multicontact.txt").read_text().splitlines()
    rows = [r for r in forces_second if not r.startswith("#")]
    assert rows and all(r in forces_full for r in rows)


def moving_deck(runs, name, read=None):
    text = (MOVING / "in.mix").read_text()
    text = text.replace("dump\t\td all custom 1000 post/dump.txt id x y z vx vy vz omegax omegay omegaz\n"
                        "dump_modify\td format \"%d %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g %.15g\" sort id\n",
                        dump_lines(name, 500, mesh=True))
    assert name in text
    if read is not None:
        text = text.replace("read_data\tdata.spheres", f"read_restart\t{read}")
    return text.replace("run\t\t12000\n", runs)


def test_write_restart_of_moving_meshes_continues_exactly(tmp_path):
    folder = tmp_path / "mm"
    shutil.copytree(MOVING, folder)
    run_in(folder, "in.full", moving_deck("run 12000\n", "full"))
    run_in(folder, "in.first", moving_deck("run 6000\nwrite_restart post/w.*\n", "first"))
    screen = run_in(folder, "in.second", moving_deck("run 6000\n", "second", read="post/w.6000"))
    assert "Resetting global state of Fix paddle Style mesh/surface from restart file info" in screen
    assert "set up afresh" not in screen
    assert_same_from(folder, "full", "second", 6000, mesh=True)
    meta, _ = restart_file.read(folder / "post" / "w.6000")
    assert meta["ntimestep"] == 6000 and meta["continuation"]


def test_restart_after_a_change_is_set_up_as_liggghts_does(tmp_path):
    """A deck that changes the skin after read_restart: the lists are built again and the forces
    computed again at set-up (LIGGGHTS' restart), with the contact history carried over; said so."""
    folder = tmp_path / "mm"
    shutil.copytree(MOVING, folder)
    run_in(folder, "in.first", moving_deck("run 3000\nwrite_restart post/w.*\n", "first"))
    second = moving_deck("run 500\n", "second", read="post/w.3000").replace("neighbor\t0.001 bin",
                                                                            "neighbor\t0.0011 bin")
    screen = run_in(folder, "in.second", second)
    assert "set up afresh from the restart file, as LIGGGHTS does (the neighbor skin is not the file's)" in screen
    assert sorted(frames(folder / "post" / "second.txt")) == [3000, 3500]


# ---- restart N: the files and their names ------------------------------------------------------------

BOX = """atom_style	granular
boundary	f f f
units		si
region		box block -1 1 -1 1 -1 1
create_box	1 box
create_atoms	1 single 0 0 0
fix		m1 all property/global youngsModulus peratomtype 5e6
fix		m2 all property/global poissonsRatio peratomtype 0.45
fix		m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix		m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style	gran model hertz tangential history
pair_coeff	* *
timestep	1e-5
fix		integr all nve/sphere
thermo		100
"""


def step_of(path):
    return restart_file.read(path)[0]["ntimestep"]


def test_restart_every_n_steps_names_and_toggles(tmp_path):
    deck = BOX + ("restart 200 post/one.*.rst\nrestart 300 post/a post/b\nrun 100\nrun 800\n"
                  "restart 0\nrun 400\nrestart 500 post/plain\nrun 600\n")
    run_in(tmp_path, "in.deck", deck)
    post = tmp_path / "post"
    # never at a run's first step; on multiples of N; the step in place of '*'
    assert sorted(p.name for p in post.glob("one.*")) == [f"one.{s}.rst" for s in (200, 400, 600, 800)]
    assert all(step_of(post / f"one.{s}.rst") == s for s in (200, 400, 600, 800))
    # two names in turn: a at 300, b at 600, a at 900 (restart 0 then stopped both)
    assert step_of(post / "a") == 900 and step_of(post / "b") == 600
    # a name without '*' gets '.step'
    assert sorted(p.name for p in post.glob("plain*")) == ["plain.1500"]


def test_read_restart_star_reads_the_latest(tmp_path):
    run_in(tmp_path, "in.first", BOX + "restart 100 post/s.*\nrun 350\n")
    screen = run_in(tmp_path, "in.second", "atom_style granular\nread_restart post/s.*\nprint \"step $(step)\"\n")
    assert "step 300" in screen


# ---- messages ---------------------------------------------------------------------------------------

CASES = {
    "restart": ("restart\n", "Illegal restart command"),
    "restart_0_name": ("restart 0 a\n", "Illegal restart command"),
    "restart_no_name": ("restart 10\n", "Illegal restart command"),
    "restart_four": ("restart 10 a b c\n", "Illegal restart command"),
    "restart_word": ("restart x a\n", "Expected integer parameter in input script or data file"),
    "read_no_file": ("read_restart\n", "Illegal read_restart command"),
    "read_two": ("read_restart a b\n", "Illegal read_restart command"),
    "write_no_box": ("write_restart x\n", "Write_restart command before simulation box is defined"),
}


def run_error(tmp_path, text):
    (tmp_path / "in.bad").write_text(text)
    with pytest.raises(DeckError) as err:
        cwd = os.getcwd()
        os.chdir(tmp_path)
        try:
            run_deck(str(tmp_path / "in.bad"), screen=io.StringIO())
        finally:
            os.chdir(cwd)
    return err.value


@pytest.mark.parametrize("case", sorted(CASES))
def test_syntax_errors_as_liggghts(tmp_path, case):
    text, message = CASES[case]
    deck = "atom_style granular\n" + text
    err = run_error(tmp_path, deck)
    assert err.message == message and err.line == 2
    if shutil.which("liggghts"):
        (tmp_path / "in.lig").write_text(deck)
        done = subprocess.run(["liggghts", "-in", "in.lig", "-log", "none", "-echo", "none"], cwd=tmp_path,
                              capture_output=True, text=True, errors="replace", timeout=120)
        errors = [x for x in (done.stdout + done.stderr).splitlines() if x.startswith("ERROR")]
        assert errors and errors[0].split(": ", 1)[1].rsplit(" (", 1)[0] == message


def test_box_errors_as_liggghts(tmp_path):
    run_in(tmp_path, "in.first", BOX + "write_restart post/w\n")
    err = run_error(tmp_path, BOX + "read_restart post/w\n")
    assert err.message == "Cannot read_restart after simulation box is defined"
    err = run_error(tmp_path, BOX + "write_restart post/w one two\n")
    assert err.message == "Write_restart expects keyword 'region'"
    err = run_error(tmp_path, "atom_style granular\nread_restart post/none.*\n")
    assert err.message == "Found no restart file matching pattern"
    err = run_error(tmp_path, "atom_style granular\nread_restart post/none\n")
    assert err.message == "Cannot open restart file post/none"


def test_liggghts_binary_restart_is_refused(tmp_path):
    """A restart file Debian's LIGGGHTS 3.8.0 wrote (tests/data/restart/liggghts_3.8.0.restart)."""
    shutil.copy(DATA / "restart" / "liggghts_3.8.0.restart", tmp_path / "lig.restart")
    err = run_error(tmp_path, "atom_style granular\nread_restart lig.restart\n")
    assert err.line == 2
    assert err.message.startswith("Restart file lig.restart is a LIGGGHTS binary restart file: LIGGGHTS restart "
                                  "files are not portable")


def test_damaged_files_are_refused(tmp_path):
    run_in(tmp_path, "in.first", BOX + "run 10\nwrite_restart post/w\n")
    data = (tmp_path / "post" / "w").read_bytes()
    (tmp_path / "cut").write_bytes(data[:-7])
    (tmp_path / "flipped").write_bytes(data[:-7] + bytes([data[-7] ^ 1]) + data[-6:])
    (tmp_path / "text").write_text("LIGGGHTS data file\n\n1 atoms\n")
    (tmp_path / "newer").write_bytes(data.replace(b"version 1\n", b"version 9\n", 1))
    for name, message in (("cut", "Restart file cut is truncated or damaged"),
                          ("flipped", "Restart file flipped is truncated or damaged"),
                          ("text", "Invalid restart file text: not a pyliggghts restart file"),
                          ("newer", "Restart file newer has format version 9; this pyliggghts reads version 1")):
        err = run_error(tmp_path, f"atom_style granular\nread_restart {name}\n")
        assert err.message == message and err.line == 2


# ---- a signal stops the run: the restart file of that step ------------------------------------------

SIGNAL_DECK = """atom_style	granular
atom_modify	map array
boundary	f f f
newton		off
communicate	single vel yes
units		si
{read}
neighbor	0.001 bin
neigh_modify	delay 0
fix		m1 all property/global youngsModulus peratomtype 5e6
fix		m2 all property/global poissonsRatio peratomtype 0.45
fix		m3 all property/global coefficientRestitution peratomtypepair 1 0.9
fix		m4 all property/global coefficientFriction peratomtypepair 1 0.5
pair_style	gran model hertz tangential history
pair_coeff	* *
timestep	1e-7
fix		integr all nve/sphere
thermo_style	custom step atoms ke
thermo		200
dump		d all custom 200 post/{name}.txt id x y z vx vy vz fx fy fz omegax omegay omegaz
dump_modify	d format {fmt} sort id
{restart}
run		{steps}
"""


def test_signal_stop_writes_a_restart_that_continues_exactly(tmp_path):
    shutil.copy(EXAMPLES / "collision" / "data.collision", tmp_path)
    (tmp_path / "post").mkdir()
    deck = SIGNAL_DECK.format(read="read_data\tdata.collision", name="long", fmt=FULL,
                              restart="restart\t\t1000000000 post/stop.*", steps=2000000000)
    (tmp_path / "in.long").write_text(deck)
    # the package these tests import, in the child too
    package_root = str(Path(pyliggghts.__file__).resolve().parent.parent)
    env = dict(os.environ, PYTHONUNBUFFERED="1",
               PYTHONPATH=os.pathsep.join(filter(None, [package_root, os.environ.get("PYTHONPATH")])))
    proc = subprocess.Popen([sys.executable, "-m", "pyliggghts", "-in", "in.long", "-log", "log.long"], cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=env)
    seen = []
    for line in proc.stdout:
        seen.append(line)
        words = line.split()
        if len(words) == 3 and words[0].isdigit() and int(words[0]) >= 400:
            break
    proc.send_signal(signal.SIGINT)
    rest, err = proc.communicate()
    out = "".join(seen) + rest
    assert proc.returncode == 130, err
    files = list((tmp_path / "post").glob("stop.*"))
    assert len(files) == 1
    stopped = int(files[0].name.split(".")[1])
    assert f"WARNING: Forced restart written: post/stop.{stopped}" in out
    assert f"at the end of step {stopped}" in out
    # read back and run on to the next multiple of 200 after 400 more steps: the dumps of a run
    # that went there without stopping
    end = (stopped // 200 + 3) * 200
    run_in(tmp_path, "in.second", SIGNAL_DECK.format(read=f"read_restart\tpost/stop.{stopped}", name="second",
                                                     fmt=FULL, restart="", steps=end - stopped))
    run_in(tmp_path, "in.full", SIGNAL_DECK.format(read="read_data\tdata.collision", name="full", fmt=FULL,
                                                   restart="", steps=end))
    a = frames(tmp_path / "post" / "full.txt")
    b = frames(tmp_path / "post" / "second.txt")
    assert max(b) == end and all(b[s] == a[s] for s in b if s > stopped)


def test_a_file_holds_the_continuation_only_at_the_end_of_a_step(tmp_path):
    """Before any run, or after a command changed the atoms since the run, a file holds no
    continuation; reading it sets the run up as LIGGGHTS does, without a word."""
    run_in(tmp_path, "in.first", BOX + "write_restart post/before\nrun 10\nwrite_restart post/after\n"
                                       "group g type 1\nwrite_restart post/changed\n")
    assert [restart_file.read(tmp_path / "post" / name)[0]["continuation"] for name in ("before", "after", "changed")] \
        == [False, True, False]
    screen = run_in(tmp_path, "in.second", "atom_style granular\nread_restart post/changed\n" + BOX.split(
        "create_atoms\t1 single 0 0 0\n")[1] + "run 10\nprint \"step $(step) atoms $(atoms)\"\n")
    assert "step 20 atoms 1" in screen and "set up afresh" not in screen
