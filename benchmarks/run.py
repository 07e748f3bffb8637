"""LIGGGHTS and pyliggghts side by side on the same decks, in the same run, on the same machine.

    python benchmarks/run.py [scene ...] [--repeats 3] [--quick] [--with-multicontact]

Each scene is run by both engines alternately (LIGGGHTS, pyliggghts, LIGGGHTS, ...), each run a
whole process in a fresh copy of the scene's folder.  Per run: wall time of the process, CPU time
and peak resident memory of the child (``os.wait4``), the loop times the engine logs.  A speed is
reported only after the run's final state has been checked against the LIGGGHTS run of the same
repeat; a run that disagrees marks its row FAILED.  The table goes to ``benchmarks/RESULTS.md``,
the cost per particle-step of the box scenes against N to ``benchmarks/scaling.png``.

Scenes: box_1000 box_10000 box_100000 mesh_box hydrogel_default startup, and
hydrogel_multicontact with --with-multicontact.  ``box_<N>`` works for any N (made on demand).
--quick: box_1000 box_10000 startup (warm only), one repeat, no two-process runs, written to
RESULTS-quick.md and scaling-quick.png so that the committed full table stays.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import re
import shlex
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))
import make_scenes  # noqa: E402

RESULTS = HERE / "RESULTS.md"
PLOT = HERE / "scaling.png"
LOG = "log.bench"
SCREEN = "screen.bench"
LOOP_RE = re.compile(r"Loop time of (\S+) on (\d+) procs for (\d+) steps with (\d+) atoms")
COMPILE_RE = re.compile(r"compil", re.IGNORECASE)
TIME = "/usr/bin/time" if os.access("/usr/bin/time", os.X_OK) else None
IMPORT_ROOT = [ROOT]  # where the pyliggghts runs import pyliggghts from (--pyliggghts-path)


# ---- engines ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Engine:
    """One way of running a deck: an argv prefix taking LIGGGHTS' flags, and its environment."""

    key: str  # liggghts, liggghts_np2, pyliggghts, pyliggghts_t2
    label: str
    argv: tuple[str, ...]
    env: tuple[tuple[str, str], ...] = ()
    procs: int = 1
    is_reference: bool = False

    def command(self, deck: str, variables=()) -> list[str]:
        argv = [*self.argv, "-in", deck, "-echo", "none", "-log", LOG]
        for name, value in variables:
            argv += ["-var", name, str(value)]
        return argv


def make_engines(liggghts: str | None, pyliggghts: str | None, mpirun: str | None) -> dict[str, Engine]:
    single = (("OMP_NUM_THREADS", "1"),)
    lig = tuple(shlex.split(liggghts)) if liggghts else ("liggghts",)
    if pyliggghts:
        py = tuple(shlex.split(pyliggghts))
    else:
        py = (sys.executable, "-m", "pyliggghts")
    engines = {
        "liggghts": Engine("liggghts", "LIGGGHTS, 1 process", lig, single, 1, True),
        "pyliggghts": Engine("pyliggghts", "pyliggghts, 1 thread", py, single + (("NUMBA_NUM_THREADS", "1"),)),
        "pyliggghts_t2": Engine("pyliggghts_t2", "pyliggghts, NUMBA_NUM_THREADS=2", py,
                                single + (("NUMBA_NUM_THREADS", "2"),), 2),
    }
    mpi = shlex.split(mpirun) if mpirun else ["mpirun"]
    if shutil.which(mpi[0]):
        # Open MPI refuses to start as root without these; other MPIs ignore them
        root_ok = (("OMPI_ALLOW_RUN_AS_ROOT", "1"), ("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1"),
                   # a rank waiting for the other yields its core: busy polling on a shared two-core
                   # machine made mpirun -np 2 twice as slow as one process
                   ("OMPI_MCA_mpi_yield_when_idle", "1"))
        engines["liggghts_np2"] = Engine("liggghts_np2", "LIGGGHTS, mpirun -np 2",
                                         (*mpi, "-np", "2", *lig), single + root_ok, 2, True)
    return engines


# ---- scenes and their state checks --------------------------------------------------------------

@dataclass
class Check:
    ok: bool
    detail: str


def read_log(path: Path):
    """Thermo blocks ([(columns, rows)]) and loop lines [(time, procs, steps, atoms)] of a log."""
    blocks, loops = [], []
    cols, rows = None, []
    text = path.read_text(errors="replace") if path.is_file() else ""
    for line in text.splitlines():
        m = LOOP_RE.search(line)
        if m:
            loops.append((float(m.group(1)), int(m.group(2)), int(m.group(3)), int(m.group(4))))
        words = line.split()
        if words and words[0] == "Step":
            cols, rows = words, []
            blocks.append((cols, rows))
            continue
        if cols is not None:
            try:
                vals = [float(w) for w in words]
            except ValueError:
                cols = None
                continue
            if len(vals) == len(cols):
                rows.append(vals)
            else:
                cols = None
    return [(c, np.array(r).reshape(-1, len(c))) for c, r in blocks], loops


def thermo_series(path: Path, column: str):
    """(steps, values) of a thermo column over all runs, the repeated first row of a run dropped."""
    steps, vals = [], []
    for cols, rows in read_log(path)[0]:
        if column not in cols:
            continue
        for row in rows:
            s = int(row[0])
            if steps and s == steps[-1]:
                continue
            steps.append(s)
            vals.append(row[cols.index(column)])
    return np.array(steps), np.array(vals)


