"""Run a deck through the engines for every value of a variation; time and judge every run.

Both engines run in the same session, one after the other, never at the same time: for each
repeat, every value is run by each engine in turn, and the order of the engines alternates from
one repeat to the next, so that a change in the machine's load hits both.  The wall time of a run
is measured around the engine's process (start-up included); the median over the repeats is
charted.  Outputs are judged on the first repeat.
"""

from __future__ import annotations

import math
import os
import platform
import re
import statistics
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path

import numpy as np

from ..crosscheck.engines import CrosscheckError, Engine, RunResult, run_engine
from .failure import Failure, detect_failure
from .quantity import (
    Quantity,
    Series,
    error_of,
    load_measure,
    read_quantity,
    read_reference_file,
    run_measure,
    thermo_rows,
)
from .variation import ChartError, DeckEdit, Variation

__all__ = ["ChartOptions", "make_chart"]

_LOOP = re.compile(r"^Loop time of ([0-9.eE+-]+)", re.M)
_CHECK = re.compile(r"time-step is ([0-9.]+) % of (rayleigh|hertz) time")


@dataclass
class ChartOptions:
    deck: Path
    variation: Variation
    quantities: list[Quantity] = field(default_factory=list)
    measure: str | None = None
    exact: dict[str, float] = field(default_factory=dict)
    reference_file: str | None = None
    reference_dt: float | None = None
    normalize: str = "none"
    scale_steps: bool = True
    scale_vars: tuple[str, ...] = ()
    until: int | None = None
    no_dumps: bool = False
    repeats: int = 1
    timeout: float | None = None
    out: Path = Path("chart")
    engines: list[Engine] = field(default_factory=list)
    vars_: list[tuple[str, str]] = field(default_factory=list)
    ke_limit: float = 10.0
    warmup: bool = True
    check_timestep: int | None = None
    time: str = "wall"  # what the chart's x axis shows: wall or loop
    title: str | None = None
    log: object = print  # progress lines


@dataclass
class _Run:
    engine: str
    value: str
    results: list[RunResult] = field(default_factory=list)
    edit_note: str = ""
    dt: float | None = None
    factor: float = 1.0
    series: dict[str, Series | None] = field(default_factory=dict)
    measured: dict[str, float] = field(default_factory=dict)
    thermo_columns: list[str] = field(default_factory=list)
    thermo: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    check: dict = field(default_factory=dict)

    @property
    def first(self) -> RunResult:
        return self.results[0]


def _safe(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_.+-]", "_", text)


def _loop_seconds(res: RunResult) -> float:
    text = ""
    if res.log is not None and res.log.exists():
        text = res.log.read_text(encoding="utf-8", errors="replace")
    if not text:
        text = res.stdout
    times = [float(m) for m in _LOOP.findall(text)]
    return float(sum(times)) if times else math.nan


def _check_values(stdout: str) -> dict:
    """The largest dt/t_Rayleigh and dt/t_Hertz that fix check/timestep/gran printed."""
    out: dict = {}
    for pct, which in _CHECK.findall(stdout):
        key = f"{which}_percent_max"
        out[key] = max(out.get(key, 0.0), float(pct))
    return out


