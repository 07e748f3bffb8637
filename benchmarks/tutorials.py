"""The LIGGGHTS tutorials through both engines, one after the other, on the same machine.

    python benchmarks/tutorials.py [NAME ...] [--full] [--repeats 1]

For each tutorial of tests/tutorials.py: the deck (cut at the tests' step, or whole with
``--full``) is run by Debian LIGGGHTS and by pyliggghts (warm numba cache: one pyliggghts run
of a small deck first), each a whole process in a fresh copy of the tutorial's folder, with
their wall times.  Agreement is judged as the tests judge it (atom counts at every thermo step,
kinetic energy within LIGGGHTS' spread), against the LIGGGHTS run of the same repeat; with
``--full`` the spread of the cut run is not known and only the atom counts are judged.  The
table goes to benchmarks/RESULTS-tutorials.md and its figures to RESULTS-tutorials.json, which
docs/make_compatibility.py renders into docs/compatibility.md's tutorial table.
"""

from __future__ import annotations

import argparse
import datetime
import json
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT))

from make_reference_tutorials import cut_deck  # noqa: E402
from test_tutorials import allowed, thermo  # noqa: E402
from tutorials import BY_NAME, TUTORIALS  # noqa: E402

RESULTS_MD = HERE / "RESULTS-tutorials.md"
RESULTS_JSON = HERE / "RESULTS-tutorials.json"


def run(argv, cwd):
    t0 = time.perf_counter()
    proc = subprocess.run(argv, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True,
                          stdin=subprocess.DEVNULL)
    return time.perf_counter() - t0, proc.returncode, proc.stdout


def engine_run(tut, engine, scratch, full):
    work = scratch / f"{tut.name}.{engine}"
    if work.exists():
        shutil.rmtree(work)
    shutil.copytree(tut.data, work, ignore=shutil.ignore_patterns("log_*"))
    (work / "post").mkdir(exist_ok=True)
    if not full:
        cut_deck(work, tut)
    argv = (["liggghts"] if engine == "liggghts" else [sys.executable, "-m", "pyliggghts"])
    wall, rc, screen = run(argv + ["-in", tut.deck, "-log", "log.txt"], work)
    rows = thermo(work / "log.txt") if rc == 0 else None
    return {"wall": wall, "rc": rc, "rows": rows, "tail": screen[-2000:]}


def judge(tut, ref, ours, full):
    if ref["rc"] != 0 or ours["rc"] != 0:
        return "fails" if ours["rc"] else "LIGGGHTS fails"
    a, b = ref["rows"], ours["rows"]
    if a.shape != b.shape or (a[:, :2] != b[:, :2]).any():
        return "atom counts differ"
    if full:
        return "atom counts equal"
    skin = thermo(tut.data / "log_liggghts_skin.txt")
    if skin.shape != a.shape:
        return "no spread for this cut"
    ok = (abs(b[:, 2] - a[:, 2]) <= allowed(a, skin)).all()
    return "yes" if ok else "kinetic energy outside LIGGGHTS' spread"


def warm_cache(scratch):
    """One small pyliggghts run, so that the timings are of warm starts (the kernels cached)."""
    tut = BY_NAME["mesh_tet"]
    engine_run(tut, "pyliggghts", scratch, False)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("names", nargs="*", help="tutorials (default: all)")
    p.add_argument("--full", action="store_true", help="run the whole decks, not the tests' cut")
    args = p.parse_args(argv)
    tuts = [BY_NAME[n] for n in args.names] if args.names else list(TUTORIALS)
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        scratch = Path(tmp)
        warm_cache(scratch)
        for tut in tuts:
            ref = engine_run(tut, "liggghts", scratch, args.full)
            ours = engine_run(tut, "pyliggghts", scratch, args.full)
            verdict = judge(tut, ref, ours, args.full)
            atoms = int(ref["rows"][-1, 1]) if ref["rows"] is not None else None
            steps = int(ref["rows"][-1, 0]) if ref["rows"] is not None else None
            rows.append({"name": tut.name, "deck": f"{tut.folder}/{tut.deck}", "steps": steps, "atoms": atoms,
                         "runs": ours["rc"] == 0, "agrees": verdict, "liggghts_s": round(ref["wall"], 2),
                         "pyliggghts_s": round(ours["wall"], 2), "ratio": round(ours["wall"] / ref["wall"], 2)})
            print(f"{tut.name}: {verdict}; LIGGGHTS {ref['wall']:.2f} s, pyliggghts {ours['wall']:.2f} s", flush=True)
            if ours["rc"] != 0:
                print(ours["tail"])
    total_l = sum(r["liggghts_s"] for r in rows)
    total_p = sum(r["pyliggghts_s"] for r in rows)
    meta = {"date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC"),
            "machine": f"{platform.processor() or platform.machine()}, {os.cpu_count()} cores",
            "load_average": " ".join(f"{x:.1f}" for x in os.getloadavg()), "full": args.full,
            "total_liggghts_s": round(total_l, 2), "total_pyliggghts_s": round(total_p, 2),
            "total_ratio": round(total_p / total_l, 2) if total_l else None}
    RESULTS_JSON.write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    RESULTS_MD.write_text(render(meta, rows))
    print(f"total: LIGGGHTS {total_l:.1f} s, pyliggghts {total_p:.1f} s, ratio {meta['total_ratio']}")


def render(meta, rows):
    cut = "whole decks" if meta["full"] else "cut at the tests' step"
    lines = [f"# The LIGGGHTS tutorials, {cut}", "",
             f"`python benchmarks/tutorials.py{' --full' if meta['full'] else ''}`, {meta['date']}, "
             f"{meta['machine']}, load average {meta['load_average']} at the end; warm numba cache; "
             "wall times of whole processes, one run each, LIGGGHTS then pyliggghts.", "",
             "| tutorial | deck | steps | atoms | runs | agrees | LIGGGHTS s | pyliggghts s | ratio |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['name']} | `{r['deck']}` | {r['steps']} | {r['atoms']} | {'yes' if r['runs'] else 'no'} | "
                     f"{r['agrees']} | {r['liggghts_s']} | {r['pyliggghts_s']} | {r['ratio']} |")
    lines += ["", f"Total: LIGGGHTS {meta['total_liggghts_s']} s, pyliggghts {meta['total_pyliggghts_s']} s, "
              f"ratio **{meta['total_ratio']}** (target ≤ 1.0)."]
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
