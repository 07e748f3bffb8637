"""The dry run (pyliggghts check DECK, -in DECK --dry-run): the whole deck read, nothing integrated,
no kernel compiled, no file written, every error reported with its line (docs/dry-run.md)."""

import contextlib
import io
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import copy_example

from pyliggghts import cli
from pyliggghts.deck import dry_run
from pyliggghts.deck.dry_run import check_deck

sys.path.insert(0, str(Path(__file__).resolve().parent / "bad_lines"))

import cases  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def snapshot(folder):
    """Every file and folder under ``folder`` with its size and modification time."""
    out = {}
    for path in Path(folder).rglob("*"):
        stat = path.stat()
        out[path.relative_to(folder).as_posix()] = (path.is_dir(), stat.st_size, stat.st_mtime_ns)
    return out


def base_deck(folder, edit=None):
    """The valid deck of tests/bad_lines in ``folder``; ``edit(lines)`` may change its lines."""
    lines = cases.BASE.read_text().splitlines()
    if edit is not None:
        lines = edit(lines)
    cases.prepare(folder, 1, lines[0])
    (Path(folder) / "in.deck").write_text("\n".join(lines) + "\n")


def dry(folder, deck="in.deck"):
    cwd = os.getcwd()
    os.chdir(folder)
    try:
        return check_deck(deck, report=io.StringIO(), out=io.StringIO())
    finally:
        os.chdir(cwd)


def located(interp):
    return [(e.line, e.message) for e in interp.errors]


@pytest.mark.parametrize("deck,flags", [("in.hydrogel_default", ["check", "in.hydrogel_default"]),
                                        ("in.hydrogel_multicontact", ["-in", "in.hydrogel_multicontact",
                                                                      "--dry-run"])])
