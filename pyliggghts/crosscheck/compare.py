"""Compare the outputs of two runs: the reference (LIGGGHTS) and the tested engine (pyliggghts).

A value passes when ``|test - ref| <= atol + rtol * |ref|``.  Vector quantities (``x y z``,
``vx vy vz``, ``omegax omegay omegaz``, ``fx fy fz``, ...) are compared as vectors: the norm of the
difference against the norm of the reference vector.  Everything is collected per quantity and
timestep into :class:`Series`; structural differences (atoms or timesteps on one side only, files
only one engine wrote) become :class:`Issue` records.
"""

from __future__ import annotations

import fnmatch
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .readers import ReadError, read_dump, read_table, read_thermo, read_vtk, sniff

__all__ = ["Comparison", "Issue", "Series", "Tolerance", "compare_files", "compare_outputs"]

# dump columns compared as one vector quantity (name -> its three columns)
VECTOR_GROUPS = {
    "x": ("x", "y", "z"),
    "xs": ("xs", "ys", "zs"),
    "xu": ("xu", "yu", "zu"),
    "ix": ("ix", "iy", "iz"),
    "v": ("vx", "vy", "vz"),
    "f": ("fx", "fy", "fz"),
    "omega": ("omegax", "omegay", "omegaz"),
    "tq": ("tqx", "tqy", "tqz"),
    "angmom": ("angmomx", "angmomy", "angmomz"),
    "mu": ("mux", "muy", "muz"),
}
MAX_LISTED = 8  # ids or steps quoted in one issue message


@dataclass(frozen=True)
class Tolerance:
    rtol: float = 1e-6
    atol: float = 1e-12


@dataclass
class Issue:
    kind: str  # missing-atoms, one-sided-steps, one-sided-file, columns, text, unreadable, binary, ...
    file: str
    message: str
    fatal: bool = True

    def to_json(self) -> dict:
        return {"kind": self.kind, "file": self.file, "message": self.message, "fatal": self.fatal}


@dataclass
class _StepStats:
    max_abs: float = 0.0
    sumsq: float = 0.0
    count: int = 0
    max_rel: float = 0.0
    max_ratio: float = 0.0


@dataclass
class Series:
    """One quantity of one file (or one group of per-step files), step by step."""

    quantity: str
    file: str
    kind: str
    key_name: str = "step"
    stats: dict = field(default_factory=dict)  # step -> _StepStats

    def add(self, step, test: np.ndarray, ref: np.ndarray, tol: Tolerance) -> None:
        """Add the values of one step; rows are items (atoms, points), columns a vector's parts."""
        test = np.asarray(test, dtype=float)
        ref = np.asarray(ref, dtype=float)
        if test.ndim == 1:
            test, ref = test[:, None], ref[:, None]
        diff = test - ref
        both_nan = np.isnan(test) & np.isnan(ref)
        diff = np.where(both_nan, 0.0, diff)
        diff = np.where(np.isnan(diff), np.inf, diff)  # NaN on one side only: as bad as it gets
        with np.errstate(invalid="ignore", over="ignore"):
            d = np.sqrt(np.sum(diff * diff, axis=1)) if diff.shape[1] > 1 else np.abs(diff[:, 0])
            r = (
                np.sqrt(np.nansum(ref * ref, axis=1))
                if ref.shape[1] > 1
                else np.abs(np.nan_to_num(ref[:, 0]))
            )
        if d.size == 0:
            return
        s = self.stats.setdefault(step, _StepStats())
        s.max_abs = max(s.max_abs, float(np.max(d)))
        s.sumsq += float(np.sum(np.minimum(d, 1e300) ** 2))
        s.count += d.size
        with np.errstate(divide="ignore", invalid="ignore"):
            rel = np.where(r > 0, d / np.where(r > 0, r, 1.0), np.where(d > 0, np.inf, 0.0))
            bound = tol.atol + tol.rtol * r
            ratio = np.where(bound > 0, d / np.where(bound > 0, bound, 1.0), np.where(d > 0, np.inf, 0.0))
        s.max_rel = max(s.max_rel, float(np.max(rel)))
        s.max_ratio = max(s.max_ratio, float(np.max(ratio)))

    # --- aggregates -------------------------------------------------------------------------
    @property
    def steps(self) -> list:
        return sorted(self.stats, key=_sort_key)

    @property
    def n_values(self) -> int:
        return sum(s.count for s in self.stats.values())

    @property
    def max_abs(self) -> float:
        return max((s.max_abs for s in self.stats.values()), default=0.0)

    @property
    def max_rel(self) -> float:
        return max((s.max_rel for s in self.stats.values()), default=0.0)

    @property
    def max_ratio(self) -> float:
        return max((s.max_ratio for s in self.stats.values()), default=0.0)

    @property
    def worst_step(self):
        if not self.stats:
            return None
        # the step that passes its tolerance by the most (or, if all pass, is closest to it)
        return max(self.steps, key=lambda k: (self.stats[k].max_ratio, self.stats[k].max_abs))

    @property
    def passed(self) -> bool:
        return self.max_ratio <= 1.0

    def per_step(self, what: str) -> list[float]:
        if what == "rms":
            return [math.sqrt(self.stats[k].sumsq / self.stats[k].count) for k in self.steps]
        return [getattr(self.stats[k], what) for k in self.steps]

    def to_json(self) -> dict:
        return {
            "quantity": self.quantity,
            "file": self.file,
            "kind": self.kind,
            "key": self.key_name,
            "max_abs": _finite(self.max_abs),
            "max_rel": _finite(self.max_rel),
            "worst_step": self.worst_step,
            "passed": self.passed,
            "n_values": self.n_values,
            "steps": self.steps,
            "max_abs_per_step": [_finite(v) for v in self.per_step("max_abs")],
            "rms_per_step": [_finite(v) for v in self.per_step("rms")],
            "max_rel_per_step": [_finite(v) for v in self.per_step("max_rel")],
        }


