"""SIGINT and SIGTERM sent to a running deck: the run ends after the current step with its thermo
line, LIGGGHTS' run summary and the step it stopped at; dumps and log are complete; exit 130/143."""

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import EXAMPLES

# two spheres, far more steps than the test waits for; a dump and thermo every 200 steps
DECK = """atom_style	granular
atom_modify	map array
boundary	f f f
newton		off
communicate	single vel yes
units		si
read_data	data.collision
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
dump		d all custom 200 post/dump.txt id x y z vx vy vz
run		2000000000
print		"not reached"
"""


def start(tmp_path, engine, stderr=subprocess.PIPE):
    shutil.copy(EXAMPLES / "collision" / "data.collision", tmp_path)
    (tmp_path / "post").mkdir()
    (tmp_path / "in.long").write_text(DECK)
    env = dict(os.environ, PYTHONUNBUFFERED="1")
    cmd = [*engine, "-in", "in.long", "-log", "log.long"]
    if engine[0] == "liggghts" and shutil.which("stdbuf"):
        cmd = ["stdbuf", "-o0", *cmd]
    proc = subprocess.Popen(cmd, cwd=tmp_path, stdout=subprocess.PIPE, stderr=stderr, text=True, env=env)
    seen = []
    # wait for two thermo lines of the long run: it is then running steps, compiled kernels loaded
    for line in proc.stdout:
        seen.append(line)
        words = line.split()
        if len(words) == 3 and words[0].isdigit() and int(words[0]) >= 400:
            break
    return proc, seen


def dump_snapshots(path):
    """Each snapshot of a text dump, checked complete: [(step, rows)]."""
    lines = Path(path).read_text().splitlines()
    snaps = []
    i = 0
    while i < len(lines):
        assert lines[i] == "ITEM: TIMESTEP"
        step = int(lines[i + 1])
        natoms = int(lines[i + 3])
        rows = lines[i + 9: i + 9 + natoms]
        assert len(rows) == natoms and all(len(r.split()) == 7 for r in rows)
        snaps.append((step, rows))
        i += 9 + natoms
    return snaps


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
def test_signal_ends_the_run_after_the_current_step(tmp_path, sig):
    proc, seen = start(tmp_path, [sys.executable, "-m", "pyliggghts"])
    proc.send_signal(sig)
    rest, err = proc.communicate(timeout=900)
    out = "".join(seen) + rest
    assert proc.returncode == 128 + sig, err
    assert "Traceback" not in err and err == ""
    lines = out.splitlines()
    k = lines.index("SIGINT/SIGTERM caught - quitting on first occasion.")
    stop_step = int(lines[k + 1].split()[0])  # the thermo line of the step the run stopped at
    assert lines[k + 2].startswith("Loop time of ") and f"for {stop_step} steps with 4 atoms" in lines[k + 2]
    name = signal.Signals(sig).name
    assert lines[-1] == (f"Run stopped by {name} at the end of step {stop_step} "
                         "(it was to run from step 0 to 2000000000)")
    assert "not reached" not in out
    # the log holds the same end, complete; the dump's snapshots are all whole
    log = (tmp_path / "log.long").read_text().splitlines()
    assert log[-1] == lines[-1] and f"for {stop_step} steps with 4 atoms" in "\n".join(log)
    snaps = dump_snapshots(tmp_path / "post" / "dump.txt")
    assert snaps[-1][0] == stop_step // 200 * 200 and len(snaps) == stop_step // 200 + 1


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_liggghts_prints_the_same_message_and_summary(tmp_path):
    proc, seen = start(tmp_path, ["liggghts"])
    proc.send_signal(signal.SIGINT)
    rest, _ = proc.communicate(timeout=300)
    lines = ("".join(seen) + rest).splitlines()
    # LIGGGHTS 3.8 writes a restart file on a signal by default (pyliggghts only with a restart command):
    # "SIGINT/SIGTERM caught - Writing restart on next occasion and quitting after that."
    k = next(i for i, line in enumerate(lines) if line.startswith("SIGINT/SIGTERM caught - "))
    # its handler writes the message at once, possibly inside a thermo line being written: the
    # end is found from the summary, whose line before is the thermo line of the last step
    end = next(i for i in range(k, len(lines)) if lines[i].startswith("Loop time of "))
    assert len(lines[end - 1].split()) == 3 and lines[end - 1].split()[0].isdigit()
    assert end - k <= 4  # it stopped on the next occasion
    assert "not reached" not in lines
    assert proc.returncode == 0  # LIGGGHTS exits 0; pyliggghts says it was stopped (130)