def read_last_frame(path: Path):
    """The last frame of a LIGGGHTS text dump: (columns, array sorted by id)."""
    lines = path.read_text().splitlines()
    k = max(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    arr = np.loadtxt(lines[k + 1:], ndmin=2)  # the last frame runs to the end of the file
    return cols, arr[np.argsort(arr[:, cols.index("id")])]


@dataclass
class SettleCheck:
    """Settling spheres: the kinetic energy at every thermo step within ``ke_tol`` of LIGGGHTS' peak
    kinetic energy, and the final mean height within ``z_tol`` of LIGGGHTS' (atom count equal)."""

    dump: str = "post/final.dump"
    ke_tol: float = 0.05
    z_tol: float = 0.02

    def describe(self) -> str:
        return f"KE(t) within {self.ke_tol:.0%} of peak KE, final mean z within {self.z_tol:.0%}"

    def __call__(self, ref: Path, test: Path) -> Check:
        s_ref, ke_ref = thermo_series(ref / LOG, "KinEng")
        s_test, ke_test = thermo_series(test / LOG, "KinEng")
        if len(s_ref) == 0 or not np.array_equal(s_ref, s_test):
            return Check(False, f"thermo steps differ ({len(s_ref)} vs {len(s_test)} rows)")
        peak = float(np.max(np.abs(ke_ref))) or 1.0
        dke = float(np.max(np.abs(ke_test - ke_ref))) / peak
        try:
            cols, a = read_last_frame(ref / self.dump)
            cols_t, b = read_last_frame(test / self.dump)
        except (OSError, ValueError) as exc:
            return Check(False, f"final dump unreadable: {exc}")
        if a.shape[0] != b.shape[0] or not np.array_equal(a[:, cols.index("id")], b[:, cols_t.index("id")]):
            return Check(False, f"atoms differ: {a.shape[0]} vs {b.shape[0]}")
        xyz = [cols.index(c) for c in "xyz"]
        xyz_t = [cols_t.index(c) for c in "xyz"]
        zr, zt = a[:, xyz[2]].mean(), b[:, xyz_t[2]].mean()
        dz = abs(zt - zr) / abs(zr)
        dx = float(np.max(np.abs(a[:, xyz] - b[:, xyz_t])))
        ok = dke <= self.ke_tol and dz <= self.z_tol
        return Check(ok, f"max dKE {dke:.1e} of peak, mean z {zt:.6g} vs {zr:.6g} ({dz:.1e}), "
                         f"max per-atom dx {dx:.1e} m")


@dataclass
class PistonForceCheck:
    """The hydrogel piston force (column 4 of the ave/time file): same steps, RMS difference in each
    30 000-step phase within the bars (three times LIGGGHTS' own spread when only its skin changes)."""

    file: str
    bars: tuple[float, ...]
    phase: int = 30000

    def describe(self) -> str:
        return "piston force RMS per phase within " + ", ".join(f"{b:g}" for b in self.bars) + " N"

    def __call__(self, ref: Path, test: Path) -> Check:
        try:
            a = np.loadtxt(ref / self.file, ndmin=2)
            b = np.loadtxt(test / self.file, ndmin=2)
        except (OSError, ValueError) as exc:
            return Check(False, f"piston force file unreadable: {exc}")
        if a.shape != b.shape or not np.array_equal(a[:, 0], b[:, 0]):
            return Check(False, f"piston force rows differ: {a.shape} vs {b.shape}")
        parts, ok = [], True
        for k, bar in enumerate(self.bars):
            m = (a[:, 0] > k * self.phase) & (a[:, 0] <= (k + 1) * self.phase)
            if not m.any():
                continue
            rms = float(np.sqrt(np.mean((a[m, 3] - b[m, 3]) ** 2)))
            ok &= rms <= bar
            parts.append(f"{rms:.1e}")
        return Check(ok, "RMS per phase " + " / ".join(parts) + " N")


@dataclass
class ThermoCheck:
    """Every thermo value within ``rtol`` of LIGGGHTS' (relative to the column's largest value)."""

    rtol: float = 1e-6

    def describe(self) -> str:
        return f"thermo values within {self.rtol:g} of each column's largest"

    def __call__(self, ref: Path, test: Path) -> Check:
        br, _ = read_log(ref / LOG)
        bt, _ = read_log(test / LOG)
        if len(br) != len(bt) or not br:
            return Check(False, f"thermo blocks differ: {len(br)} vs {len(bt)}")
        worst = 0.0
        for (cr, rr), (ct, rt) in zip(br, bt, strict=True):
            if cr != ct or rr.shape != rt.shape:
                return Check(False, "thermo columns or rows differ")
            scale = np.maximum(np.abs(rr).max(axis=0), 1e-300)
            worst = max(worst, float((np.abs(rr - rt) / scale).max(initial=0.0)))
        return Check(worst <= self.rtol, f"largest thermo difference {worst:.1e} of column max")


@dataclass
class Scene:
    name: str
    deck: str
    source: Path  # folder copied for each run
    check: object
    target: float  # pyliggghts wall / LIGGGHTS wall, at most
    natoms_hint: int = 0
    two_process: bool = False  # also mpirun -np 2 against pyliggghts with two threads
    target_2: float = 1.0 / 1.5
    kind: str = "throughput"  # or "startup"
    variables: tuple = ()
    timeout: float = 3600.0


MULTICONTACT_BARS = (1.0e-1, 8.1e-2, 2.5e-1, 3.8e-1)  # 3x LIGGGHTS' largest spread over skins 0.0041, 0.002, 0.006
DEFAULT_BARS = (3e-6, 1e-5, 3e-3, 3e-3)


def scene(name: str, scene_root: Path, steps: int | None = None) -> Scene:
    variables = (("nsteps", steps),) if steps else ()
    if name.startswith("box_"):
        n = int(name[4:])
        return Scene(name, "in.box", _made(name, scene_root), SettleCheck(), 1.0, n, two_process=True,
                     variables=variables)
    if name == "mesh_box":
        return Scene(name, "in.mesh_box", _made(name, scene_root), SettleCheck(), 1.0,
                     make_scenes.MESH_BOX_N, variables=variables)
    if name == "hydrogel_default":
        return Scene(name, "in.hydrogel_default", make_scenes.HYDROGEL,
                     PistonForceCheck("post/piston_force_default.txt", DEFAULT_BARS), 0.7, 514)
    if name == "hydrogel_multicontact":
        return Scene(name, "in.hydrogel_multicontact", make_scenes.HYDROGEL,
                     PistonForceCheck("post/piston_force_multicontact.txt", MULTICONTACT_BARS), 0.1, 514,
                     timeout=4 * 3600.0)
    if name == "startup":
        return Scene(name, "in.startup", _made(name, scene_root), ThermoCheck(), 0.0, 514, kind="startup")
    raise SystemExit(f"run.py: unknown scene {name!r}")


def _made(name: str, scene_root: Path) -> Path:
    d = scene_root / name
    deck = {"mesh_box": "in.mesh_box", "startup": "in.startup"}.get(name, "in.box")
    # a fresh clone holds the decks but not the generated data beside them (benchmarks/.gitignore)
    if not (d / deck).is_file() or not any(d.glob("data*")):
        make_scenes.make(name, scene_root)
    return d


# ---- one run ------------------------------------------------------------------------------------

@dataclass
class Run:
    engine: str
    wall: float
    cpu: float
    maxrss_kb: int
    rc: int
    loops: list
    workdir: Path
    timed_out: bool = False
    screen: str = ""

    @property
    def loop_time(self) -> float:
        return sum(t for t, _, _, _ in self.loops)

    @property
    def particle_steps(self) -> int:
        return sum(s * n for _, _, s, n in self.loops)

    def error(self) -> str:
        if self.rc < 0:
            try:
                name = signal.Signals(-self.rc).name
            except ValueError:
                name = str(-self.rc)
            return f"killed by signal {-self.rc} ({name})"
        lines = [ln.strip() for ln in self.screen.splitlines() if ln.strip()]
        lines = [ln for ln in lines if ln.strip("-= ")]
        errs = [ln for ln in lines if ln.startswith("ERROR") or "Error" in ln]
        return (errs or lines or ["(no output)"])[-1][:200]


def copy_scene(src: Path, dest: Path) -> None:
    def ignore(folder, names):
        skip = {n for n in names if n.startswith("log.") or n in ("__pycache__",)}
        if Path(folder).name == "post":
            skip |= {n for n in names if n != ".gitkeep"}
        return skip

    shutil.copytree(src, dest, ignore=ignore)
    (dest / "post").mkdir(exist_ok=True)


def run_process(argv, cwd: Path, env: dict, timeout: float):
    """Run argv to its end: (wall s, cpu s, peak RSS kB, exit status, timed out, screen text)."""
    screen_path = cwd / SCREEN
    rss_path = cwd / "rss.bench"
    if TIME:
        # GNU time reports its child's own peak RSS; os.wait4 on our child would also count this
        # Python process's memory, which the child holds between fork and exec
        argv = [TIME, "-f", "%M", "-o", str(rss_path), *argv]
    with open(screen_path, "wb") as out:
        t0 = time.perf_counter()
        proc = subprocess.Popen(argv, cwd=cwd, env=env, stdout=out, stderr=subprocess.STDOUT,
                                stdin=subprocess.DEVNULL, start_new_session=True)
        killed = threading.Event()

        def kill():
            killed.set()
            try:
                os.killpg(proc.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass

        timer = threading.Timer(timeout, kill)
        timer.start()
        try:
            # wait4 gives this child's own rusage: a RUSAGE_CHILDREN max would mix all children
            _, status, usage = os.wait4(proc.pid, 0)
        finally:
            timer.cancel()
        wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    cpu = usage.ru_utime + usage.ru_stime
    rss = int(usage.ru_maxrss)
    if TIME:
        try:
            text = rss_path.read_text()
            rss = int(text.split()[-1])
        except (OSError, ValueError, IndexError):
            text, rss = "", -1
        m = re.search(r"terminated by signal (\d+)", text)
        if m:  # GNU time exits 128 + signal; say which signal
            proc.returncode = -int(m.group(1))
    return wall, cpu, rss, proc.returncode, killed.is_set(), screen_path.read_text(errors="replace")


def run_engine(engine: Engine, sc: Scene, scratch: Path, tag: str, deck: str | None = None,
               extra_env: dict | None = None, variables=None) -> Run:
    work = scratch / f"{sc.name}.{engine.key}.{tag}"
    if work.exists():
        shutil.rmtree(work)
    copy_scene(sc.source, work)
    env = dict(os.environ)
    env["PYTHONPATH"] = str(IMPORT_ROOT[0]) + (os.pathsep + env["PYTHONPATH"] if env.get("PYTHONPATH") else "")
    env.update(dict(engine.env))
    env.update(extra_env or {})
    argv = engine.command(deck or sc.deck, sc.variables if variables is None else variables)
    wall, cpu, rss, rc, timed_out, screen = run_process(argv, work, env, sc.timeout)
    _, loops = read_log(work / LOG)
    return Run(engine.key, wall, cpu, rss, rc, loops, work, timed_out, screen)


def warmup(engine: Engine, sc: Scene, scratch: Path, extra_env=None) -> Run:
    """An untimed short run so that numba's cache is filled before the timed runs."""
    work_deck = "in.bench_warmup"
    src = (sc.source / sc.deck).read_text()
    short = re.sub(r"(?m)^(\s*run\s+)\S+", r"\g<1>200", src)
    tmp = scratch / f"{sc.name}.warmup-src"
    if tmp.exists():
        shutil.rmtree(tmp)
    copy_scene(sc.source, tmp)
    (tmp / work_deck).write_text(short)
    wsc = Scene(sc.name, work_deck, tmp, sc.check, sc.target, timeout=sc.timeout)
    r = run_engine(engine, wsc, scratch, "warmup", extra_env=extra_env, variables=())
    shutil.rmtree(tmp, ignore_errors=True)
    return r


# ---- the benchmark ------------------------------------------------------------------------------

@dataclass
class SceneResult:
    scene: Scene
    runs: dict = field(default_factory=dict)  # engine key -> [Run]
    checks: dict = field(default_factory=dict)  # engine key -> [Check]
    notes: list = field(default_factory=list)
    startup: dict = field(default_factory=dict)


def checked(sc: Scene, ref: Run, test: Run) -> Check:
    if test.timed_out:
        return Check(False, f"timed out after {sc.timeout:.0f} s")
    if test.rc != 0:
        return Check(False, f"exit status {test.rc}: {test.error()}")
    if ref.rc != 0:
        return Check(False, f"LIGGGHTS failed (exit {ref.rc}): {ref.error()}")
    steps_ref = [(s, n) for _, _, s, n in ref.loops]
    steps_test = [(s, n) for _, _, s, n in test.loops]
    if steps_ref != steps_test:
        return Check(False, f"runs differ: steps/atoms {steps_test[:4]} vs LIGGGHTS {steps_ref[:4]}")
    return sc.check(ref.workdir, test.workdir)


def bench_scene(sc: Scene, engines: dict, repeats: int, scratch: Path, two_process: bool, do_warmup: bool,
                keep: bool, say) -> SceneResult:
    res = SceneResult(sc)
    order = ["liggghts", "pyliggghts"]
    if two_process and sc.two_process:
        if "liggghts_np2" in engines:
            order += ["liggghts_np2", "pyliggghts_t2"]
        else:
            res.notes.append("mpirun not found: no two-process LIGGGHTS runs")
    if do_warmup:
        w = warmup(engines["pyliggghts"], sc, scratch)
        say(f"  warm-up pyliggghts: {w.wall:.1f} s" + ("" if w.rc == 0 else f" (exit {w.rc}: {w.error()})"))
        shutil.rmtree(w.workdir, ignore_errors=True)
    for rep in range(repeats):
        ref = None
        for key in order:
            r = run_engine(engines[key], sc, scratch, f"r{rep}")
            res.runs.setdefault(key, []).append(r)
            if key == "liggghts":
                ref = r
                c = Check(r.rc == 0 and not r.timed_out, "reference" if r.rc == 0 else f"failed: {r.error()}")
            else:
                c = checked(sc, ref, r)
            res.checks.setdefault(key, []).append(c)
            say(f"  {sc.name} #{rep + 1} {engines[key].label}: {r.wall:.2f} s wall, {r.cpu:.2f} s CPU, "
                f"{r.maxrss_kb / 1024:.0f} MB" + ("" if key == "liggghts" else f"; {'OK' if c.ok else 'FAILED'}"
                                                     f" ({c.detail})"))
            if key != "liggghts" and not keep:
                shutil.rmtree(r.workdir, ignore_errors=True)
        if not keep and ref is not None:
            shutil.rmtree(ref.workdir, ignore_errors=True)
    return res


def bench_startup(sc: Scene, engines: dict, repeats: int, scratch: Path, cold: bool, keep: bool, say) -> SceneResult:
    """Time to the first steps of the hydrogel deck: a cold numba cache once (does the engine say it
    is compiling?), then the same cache again ``repeats`` times, LIGGGHTS alternating."""
    res = SceneResult(sc)
    cache = Path(tempfile.mkdtemp(prefix="numba-cache-", dir=scratch))
    env = {"NUMBA_CACHE_DIR": str(cache)}
    py = engines["pyliggghts"]
    if cold:
        r = run_engine(py, sc, scratch, "cold", extra_env=env)
        said = [ln.strip() for ln in r.screen.splitlines() if COMPILE_RE.search(ln)]
        res.startup["cold"] = r
        res.startup["compile_message"] = said[0] if said else None
        say(f"  startup cold cache: {r.wall:.1f} s; compiling message: {said[0] if said else 'none'}")
        if not keep:
            shutil.rmtree(r.workdir, ignore_errors=True)
    else:
        w = run_engine(py, sc, scratch, "warmup", extra_env=env)
        shutil.rmtree(w.workdir, ignore_errors=True)
    for rep in range(repeats):
        ref = run_engine(engines["liggghts"], sc, scratch, f"r{rep}")
        res.runs.setdefault("liggghts", []).append(ref)
        res.checks.setdefault("liggghts", []).append(Check(ref.rc == 0, "reference"))
        r = run_engine(py, sc, scratch, f"r{rep}", extra_env=env)
        res.runs.setdefault("pyliggghts", []).append(r)
        c = checked(sc, ref, r)
        res.checks.setdefault("pyliggghts", []).append(c)
        say(f"  startup #{rep + 1}: LIGGGHTS {ref.wall:.2f} s, pyliggghts (warm cache) {r.wall:.2f} s; "
            f"{'OK' if c.ok else 'FAILED'} ({c.detail})")
        if not keep:
            shutil.rmtree(ref.workdir, ignore_errors=True)
            shutil.rmtree(r.workdir, ignore_errors=True)
    shutil.rmtree(cache, ignore_errors=True)
    return res


# ---- report -------------------------------------------------------------------------------------

def _median(runs, attr):
    vals = [getattr(r, attr) for r in runs if r.rc == 0 and not r.timed_out]
    return statistics.median(vals) if vals else float("nan")


def _sh(cmd: str) -> str:
    try:
        return subprocess.run(cmd, shell=True, capture_output=True, text=True, timeout=30).stdout.strip()
    except (OSError, subprocess.SubprocessError):
        return ""


def machine_info() -> dict:
    info = {}
    lscpu = _sh("lscpu")
    m = re.search(r"Model name:\s*(.+)", lscpu)
    info["cpu"] = m.group(1).strip() if m else platform.processor()
    info["cores"] = os.cpu_count()
    try:
        kb = int(re.search(r"MemTotal:\s+(\d+)", Path("/proc/meminfo").read_text()).group(1))
        info["memory"] = f"{kb / 1024 / 1024:.1f} GiB"
    except (OSError, AttributeError):
        info["memory"] = "?"
    return info


def versions(engines: dict) -> dict:
    v = {"python": platform.python_version()}
    for mod in ("pyliggghts", "numba", "numpy"):
        try:
            v[mod] = __import__(mod).__version__
        except Exception:  # noqa: BLE001 - a version is only reported
            v[mod] = "?"
    v["liggghts"] = _sh("dpkg-query -W -f '${Version}' liggghts") or "?"
    stamp = Path(IMPORT_ROOT[0]) / "COMMIT"
    if Path(IMPORT_ROOT[0]) != ROOT:
        # a frozen copy, so that commits landing during a long run do not change the engine under it
        v["git"] = (stamp.read_text().strip() if stamp.is_file() else "?") + ", run from a snapshot of it"
        return v
    v["git"] = _sh(f"git -C {shlex.quote(str(ROOT))} rev-parse --short HEAD")
    dirty = _sh(f"git -C {shlex.quote(str(ROOT))} status --porcelain --untracked-files=no -- pyliggghts")
    if dirty:
        v["git"] += " (pyliggghts/ has uncommitted changes)"
    return v


def load_average() -> str:
    try:
        return " ".join(Path("/proc/loadavg").read_text().split()[:3])
    except OSError:
        return "?"


def _fmt_rate(x: float) -> str:
    if not np.isfinite(x):
        return "—"
    return f"{x / 1e6:.2f} M" if x >= 1e6 else f"{x / 1e3:.0f} k"


def _fmt(x: float, nd: int = 2) -> str:
    return "—" if not np.isfinite(x) else f"{x:.{nd}f}"


ENGINE_LABEL = {
    "liggghts": "LIGGGHTS, 1 process",
    "pyliggghts": "pyliggghts, 1 thread",
    "liggghts_np2": "LIGGGHTS, mpirun -np 2",
    "pyliggghts_t2": "pyliggghts, NUMBA_NUM_THREADS=2 ¹",
}
PAIRS = (("pyliggghts", "liggghts"), ("pyliggghts_t2", "liggghts_np2"))


def table_rows(results: list[SceneResult]):
    """Rows of the main table as dicts (also what the tests read)."""
    rows = []
    for res in results:
        sc = res.scene
        if sc.kind != "throughput":
            continue
        ref_runs = res.runs.get("liggghts", [])
        psteps = ref_runs[0].particle_steps if ref_runs else 0
        steps = sum(s for _, _, s, _ in ref_runs[0].loops) if ref_runs else 0
        for key in ("liggghts", "pyliggghts", "liggghts_np2", "pyliggghts_t2"):
            runs = res.runs.get(key)
            if not runs:
                continue
            wall, cpu, loop = _median(runs, "wall"), _median(runs, "cpu"), _median(runs, "loop_time")
            checks = res.checks.get(key, [])
            ok = all(c.ok for c in checks)
            row = dict(scene=sc.name, natoms=ref_runs[0].loops[-1][3] if ref_runs and ref_runs[0].loops else
                       sc.natoms_hint, steps=steps, engine=key, label=ENGINE_LABEL[key], repeats=len(runs),
                       wall=wall, wall_min=min(r.wall for r in runs), wall_max=max(r.wall for r in runs),
                       cpu=cpu, loop=loop, rate=psteps / wall if wall > 0 else float("nan"),
                       loop_rate=psteps / loop if loop > 0 else float("nan"),
                       rss_mb=max(r.maxrss_kb for r in runs) / 1024.0, ok=ok,
                       check="reference" if key == "liggghts" else ("OK" if ok else "FAILED"),
                       detail=(checks[-1].detail if ok else next(c.detail for c in checks if not c.ok))
                       if checks else "", ratio=None, loop_ratio=None, cpu_ratio=None, target=None)
            for test, ref in PAIRS:
                if key == test and res.runs.get(ref):
                    rwall, rloop = _median(res.runs[ref], "wall"), _median(res.runs[ref], "loop_time")
                    rcpu = _median(res.runs[ref], "cpu")
                    row["ratio"] = wall / rwall if rwall > 0 else float("nan")
                    row["cpu_ratio"] = cpu / rcpu if rcpu > 0 else float("nan")
                    row["loop_ratio"] = loop / rloop if rloop > 0 else float("nan")
                    row["target"] = sc.target if test == "pyliggghts" else sc.target_2
                    row["vs"] = ref
            if key == "liggghts_np2" and res.runs.get("liggghts"):
                row["check"] = "OK" if ok else "FAILED"  # LIGGGHTS against itself: the tolerance's floor
            rows.append(row)
    return rows


def _public_argv(argv):
    """The command line as RESULTS.md shows it: folders of this machine left out (an absolute
    --results or --plot path is one too)."""
    out = []
    for k, word in enumerate(argv):
        prev = argv[k - 1] if k else ""
        machine = prev in ("--pyliggghts-path", "--scratch", "--scene-root") or (
            prev in ("--results", "--plot") and Path(word).is_absolute())
        out.append("DIR" if machine else word)
    return out


def write_results(path: Path, results: list[SceneResult], args, info: dict, vers: dict, load_start: str,
                  load_end: str, started: str, plot_written: bool, plot_path: Path) -> list[dict]:
    rows = table_rows(results)
    out = [
        "# Benchmarks: pyliggghts against LIGGGHTS, side by side",
        "",
        f"Written by `python benchmarks/run.py {' '.join(_public_argv(args.argv))}` on {started}"
        + (" (quick run: one repeat, a subset of the scenes)" if args.quick else "") + ".",
        "",
        f"- Machine: {info['cpu']}, {info['cores']} cores, {info['memory']}; {platform.system()} "
        f"{platform.release()}",
        f"- Load average (1, 5, 15 min) at start: {load_start}; at end: {load_end}."
        " The machine is shared: wall times carry that noise; CPU times are the child's own.",
        f"- Versions: pyliggghts {vers['pyliggghts']} (commit {vers['git']}), numba {vers['numba']}, "
        f"numpy {vers['numpy']}, Python {vers['python']}; LIGGGHTS 3.8.0 (Debian package {vers['liggghts']})",
        f"- Each engine run as a whole process in a fresh copy of the scene, alternately, "
        f"{args.repeats} time(s); the table gives medians. "
        + ("pyliggghts was not run before the timed runs (--no-warmup): its numba cache was as the run found it."
           if args.no_warmup else "pyliggghts ran once untimed before (warm numba cache)."),
        "",
        "Wall = whole process (start-up, reading, writing included); CPU = the child's user + system time "
        "(all ranks of an mpirun); loop = the engine's own `Loop time` lines summed; particle-steps/s = "
        "atoms × steps / wall; ratio = pyliggghts wall / LIGGGHTS wall, with the ratios of CPU and loop "
        "times in brackets; a target is met when the wall ratio is at most the target. On a loaded "
        "machine each process gets a share of a core, so the wall times run above the CPU times.",
        "",
        "| scene | atoms | steps | engine | wall s (min–max) | CPU s | loop s | particle-steps/s | "
        "peak RSS MB | ratio | target | state check |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        if r["ratio"] is not None:
            met = "met" if r["ok"] and r["ratio"] <= r["target"] else "not met"
            if not r["ok"]:
                met = "FAILED"
            ratio = f"{_fmt(r['ratio'])} (CPU {_fmt(r['cpu_ratio'])}, loop {_fmt(r['loop_ratio'])})"
            target = f"≤ {r['target']:.2f}: {met}"
        else:
            ratio, target = "", ""
        check = r["check"] + ("" if r["check"] == "reference" else f": {r['detail']}".replace("|", "/"))
        wall = f"{_fmt(r['wall'])} ({_fmt(r['wall_min'])}–{_fmt(r['wall_max'])})" if r["repeats"] > 1 \
            else _fmt(r["wall"])
        out.append(f"| {r['scene']} | {r['natoms']} | {r['steps']} | {r['label']} | {wall} | {_fmt(r['cpu'])} | "
                   f"{_fmt(r['loop'])} | {_fmt_rate(r['rate'])} | {r['rss_mb']:.0f} | {ratio} | {target} | "
                   f"{check} |")
    t2 = [r for r in rows if r["engine"] == "pyliggghts_t2"]
    if t2:
        use = max(r["cpu"] / r["wall"] for r in t2 if r["wall"] > 0) if any(r["wall"] > 0 for r in t2) else 0.0
        threads = ("it ran on one core (CPU time / wall time at most "
                   f"{use:.2f}): pyliggghts has no thread parallelism for these scenes yet, and the two-core "
                   "target is not yet within reach") if use < 1.2 else \
            f"CPU time / wall time reached {use:.2f}, so a second core did work"
        out += ["", "¹ pyliggghts run with NUMBA_NUM_THREADS=2: " + threads + ". The LIGGGHTS "
                "`mpirun -np 2` row's state check compares it with LIGGGHTS on one process: LIGGGHTS' "
                "own spread, the floor of each tolerance. Peak RSS of an mpirun run is its largest process."]
    one = [r for r in rows if r["engine"] == "pyliggghts" and r["wall"] > 0 and r["cpu"] / r["wall"] > 1.05]
    if one:
        out += ["", "On one thread, pyliggghts' time loop runs on one core; the CPU time of a row above its wall "
                "time (" + ", ".join(f"{r['scene']} {r['cpu'] / r['wall']:.2f}" for r in one) + ") is the dump "
                "writer formatting the deck's dumps on a second thread while the loop goes on."]
    startup = [res for res in results if res.scene.kind == "startup"]
    for res in startup:
        lig, py = res.runs.get("liggghts", []), res.runs.get("pyliggghts", [])
        ok = all(c.ok for c in res.checks.get("pyliggghts", []))
        out += ["", "## Start-up", "",
                "The hydrogel_default deck stopped after step 2 (every style of the deck set up, both dumps "
                "written once): the whole process is the time before the first steps.", "",
                "| engine | numba cache | wall s | CPU s | peak RSS MB | target | state check |",
                "|---|---|---|---|---|---|---|"]
        if lig:
            out.append(f"| LIGGGHTS, 1 process | — | {_fmt(_median(lig, 'wall'))} | {_fmt(_median(lig, 'cpu'))} | "
                       f"{max(r.maxrss_kb for r in lig) / 1024:.0f} | | reference |")
        cold = res.startup.get("cold")
        if cold is not None:
            out.append(f"| pyliggghts | empty (fresh NUMBA_CACHE_DIR) | {_fmt(cold.wall)} | {_fmt(cold.cpu)} | "
                       f"{cold.maxrss_kb / 1024:.0f} | | {'exit 0' if cold.rc == 0 else cold.error()} |")
        if py:
            wall = _median(py, "wall")
            met = ("met" if wall <= 2.0 else "not met") if ok else "FAILED"
            detail = res.checks["pyliggghts"][-1].detail
            out.append(f"| pyliggghts | filled by the run before | {_fmt(wall)} | {_fmt(_median(py, 'cpu'))} | "
                       f"{max(r.maxrss_kb for r in py) / 1024:.0f} | ≤ 2 s: {met} | "
                       f"{'OK' if ok else 'FAILED'}: {detail} |")
        if cold is not None:
            msg = res.startup.get("compile_message")
            out += ["", "Does a first run in a fresh cache say on screen that it is compiling? "
                    + (f"Yes: `{msg}`." if msg else "**No**: the screen shows no line about compiling while "
                       f"the first run spends {cold.wall:.0f} s in it.")]
    notes = [n for res in results for n in res.notes]
    if plot_written:
        out += ["", "## Scaling", "", f"![cost per particle-step against N]({plot_path.name})", "",
                "Cost per particle-step of the box scenes (µs) against the number of spheres: whole process "
                "(solid) and loop time only (dashed)."]
    if notes:
        out += ["", "Notes:", ""] + [f"- {n}" for n in notes]
    path.write_text("\n".join(out) + "\n")
    return rows


def write_plot(path: Path, rows: list[dict]) -> bool:
    boxes = [r for r in rows if r["scene"].startswith("box_") and r["ok"]]
    if len({r["natoms"] for r in boxes}) < 2:
        return False
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        return False
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    styles = {"liggghts": ("C0", "o"), "pyliggghts": ("C3", "s"), "liggghts_np2": ("C2", "^"),
              "pyliggghts_t2": ("C1", "v")}
    for key, (color, marker) in styles.items():
        pts = sorted((r["natoms"], r["wall"], r["loop"], r["natoms"] * r["steps"]) for r in boxes
                     if r["engine"] == key)
        if not pts:
            continue
        n = np.array([p[0] for p in pts], float)
        ps = np.array([p[3] for p in pts], float)
        wall = np.array([p[1] for p in pts]) / ps * 1e6
        loop = np.array([p[2] for p in pts]) / ps * 1e6
        label = ENGINE_LABEL[key].replace(" ¹", "")
        ax.plot(n, wall, color=color, marker=marker, label=f"{label}: whole process")
        ax.plot(n, loop, color=color, marker=marker, ls="--", mfc="none", label=f"{label}: loop")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.yaxis.set_minor_formatter(matplotlib.ticker.FormatStrFormatter("%g"))
    ax.set_xlabel("spheres N (box_N, 2000 steps)")
    ax.set_ylabel("wall time per particle-step (µs)")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


QUICK = ["box_1000", "box_10000", "startup"]
FULL = ["box_1000", "box_10000", "box_100000", "mesh_box", "hydrogel_default", "startup"]


def build_parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="benchmarks/run.py", description=__doc__.split("\n\n")[0])
    ap.add_argument("scenes", nargs="*", help="default: " + " ".join(FULL) + " (--quick: " + " ".join(QUICK) + ")")
    ap.add_argument("--repeats", type=int, default=None, help="runs per engine and scene (default 3; --quick: 1)")
    ap.add_argument("--quick", action="store_true", help="a subset of the scenes, one repeat, no mpirun runs")
    ap.add_argument("--with-multicontact", action="store_true", help="add hydrogel_multicontact (10-20 minutes)")
    ap.add_argument("--two-process", dest="two_process", action="store_true", default=None,
                    help="also mpirun -np 2 LIGGGHTS against pyliggghts with two threads (default unless --quick)")
    ap.add_argument("--no-two-process", dest="two_process", action="store_false")
    ap.add_argument("--cold", dest="cold", action="store_true", default=None,
                    help="time a first start-up in an empty numba cache (default unless --quick)")
    ap.add_argument("--no-cold", dest="cold", action="store_false")
    ap.add_argument("--steps", type=int, help="shorten the box and mesh scenes to this many steps (smoke tests)")
    ap.add_argument("--liggghts", help="reference command (default: liggghts)")
    ap.add_argument("--pyliggghts", help="pyliggghts command (default: this Python -m pyliggghts)")
    ap.add_argument("--mpirun", help="mpirun command (default: mpirun)")
    ap.add_argument("--pyliggghts-path", type=Path,
                    help="import pyliggghts from this folder (e.g. a `git archive` snapshot with a COMMIT file)")
    ap.add_argument("--results", type=Path, help="default: benchmarks/RESULTS.md (--quick: RESULTS-quick.md)")
    ap.add_argument("--plot", type=Path, help="default: benchmarks/scaling.png (--quick: scaling-quick.png)")
    ap.add_argument("--scene-root", type=Path, default=make_scenes.SCENES, help="where generated scenes live")
    ap.add_argument("--scratch", type=Path, help="folder for the runs' copies (default: a temporary one)")
    ap.add_argument("--keep", action="store_true", help="keep the runs' folders")
    ap.add_argument("--no-warmup", action="store_true",
                    help="no untimed pyliggghts run before the timed ones (its numba cache as found)")
    return ap


def main(argv=None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = build_parser().parse_args(argv)
    args.argv = argv
    names = args.scenes or (QUICK if args.quick else FULL)
    if args.with_multicontact and "hydrogel_multicontact" not in names:
        names = [*names, "hydrogel_multicontact"]
    if args.repeats is None:
        args.repeats = 1 if args.quick else 3
    # a routine quick run leaves the committed full table alone
    if args.results is None:
        args.results = RESULTS.with_name("RESULTS-quick.md") if args.quick else RESULTS
    if args.plot is None:
        args.plot = PLOT.with_name("scaling-quick.png") if args.quick else PLOT
    two_process = (not args.quick) if args.two_process is None else args.two_process
    cold = (not args.quick) if args.cold is None else args.cold
    if args.pyliggghts_path:
        IMPORT_ROOT[0] = args.pyliggghts_path.resolve()
    engines = make_engines(args.liggghts, args.pyliggghts, args.mpirun)
    if not shutil.which(engines["liggghts"].argv[0]):
        print(f"ERROR: LIGGGHTS not found: {engines['liggghts'].argv[0]}", file=sys.stderr)
        return 2
    scenes = [scene(n, args.scene_root, args.steps) for n in names]
    started = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    load_start = load_average()
    info, vers = machine_info(), versions(engines)
    scratch = args.scratch or Path(tempfile.mkdtemp(prefix="pyliggghts-bench-"))
    scratch.mkdir(parents=True, exist_ok=True)

    def say(text):
        print(text, flush=True)

    say(f"benchmarks: {' '.join(names)}; {args.repeats} repeat(s); load {load_start}")
    results = []
    try:
        for sc in scenes:
            say(f"{sc.name}:")
            if sc.kind == "startup":
                results.append(bench_startup(sc, engines, args.repeats, scratch, cold, args.keep, say))
            else:
                results.append(bench_scene(sc, engines, args.repeats, scratch, two_process,
                                           not args.no_warmup, args.keep, say))
            rows = write_results(args.results, results, args, info, vers, load_start, load_average(), started,
                                 False, args.plot)
        plotted = write_plot(args.plot, table_rows(results))
        rows = write_results(args.results, results, args, info, vers, load_start, load_average(), started,
                             plotted, args.plot)
    finally:
        if not args.keep and args.scratch is None:
            shutil.rmtree(scratch, ignore_errors=True)
    say(f"wrote {args.results}" + (f" and {args.plot}" if plotted else ""))
    failed = [r for r in rows if not r["ok"]]
    for r in rows:
        if r["ratio"] is not None:
            say(f"  {r['scene']}: {r['label']} {r['wall']:.2f} s, ratio {r['ratio']:.2f} "
                f"(target {r['target']:.2f}) {r['check']}")
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