def _sort_key(k):
    return k if isinstance(k, tuple) else (k,)


def _finite(v):
    # JSON has no inf/nan
    if isinstance(v, float) and not math.isfinite(v):
        return "inf" if v > 0 else ("-inf" if v < 0 else "nan")
    return v


@dataclass
class Comparison:
    tol: Tolerance
    allow_missing: bool = False
    series: dict = field(default_factory=dict)  # (file, quantity) -> Series
    issues: list[Issue] = field(default_factory=list)
    compared: list[str] = field(default_factory=list)
    not_compared: list[str] = field(default_factory=list)

    def get(self, file: str, quantity: str, kind: str, key_name: str = "step") -> Series:
        key = (file, quantity)
        if key not in self.series:
            self.series[key] = Series(quantity, file, kind, key_name)
        return self.series[key]

    def issue(self, kind: str, file: str, message: str, fatal: bool = True) -> None:
        self.issues.append(Issue(kind, file, message, fatal))

    def one_sided(self, kind: str, file: str, message: str) -> None:
        self.issue(kind, file, message, fatal=not self.allow_missing)

    @property
    def passed(self) -> bool:
        return all(s.passed for s in self.series.values()) and not any(i.fatal for i in self.issues)

    @property
    def failing(self) -> list[Series]:
        return [s for s in self.series.values() if not s.passed]


def _listing(items, limit=MAX_LISTED) -> str:
    items = list(items)
    text = ", ".join(str(i) for i in items[:limit])
    return text + (f", ... ({len(items)} in all)" if len(items) > limit else "")


# ---------------------------------------------------------------------------------------------
# text dumps


