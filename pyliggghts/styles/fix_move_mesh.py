"""fix move/mesh: prescribed motion of a mesh (``linear vx vy vz``, ``rotate origin … axis …
period T``).  The node velocities are what the wall contacts see as the wall velocity.

Each motion is a mesh motion kernel (engine/stage_kernels.py), which the compiled step and the
Python step both call: the first motion of a mesh in a step finds the node velocities zeroed, and
every motion adds its own.
"""

import math

import numpy as np

from ..deck.signature import ID, Arg, Choice, Float, Messages, Plain, Signature, Variants
from ..engine.stage_kernels import mesh_motion_kernel
from ..registry import style
from .base import Fix


@mesh_motion_kernel
def linear_motion(nodes, node_vel, reference_point, dt, fp):
    """fp: the velocity.  The stress reference point travels with the mesh."""
    for t in range(nodes.shape[0]):
        for k in range(3):
            for d in range(3):
                nodes[t, k, d] += fp[d] * dt
                node_vel[t, k, d] += fp[d]
    for d in range(3):
        reference_point[d] += fp[d] * dt


@mesh_motion_kernel
def rotate_motion(nodes, node_vel, reference_point, dt, fp):
    """fp: the origin, the unit axis, the angular velocity.  The nodes turn by the step's angle
    about the axis through the origin (the quaternion product q v q*, as LIGGGHTS turns a mesh),
    then get the velocity omega x r of their new places."""
    omega = fp[6]
    half = 0.5 * omega * dt
    q0 = math.cos(half)
    s = math.sin(half)
    q1, q2, q3 = fp[3] * s, fp[4] * s, fp[5] * s
    for t in range(nodes.shape[0]):
        for k in range(3):
            vx = nodes[t, k, 0] - fp[0]
            vy = nodes[t, k, 1] - fp[1]
            vz = nodes[t, k, 2] - fp[2]
            # p = q (0, v), then q p q* without its scalar part
            p0 = -q1 * vx - q2 * vy - q3 * vz
            p1 = q0 * vx + q2 * vz - q3 * vy
            p2 = q0 * vy + q3 * vx - q1 * vz
            p3 = q0 * vz + q1 * vy - q2 * vx
            rx = -p0 * q1 + q0 * p1 - p2 * q3 + p3 * q2
            ry = -p0 * q2 + q0 * p2 - p3 * q1 + p1 * q3
            rz = -p0 * q3 + q0 * p3 - p1 * q2 + p2 * q1
            nodes[t, k, 0] = rx + fp[0]
            nodes[t, k, 1] = ry + fp[1]
            nodes[t, k, 2] = rz + fp[2]
            wx, wy, wz = omega * fp[3], omega * fp[4], omega * fp[5]
            node_vel[t, k, 0] += wy * rz - wz * ry
            node_vel[t, k, 1] += wz * rx - wx * rz
            node_vel[t, k, 2] += wx * ry - wy * rx


NEED_MESH = Plain("Illegal fix move/mesh command, you need to specify a mesh")
_MESH = (Arg("mesh", Choice("mesh", message=Plain("Illegal fix move/mesh command, expecting keyword 'mesh'")),
             missing=NEED_MESH),
         Arg("mesh-ID", ID(), attr="mesh_id", missing=NEED_MESH))
_ROTATE = "expecting 'rotate origin ox oy oz axis ax ay az period T'"
# LIGGGHTS 3.8's mesh movers (style_mesh_mover.h)
LIGGGHTS_MOVERS = ("linear", "linear/variable", "wiggle", "viblin", "rotate", "rotate/variable", "riggle",
                   "vibrot")


def _word(word):
    return Arg(word, Choice(word, message=_ROTATE))


def _floats(*names):
    return tuple(Arg(name, Float()) for name in names)


def _too_few(kind):
    return Plain(f"Not enough arguments for movement type {kind}")


def _unknown_mover(word):
    return Plain(f"Mesh movement type not available: {word}" + (
        " (a LIGGGHTS movement type that pyliggghts does not support yet; it has linear and rotate)"
        if word in LIGGGHTS_MOVERS else ""))


SIGNATURE = Variants("fix move/mesh", at=2, head=_MESH, missing=NEED_MESH, table={
    "linear": Signature("fix move/mesh", args=_MESH + (Arg("style", Choice("linear")),) + _floats("vx", "vy", "vz"),
                        most=6, messages=Messages(too_few=_too_few("linear"), too_many="too many arguments")),
    "rotate": Signature("fix move/mesh", most=13, messages=Messages(too_few=_too_few("rotate"), too_many=_ROTATE),
                        args=_MESH + (Arg("style", Choice("rotate")), _word("origin")) + _floats("ox", "oy", "oz")
                        + (_word("axis"),) + _floats("ax", "ay", "az") + (_word("period"), Arg("T", Float()))),
}, unknown=_unknown_mover)


@style("fix", "move/mesh")
class FixMoveMesh(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        p = self.params
        self.fix_mesh = sim.find_fix(p.mesh_id)
        if self.fix_mesh is None or not getattr(self.fix_mesh, "style_name", "").startswith("mesh/surface"):
            raise cmd.error(f"Illegal fix move/mesh command, illegal mesh ID provided: {p.mesh_id}")
        self.mesh = self.fix_mesh.mesh
        self.kind = p.variant
        if self.kind == "linear":
            self.vel = np.array([p.vx, p.vy, p.vz])
            self.motion, self.settings = linear_motion, self.vel
        else:
            self.origin = np.array([p.ox, p.oy, p.oz])
            axis = np.array([p.ax, p.ay, p.az])
            if not np.any(axis):
                raise self.fix_error("axis must not be a zero vector")
            self.axis = axis / np.linalg.norm(axis)
            self.period = p.T
            if self.period == 0.0:
                raise self.fix_error("period must not be zero")
            self.motion = rotate_motion
            self.settings = np.concatenate([self.origin, self.axis, [2.0 * math.pi / self.period]])
        self.mesh.moving = True
        self.mesh.turning = self.mesh.turning or self.kind == "rotate"

    def _movers(self):
        return [f for f in self.sim.fixes if isinstance(f, FixMoveMesh) and f.mesh is self.mesh]

    def compiled_part(self, plan):
        return plan.add_mesh_motion(self.fix_mesh, self.motion, self.settings)

    def setup(self):
        if self._movers()[0] is self:
            self.mesh.node_velocity[:] = 0.0

    def initial_integrate(self):
        m = self.mesh
        movers = self._movers()
        if movers[0] is self:
            m.node_velocity[:] = 0.0
        self.motion(m.nodes, m.node_velocity, self.fix_mesh.reference_point, self.sim.dt, self.settings)
        if m.turning and movers[-1] is self:
            m.turned()

    def unfix(self):
        self.mesh.node_velocity[:] = 0.0
        others = [f for f in self._movers() if f is not self]
        self.mesh.moving = bool(others)
        self.mesh.turning = any(f.kind == "rotate" for f in others)
