"""Helpers of the output tests: simulations rebuilt from LIGGGHTS' reference outputs, stand-in
meshes and fixes, and a small reader of ASCII legacy VTK files."""

import io
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from pyliggghts.deck.command import Command
from pyliggghts.engine.simulation import Simulation
from pyliggghts.registry import lookup_style

DATA = Path(__file__).parent / "data" / "output"
OUT = DATA / "output"  # in.output
EDGE = DATA / "edge"  # in.edge
MESH = DATA / "mesh"  # in.mesh
AVETIME = DATA / "avetime"  # in.avetime

BOX = (np.array([-0.01, -0.01, -0.05]), np.array([0.11, 0.11, 0.1]))
EXACT_FIELDS = ("id type x y z vx vy vz fx fy fz omegax omegay omegaz radius mass ix iy iz "
                "tqx tqy tqz density").split()


class Ctx:
    """What styles reach through ``sim.ctx``: messages, warnings and variables."""

    def __init__(self, variables=None):
        self.values = dict(variables or {})
        self.variables = {name: SimpleNamespace(style="equal") for name in self.values}
        self.out = io.StringIO()

    def variable_value(self, name):
        value = self.values[name]
        return float(value() if callable(value) else value)

    def message(self, text):
        self.out.write(text + "\n")

    def warning(self, text):
        self.out.write(f"WARNING: {text}\n")


def new_sim(ctx=None, boundary=("f", "f", "f")):
    sim = Simulation(ctx or Ctx())
    sim.box = (BOX[0].copy(), BOX[1].copy())
    sim.boundary = boundary
    sim.units = "si"
    sim.atom_style = "granular"
    sim.ntypes = 2
    sim.dt = 1e-5
    return sim


def read_liggghts_dump(path):
    """[(step, {field: column})] of a LIGGGHTS text dump."""
    lines = Path(path).read_text().split("\n")
    snaps = []
    i = 0
    while i < len(lines) and lines[i].startswith("ITEM: TIMESTEP"):
        step = int(lines[i + 1])
        j = i + 2
        if lines[j] == "ITEM: LABEL":
            j += 2
        n = int(lines[j + 1])
        fields = lines[j + 6].split()[2:]
        rows = [lines[j + 7 + k].split() for k in range(n)]
        snaps.append((step, {f: [r[c] for r in rows] for c, f in enumerate(fields)}))
        i = j + 7 + n
    return snaps


def exact_sim(step, ctx=None):
    """The state of in.output at ``step`` (50, 100, ..., 300) from its 17-digit dump."""
    (snap_step, cols), = read_liggghts_dump(OUT / f"exact{step}.txt")
    assert snap_step == step

    def col(name, dtype=float):
        return np.array(cols[name], dtype=dtype)

    def vec(*names):
        return np.column_stack([col(n) for n in names])

    sim = new_sim(ctx)
    sim.ntimestep = step
    n = len(cols["id"])
    sim.atoms.add(tag=col("id", int), type=col("type", int), x=vec("x", "y", "z"),
                  v=vec("vx", "vy", "vz"), f=vec("fx", "fy", "fz"),
                  omega=vec("omegax", "omegay", "omegaz"), torque=vec("tqx", "tqy", "tqz"),
                  radius=col("radius"), rmass=col("mass"), density=col("density"),
                  image=np.column_stack([col(n, int) for n in ("ix", "iy", "iz")]),
                  mask=np.ones(n, dtype=np.int64))
    return sim


def reversed_atoms(sim):
    """The atoms of ``sim`` in reverse storage order (a fresh AtomState)."""
    a = sim.atoms
    state = type(a)()
    state.add(**{name: a.field(name)[::-1].copy() for name in ("x", "v", "f", "omega", "torque", "radius",
                                                                "density", "rmass", "type", "tag",
                                                                "mask", "image")})
    return state


def command(name, *words):
    return Command(name, tuple(str(w) for w in words), "in.test", 1)


def make_dump(sim, *args):
    cmd = command("dump", *args)
    obj = lookup_style("dump", args[2], cmd)(sim, cmd)
    sim.dumps.append(obj)
    return obj


def make_fix(sim, *args):
    cmd = command("fix", *args)
    obj = lookup_style("fix", args[2], cmd)(sim, cmd)
    sim.fixes.append(obj)
    return obj


def make_compute(sim, *args):
    cmd = command("compute", *args)
    obj = lookup_style("compute", args[2], cmd)(sim, cmd)
    sim.computes[args[0]] = obj
    return obj


def dump_modify(dump, *words):
    dump.modify(command("dump_modify", dump.id, *words), [str(w) for w in words])