def _compare_dump(cmp: Comparison, ref_path: Path, test_path: Path, name: str, group: str | None, labels):
    ref_frames, test_frames = read_dump(ref_path), read_dump(test_path)
    file = group if group and len(ref_frames) == 1 and len(test_frames) == 1 else name

    def by_step(frames):
        out, seen = {}, {}
        for fr in frames:
            k = seen.get(fr.step, 0)
            seen[fr.step] = k + 1
            out[fr.step if k == 0 else (fr.step, k)] = fr
        return out

    ref, test = by_step(ref_frames), by_step(test_frames)
    only_ref = [k for k in ref if k not in test]
    only_test = [k for k in test if k not in ref]
    if only_ref:
        cmp.one_sided("one-sided-steps", file, f"timesteps only {labels[0]} wrote: {_listing(only_ref)}")
    if only_test:
        cmp.one_sided("one-sided-steps", file, f"timesteps only {labels[1]} wrote: {_listing(only_test)}")
    missing_ref: dict = {}
    missing_test: dict = {}
    column_issue = False
    for step in sorted((k for k in ref if k in test), key=_sort_key):
        a, b = test[step], ref[step]  # a is tested, b the reference
        plot_step = step[0] if isinstance(step, tuple) else step
        if not column_issue and (set(a.columns) != set(b.columns)):
            column_issue = True
            cmp.issue(
                "columns",
                file,
                f"columns differ: only {labels[0]}: {sorted(set(b.columns) - set(a.columns))}, "
                f"only {labels[1]}: {sorted(set(a.columns) - set(b.columns))}",
            )
        common = [c for c in b.columns if c in a.columns]
        ia = {c: a.columns.index(c) for c in common}
        ib = {c: b.columns.index(c) for c in common}
        da, db = a.data, b.data
        if "id" in common and b.kind == "ATOMS":
            ida = da[:, ia["id"]].astype(np.int64)
            idb = db[:, ib["id"]].astype(np.int64)
            for ids, label in ((ida, labels[1]), (idb, labels[0])):
                uniq, counts = np.unique(ids, return_counts=True)
                if np.any(counts > 1):
                    cmp.issue(
                        "duplicate-atoms",
                        file,
                        f"step {plot_step}: {label} lists atom ids "
                        f"{_listing(uniq[counts > 1])} more than once",
                    )
            gone = np.setdiff1d(idb, ida)
            extra = np.setdiff1d(ida, idb)
            if gone.size:
                missing_test[plot_step] = gone
            if extra.size:
                missing_ref[plot_step] = extra
            shared, ra, rb = np.intersect1d(ida, idb, return_indices=True)
            da, db = da[ra], db[rb]
        elif da.shape[0] != db.shape[0]:
            cmp.issue(
                "row-count",
                file,
                f"step {plot_step}: {labels[0]} wrote {db.shape[0]} rows, {labels[1]} {da.shape[0]}",
            )
            n = min(da.shape[0], db.shape[0])
            da, db = da[:n], db[:n]
        used = {"id"}
        for qname, cols in VECTOR_GROUPS.items():
            if all(c in ia for c in cols):
                cmp.get(file, qname, "dump").add(
                    plot_step, da[:, [ia[c] for c in cols]], db[:, [ib[c] for c in cols]], cmp.tol
                )
                used.update(cols)
        for c in common:
            if c not in used:
                cmp.get(file, c, "dump").add(plot_step, da[:, ia[c]], db[:, ib[c]], cmp.tol)
        if a.box.size and a.box.size == b.box.size:
            cmp.get(file, "box", "dump").add(plot_step, a.box, b.box, cmp.tol)
    for missing, who, other in ((missing_test, labels[1], labels[0]), (missing_ref, labels[0], labels[1])):
        if missing:
            steps = sorted(missing)
            first = steps[0]
            cmp.issue(
                "missing-atoms",
                file,
                f"atoms {other} wrote but {who} did not, at {len(steps)} timestep(s) from step {first}: "
                f"ids {_listing(missing[first].tolist())} (step {first})",
            )


# ---------------------------------------------------------------------------------------------
# VTK


def _step_from_name(name: str):
    m = re.search(r"(\d+)(?!.*\d)", Path(name).name)
    return int(m.group(1)) if m else 0


def _compare_vtk(cmp: Comparison, ref_path: Path, test_path: Path, name: str, group: str | None, labels):
    ref, test = read_vtk(ref_path), read_vtk(test_path)
    file = group or name
    step = _step_from_name(name) if group else 0
    order_ref = order_test = None
    if "id" in ref.point_data and "id" in test.point_data:
        idr = ref.point_data["id"][:, 0].astype(np.int64)
        idt = test.point_data["id"][:, 0].astype(np.int64)
        gone, extra = np.setdiff1d(idr, idt), np.setdiff1d(idt, idr)
        if gone.size:
            cmp.issue(
                "missing-atoms",
                name,
                f"points (ids) {labels[0]} wrote but {labels[1]} did not: {_listing(gone.tolist())}",
            )
        if extra.size:
            cmp.issue(
                "missing-atoms",
                name,
                f"points (ids) {labels[1]} wrote but {labels[0]} did not: {_listing(extra.tolist())}",
            )
        _, order_test, order_ref = np.intersect1d(idt, idr, return_indices=True)
    elif len(ref.points) != len(test.points):
        cmp.issue(
            "row-count", name, f"{labels[0]} wrote {len(ref.points)} points, {labels[1]} {len(test.points)}"
        )

    def pick(a, order, n):
        return a[order] if order is not None else a[:n]

    n_points = min(len(ref.points), len(test.points))
    if len(ref.points) or len(test.points):
        cmp.get(file, "points", "vtk").add(
            step, pick(test.points, order_test, n_points), pick(ref.points, order_ref, n_points), cmp.tol
        )
    for key in ref.grid:
        if key in test.grid and len(ref.grid[key]) == len(test.grid[key]):
            cmp.get(file, key, "vtk").add(step, test.grid[key], ref.grid[key], cmp.tol)
        else:
            cmp.issue("columns", name, f"{key} differ in length or are missing in {labels[1]}")
    for where, rd, td, n, o_r, o_t in (
        ("point", ref.point_data, test.point_data, n_points, order_ref, order_test),
        ("cell", ref.cell_data, test.cell_data, None, None, None),
    ):
        only_r = sorted(set(rd) - set(td))
        only_t = sorted(set(td) - set(rd))
        if only_r or only_t:
            cmp.issue(
                "columns",
                name,
                f"{where} arrays differ: only {labels[0]}: {only_r}, only {labels[1]}: {only_t}",
            )
        for key in rd:
            if key not in td or key == "id" and where == "point":
                continue
            r, t = rd[key], td[key]
            if r.shape[1] != t.shape[1]:
                cmp.issue(
                    "columns",
                    name,
                    f"{where} array '{key}' has {r.shape[1]} components in "
                    f"{labels[0]}, {t.shape[1]} in {labels[1]}",
                )
                continue
            if n is None:
                if len(r) != len(t):
                    cmp.issue(
                        "row-count",
                        name,
                        f"cell array '{key}': {labels[0]} {len(r)} cells, {labels[1]} {len(t)}",
                    )
                m = min(len(r), len(t))
                r, t = r[:m], t[:m]
            else:
                r, t = pick(r, o_r, n), pick(t, o_t, n)
            cmp.get(file, key, "vtk").add(step, t, r, cmp.tol)


