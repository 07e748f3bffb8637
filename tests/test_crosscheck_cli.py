"""``pyliggghts crosscheck`` end to end with a stand-in engine (no LIGGGHTS needed)."""

import json
import os
import shlex
import sys
import time
from pathlib import Path

import pytest

try:  # tests/ as a package, or (pytest's default) as a folder on sys.path
    from .test_crosscheck_compare import LOG, atoms, write_dump
except ImportError:
    from test_crosscheck_compare import LOG, atoms, write_dump

from pyliggghts.crosscheck.cli import main
from pyliggghts.crosscheck.engines import Engine, RunResult, run_engine

FAKE = Path(__file__).parent / "data" / "crosscheck" / "fake_engine.py"


@pytest.fixture
def case(tmp_path, monkeypatch):
    """A deck folder with reference outputs to copy, and wrappers that start the fake engine."""
    src = tmp_path / "case"
    frames = [(s, atoms(step=s)) for s in (0, 100, 200)]
    write_dump(src / "src" / "a.txt", frames)
    changed = [(s, [r[:] for r in rows]) for s, rows in frames]
    changed[2][1][1][2] += 1e-3  # x of atom 2 at step 200
    write_dump(src / "src" / "b.txt", changed)
    (src / "src" / "thermo.txt").write_text(LOG)
    (src / "post").mkdir()
    wrapper = tmp_path / "bin" / "liggghts"
    wrapper.parent.mkdir()
    wrapper.write_text(f'#!/bin/sh\nexec {shlex.quote(sys.executable)} {shlex.quote(str(FAKE))} "$@"\n')
    wrapper.chmod(0o755)
    monkeypatch.chdir(tmp_path)
    return src


def deck(case, name, *lines):
    path = case / name
    path.write_text("\n".join(lines) + "\n")
    return str(path)


def fake_args(case):
    return [
        "--liggghts",
        str(case.parent / "bin" / "liggghts"),
        "--pyliggghts",
        f"{shlex.quote(sys.executable)} {shlex.quote(str(FAKE))}",
    ]


GOOD = (
    "dump d all custom 100 post/d.txt id x y z",
    "copy src/a.txt post/d.txt",
    "thermo src/thermo.txt",
    "run 30000 upto",
)


def test_identical_outputs_pass(case, capsys):
    d = deck(case, "in.good", *GOOD)
    rc = main([d, *fake_args(case)])
    out = capsys.readouterr().out
    assert rc == 0, out
    assert "PASS" in out and "quantity" in out and "post/d.txt" in out
    doc = json.loads((case.parent / "crosscheck" / "crosscheck.json").read_text())
    assert doc["passed"] is True
    assert {"x", "v", "KinEng"} <= {q["quantity"] for q in doc["quantities"]}
    assert doc["runs"]["tested"]["outputs"] == ["log.pyliggghts", "post/d.txt"]
    pytest.importorskip("matplotlib")
    assert (case.parent / "crosscheck" / "crosscheck.png").stat().st_size > 1000


def test_difference_fails_with_quantity_and_step(case, capsys):
    ref = deck(case, "in.ref", *GOOD)
    test = deck(case, "in.test", *(ln.replace("src/a.txt", "src/b.txt") for ln in GOOD))
    rc = main([test, "--liggghts-deck", ref, "--out", "cc", *fake_args(case)])
    out = capsys.readouterr().out
    assert rc == 1, out
    row = next(ln for ln in out.splitlines() if ln.startswith("x "))
    assert "FAIL" in row and "200" in row and "0.001" in row
    doc = json.loads((case.parent / "cc" / "crosscheck.json").read_text())
    failing = [q["quantity"] for q in doc["quantities"] if not q["passed"]]
    assert failing == ["x"]
    # a looser tolerance lets the same difference pass
    assert main([test, "--liggghts-deck", ref, "--out", "cc", "--atol", "1e-2", *fake_args(case)]) == 0


def test_both_engines_failing_the_same_way(case, capsys):
    d = deck(case, "in.bad", "fail Unknown command: foo bar")
    rc = main([d, *fake_args(case)])
    err = capsys.readouterr().err
    assert rc == 2
    assert "both engines fail the same way: ERROR: Unknown command: foo bar" in err


def test_one_engine_failing_reports_its_error(case, capsys):
    ref = deck(case, "in.ref", *GOOD)
    bad = deck(case, "in.bad", "copy src/a.txt post/d.txt", "fail Illegal fix nve/sphere command")
    rc = main([bad, "--liggghts-deck", ref, *fake_args(case)])
    err = capsys.readouterr().err
    assert rc == 2
    assert "pyliggghts failed (exit status 1)" in err and "Illegal fix nve/sphere command" in err


def test_liggghts_missing(case, capsys, monkeypatch):
    d = deck(case, "in.good", *GOOD)
    assert main([d, "--liggghts", str(case / "no-such-liggghts")]) == 2
    assert "LIGGGHTS executable not found" in capsys.readouterr().err
    monkeypatch.setenv("PATH", str(case))  # no liggghts there
    assert main([d]) == 2
    assert "liggghts not found on PATH" in capsys.readouterr().err


def test_usage_errors_exit_2(case, capsys):
    assert main([]) == 2
    assert main([str(case / "in.missing"), *fake_args(case)]) == 2
    assert "Cannot open input script" in capsys.readouterr().err
    assert main(["--help"]) == 0


