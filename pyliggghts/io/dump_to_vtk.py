"""``pyliggghts vtk DUMP... --dt DT``: text dumps (``dump custom``, LIGGGHTS' or pyliggghts') to
legacy VTK files and a ``.vtk.series`` time index, the job LIGGGHTS users gave Pizza.py's lpp.

Each DUMP is a file or a LIGGGHTS file pattern: ``*`` stands for the step and ``%`` for the
processor, so ``post/dump*.txt`` takes every step's file and ``post/dump.%.txt`` the pieces the
processes of one run wrote (merged step by step).  A file may hold many snapshots.  Every
snapshot becomes one VTK file of vertices (meshio's writer): the positions (``x y z``, or
``xs ys zs`` / ``xu yu zu`` converted) as points, each other column as point data, with
``vx vy vz``, ``fx fy fz``, ``omegax omegay omegaz`` and ``tqx tqy tqz`` as 3-vectors ``v``,
``f``, ``omega``, ``tq``.  A text dump holds step numbers only: ``--dt`` gives the time step, and
the index carries step * dt as each file's time (a deck whose time step changed needs one call
per run).
"""

import argparse
import glob
import gzip
import os
import re
import sys
import warnings

import numpy as np

from ..errors import DeckError
from .vtk_series import write_series

VECTORS = {"v": ("vx", "vy", "vz"), "f": ("fx", "fy", "fz"), "omega": ("omegax", "omegay", "omegaz"),
           "tq": ("tqx", "tqy", "tqz")}
INTEGER = {"id", "type", "mol", "proc", "ix", "iy", "iz"}


class Snapshot:
    def __init__(self, step, box, columns, rows):
        self.step, self.box, self.columns, self.rows = step, box, columns, rows


def read_dump(path):
    """The snapshots of one ``dump custom`` text file (``.gz`` too)."""
    opener = gzip.open if path.endswith(".gz") else open
    try:
        with opener(path, "rt", encoding="utf-8", errors="replace") as fp:
            lines = fp.read().split("\n")
    except OSError:
        raise DeckError(f"Cannot open dump file {path}") from None
    snaps, i = [], 0
    where = path
    try:
        while i < len(lines):
            if not lines[i].strip():
                i += 1
                continue
            if not lines[i].startswith("ITEM: TIMESTEP"):
                raise ValueError(f"expected 'ITEM: TIMESTEP' at line {i + 1}")
            step = int(lines[i + 1])
            i += 2
            if lines[i].startswith("ITEM: LABEL"):  # dump_modify label
                i += 2
            if not lines[i].startswith("ITEM: NUMBER OF ATOMS"):
                raise ValueError(f"expected 'ITEM: NUMBER OF ATOMS' at line {i + 1}")
            n = int(lines[i + 1])
            if not lines[i + 2].startswith("ITEM: BOX BOUNDS"):
                raise ValueError(f"expected 'ITEM: BOX BOUNDS' at line {i + 3}")
            box = np.array([[float(v) for v in lines[i + 3 + d].split()[:2]] for d in range(3)])
            header = lines[i + 6]
            if not header.startswith("ITEM: ATOMS"):
                raise ValueError(f"expected 'ITEM: ATOMS' at line {i + 7}")
            columns = header.split()[2:]
            body = lines[i + 7:i + 7 + n]
            if len(body) < n:
                raise ValueError(f"snapshot of step {step} ends after {len(body)} of {n} atoms")
            rows = np.array([ln.split() for ln in body], dtype=np.float64).reshape(n, len(columns))
            snaps.append(Snapshot(step, box, columns, rows))
            i += 7 + n
    except (ValueError, IndexError) as err:
        text = str(err) if isinstance(err, ValueError) and str(err).startswith(("expected", "snapshot")) else \
            f"unreadable snapshot near line {i + 1}"
        raise DeckError(f"{where}: not a dump custom text file: {text}") from None
    return snaps


def expand(pattern):
    """The files of a LIGGGHTS dump file pattern, sorted by step then processor."""
    if "*" not in pattern and "%" not in pattern:
        if not os.path.exists(pattern):
            raise DeckError(f"Cannot open dump file {pattern}")
        return [pattern]
    regex = re.compile("^" + re.escape(pattern).replace(r"\*", r"(\d+)").replace("%", r"(\d+)") + "$")
    found = [p for p in glob.glob(pattern.replace("%", "*")) if regex.match(p)]
    if not found:
        raise DeckError(f"No dump file matches {pattern}")
    return sorted(found, key=lambda p: [int(g) for g in regex.match(p).groups()])


