"""The output a chart judges, read from one run, and its error against a reference.

A quantity is either

* ``FILE:COLUMN``: a column of a table the deck writes (``fix ave/time``, ``print ... file``), by
  its header name (``f_piston_m[3]``) or its 1-based number in the file (column 1 is the step), or
  ``thermo:COLUMN`` for a thermo column of the log.  Rows become a time series with
  ``time = step * dt``; a file with one row and no step column is a single number;
* a value returned by a ``--measure`` script: ``measure(outputs, dt) -> {name: number}``, with
  ``outputs`` the files the run wrote (relative path -> path).

Error of a series: the run's values, interpolated linearly in time at the reference's times
(within the time both cover), minus the reference's: the RMS.  Error of a number: ``|value - ref|``.
``normalize="peak"`` divides by the largest ``|ref|`` (a number: by ``|ref|``).
"""

from __future__ import annotations

import importlib.util
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..crosscheck.readers import ReadError, read_table, read_thermo
from .variation import ChartError

__all__ = [
    "Quantity",
    "Series",
    "error_of",
    "load_measure",
    "parse_quantity",
    "thermo_rows",
]


@dataclass(frozen=True)
class Quantity:
    name: str  # shown in the chart
    file: str | None  # relative path in the run folder; "thermo" for the log; None for a measure
    column: str | None

    @property
    def spec(self) -> str:
        return f"{self.file}:{self.column}" if self.file else self.name


@dataclass
class Series:
    """Values of one quantity in one run: ``times`` is None for a single number."""

    times: np.ndarray | None
    values: np.ndarray

    @property
    def scalar(self) -> bool:
        return self.times is None

    def to_json(self) -> dict:
        if self.times is None:
            return {"value": _num(float(self.values[0]))}
        return {"times": [_num(t) for t in self.times], "values": [_num(v) for v in self.values]}

    @classmethod
    def from_json(cls, data: dict) -> Series:
        if "value" in data:
            return cls(None, np.array([_unnum(data["value"])]))
        return cls(np.array([_unnum(t) for t in data["times"]]), np.array([_unnum(v) for v in data["values"]]))


def _num(x: float):
    x = float(x)
    return x if math.isfinite(x) else str(x)  # JSON has no NaN/inf: write them as text


def _unnum(x) -> float:
    return float(x)


def parse_quantity(text: str) -> Quantity:
    file, sep, column = text.rpartition(":")
    if not sep or not file or not column:
        raise ChartError(f"--quantity {text}: expected FILE:COLUMN (or thermo:COLUMN)")
    return Quantity(name=f"{column}" if file != "thermo" else f"thermo {column}", file=file, column=column)


# ---------------------------------------------------------------------------------------------
# reading


def thermo_rows(log: Path | None) -> tuple[list[str], np.ndarray]:
    """All thermo rows of a log in one table (the first row of a run repeats the last of the one
    before and is dropped); the columns of the first block.  Missing log: no rows."""
    if log is None or not Path(log).exists():
        return [], np.zeros((0, 0))
    blocks = read_thermo(log)
    if not blocks:
        return [], np.zeros((0, 0))
    columns = blocks[0].columns
    rows = []
    last_step = None
    for block in blocks:
        idx = [block.columns.index(c) if c in block.columns else None for c in columns]
        for row in block.rows:
            step = row[0]
            if last_step is not None and step <= last_step:
                continue
            rows.append([row[i] if i is not None else math.nan for i in idx])
            last_step = step
    return columns, np.array(rows, dtype=float).reshape(-1, len(columns))


def _column_index(columns: list[str], wanted: str, where: str, has_step: bool = True) -> int:
    """Index into ``columns`` (the value columns, without the step) of a name or a 1-based number
    counted in the file (column 1 is the step, if the file has one)."""
    if wanted in columns:
        return columns.index(wanted)
    if wanted.isdigit():
        k = int(wanted)
        first = 2 if has_step else 1
        if first <= k < len(columns) + first:
            return k - first
        raise ChartError(f"{where} has columns 1 to {len(columns) + first - 1}"
                         f"{' (1 is the step)' if has_step else ''}; asked for {k}")
    raise ChartError(f"{where} has no column '{wanted}' (columns: {', '.join(columns) or 'none'})")