def test_vars_reach_both_engines(case):
    d = deck(case, "in.vars", "vars post/vars.txt", "copy src/${which}.txt post/d.txt")
    assert main([d, "-var", "which", "a", "--var", "n", "3", *fake_args(case)]) == 0
    for side in ("liggghts", "pyliggghts"):
        assert (case.parent / "crosscheck" / side / "post" / "vars.txt").read_text() == "which a\nn 3\n"


def test_until_rewrites_both_copies(case, capsys):
    d = deck(case, "in.good", *GOOD)
    assert main([d, "--until", "500", *fake_args(case)]) == 0
    out = capsys.readouterr().out
    assert out.count("--until 500: truncated 'run 30000 upto' at in.good:4 to 'run 500 upto'") == 2
    for side in ("liggghts", "pyliggghts"):
        assert (case.parent / "crosscheck" / side / "in.good").read_text().splitlines()[3] == "run 500 upto"


def test_until_refusal_is_a_usage_error(case, capsys):
    d = deck(case, "in.loop", "label a", "run 10", "jump SELF a")
    assert main([d, "--until", "5", *fake_args(case)]) == 2
    assert "jump" in capsys.readouterr().err


def test_earlier_outputs_and_the_output_folder_are_not_copied(case, monkeypatch, capsys):
    (case / "post" / "stale.txt").write_text("old output\n")
    (case / "post" / "d.txt").write_text("old output\n")
    (case / "src" / "keep.data").write_text("input\n")
    d = deck(case, "in.good", "dump s all custom 100 post/stale*.txt id", *GOOD)
    monkeypatch.chdir(case)  # the default output folder lands inside the deck's folder
    for _ in range(2):  # the second run replaces the scratch folders of the first
        assert main([d, *fake_args(case)]) == 0
    scratch = case / "crosscheck" / "liggghts"
    assert not (scratch / "post" / "stale.txt").exists()
    assert (scratch / "src" / "keep.data").exists()
    assert not (scratch / "crosscheck").exists()
    doc = json.loads((case / "crosscheck" / "crosscheck.json").read_text())
    assert doc["runs"]["reference"]["left_out_of_copy"] == ["post/stale.txt"]
    # post/d.txt is also named by a command that is not an output command: kept, as an input may be
    assert (scratch / "post" / "d.txt").exists()


def test_refuses_to_replace_a_folder_it_did_not_make(case, capsys):
    d = deck(case, "in.good", *GOOD)
    (case.parent / "crosscheck" / "liggghts").mkdir(parents=True)
    (case.parent / "crosscheck" / "liggghts" / "precious.txt").write_text("x")
    assert main([d, *fake_args(case)]) == 2
    assert "is not a crosscheck scratch folder" in capsys.readouterr().err
    assert (case.parent / "crosscheck" / "liggghts" / "precious.txt").exists()


def test_run_engine_reports_new_and_modified_files(case, tmp_path):
    (case / "post" / "d.txt").write_text("to be overwritten\n")
    (case / "untouched.txt").write_text("input\n")
    d = deck(case, "in.run", "copy src/a.txt post/d.txt", "copy src/b.txt post/new/e.txt", "vars v.txt")
    engine = Engine("fake", (sys.executable, str(FAKE)), "log.fake")
    result = run_engine(engine, d, tmp_path / "work", vars=[("k", "1")])
    assert isinstance(result, RunResult)
    assert result.returncode == 0 and not result.failed
    assert sorted(result.outputs) == ["log.fake", "post/d.txt", "post/new/e.txt", "v.txt"]
    assert result.outputs["post/d.txt"] == tmp_path / "work" / "post" / "d.txt"
    assert result.log == tmp_path / "work" / "log.fake"
    assert result.command[-3:] == ["-var", "k", "1"]
    assert result.wall_seconds > 0


def test_run_engine_timeout(case, tmp_path):
    d = deck(case, "in.slow", "sleep 30")
    engine = Engine("fake", (sys.executable, str(FAKE)), "log.fake")
    start = time.perf_counter()
    result = run_engine(engine, d, tmp_path / "work", timeout=0.5)
    assert result.timed_out and result.failed
    assert time.perf_counter() - start < 20


def test_pyliggghts_subprocess_imports_this_checkout(tmp_path):
    # the default tested engine is 'python -m pyliggghts' started in a scratch folder elsewhere
    from pyliggghts.crosscheck.engines import _python_path_env, pyliggghts_engine

    engine = pyliggghts_engine()
    assert engine.command == (sys.executable, "-m", "pyliggghts")
    root = Path(__file__).resolve().parents[1]
    assert _python_path_env()["PYTHONPATH"].split(os.pathsep)[0] == str(root)


def test_a_misspelt_style_fails_the_same_way_in_both_engines():
    from pyliggghts.crosscheck.cli import _strip_location

    # LIGGGHTS' line and pyliggghts', which names the style and the nearest known one
    assert _strip_location("ERROR: Invalid fix style (../modify.cpp:702)") == _strip_location(
        "ERROR: Invalid fix style: nve/sphre (did you mean nve/sphere?) (in.deck:3)") == "ERROR: Invalid fix style"
    assert _strip_location("ERROR: Invalid dump style: xyzz (in.deck:9)") == "ERROR: Invalid dump style"