class _Chart:
    def __init__(self, opts: ChartOptions):
        self.o = opts
        if not opts.engines:
            raise ChartError("no engine to run")
        if opts.repeats < 1:
            raise ChartError("--repeats must be >= 1")
        self.deck = Path(opts.deck)
        if not self.deck.is_file():
            raise ChartError(f"cannot open input script {opts.deck}")
        if not opts.quantities and not opts.measure:
            raise ChartError("nothing to judge: give --quantity FILE:COLUMN or --measure SCRIPT")
        self.measure_fn = load_measure(opts.measure) if opts.measure else None
        self.out = Path(opts.out)
        self.runs: dict[tuple[str, str], _Run] = {}

    # ---- running -------------------------------------------------------------------------------
    def edit_for(self, value: str) -> tuple[DeckEdit, list[tuple[str, str]]]:
        o = self.o
        edit = DeckEdit(o.variation, value, o.scale_steps, o.scale_vars, o.no_dumps, tuple(o.vars_),
                        o.check_timestep)
        extra = edit.command_line_vars(self.deck)
        edit.vars_ = tuple(o.vars_) + tuple(extra)
        return edit, list(o.vars_) + extra

    def run_one(self, engine: Engine, value: str, workdir: Path, until_override: int | None = None):
        edit, vars_ = self.edit_for(value)
        until = self.o.until
        if until_override is not None:
            until = until_override
        elif until is not None:
            # --until counts steps of the deck as written: the same physical time at this dt
            until = max(0, int(math.floor(until * edit.factor_of(self.deck) + 0.5)))
        try:
            res = run_engine(engine, self.deck, workdir, vars=vars_, until=until, timeout=self.o.timeout,
                             exclude=[self.out], edit=edit)
        except CrosscheckError as exc:
            raise ChartError(str(exc)) from None
        return res, edit

    def run_all(self) -> None:
        o = self.o
        values = list(o.variation.values)
        if o.warmup:
            # numba compiles (or loads its cache) on the first start: keep that out of the timings
            for engine in o.engines:
                workdir = self.out / "runs" / "warmup" / engine.name
                res, _ = self.run_one(engine, values[0], workdir, until_override=self._warmup_steps())
                o.log(f"warm-up {engine.name}: {res.wall_seconds:.2f} s"
                      f"{'' if not res.failed else ' (failed: ' + (res.tail(1) or '?') + ')'}")
        for rep in range(o.repeats):
            order = o.engines if rep % 2 == 0 else list(reversed(o.engines))
            for value in values:
                for engine in order:
                    key = (engine.name, value)
                    run = self.runs.setdefault(key, _Run(engine.name, value))
                    workdir = self.out / "runs" / engine.name / f"{o.variation.label}_{_safe(value)}"
                    res, edit = self.run_one(engine, value, workdir)
                    run.results.append(res)
                    status = "ok" if not res.failed else ("timeout" if res.timed_out else f"exit {res.returncode}")
                    o.log(f"{engine.name:>10} {o.variation.label}={value:<10} repeat {rep + 1}/{o.repeats}: "
                          f"{res.wall_seconds:8.2f} s  {status}")
                    if rep == 0:
                        run.edit_note = edit.changes and "; ".join(edit.changes) or "no change"
                        run.dt = edit.run_dt
                        run.factor = edit.factor
                        self.read_outputs(run, res)

    def _warmup_steps(self) -> int:
        return 10

    def read_outputs(self, run: _Run, res: RunResult) -> None:
        dt = run.dt if run.dt is not None else 1.0
        run.thermo_columns, run.thermo = thermo_rows(res.log)
        for q in self.o.quantities:
            run.series[q.name] = read_quantity(q, res.outputs, res.log, dt)
        if self.measure_fn is not None:
            run.measured = run_measure(self.measure_fn, self.o.measure, res.outputs, dt)
        run.check = _check_values(res.stdout)

    # ---- judging -------------------------------------------------------------------------------
    def reference_run(self) -> _Run:
        names = [e.name for e in self.o.engines]
        engine = "liggghts" if "liggghts" in names else names[0]
        return self.runs[(engine, self.o.variation.reference_value())]

    def quantity_names(self) -> list[str]:
        names = [q.name for q in self.o.quantities]
        if self.measure_fn is not None:
            ref = self.reference_run()
            keys = [k for k in ref.measured if k != "__error__"]
            if not keys:
                extra = ref.measured.get("__error__", "it returned no values")
                raise ChartError(f"the measure script failed on the reference run: {extra}")
            names += keys
        return names

    def references(self) -> tuple[dict[str, Series], dict[str, str]]:
        o = self.o
        refs: dict[str, Series] = {}
        sources: dict[str, str] = {}
        ref_run = self.reference_run()
        ref_label = f"{ref_run.engine} at {o.variation.label}={ref_run.value}"
        ref_ok = not ref_run.first.failed
        for name in self.quantity_names():
            if name in o.exact:
                refs[name] = Series(None, np.array([o.exact[name]]))
                sources[name] = f"exact value {o.exact[name]:.15g}"
                continue
            q = next((q for q in o.quantities if q.name == name), None)
            if q is not None and o.reference_file:
                dt = o.reference_dt or self._deck_dt()
                refs[name] = read_reference_file(q, Path(o.reference_file), dt)
                sources[name] = f"file {o.reference_file} (dt {dt:g})"
                continue
            if not ref_ok:
                raise ChartError(f"the reference run ({ref_label}) failed: {ref_run.first.tail(3)}")
            series = ref_run.series.get(name) if q is not None else None
            if q is None:
                value = ref_run.measured.get(name)
                series = None if value is None else Series(None, np.array([value]))
            if series is None:
                raise ChartError(f"the reference run ({ref_label}) wrote no {q.spec if q else name}")
            refs[name] = series
            sources[name] = ref_label
        unknown = set(o.exact) - set(refs)
        if unknown:
            raise ChartError(f"--exact names no quantity: {', '.join(sorted(unknown))} "
                             f"(quantities: {', '.join(refs)})")
        return refs, sources

    def _deck_dt(self) -> float:
        probe = DeckEdit(self.o.variation, self.o.variation.values[0], vars_=tuple(self.o.vars_))
        dt = probe.deck_timestep(self.deck)
        if dt is None:
            raise ChartError("cannot read the deck's timestep: give --reference-dt")
        return dt

    def judge(self) -> dict:
        o = self.o
        refs, sources = self.references()
        ref_run = self.reference_run()
        ke_ref = None
        if "KinEng" in ref_run.thermo_columns and len(ref_run.thermo):
            ke = ref_run.thermo[:, ref_run.thermo_columns.index("KinEng")]
            ke = ke[np.isfinite(ke)]
            ke_ref = float(ke.max()) if ke.size else None
        records = []
        for (engine, value), run in self.runs.items():
            res = run.first
            dt = run.dt if run.dt is not None else 1.0
            series_steps = []
            for name, s in run.series.items():
                if s is not None and not s.scalar:
                    series_steps.append((name, np.rint(s.times / dt), s.values))
                elif s is not None:
                    series_steps.append((name, None, s.values))
            failure = detect_failure(res.returncode, res.timed_out, res.error_lines(), run.thermo_columns,
                                     run.thermo, series_steps, ke_ref, o.ke_limit, o.timeout)
            errors: dict[str, float | None] = {}
            values: dict[str, float | None] = {}
            for name, ref in refs.items():
                test = run.series.get(name)
                if test is None and name in run.measured:
                    test = Series(None, np.array([run.measured[name]]))
                if test is None or failure is not None:
                    errors[name] = None
                    values[name] = None if test is None or not test.scalar else float(test.values[-1])
                    if test is None and failure is None:
                        failure = Failure("no output", None, f"the run wrote no {name}"
                                          + (f" ({run.measured['__error__']})" if "__error__" in run.measured
                                             else ""))
                    continue
                err, covered = error_of(test, ref, o.normalize)
                if covered < 0.99:
                    failure = Failure("incomplete", int(round(test.times[-1] / dt)) if test.times is not None
                                      else None, f"{name} covers {covered:.0%} of the reference's time", after=True)
                    errors[name] = None
                else:
                    errors[name] = err
                values[name] = float(test.values[-1]) if test.scalar else None
            walls = [r.wall_seconds for r in run.results]
            loops = [_loop_seconds(r) for r in run.results]
            last = None
            if len(run.thermo):
                last = int(run.thermo[-1, 0])
            records.append({
                "engine": engine,
                "value": value,
                "reference": run is ref_run,
                "dt": run.dt,
                "steps_factor": run.factor,
                "last_step": last,
                "wall_seconds": walls,
                "wall": statistics.median(walls),
                "loop_seconds": loops,
                "loop": statistics.median(loops) if all(math.isfinite(x) for x in loops) else None,
                "returncode": res.returncode,
                "failure": failure.to_json() if failure else None,
                "errors": errors,
                "values": values,
                "check": run.check,
                "edit": run.edit_note,
                "until": res.until_note,
                "command": _portable(res.command),
            })
        return {
            "refs": refs,
            "sources": sources,
            "records": records,
            "ke_reference_max": ke_ref,
            "liggghts_version": self._liggghts_version(),
        }

    def _liggghts_version(self) -> str | None:
        for (engine, _), run in self.runs.items():
            if engine == "liggghts" and run.results:
                first = run.first.stdout.strip().splitlines()[:1]
                if first:
                    return first[0]
        return None