def merge(snaps):
    """Snapshots of the same step (the pieces of ``%`` files) as one, in step order."""
    by_step = {}
    for s in snaps:
        if s.step in by_step:
            first = by_step[s.step]
            if first.columns != s.columns:
                raise DeckError(f"The pieces of step {s.step} have different columns")
            first.rows = np.concatenate([first.rows, s.rows])
        else:
            by_step[s.step] = s
    return [by_step[k] for k in sorted(by_step)]


def points_of(snap):
    cols = {c: k for k, c in enumerate(snap.columns)}
    for names, kind in ((("x", "y", "z"), "plain"), (("xu", "yu", "zu"), "plain"), (("xs", "ys", "zs"), "scaled"),
                        (("xsu", "ysu", "zsu"), "scaled")):
        if all(n in cols for n in names):
            p = snap.rows[:, [cols[n] for n in names]]
            if kind == "scaled":
                lo, hi = snap.box[:, 0], snap.box[:, 1]
                p = lo + p * (hi - lo)
            return p, set(names)
    raise DeckError(f"Dump of step {snap.step} has no positions (x y z, xu yu zu or xs ys zs)")


def to_mesh(snap):
    import meshio

    points, used = points_of(snap)
    cols = {c: k for k, c in enumerate(snap.columns)}
    data = {}
    for name, trio in VECTORS.items():
        if all(c in cols for c in trio):
            data[name] = snap.rows[:, [cols[c] for c in trio]]
            used.update(trio)
    for c, k in cols.items():
        if c not in used:
            values = snap.rows[:, k]
            data[c] = values.astype(np.int64) if c in INTEGER else values
    n = len(points)
    return meshio.Mesh(points, [("vertex", np.arange(n, dtype=np.int64).reshape(n, 1))], point_data=data)


def out_prefix(pattern):
    """``post/dump*.txt`` -> ``post/dump``; ``post/dump.liggghts`` -> ``post/dump.liggghts_``."""
    folder, base = os.path.split(pattern)
    if "*" in base:
        base = base[:base.index("*")]
    else:
        base = os.path.splitext(base.replace("%", ""))[0] + "_"
    return os.path.join(folder, base.replace("%", ""))


def convert(patterns, dt, prefix=None, binary=True):
    """Write the VTK files and the index; returns [(file, time)]."""
    import meshio

    snaps = []
    for pattern in patterns:
        for path in expand(pattern):
            snaps += read_dump(path)
    snaps = merge(snaps)
    prefix = out_prefix(patterns[0]) if prefix is None else prefix
    if os.path.dirname(prefix):
        os.makedirs(os.path.dirname(prefix), exist_ok=True)
    written = []
    for s in snaps:
        name = f"{prefix}{s.step}.vtk"
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # meshio's "ASCII files are only meant for debugging", per file
            meshio.write(name, to_mesh(s), file_format="vtk", binary=binary)
        written.append((name, float("%.15g" % (s.step * dt))))  # noqa: UP031 -- 1e-4, not 9.999999999999999e-05
    write_series(prefix.rstrip("_") + ".vtk.series", written)
    return written


def main(argv):
    parser = argparse.ArgumentParser(
        prog="pyliggghts vtk",
        description="Convert dump custom text files into legacy VTK files plus a .vtk.series time index "
                    "(open the .series file in ParaView: its time axis is then step * dt).")
    parser.add_argument("dumps", nargs="+", metavar="DUMP",
                        help="dump files or LIGGGHTS patterns (* = step, %% = processor); quote the patterns")
    parser.add_argument("--dt", type=float, required=True, help="the deck's time step (the time of step N is N*dt)")
    parser.add_argument("-o", "--prefix", help="output file prefix (default: the first DUMP's name up to '*')")
    parser.add_argument("--ascii", action="store_true", help="ASCII legacy VTK instead of binary")
    args = parser.parse_args(argv)
    try:
        written = convert(args.dumps, args.dt, args.prefix, binary=not args.ascii)
    except DeckError as err:
        print(err, file=sys.stderr)
        return 1
    print(f"{len(written)} VTK files, time index {(args.prefix or out_prefix(args.dumps[0])).rstrip('_')}.vtk.series")
    return 0