# ---------------------------------------------------------------------------------------------
# thermo


def compare_thermo(cmp: Comparison, ref_log: Path, test_log: Path, name: str, labels) -> None:
    ref, test = read_thermo(ref_log), read_thermo(test_log)
    if not ref and not test:
        return
    if len(ref) != len(test):
        cmp.one_sided(
            "thermo-blocks", name, f"{labels[0]} printed {len(ref)} thermo block(s), {labels[1]} {len(test)}"
        )
    for b_ref, b_test in zip(ref, test, strict=False):  # extra blocks: reported above
        if b_ref.columns != b_test.columns:
            cmp.issue(
                "columns",
                name,
                f"thermo columns differ: {labels[0]} {b_ref.columns}, {labels[1]} {b_test.columns}",
            )
        steps_r = {int(s): i for i, s in enumerate(b_ref.rows[:, 0])}
        steps_t = {int(s): i for i, s in enumerate(b_test.rows[:, 0])}
        only_r = sorted(set(steps_r) - set(steps_t))
        only_t = sorted(set(steps_t) - set(steps_r))
        if only_r:
            cmp.one_sided(
                "one-sided-steps", name, f"thermo steps only {labels[0]} printed: {_listing(only_r)}"
            )
        if only_t:
            cmp.one_sided(
                "one-sided-steps", name, f"thermo steps only {labels[1]} printed: {_listing(only_t)}"
            )
        seen = {}
        for jr, col in enumerate(b_ref.columns):
            if jr == 0:
                continue
            k = seen.get(col, 0)
            seen[col] = k + 1
            positions = [j for j, c in enumerate(b_test.columns) if c == col]
            if k >= len(positions):
                continue
            jt = positions[k]
            series = cmp.get(name, col if k == 0 else f"{col}#{k + 1}", "thermo")
            for step in sorted(set(steps_r) & set(steps_t)):
                series.add(
                    step,
                    b_test.rows[steps_t[step], jt : jt + 1],
                    b_ref.rows[steps_r[step], jr : jr + 1],
                    cmp.tol,
                )


# ---------------------------------------------------------------------------------------------
# numeric tables


def _compare_table(cmp: Comparison, ref_path: Path, test_path: Path, name: str, labels) -> None:
    ref, test = read_table(ref_path), read_table(test_path)
    if ref.key_name != test.key_name or (ref.key_name == "step" and ref.columns != test.columns):
        if len(ref.columns) != len(test.columns):
            cmp.issue(
                "columns", name, f"columns differ: {labels[0]} {ref.columns}, {labels[1]} {test.columns}"
            )
    rows_r = {k: i for i, k in enumerate(ref.keys)}
    rows_t = {k: i for i, k in enumerate(test.keys)}
    only_r = [k for k in ref.keys if k not in rows_t]
    only_t = [k for k in test.keys if k not in rows_r]
    what = "timesteps" if ref.key_name == "step" else "lines"
    if only_r:
        cmp.one_sided("one-sided-steps", name, f"{what} only {labels[0]} wrote: {_listing(only_r)}")
    if only_t:
        cmp.one_sided("one-sided-steps", name, f"{what} only {labels[1]} wrote: {_listing(only_t)}")
    text_diffs = []
    for key in ref.keys:
        if key not in rows_t:
            continue
        ir, it = rows_r[key], rows_t[key]
        if ref.texts[ir] != test.texts[it]:
            text_diffs.append(key)
        vr, vt = ref.values[ir], test.values[it]
        if len(vr) != len(vt):
            text_diffs.append(key)
        step = key[0] if isinstance(key, tuple) else key
        for j in range(min(len(vr), len(vt))):
            col = ref.columns[j] if j < len(ref.columns) else f"col{j + 1}"
            cmp.get(name, col, "table", ref.key_name).add(step, [vt[j]], [vr[j]], cmp.tol)
    if text_diffs:
        cmp.issue(
            "text",
            name,
            f"the words of {len(text_diffs)} line(s) differ, first at {what[:-1]} {text_diffs[0]}",
        )