def _portable(argv) -> list[str]:
    # programs by name only: the chart's data is committed and should not carry this machine's paths
    return [Path(a).name if os.path.isabs(a) else a for a in argv]


def _checkout() -> str | None:
    """The pyliggghts that ran: its version and, in a git checkout, the commit (and local changes)."""
    import subprocess

    from .. import __version__

    root = Path(__file__).resolve().parents[2]
    text = f"pyliggghts {__version__}"
    try:
        head = subprocess.run(["git", "-C", str(root), "rev-parse", "--short", "HEAD"], capture_output=True,
                              text=True, timeout=10)
        if head.returncode == 0:
            dirty = subprocess.run(["git", "-C", str(root), "status", "--porcelain", "--untracked-files=no",
                                    "--", "pyliggghts", "grammar"], capture_output=True, text=True, timeout=10)
            text += f" (git {head.stdout.strip()}{', with local changes' if dirty.stdout.strip() else ''})"
    except (OSError, subprocess.SubprocessError):
        pass
    return text


def machine_info() -> dict:
    info = {
        "host": platform.node(),
        "system": f"{platform.system()} {platform.release()}",
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "date": datetime.now().astimezone().isoformat(timespec="seconds"),
        "pyliggghts": _checkout(),
        "numba_threads": os.environ.get("NUMBA_NUM_THREADS", "default"),
    }
    try:
        info["load_average"] = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        pass
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                info["cpu"] = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return info


