"""dump mesh/vtk: surface meshes as a legacy VTK POLYDATA file, as LIGGGHTS 3.8 writes it
(dump_mesh_vtk.cpp + dump_mesh.cpp through VTK 9.1).

    dump ID group mesh/vtk N file [output face|interpolate|original] [mesh IDs...] properties...

Each triangle has its own three points (written as float) and one POLYGONS cell.  Per triangle
(cell data, in this order whatever the order of the command): ``stress`` gives
``normal_stress_average`` = |f·n|/A and ``shear_stress_average`` = |f - (f·n)n|/A and
``stresscomponents`` gives ``stress`` = f/A (f: force of the particles on the triangle; only
for meshes with the stress module), ``id`` gives ``meshid`` (0-based), then ``wear``, ``temp``,
``owner``, ``area``, ``aedges``, ``acorners``, ``index``, ``nneighs``, ``distaa``, ``liquid`` where
the mesh has them.  ``vel`` gives the velocity ``v`` of each vertex (point data), once the mesh
has been moved.

Several meshes are merged into one file; an array a mesh lacks is written as zeros for its
triangles.  The default output mode ``face`` turns point data into cell data (the average of the
three vertices, appended after the cell arrays); ``interpolate`` turns cell data into point data
(integers become float); ``original`` writes both as they are.

Engine mesh objects (``sim.meshes[ID]``) provide ``nodes`` (ntri,3,3), ``node_velocity``
(ntri,3,3), ``f_tri`` (ntri,3), ``area`` (ntri,), ``normal`` (ntri,3), ``tri_id`` (ntri,); the
stress module is detected from the mesh fix's ``track_stress`` (or the mesh's), the velocity from
the mesh's ``has_velocity`` (or ``moving``: once a mesh has moved, LIGGGHTS keeps writing ``v``).
"""

import numpy as np

from ..deck.signature import Arg, Choice, Keyword, Signature, Word
from ..io import vtk_legacy
from ..registry import style
from .dump_base import N_FILE, Dump, VtkDump

PROPERTIES = ("stress", "stresscomponents", "id", "vel", "wear", "temp", "owner", "area", "aedges",
              "acorners", "index", "nneighs", "liquid", "distaa")
# optional per-triangle quantities: keyword -> (array name, mesh attribute, vtk type)
OPTIONAL = {
    "wear": ("wear", "wear", "double"),
    "temp": ("Temp", "temperature", "double"),
    "aedges": ("active_edges", "n_active_edges", "int"),
    "acorners": ("active_corners", "n_active_corners", "int"),
    "nneighs": ("nneighs", "n_neighs", "int"),
    "distaa": ("min_active_edge_dist", "min_active_edge_dist", "double"),
    "liquid": ("liquid_content", "liquid_content", "double"),
}
ALWAYS_PRESENT = ("aedges", "acorners", "nneighs")  # LIGGGHTS always has them; pyliggghts may not


class Block:
    """One mesh of the snapshot: points, cell arrays and point arrays, in LIGGGHTS' order."""

    def __init__(self, points, cells, pointdata):
        self.points = points
        self.cells = cells  # [(name, vtype, ncomp, values)]
        self.pointdata = pointdata


