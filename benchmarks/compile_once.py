"""Compile once, start every deck from the cache: measured, beside LIGGGHTS' start-up.

    python benchmarks/compile_once.py            # writes benchmarks/RESULTS-compile.md

With an empty numba cache (a fresh NUMBA_CACHE_DIR), ``pyliggghts compile`` is timed; then
decks of different mixes of styles, one after the other with that cache, each as a whole
process cut to its first steps, with the same decks through Debian's ``liggghts``. A deck whose
run says on stderr that it compiles has recompiled: the table says so.
"""

import argparse
import os
import platform
import re
import resource
import shutil
import subprocess
import sys
import tempfile
import time
from datetime import datetime
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

# (name, folder, deck): run lengths cut to a few steps (the time before the steps is the figure)
DECKS = [
    ("collision", ROOT / "examples" / "collision", "in.collision"),
    ("hooke wall + viscous", ROOT / "tests" / "data" / "mixes" / "hooke_wall", "in.mix"),
    ("two moving meshes", ROOT / "tests" / "data" / "mixes" / "moving_meshes", "in.mix"),
    ("six mesh walls", ROOT / "tests" / "data" / "mixes" / "six_meshes", "in.mix"),
    ("hydrogel_default", ROOT / "examples" / "hydrogel", "in.hydrogel_default"),
    ("hydrogel_multicontact", ROOT / "examples" / "hydrogel", "in.hydrogel_multicontact"),
]
STEPS = 2


def cut(text):
    """The deck stopped after its first run, cut to STEPS steps."""
    out, done = [], False
    for line in text.splitlines():
        if re.match(r"\s*run\s", line):
            if done:
                continue
            out.append(f"run {STEPS}")
            done = True
        else:
            out.append(line)
    return "\n".join(out) + "\n"


def cpu_name():
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def timed(cmd, cwd, env):
    """(wall s, CPU s of the child, stderr, return code)."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    run = subprocess.run(cmd, cwd=cwd, env=env, capture_output=True, text=True, errors="replace")
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, run.stderr, run.returncode


def scene(folder, deck, scratch):
    work = scratch / f"{folder.name}-{deck}"
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(folder, work, ignore=shutil.ignore_patterns("post", "results", "*.png"))
    (work / "post").mkdir()
    (work / "in.cut").write_text(cut((work / deck).read_text()))
    return work


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--results", default=str(ROOT / "benchmarks" / "RESULTS-compile.md"))
    args = ap.parse_args(argv)
    load0 = os.getloadavg()
    rows = []
    with tempfile.TemporaryDirectory(prefix="compile-once-") as tmp:
        scratch = Path(tmp)
        env = {**os.environ, "NUMBA_CACHE_DIR": str(scratch / "cache")}
        env.pop("PYLIGGGHTS_PYTHON_LOOP", None)
        py = [sys.executable, "-m", "pyliggghts"]
        wall, cpu, err, rc = timed([*py, "compile"], scratch, env)
        compile_row = (wall, cpu, rc, err.strip().splitlines()[-1:] if rc else [])
        print(f"pyliggghts compile: {wall:.1f} s wall, {cpu:.1f} s CPU", flush=True)
        for name, folder, deck in DECKS:
            work = scene(folder, deck, scratch)
            ours = timed([*py, "-in", "in.cut", "-log", "none", "-echo", "none", "-screen", "none"], work, env)
            theirs = (timed(["liggghts", "-in", "in.cut", "-log", "none", "-echo", "none", "-screen", "none"],
                            scene(folder, deck, scratch / "liggghts"), env)
                      if shutil.which("liggghts") else None)
            compiled = "compiling" in ours[2] or "compiled" in ours[2]
            rows.append((name, ours, theirs, compiled))
            print(f"{name}: pyliggghts {ours[0]:.2f} s (compiled: {compiled}), "
                  f"LIGGGHTS {theirs[0] if theirs else float('nan'):.2f} s", flush=True)
    load1 = os.getloadavg()
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    out = ["# Compile once, then every deck from the cache", "",
           f"Written by `python benchmarks/compile_once.py` on {datetime.now():%Y-%m-%d %H:%M} at commit {commit}.",
           "",
           f"- Machine: {cpu_name()}, {os.cpu_count()} cores; "
           f"load average at start {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}, at end "
           f"{load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f} (a loaded machine stretches the wall times; "
           "the CPU column is the child's own)",
           "- An empty numba cache (a fresh `NUMBA_CACHE_DIR`), then `pyliggghts compile`, then each deck in "
           f"turn with that cache, as a whole process, its first run cut to {STEPS} steps; LIGGGHTS runs the "
           "same cut decks.", "",
           "| what | pyliggghts wall s | pyliggghts CPU s | compiled again | LIGGGHTS wall s | ratio | target |",
           "|---|---|---|---|---|---|---|",
           f"| `pyliggghts compile`, empty cache | {compile_row[0]:.1f} | {compile_row[1]:.1f} | | | | "
           f"≤ 60 s CPU: {'met' if compile_row[1] <= 60 else 'not met'} |"]
    for name, ours, theirs, compiled in rows:
        ratio = f"{ours[0] / theirs[0]:.1f}" if theirs and theirs[0] > 0 else ""
        met = "met" if ours[0] <= 1.5 and not compiled else "not met"
        status = "" if ours[3] == 0 else f" (exit {ours[3]})"
        out.append(f"| start-up of {name}{status} | {ours[0]:.2f} | {ours[1]:.2f} | {'yes' if compiled else 'no'} | "
                   f"{theirs[0]:.2f} | {ratio} | ≤ 1.5 s wall, no compiling: {met} |" if theirs else
                   f"| start-up of {name}{status} | {ours[0]:.2f} | {ours[1]:.2f} | {'yes' if compiled else 'no'} | "
                   f"| | ≤ 1.5 s wall, no compiling: {met} |")
    Path(args.results).write_text("\n".join(out) + "\n")
    print(f"wrote {args.results}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