def make_chart(opts: ChartOptions) -> dict:
    """Run everything; return the chart's data (what chart.json holds)."""
    chart = _Chart(opts)
    start = machine_info()
    chart.run_all()
    judged = chart.judge()
    end_load = None
    try:
        end_load = [round(x, 2) for x in os.getloadavg()]
    except OSError:
        pass
    o = opts
    data = {
        "deck": str(o.deck),
        "title": o.title,
        "vary": {"kind": o.variation.kind, "name": o.variation.label, "values": list(o.variation.values),
                 "reference_value": o.variation.reference_value()},
        "quantities": [
            {
                "name": name,
                "spec": next((q.spec for q in o.quantities if q.name == name), f"measure {o.measure}"),
                "kind": "number" if judged["refs"][name].scalar else "series",
                "reference": judged["sources"][name],
                "reference_data": judged["refs"][name].to_json(),
                "normalize": o.normalize,
            }
            for name in judged["refs"]
        ],
        "options": {
            "repeats": o.repeats,
            "until": o.until,
            "no_dumps": o.no_dumps,
            "scale_steps": o.scale_steps,
            "scale_vars": list(o.scale_vars),
            "timeout": o.timeout,
            "ke_limit": o.ke_limit,
            "vars": [list(v) for v in o.vars_],
            "time": o.time,
            "check_timestep": o.check_timestep,
        },
        "engines": [{"name": e.name, "command": _portable(e.command)} for e in o.engines],
        "machine": {**start, "load_average_end": end_load, "liggghts": judged["liggghts_version"]},
        "ke_reference_max": judged["ke_reference_max"],
        "runs": judged["records"],
    }
    return data
