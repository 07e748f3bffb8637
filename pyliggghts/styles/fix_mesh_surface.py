"""fix mesh/surface and fix mesh/surface/stress: a triangle mesh read from an STL file.

The stress variant sums the force the atoms exert on the mesh: ``f_ID[1..3]`` is the total
force and ``f_ID[4..6]`` the total torque about the reference point.
"""

import math
import os
import warnings

import numpy as np

from ..deck.signature import Arg, Choice, File, Float, Int, Keyword, Messages, Signature, Word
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
    # LIGGGHTS' FixMesh::rotateMesh turns by angle*3.14159265/180: its meshes are off a right
    # angle by 1.8e-9 rad, and so are ours (dump mesh/stl writes them as LIGGGHTS does)
    a = angle_deg * 3.14159265 / 180.0
    c, s = math.cos(a), math.sin(a)
    x, y, z = axis
    return np.array([
        [c + x * x * (1 - c), x * y * (1 - c) - z * s, x * z * (1 - c) + y * s],
        [y * x * (1 - c) + z * s, c + y * y * (1 - c), y * z * (1 - c) - x * s],
        [z * x * (1 - c) - y * s, z * y * (1 - c) + x * s, c + z * z * (1 - c)],
    ])


def _float3(what):
    return tuple(Float() for _ in range(3)), (f"{what}x", f"{what}y", f"{what}z")


_MOVE, _MOVE_META = _float3("d")
_ON_OFF = Choice("on", "off", message="expecting 'on' or 'off' after keyword 'stress'")
# move, rotate and scale act on the nodes in the order the line gives them
KEYWORDS = (
    Keyword("type", Int(gt=0, message="'type' > 0 required"), doc="the atom type of the wall (required)"),
    Keyword("verbose", Word(), doc="accepted; pyliggghts reports as LIGGGHTS' default does"),
    Keyword("heal", Word(), doc="accepted; pyliggghts does not heal meshes"),
    Keyword("curvature_tolerant", Word(), doc="accepted"),
    Keyword("precision", Float(ge=0.0, le=0.001, message="0 < precision < 0.001 required"),
            doc="accepted: the nodes are compared exactly"),
    Keyword("curvature", Float(), doc="kept; not used by the contact"),
    Keyword("move", _MOVE, repeat="list", meta=_MOVE_META, doc="translate the nodes"),
    Keyword("rotate", (Choice("axis", message="expecting keyword 'axis' after keyword 'rotate'"),
                       Float(), Float(), Float(),
                       Choice("angle", message="expecting keyword 'angle' after axis definition"), Float()),
            repeat="list", meta=("axis", "ax", "ay", "az", "angle", "degrees"),
            doc="turn the nodes about an axis through the origin"),
    Keyword("scale", Float(), repeat="list", doc="scale the nodes"),
    Keyword("temperature", Float(), doc="kept; no heat transfer"),
)
_STRESS = (
    Keyword("stress", _ON_OFF, default="on", doc="accepted; the force sums are always kept"),
    Keyword("reference_point", _float3("")[0], default=(0.0, 0.0, 0.0), meta=("x", "y", "z"),
            doc="the point f_ID[4..6]'s torque is about"),
)
_MESH_ARGS = (Arg("file", Choice("file", message="expecting keyword 'file' or 'fix'"),
                  missing="expecting keyword 'file' or 'fix'"),
              Arg("path", File(), doc="an STL file"))
_MESSAGES = Messages(missing="not enough arguments", unknown="unknown keyword {word}")
_REFUSED = ("element_exclusion_list", "mass_temperature", "min_feature_length", "region", "surface_vel",
            "surface_ang_vel")


TYPE_REQUIRED = "expecting keyword 'type'"


class MeshSignature(Signature):
    """The words of fix mesh/surface: LIGGGHTS requires 'type', and checks it where the mesh's
    keywords end, at the first word they do not take (which it reports only once a type came) or
    at the end of the line."""

    def _parse(self, words, error, counted=None, partial=False):
        out, used = super()._parse(words, error, counted, partial=True)
        if "type" not in out.given:
            raise error(TYPE_REQUIRED)
        if used < len(words) and not partial:
            raise self.unknown(words[used], error)
        return out, used


@style("fix", "mesh/surface")
class FixMeshSurface(Fix):
    track_stress = False
    signature = MeshSignature("fix mesh/surface", args=_MESH_ARGS, keywords=KEYWORDS,
                              messages=_MESSAGES, refused=_REFUSED, sequential=True)

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        path = params.path
        self.atom_type_wall = params.type
        self.curvature = params.curvature
        self.temperature = params.temperature
        self.reference_point = np.array(getattr(params, "reference_point", (0.0, 0.0, 0.0)))
        nodes = read_stl(path, cmd)
        for key, value in params.sequence:
            if key == "move":
                nodes = nodes + np.array(value)
            elif key == "rotate":
                nodes = nodes @ rotation_matrix(value[1:4], value[5]).T
            elif key == "scale":
                nodes = nodes * value
        self.mesh = TriMesh(self.id, nodes, contacts=not sim.dry_run)
        sim.meshes[self.id] = self.mesh
        sim.message(f"\nReading STL file '{path}' (mesh processing step 1/3) ")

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
    signature = MeshSignature("fix mesh/surface/stress", args=_MESH_ARGS, keywords=KEYWORDS + _STRESS,
                              messages=_MESSAGES, refused=_REFUSED, sequential=True)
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
