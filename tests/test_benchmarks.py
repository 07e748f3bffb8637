"""The benchmark runner's machinery (benchmarks/run.py) on tiny scenes: rows, state checks, plot.

No test here asserts a time: the runs are short smoke runs of the runner itself.
"""

import importlib.util
import re
import shutil
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
WRONG = Path(__file__).parent / "data" / "benchmarks" / "wrong_engine.py"


def load_runner():
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "benchmarks" / "run.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules["bench_run"] = mod
    spec.loader.exec_module(mod)
    return mod


bench = load_runner()
PY = f"{sys.executable} -m pyliggghts"


def table(path):
    """The rows of RESULTS.md's main table as lists of cells."""
    rows = []
    for line in Path(path).read_text().splitlines():
        if line.startswith("| box_") or line.startswith("| mesh_") or line.startswith("| hydrogel"):
            rows.append([c.strip() for c in line.strip("|").split("|")])
    return rows


def run_quick(tmp_path, scenes, reference, steps=200, extra=()):
    results, plot = tmp_path / "RESULTS.md", tmp_path / "scaling.png"
    argv = [*scenes, "--quick", "--steps", str(steps), "--liggghts", reference, "--pyliggghts", PY,
            "--results", str(results), "--plot", str(plot), "--scene-root", str(tmp_path / "scenes"),
            "--scratch", str(tmp_path / "scratch"), "--no-warmup", *extra]
    status = bench.main(argv)
    return status, results, plot


def test_rows_and_plot_with_pyliggghts_standing_in_for_liggghts(tmp_path):
    status, results, plot = run_quick(tmp_path, ["box_8", "box_27"], PY)
    assert status == 0, results.read_text()
    rows = table(results)
    assert [r[0] for r in rows] == ["box_8", "box_8", "box_27", "box_27"]
    ref, test = rows[2], rows[3]
    assert ref[1:4] == ["27", "200", "LIGGGHTS, 1 process"] and ref[-1] == "reference"
    assert test[3] == "pyliggghts, 1 thread"
    # the same engine on both sides: the check passes and the final state is the same to the bit
    assert test[-1].startswith("OK:") and "max per-atom dx 0.0e+00 m" in test[-1]
    assert re.fullmatch(r"\d+\.\d\d \(CPU \d+\.\d\d, loop \d+\.\d\d\)", test[9]), test[9]
    assert re.match(r"≤ 1\.00: (met|not met)", test[10])
    text = results.read_text()
    for fact in ("Machine:", "cores", "Load average", "numba", "numpy", "LIGGGHTS 3.8.0"):
        assert fact in text
    # the header says that no untimed run filled numba's cache first (--no-warmup)
    assert "not run before the timed runs (--no-warmup)" in text and "ran once untimed" not in text
    assert plot.is_file() and plot.read_bytes()[:4] == b"\x89PNG"
    # the scratch copies are removed once checked
    assert not any((tmp_path / "scratch").iterdir())


def test_a_reference_that_disagrees_marks_the_row_failed(tmp_path):
    status, results, _ = run_quick(tmp_path, ["box_27"], f"{sys.executable} {WRONG}", steps=300)
    assert status == 1
    test = table(results)[1]
    assert test[3] == "pyliggghts, 1 thread"
    assert test[-1].startswith("FAILED:") and test[10].endswith("FAILED")


def test_a_failing_engine_marks_the_row_failed(tmp_path):
    status, results, _ = run_quick(tmp_path, ["box_8"], PY, steps=50,
                                   extra=["--pyliggghts", f"{sys.executable} -c 'import sys; sys.exit(3)'"])
    assert status == 1
    assert "FAILED: exit status 3" in table(results)[1][-1]


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_a_tiny_box_against_liggghts(tmp_path):
    status, results, _ = run_quick(tmp_path, ["box_27"], "liggghts", steps=300)
    test = table(results)[1]
    assert test[-1].startswith("OK:"), test[-1]
    assert status == 0


# ---- the state checks on their own ----------------------------------------------------------------