@style("dump", "mesh/vtk")
class DumpMeshVTK(VtkDump, Dump):
    allowed = ("vtk", "vtp", "pvtp")

    # DumpMeshVTK's constructor: 'output' anywhere; any other word is a mesh (a fix mesh/surface)
    # or a property
    signature = Signature("dump mesh/vtk", args=N_FILE, loose=Arg(
        "mesh-ID|property", Word(), attr="items",
        doc=f"a mesh (default: all of them) or one of {' '.join(PROPERTIES)}"),
        keywords=(Keyword("output", Choice("face", "interpolate", "original",
                                           message="Dump mesh/vtk: wrong argument for 'output'"),
                          default="face", missing="Dump mesh/vtk: not enough arguments for 'interpolate'",
                          doc="face: point data as cell data; interpolate: cell data as point data"),))

    @staticmethod
    def modify_keywords(dump):
        return Dump.modify_keywords(dump) + VtkDump.vtk_keywords()

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.vtk_init(cmd)
        params = self.read_words()
        self.mode = params.output
        self.mesh_ids = [w for w in params.items if w in sim.meshes]
        self.properties = [w for w in params.items if w not in sim.meshes]
        if not self.properties:
            raise cmd.error("Dump mesh/vtk: No dump quantity selected")
        self.all_meshes = not self.mesh_ids
        if self.all_meshes and not sim.meshes:
            sim.warning("Dump mesh cannot find any fix of type 'mesh/surface' to dump")
            raise cmd.error("No mesh was added to the dump, use either keyword 'all' or one or several "
                            "mesh ids.")
        self.what = {p for p in self.properties if p in PROPERTIES}
        self.containers = [p for p in self.properties if p not in PROPERTIES]
        self.moved = set()  # meshes seen moving: LIGGGHTS' "v" property, once added, stays

    def modify_apply(self, cmd, key, value):
        if not self.modify_vtk(cmd, key, value):
            super().modify_apply(cmd, key, value)

    def init_style(self):
        for _, mesh in self.meshes():
            for name in self.containers:
                if name not in getattr(mesh, "element_properties", {}):
                    raise self.cmd.error("Illegal dump mesh/vtk command, unknown keyword or mesh")
            for key in ALWAYS_PRESENT:
                if key in self.what and getattr(mesh, OPTIONAL[key][1], None) is None:
                    raise self.cmd.error(f"dump mesh/vtk: '{key}' is not available in pyliggghts")

    def meshes(self):
        ids = list(self.sim.meshes) if self.all_meshes else self.mesh_ids
        return [(mid, self.sim.meshes[mid]) for mid in ids if mid in self.sim.meshes]

    # ---- one mesh ------------------------------------------------------------------------------
    def tracks_stress(self, mesh_id, mesh):
        flag = getattr(mesh, "track_stress", None)
        if flag is None:
            fix = self.sim.find_fix(mesh_id)
            flag = getattr(fix, "track_stress", getattr(mesh, "f_tri", None) is not None)
        return bool(flag) and getattr(mesh, "f_tri", None) is not None

    def has_velocity(self, mesh_id, mesh):
        if getattr(mesh, "node_velocity", None) is None:
            return False
        flag = getattr(mesh, "has_velocity", None)
        if flag is not None:
            return bool(flag)
        if getattr(mesh, "moving", True):
            self.moved.add(mesh_id)
        return mesh_id in self.moved

    def block(self, mesh_id, mesh):
        nodes = np.asarray(mesh.nodes, dtype=np.float64)
        ntri = len(nodes)
        what = self.what
        cells = []
        if "stress" in what or "stresscomponents" in what:
            stress = self.tracks_stress(mesh_id, mesh)
            f = np.asarray(mesh.f_tri, dtype=np.float64) if stress else None
            inv_area = 1.0 / np.asarray(mesh.area, dtype=np.float64) if stress else None
        if "stress" in what and stress:
            n = np.asarray(mesh.normal, dtype=np.float64)
            fn = f[:, 0] * n[:, 0] + f[:, 1] * n[:, 1] + f[:, 2] * n[:, 2]
            t = f - n * fn[:, None]
            ft = np.sqrt(t[:, 0] * t[:, 0] + t[:, 1] * t[:, 1] + t[:, 2] * t[:, 2])
            cells.append(("normal_stress_average", "double", 1, np.abs(fn) * inv_area))
            cells.append(("shear_stress_average", "double", 1, np.abs(ft) * inv_area))
        if "stresscomponents" in what and stress:
            cells.append(("stress", "double", 3, f * inv_area[:, None]))
        if "id" in what:
            cells.append(("meshid", "int", 1, np.asarray(mesh.tri_id)))
        for key in ("wear", "temp"):
            if key in what:
                name, attr, vtype = OPTIONAL[key]
                values = getattr(mesh, attr, None)
                if values is not None:
                    cells.append((name, vtype, 1, np.broadcast_to(np.asarray(values), (ntri,))))
        if "owner" in what:
            cells.append(("owner", "int", 1, np.zeros(ntri, dtype=np.int64)))
        if "area" in what:
            cells.append(("area", "double", 1, np.asarray(mesh.area)))
        for key in ("aedges", "acorners"):
            if key in what:
                name, attr, vtype = OPTIONAL[key]
                cells.append((name, vtype, 1, np.asarray(getattr(mesh, attr))))
        if "index" in what:
            cells.append(("index", "int", 1, np.arange(ntri)))
        for key in ("nneighs", "distaa", "liquid"):
            if key in what:
                name, attr, vtype = OPTIONAL[key]
                values = getattr(mesh, attr, None)
                if values is not None:
                    cells.append((name, vtype, 1, np.asarray(values)))
        for name in self.containers:
            values = np.asarray(getattr(mesh, "element_properties", {})[name], dtype=np.float64)
            cells.append((name, "double", 1 if values.ndim == 1 else values.shape[1], values))
        pointdata = []
        if "vel" in what and self.has_velocity(mesh_id, mesh):
            v = np.asarray(mesh.node_velocity, dtype=np.float64).reshape(-1, 3)
            pointdata.append(("v", "double", 3, v))
        return Block(nodes.reshape(-1, 3), cells, pointdata)

    # ---- the snapshot --------------------------------------------------------------------------
    def write(self):
        self.sim.output_job(self.prepare())

    def prepare(self):
        """Copy what this snapshot shows; the returned job formats and writes it (maybe later)."""
        blocks = [self.block(mid, mesh) for mid, mesh in self.meshes()]
        if len(blocks) == 1:
            points = blocks[0].points
            cells = blocks[0].cells
            pointdata = blocks[0].pointdata
        else:
            points = (np.concatenate([b.points for b in blocks]) if blocks else np.zeros((0, 3)))
            cells = merge([b.cells for b in blocks], [len(b.points) // 3 for b in blocks])
            pointdata = merge([b.pointdata for b in blocks], [len(b.points) for b in blocks])
        ntri = len(points) // 3
        if self.mode == "face":
            cells = cells + [(name, vtype, ncomp, vertex_average(values, ncomp))
                             for name, vtype, ncomp, values in pointdata]
            pointdata = []
        elif self.mode == "interpolate":
            pointdata = pointdata + [(name, "double" if vtype == "double" else "float", ncomp,
                                      np.repeat(np.asarray(values).reshape(ntri, ncomp), 3, axis=0))
                                     for name, vtype, ncomp, values in cells]
            cells = []
        points = np.array(points)
        cells = [(n, t, c, np.array(v) if t != "string" else list(v)) for n, t, c, v in cells]
        pointdata = [(n, t, c, np.array(v) if t != "string" else list(v)) for n, t, c, v in pointdata]
        name = self.current_filename()
        self.record_series(name)
        binary = self.vtk_binary

        def job():
            offsets, connectivity = vtk_legacy.triangles(ntri)
            data = vtk_legacy.polydata(
                "Generated by LIGGGHTS", points, "POLYGONS", offsets, connectivity,
                cell_arrays=[vtk_legacy.Array(n, v, t, c) for n, t, c, v in cells],
                point_arrays=[vtk_legacy.Array(n, v, t, c) for n, t, c, v in pointdata],
                binary=binary)
            self.write_file(name, data)

        return job


def vertex_average(values, ncomp):
    """vtkPointDataToCellData: per triangle ((0 + a) + b + c) / 3 over its three points."""
    v = np.asarray(values, dtype=np.float64).reshape(-1, 3, ncomp)
    total = 0.0 + v[:, 0]
    total = total + v[:, 1]
    total = total + v[:, 2]
    return total / 3.0


def merge(lists, counts):
    """DumpMeshVTK::write_data for several meshes: one array per name, zeros where a mesh lacks it.

    LIGGGHTS collects the (name, type, components) of every mesh's arrays in turn, drops names
    equal to the one before (std::list::unique on the names only, so a dropped name shifts the
    type list against the name list, as in LIGGGHTS), and adds the arrays to the file in that
    order; an array added again under the same name replaces the first in its place.
    """
    names = [a[0] for arrays in lists for a in arrays]
    types = [(a[1], a[2]) for arrays in lists for a in arrays]
    unique = [n for k, n in enumerate(names) if k == 0 or names[k - 1] != n]
    merged = {}
    for name, (vtype, ncomp) in zip(unique, types, strict=False):
        parts = []
        for arrays, count in zip(lists, counts, strict=True):
            found = next((a for a in arrays if a[0] == name), None)
            if found is None:
                parts.append(np.zeros((count, ncomp)))
            else:
                parts.append(np.asarray(found[3], dtype=np.float64).reshape(count, -1)[:, :ncomp])
        values = np.concatenate(parts) if parts else np.zeros((0, ncomp))
        if vtype == "int":
            values = values.astype(np.int64)
        merged[name] = (name, vtype, ncomp, values)  # dict keeps the first position of a name
    return list(merged.values())
