"""Where pyliggghts spends a scene's time: cProfile of one run, the top functions by own time.

    python benchmarks/profile.py box_10000 [--python-loop] [--top 20] [--steps N]

Each compiled kernel is one Python-level call, so cProfile sees them by name.  With the compiled
time loop (the default for decks of the common fixes) the loop is one kernel (``advance``) plus the
neighbour rebuilds between its calls; ``--python-loop`` (PYLIGGGHTS_PYTHON_LOOP=1) takes the
Python step instead, whose kernels (pair, walls, integration) then show up one by one: the same
numbers, a little Python overhead per call.
"""

from __future__ import annotations

import argparse
import os
import pstats
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import run as bench  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scene")
    ap.add_argument("--python-loop", action="store_true", help="profile the Python step, kernel by kernel")
    ap.add_argument("--top", type=int, default=20)
    ap.add_argument("--steps", type=int, help="shorten a box or mesh scene")
    ap.add_argument("--scene-root", type=Path, default=bench.make_scenes.SCENES)
    args = ap.parse_args(argv)
    sc = bench.scene(args.scene, args.scene_root, args.steps)
    work = Path(tempfile.mkdtemp(prefix="pyliggghts-profile-"))
    try:
        bench.copy_scene(sc.source, work / "run")
        env = dict(os.environ)
        env["PYTHONPATH"] = str(bench.ROOT) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
        if args.python_loop:
            env["PYLIGGGHTS_PYTHON_LOOP"] = "1"
        out = work / "profile.out"
        argv_ = [sys.executable, "-m", "cProfile", "-o", str(out), "-m", "pyliggghts", "-in", sc.deck,
                 "-echo", "none", "-log", bench.LOG]
        for name, value in sc.variables:
            argv_ += ["-var", name, str(value)]
        proc = subprocess.run(argv_, cwd=work / "run", env=env, capture_output=True, text=True)
        loops = bench.read_log(work / "run" / bench.LOG)[1]
        print(f"{args.scene}: exit {proc.returncode}; loop time {sum(t for t, *_ in loops):.2f} s "
              f"over {sum(s for _, _, s, _ in loops)} steps")
        if not out.is_file():
            print(proc.stdout[-2000:], proc.stderr[-2000:])
            return 1
        pstats.Stats(str(out)).sort_stats("tottime").print_stats(args.top)
        return proc.returncode
    finally:
        shutil.rmtree(work, ignore_errors=True)


if __name__ == "__main__":
    raise SystemExit(main())