def write_log(folder, ke, steps=None):
    steps = steps if steps is not None else range(0, 100 * len(ke), 100)
    lines = ["LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0)", "    Step    Atoms         KinEng "]
    lines += [f"{s:8d} {3:8d} {k:14.8g}" for s, k in zip(steps, ke, strict=True)]
    lines.append(f"Loop time of 0.5 on 1 procs for {100 * (len(ke) - 1)} steps with 3 atoms")
    folder.mkdir(parents=True, exist_ok=True)
    (folder / bench.LOG).write_text("\n".join(lines) + "\n")


def write_dump(folder, z):
    (folder / "post").mkdir(parents=True, exist_ok=True)
    rows = "\n".join(f"{i + 1} 1 0.001 0 0 {zi} 0 0 0" for i, zi in enumerate(z))
    (folder / "post" / "final.dump").write_text(
        f"ITEM: TIMESTEP\n200\nITEM: NUMBER OF ATOMS\n{len(z)}\nITEM: BOX BOUNDS ff ff ff\n0 1\n0 1\n0 1\n"
        f"ITEM: ATOMS id type radius x y z vx vy vz\n{rows}\n")


def test_settle_check_tolerances(tmp_path):
    check = bench.SettleCheck(ke_tol=0.05, z_tol=0.02)
    write_log(tmp_path / "ref", [0.0, 1.0, 0.5])
    write_dump(tmp_path / "ref", [1.0, 2.0, 3.0])
    write_log(tmp_path / "near", [0.0, 1.04, 0.46])  # within 5 % of the peak
    write_dump(tmp_path / "near", [1.0, 2.0, 3.1])  # mean height 1.7 % higher
    assert check(tmp_path / "ref", tmp_path / "near").ok
    write_log(tmp_path / "far", [0.0, 1.0, 0.4])
    write_dump(tmp_path / "far", [1.0, 2.0, 3.0])
    c = check(tmp_path / "ref", tmp_path / "far")
    assert not c.ok and "dKE 1.0e-01" in c.detail
    write_log(tmp_path / "low", [0.0, 1.0, 0.5])
    write_dump(tmp_path / "low", [1.0, 2.0, 2.8])
    assert not check(tmp_path / "ref", tmp_path / "low").ok
    write_log(tmp_path / "short", [0.0, 1.0])
    assert "thermo steps differ" in check(tmp_path / "ref", tmp_path / "short").detail


def test_piston_force_check_uses_the_rms_bars_per_phase(tmp_path):
    steps = np.arange(100, 120001, 100)
    force = np.sin(steps / 2e4)
    ref, test = tmp_path / "ref", tmp_path / "test"
    for folder in (ref, test):
        (folder / "post").mkdir(parents=True)
    np.savetxt(ref / "post" / "f.txt", np.column_stack([steps, force, force, force]))
    check = bench.PistonForceCheck("post/f.txt", bench.DEFAULT_BARS)
    noisy = force + np.where(steps > 60000, 2e-3, 0.0)  # inside the late phases' 3e-3 N bars
    np.savetxt(test / "post" / "f.txt", np.column_stack([steps, force, force, noisy]))
    assert check(ref, test).ok
    noisy = force + np.where(steps <= 30000, 1e-5, 0.0)  # above the first phase's 3e-6 N bar
    np.savetxt(test / "post" / "f.txt", np.column_stack([steps, force, force, noisy]))
    c = check(ref, test)
    assert not c.ok and c.detail.startswith("RMS per phase 1.0e-05")


def test_run_process_reports_the_childs_own_memory(tmp_path):
    # a child that holds ~200 MB: its peak RSS, not this process's, is what comes back
    code = "import numpy as np; a = np.ones(25_000_000); print(a.sum())"
    wall, cpu, rss_kb, rc, timed_out, screen = bench.run_process([sys.executable, "-c", code], tmp_path,
                                                                 dict(__import__("os").environ), 60)
    assert rc == 0 and not timed_out and "25000000.0" in screen
    assert 190_000 < rss_kb < 400_000
    _, _, small_kb, _, _, _ = bench.run_process([sys.executable, "-c", "pass"], tmp_path,
                                                dict(__import__("os").environ), 60)
    assert small_kb < rss_kb - 150_000
