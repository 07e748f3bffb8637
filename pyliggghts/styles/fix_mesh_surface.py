"""fix mesh/surface and fix mesh/surface/stress: a triangle mesh read from an STL file.

The stress variant sums the force the atoms exert on the mesh: ``f_ID[1..3]`` is the total
force and ``f_ID[4..6]`` the total torque about the reference point.
"""

import math
import os
import warnings

import numpy as np

from ..engine.trimesh import TriMesh
from ..registry import style
from .base import Fix


def read_stl(path, cmd):
    # imported here: meshio takes 0.1 s to import, which a deck without a mesh need not spend
    import meshio

    if not os.path.exists(path):
        raise cmd.error(f"Cannot open mesh file {path}")
    try:
        with warnings.catch_warnings():
            # meshio probes an ASCII file as binary first, which overflows a header count
            warnings.simplefilter("ignore", RuntimeWarning)
            data = meshio.read(path, file_format="stl")
    # meshio raises several types for malformed files, and ends the process (SystemExit) on an
    # ASCII file with a line missing
    except (Exception, SystemExit) as exc:
        raise cmd.error(f"Cannot read STL file {path}: {exc}") from None
    tris = [c.data for c in data.cells if c.type == "triangle"]
    if not tris:
        raise cmd.error(f"STL file {path} contains no triangles")
    return np.asarray(data.points, dtype=np.float64)[np.concatenate(tris)]


def rotation_matrix(axis, angle_deg):
    axis = np.asarray(axis, dtype=float)
    axis = axis / np.linalg.norm(axis)
    a = math.radians(angle_deg)
    c, s = math.cos(a), math.sin(a)
    x, y, z = axis
    return np.array([
        [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
        [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
        [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
    ])


@style("fix", "mesh/surface")
class FixMeshSurface(Fix):
    track_stress = False

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        w = self.args
        if not w or w[0] not in ("file",):
            raise self.fix_error("expecting keyword 'file' or 'fix'")
        if len(w) < 2:
            raise self.fix_error("not enough arguments")
        path = w[1]
        self.atom_type_wall = None  # LIGGGHTS requires the type
        self.curvature = None
        self.temperature = None
        self.reference_point = np.zeros(3)
        i = 2
        nodes = None
        while i < len(w):
            key = w[i]
            if key == "type":
                self.atom_type_wall = self.arg_integer(w, i + 1)
                if self.atom_type_wall < 1:
                    raise self.fix_error("'type' > 0 required")
                i += 2
            elif key in ("verbose", "heal", "curvature_tolerant"):
                self._need(w, i, 1)
                i += 2
            elif key == "precision":
                self._need(w, i, 1)
                p = self.arg_number(w, i + 1)
                if p < 0.0 or p > 0.001:
                    raise self.fix_error("0 < precision < 0.001 required")
                i += 2
            elif key == "curvature":
                self._need(w, i, 1)
                self.curvature = self.arg_number(w, i + 1)
                i += 2
            elif key in ("move", "rotate", "scale"):
                if nodes is None:
                    nodes = read_stl(path, cmd)
                if key == "move":
                    self._need(w, i, 3)
                    nodes = nodes + np.array([self.arg_number(w, i + k) for k in (1, 2, 3)])
                    i += 4
                elif key == "rotate":
                    self._need(w, i, 6)
                    if w[i + 1] != "axis":
                        raise self.fix_error("expecting keyword 'axis' after keyword 'rotate'")
                    if w[i + 5] != "angle":
                        raise self.fix_error("expecting keyword 'angle' after axis definition")
                    rot = rotation_matrix([self.arg_number(w, i + k) for k in (2, 3, 4)], self.arg_number(w, i + 6))
                    nodes = nodes @ rot.T
                    i += 7
                else:
                    self._need(w, i, 1)
                    nodes = nodes * self.arg_number(w, i + 1)
                    i += 2
            elif key == "temperature":
                self._need(w, i, 1)
                self.temperature = self.arg_number(w, i + 1)
                i += 2
            elif self.track_stress and key == "stress":
                self._need(w, i, 1)
                if w[i + 1] not in ("on", "off"):
                    raise self.fix_error("expecting 'on' or 'off' after keyword 'stress'")
                i += 2
            elif self.track_stress and key == "reference_point":
                self._need(w, i, 3)
                self.reference_point = np.array([self.arg_number(w, i + k) for k in (1, 2, 3)])
                i += 4
            elif self.atom_type_wall is None:  # LIGGGHTS checks the type before its own keywords
                raise self.fix_error("expecting keyword 'type'")
            else:
                raise self.fix_error(f"unknown keyword {key}")
        if self.atom_type_wall is None:
            raise self.fix_error("expecting keyword 'type'")
        if nodes is None:
            nodes = read_stl(path, cmd)
        self.mesh = TriMesh(self.id, nodes, contacts=not sim.dry_run)
        sim.meshes[self.id] = self.mesh
        sim.message(f"\nReading STL file '{path}' (mesh processing step 1/3) ")

    # --- argument helpers ---------------------------------------------------------------------
    def _need(self, w, i, k):
        if len(w) < i + 1 + k:
            raise self.fix_error("not enough arguments")

    # --- run --------------------------------------------------------------------------------------
    def init(self):
        if not getattr(self, "_announced", False):
            self._announced = True
            self.sim.message(f"\nImport and parallelization of mesh {self.id} containing "
                             f"{self.mesh.ntri} triangle(s) successful")

    def compiled_part(self, plan):
        # the compiled step checks a moving mesh's travel itself (fastloop.mesh_moved)
        return None

    def pre_force(self):
        # a mesh that moved more than half the skin since the last build asks for a rebuild on
        # the next step (LIGGGHTS checks after the move, so the rebuild comes one step late)
        sim = self.sim
        if self.mesh.moving and self.mesh.moved_more_than(0.5 * sim.neighbor_skin):
            sim.request_reneighbor(sim.ntimestep + 1)

    def unfix(self):
        self.sim.meshes.pop(self.id, None)


@style("fix", "mesh/surface/stress")
class FixMeshSurfaceStress(FixMeshSurface):
    track_stress = True
    size_vector = 9  # force, torque, reference point

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.f_total_old = np.zeros(3)
        self.torque_total_old = np.zeros(3)
        self.updated = False

    def compiled_part(self, plan):
        plan.add_stress_mesh(self)

    def pre_force(self):
        super().pre_force()
        self._clear_stress()

    def setup_pre_force(self):
        self._clear_stress()

    def _clear_stress(self):
        m = self.mesh
        self.f_total_old[:] = m.f_total
        self.torque_total_old[:] = m.torque_total
        m.f_total[:] = 0.0
        m.torque_total[:] = 0.0
        m.f_tri[:] = 0.0
        self.updated = False

    def final_integrate(self):
        self.updated = True

    def vector(self, i):
        if not 1 <= i <= 9:
            raise self.cmd.error("Fix mesh/surface/stress vector is accessed out-of-range")
        if i > 6:
            return float(self.reference_point[i - 7])
        m = self.mesh
        if i <= 3:
            return float((m.f_total if self.updated else self.f_total_old)[i - 1])
        return float((m.torque_total if self.updated else self.torque_total_old)[i - 4])