def read_quantity(q: Quantity, outputs: dict[str, Path], log: Path | None, dt: float) -> Series | None:
    """The quantity's values in one run; None when the run did not write the file."""
    if q.file == "thermo":
        columns, rows = thermo_rows(log)
        if not len(rows):
            return None
        if q.column == "Step" or q.column == "1":
            raise ChartError("thermo:Step is the time axis, not a quantity")
        k = _column_index(columns[1:], q.column, "the thermo output")
        return Series(rows[:, 0] * dt, rows[:, k + 1].copy())
    path = outputs.get(q.file)
    if path is None:
        return None
    try:
        table = read_table(path)
    except (ReadError, OSError) as exc:
        raise ChartError(f"cannot read {q.file}: {exc}") from None
    k = _column_index(table.columns, q.column, q.file, table.key_name == "step")
    values = np.array([row[k] if k < len(row) else math.nan for row in table.values], dtype=float)
    if table.key_name == "step" and table.keys and not isinstance(table.keys[0], tuple):
        return Series(np.array(table.keys, dtype=float) * dt, values)
    if len(values) == 1:
        return Series(None, values)
    raise ChartError(f"{q.file} has {len(values)} rows but no step column: cannot place them in time")


def read_reference_file(q: Quantity, path: Path, dt: float) -> Series:
    """``--reference FILE``: the same layout as the quantity's file (or a LIGGGHTS log)."""
    if not Path(path).exists():
        raise ChartError(f"cannot open reference file {path}")
    if q.file == "thermo":
        series = read_quantity(q, {}, Path(path), dt)
    else:
        series = read_quantity(q, {q.file: Path(path)}, None, dt)
    if series is None:
        raise ChartError(f"reference file {path} has no {q.spec}")
    return series


def load_measure(path: str):
    """The ``measure(outputs, dt)`` function of a ``--measure`` script."""
    script = Path(path)
    if not script.is_file():
        raise ChartError(f"cannot open measure script {path}")
    spec = importlib.util.spec_from_file_location(f"chart_measure_{script.stem}", script)
    module = importlib.util.module_from_spec(spec)
    try:
        spec.loader.exec_module(module)
    except Exception as exc:  # the user's script: report, do not trace back through chart
        raise ChartError(f"measure script {path} failed to load: {type(exc).__name__}: {exc}") from None
    fn = getattr(module, "measure", None)
    if not callable(fn):
        raise ChartError(f"measure script {path} defines no function measure(outputs, dt)")
    return fn


def run_measure(fn, path: str, outputs: dict[str, Path], dt: float) -> dict[str, float]:
    try:
        values = fn(dict(outputs), dt)
    except Exception as exc:
        # a failed run leaves partial outputs; the measure cannot be taken, which is not fatal
        return {"__error__": f"{type(exc).__name__}: {exc}"}
    if not isinstance(values, dict):
        raise ChartError(f"measure script {path}: measure() must return a dict of name -> number")
    return {str(k): float(v) for k, v in values.items()}


# ---------------------------------------------------------------------------------------------
# error


def peak(ref: Series) -> float:
    finite = ref.values[np.isfinite(ref.values)]
    return float(np.max(np.abs(finite))) if finite.size else math.nan


def error_of(test: Series, ref: Series, normalize: str = "none") -> tuple[float, float]:
    """(error, fraction of the reference's time span the test run covers)."""
    scale = 1.0
    if normalize == "peak":
        scale = peak(ref)
        if not scale > 0:
            scale = 1.0
    if ref.scalar or test.scalar:
        a = float(test.values[-1])
        b = float(ref.values[-1])
        return abs(a - b) / scale, 1.0
    t_ref, v_ref = ref.times, ref.values
    order = np.argsort(test.times, kind="stable")
    t, v = test.times[order], test.values[order]
    if len(t) == 0:
        return math.nan, 0.0
    lo, hi = max(t[0], t_ref[0]), min(t[-1], t_ref[-1])
    # a tolerance of a thousandth of the reference's sampling: times are products step*dt
    tol = 1e-6 * max(abs(t_ref[-1]), 1e-300)
    inside = (t_ref >= lo - tol) & (t_ref <= hi + tol)
    if not inside.any():
        return math.nan, 0.0
    span = t_ref[-1] - t_ref[0]
    covered = 1.0 if span <= 0 else float(min(1.0, (hi - t_ref[0]) / span))
    if len(t) == 1:
        interp = np.full(int(inside.sum()), v[0])
    else:
        interp = np.interp(t_ref[inside], t, v)
    diff = interp - v_ref[inside]
    return float(np.sqrt(np.mean(diff * diff))) / scale, covered