def test_the_hydrogel_decks_pass_and_nothing_is_compiled_or_written(deck, flags, tmp_path):
    work = copy_example("hydrogel", tmp_path / "hydrogel")
    before = snapshot(work)
    cache = tmp_path / "numba_cache"  # empty: any kernel called would be compiled and saved here
    env = {**os.environ, "NUMBA_CACHE_DIR": str(cache),
           "PYTHONPATH": str(ROOT) + os.pathsep + os.environ.get("PYTHONPATH", "")}
    proc = subprocess.run([sys.executable, "-m", "pyliggghts", *flags], cwd=work, env=env,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    lines = 102 if "multicontact" in deck else 100
    assert proc.stdout.splitlines()[-1] == f"{deck}: {lines} lines executed, 5 runs set up (not integrated), no errors"
    assert snapshot(work) == before
    assert [p.name for p in cache.rglob("*.nb[ic]")] == []


def test_every_error_is_reported_with_its_line_and_the_deck_goes_on(tmp_path):
    def edit(lines):
        lines[9] = "neighbor 0.001 binn"  # line 10
        lines[17] = "timestep nan"  # line 18
        lines[23] = "fix integr all nve/sphre"  # line 24
        return lines

    base_deck(tmp_path, edit)
    err, out = io.StringIO(), io.StringIO()
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
            status = cli.main(["check", "in.deck"])
    finally:
        os.chdir(cwd)
    assert status == 1
    assert err.getvalue().splitlines() == [
        "ERROR: Illegal neighbor command (in.deck:10)",
        "ERROR: Expected floating point parameter in input script or data file (in.deck:18)",
        'ERROR: Invalid fix style: "nve/sphre" (did you mean nve/sphere?) (in.deck:24)',
    ]
    # the run after them is set up: units si gave it a time step
    assert out.getvalue().splitlines()[-1] == "in.deck: 29 lines executed, 1 run set up (not integrated), 3 errors"


def test_a_run_moves_the_step_counter_that_later_lines_read(tmp_path):
    base_deck(tmp_path, lambda lines: lines + [
        "variable s equal step",
        'if "${s} == 200" then "run 300 upto" else "run 1 foo"',  # the step of the run's end
        "run 250 upto",  # before the current step: refused
        "reset_timestep 0",
        "run 50 upto",
        "run 1000 every 400 \"variable last equal step\"",
    ])
    interp = dry(tmp_path)
    assert located(interp) == [(32, "Invalid run command upto value")]
    assert interp.runs == 4
    assert interp.sim.ntimestep == 1050
    assert interp.variables.value("last") == 1050.0  # the every-commands ran at each part's end


def test_loops_jumps_and_includes_run_as_in_a_run(tmp_path):
    base_deck(tmp_path, lambda lines: lines[:-1] + [
        "variable a loop 3",
        "label again",
        "include in.part",
        "next a",
        "jump SELF again",
        "jump SELF nowhere",
        "print done",
    ])
    (tmp_path / "in.part").write_text("run 10\nthermo_style custom step kee\n")
    interp = dry(tmp_path)
    assert interp.runs == 3
    assert interp.sim.ntimestep == 30
    assert located(interp) == [(2, "Invalid keyword in thermo_style custom command")] * 3 + [
        (34, "Label wasn't found in input script")]
    assert [e.file for e in interp.errors] == ["in.part"] * 3 + ["in.deck"]


def test_no_file_or_folder_is_made(tmp_path):
    base_deck(tmp_path, lambda lines: lines + [
        "log log.second",
        "print hello file printed.txt",
        "shell mkdir out",
        "shell touch out/touched",
        "dump d2 all custom 10 out2/deep/d*.txt id x",
        "fix ave all ave/time 1 10 10 c_rke file out2/deep/ave.txt",
        "fix ave2 all ave/time 1 10 10 c_rke file out/ave.txt",
        "restart 100 out2/restart.*",
        "run 200",
        "write_restart out/final.restart",
        "shell rm data.two",
        "shell mv plane.stl moved.stl",
    ])
    before = snapshot(tmp_path)
    interp = dry(tmp_path)
    assert located(interp) == []
    assert interp.runs == 2
    assert snapshot(tmp_path) == before
    assert interp.sim.files.skipped == ["touch out/touched"]


def test_a_file_in_a_missing_folder_is_an_error(tmp_path):
    base_deck(tmp_path, lambda lines: lines + ["fix ave all ave/time 1 10 10 c_rke file nofolder/ave.txt",
                                               "print hello file nofolder/printed.txt",
                                               "shell mkdir made",
                                               "print hello file made/printed.txt",
                                               "print hello file made/sub/printed.txt"])
    interp = dry(tmp_path)
    assert located(interp) == [(30, "Cannot open fix ave/time file nofolder/ave.txt"),
                               (31, "Cannot open print file nofolder/printed.txt"),
                               (34, "Cannot open print file made/sub/printed.txt")]


def test_what_a_run_refuses_before_its_outputs_is_found(tmp_path):
    base_deck(tmp_path, lambda lines: lines[:-1] + ["variable n equal 10", "dump_modify d every v_m", "run 10"])
    interp = dry(tmp_path)
    assert located(interp) == [(31, "Variable name for dump every does not exist")]


def test_the_set_up_of_a_run_is_checked(tmp_path):
    # no friction coefficient: the pair style asks for it at the run's set-up, as in LIGGGHTS
    base_deck(tmp_path, lambda lines: [ln for ln in lines if "coefficientFriction" not in ln])
    interp = dry(tmp_path)
    assert len(interp.errors) == 1
    assert interp.errors[0].line == 28
    assert interp.errors[0].message.startswith("Could not locate a fix/property storing value(s) for "
                                               "coefficientFriction")


def test_a_loop_on_a_value_only_a_run_changes_is_stopped(tmp_path, monkeypatch):
    monkeypatch.setattr(dry_run, "MAX_LINES", 500)
    base_deck(tmp_path, lambda lines: lines + ["label settle", "run 100", "variable k equal ke",
                                               'if "${k} >= 0" then "jump SELF settle"'])
    interp = dry(tmp_path)
    assert located(interp)[-1][1] == ("The dry run stopped after 500 deck lines: the deck may loop on a value "
                                      "that only a run changes")


def test_a_missing_deck_is_an_error_without_a_line(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert cli.main(["check", "in.missing"]) == 1
    captured = capsys.readouterr()
    assert captured.err == "ERROR: Cannot open input script in.missing\n"
    assert captured.out == "in.missing: 0 lines executed, 0 runs set up (not integrated), 1 error\n"