def stand_in_mesh(nodes, f_tri=None, node_velocity=None, normal=None, area=None, track_stress=True,
                  moving=True):
    nodes = np.asarray(nodes, dtype=np.float64).reshape(-1, 3, 3)
    ntri = len(nodes)
    e1 = nodes[:, 1] - nodes[:, 0]
    e2 = nodes[:, 2] - nodes[:, 0]
    cross = np.cross(e1, e2)
    if area is None:
        area = 0.5 * np.linalg.norm(cross, axis=1)
    if normal is None:
        normal = cross / np.linalg.norm(cross, axis=1)[:, None]
    return SimpleNamespace(
        nodes=nodes, tri_id=np.arange(ntri), area=np.asarray(area, dtype=np.float64),
        normal=np.asarray(normal, dtype=np.float64),
        f_tri=np.zeros((ntri, 3)) if f_tri is None else np.asarray(f_tri, dtype=np.float64),
        node_velocity=np.zeros((ntri, 3, 3)) if node_velocity is None else np.asarray(node_velocity),
        track_stress=track_stress, moving=moving)


def read_vtk(path):
    """ASCII legacy VTK: {'points', 'cells': {kind: (offsets, connectivity)}, 'cell': {name: array},
    'point': {name: array}, 'types': {(section, name): vtk type}, 'header': first 4 lines}."""
    lines = Path(path).read_text().split("\n")
    out = {"header": lines[:4], "points": None, "cells": {}, "cell": {}, "point": {}, "types": {}}

    def take(i, count):
        vals = []
        while len(vals) < count:
            vals += lines[i].split()
            i += 1
        return vals, i

    i, section = 4, None
    while i < len(lines):
        words = lines[i].split()
        i += 1
        if not words:
            continue
        key = words[0]
        if key == "POINTS":
            vals, i = take(i, 3 * int(words[1]))
            out["points"] = np.array(vals, dtype=float).reshape(-1, 3)
        elif key in ("VERTICES", "POLYGONS"):
            kind, noff, nconn = key, int(words[1]), int(words[2])
            vals, i = take(i + 1, noff)
            offsets = np.array(vals, dtype=int)
            vals, i = take(i + 1, nconn)
            out["cells"][kind] = (offsets, np.array(vals, dtype=int))
        elif key in ("CELL_DATA", "POINT_DATA"):
            section = "cell" if key == "CELL_DATA" else "point"
        elif key == "FIELD":
            continue
        elif key in ("DIMENSIONS",):
            out["dimensions"] = [int(w) for w in words[1:]]
        elif key.endswith("_COORDINATES"):
            vals, i = take(i, int(words[1]))
            out[key] = np.array(vals, dtype=float)
        else:
            name, ncomp, ntup, vtype = words[0], int(words[1]), int(words[2]), words[3]
            vals, i = take(i, ncomp * ntup)
            arr = np.array(vals, dtype=float).reshape(ntup, ncomp)
            out[section][name] = arr[:, 0] if ncomp == 1 else arr
            out["types"][(section, name)] = vtype
    return out


def read_binary_particles(path):
    """The binary custom/vtk file of in.edge: ids, types, float32 points, double velocities."""
    data = Path(path).read_bytes()

    def after(marker, start=0):
        k = data.index(marker, start)
        return data.index(b"\n", k) + 1

    n = int(data[data.index(b"POINTS ") + 7:].split()[0])
    p0 = after(b"POINTS ")
    points = np.frombuffer(data[p0:p0 + 12 * n], dtype=">f4").astype(np.float64).reshape(n, 3)
    arrays = {}
    pos = after(b"FIELD FieldData")
    while pos < len(data):
        line_end = data.index(b"\n", pos)
        name, ncomp, ntup, vtype = data[pos:line_end].decode().split()
        ncomp, ntup = int(ncomp), int(ntup)
        size = {"int": 4, "double": 8}[vtype]
        dtype = {"int": ">i4", "double": ">f8"}[vtype]
        start = line_end + 1
        nbytes = size * ncomp * ntup
        arrays[name] = np.frombuffer(data[start:start + nbytes], dtype=dtype).reshape(ntup, ncomp)
        pos = start + nbytes + 1
    return points, arrays


def thermo_runs(path, ncols):
    """[[(step, [values...])]] of every run in a LIGGGHTS log (columns after Step)."""
    runs, current = [], None
    for line in Path(path).read_text().split("\n"):
        words = line.split()
        if words[:1] == ["Step"]:
            current = []
            runs.append(current)
        elif current is not None and len(words) == ncols and words[0].isdigit():
            current.append((int(words[0]), [float(w) for w in words[1:]]))
        elif words[:2] == ["Loop", "time"]:
            current = None
    return runs