# ---------------------------------------------------------------------------------------------
# orchestration


def _group_patterns(names) -> dict[str, str]:
    """Per-step files (digits in the name) that share a pattern: name -> pattern with ``*``."""
    pattern_of = {}
    for n in names:
        p = Path(n)
        stem = re.sub(r"(\d+)(?!.*\d)", "*", p.name)
        if stem != p.name:
            pattern_of[n] = str(p.with_name(stem))
    counts: dict[str, int] = {}
    for pat in pattern_of.values():
        counts[pat] = counts.get(pat, 0) + 1
    return {n: pat for n, pat in pattern_of.items() if counts[pat] > 1}


def compare_files(
    cmp: Comparison, ref_path: Path, test_path: Path, name: str, group=None, labels=("liggghts", "pyliggghts")
) -> None:
    """Compare one output file both engines wrote (its format sniffed from the reference)."""
    kind_r, kind_t = sniff(ref_path), sniff(test_path)
    if kind_r != kind_t and not (kind_r == "table" and kind_t == "table"):
        cmp.issue("format", name, f"{labels[0]} wrote a {kind_r} file, {labels[1]} a {kind_t} file")
        return
    try:
        if kind_r == "dump":
            _compare_dump(cmp, ref_path, test_path, name, group, labels)
        elif kind_r == "vtk":
            _compare_vtk(cmp, ref_path, test_path, name, group, labels)
        elif kind_r == "log":
            compare_thermo(cmp, ref_path, test_path, name, labels)
        elif kind_r == "table":
            _compare_table(cmp, ref_path, test_path, name, labels)
        else:
            if ref_path.read_bytes() != test_path.read_bytes():
                cmp.issue("binary", name, "binary files differ (not compared numerically)", fatal=False)
            cmp.not_compared.append(name)
            return
    except ReadError as exc:
        cmp.issue("unreadable", name, str(exc))
        return
    cmp.compared.append(name)


def compare_outputs(
    ref_outputs: dict[str, Path],
    test_outputs: dict[str, Path],
    tol: Tolerance = Tolerance(),
    ref_log: Path | None = None,
    test_log: Path | None = None,
    ignore=(),
    allow_missing: bool = False,
    labels=("liggghts", "pyliggghts"),
    skip=(),
) -> Comparison:
    """Compare every output both runs wrote (matched by relative path) and the thermo of their logs.

    ``skip`` are relative paths left out on both sides (the engines' own logs, compared through
    ``ref_log``/``test_log``); ``ignore`` are glob patterns the user left out.
    """
    cmp = Comparison(tol, allow_missing)

    def keep(rel):
        return rel not in skip and not any(fnmatch.fnmatchcase(rel, p) for p in ignore)

    ref = {k: v for k, v in ref_outputs.items() if keep(k)}
    test = {k: v for k, v in test_outputs.items() if keep(k)}
    only_ref = sorted(set(ref) - set(test))
    only_test = sorted(set(test) - set(ref))
    if only_ref:
        cmp.one_sided(
            "one-sided-file", _listing(only_ref, 3), f"files only {labels[0]} wrote: {_listing(only_ref)}"
        )
    if only_test:
        cmp.one_sided(
            "one-sided-file", _listing(only_test, 3), f"files only {labels[1]} wrote: {_listing(only_test)}"
        )
    common = sorted(set(ref) & set(test))
    groups = _group_patterns(common)
    for rel in common:
        compare_files(cmp, ref[rel], test[rel], rel, groups.get(rel), labels)
    if ref_log is not None and test_log is not None:
        name = "thermo"
        compare_thermo(cmp, ref_log, test_log, name, labels)
        if not read_thermo(test_log) and read_thermo(ref_log):
            cmp.issue("thermo-blocks", name, f"{labels[1]}'s log has no thermo output")
    elif (ref_log is None) != (test_log is None):
        cmp.issue("log", "thermo", f"{labels[0] if ref_log is None else labels[1]} wrote no log file")
    return cmp
