"""fix move/mesh: prescribed motion of a mesh (``linear vx vy vz``, ``rotate origin … axis …
period T``).  The node velocities are what the wall contacts see as the wall velocity."""

import math

import numpy as np

from ..registry import style
from .base import Fix
from .fix_mesh_surface import rotation_matrix


@style("fix", "move/mesh")
class FixMoveMesh(Fix):
    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        w = self.args
        if len(w) < 2 or w[0] != "mesh":
            raise self.fix_error("expecting keyword 'mesh'")
        self.fix_mesh = sim.find_fix(w[1])
        if self.fix_mesh is None or not getattr(self.fix_mesh, "style_name", "").startswith("mesh/surface"):
            raise self.fix_error("Fix move/mesh: could not find fix mesh/surface ID " + w[1])
        self.mesh = self.fix_mesh.mesh
        if len(w) < 3:
            raise self.fix_error("not enough arguments")
        self.kind = w[2]
        if self.kind == "linear":
            if len(w) != 6:
                raise self.fix_error("not enough arguments" if len(w) < 6 else "too many arguments")
            self.vel = np.array([self.number(s) for s in w[3:6]])
        elif self.kind == "rotate":
            if len(w) != 13 or w[3] != "origin" or w[7] != "axis" or w[11] != "period":
                raise self.fix_error("expecting 'rotate origin ox oy oz axis ax ay az period T'")
            self.origin = np.array([self.number(s) for s in w[4:7]])
            axis = np.array([self.number(s) for s in w[8:11]])
            if not np.any(axis):
                raise self.fix_error("axis must not be a zero vector")
            self.axis = axis / np.linalg.norm(axis)
            self.period = self.number(w[12])
            if self.period == 0.0:
                raise self.fix_error("period must not be zero")
        else:
            raise self.fix_error(f"unknown move style '{self.kind}' (pyliggghts supports linear and rotate)")
        movers = [f for f in sim.fixes if isinstance(f, FixMoveMesh) and f.mesh is self.mesh]
        self.first = not movers
        self.mesh.moving = True
        self.mesh.turning = self.mesh.turning or self.kind == "rotate"

    def compiled_part(self, plan):
        return plan.set_mesh_motion(self)

    def setup(self):
        if self.first:
            self.mesh.node_velocity[:] = 0.0

    def initial_integrate(self):
        m = self.mesh
        dt = self.sim.dt
        if self.first:
            m.node_velocity[:] = 0.0
        if self.kind == "linear":
            m.translate(self.vel * dt)
            m.node_velocity += self.vel
            # the stress reference point travels with the mesh
            self.fix_mesh.reference_point += self.vel * dt
        else:
            omega = 2.0 * math.pi / self.period
            rot = rotation_matrix(self.axis, math.degrees(omega * dt))
            rel = m.nodes - self.origin
            m.nodes[:] = rel @ rot.T + self.origin
            m.refresh()
            m.node_velocity += np.cross(omega * self.axis, m.nodes - self.origin)

    def unfix(self):
        self.mesh.node_velocity[:] = 0.0
        others = [f for f in self.sim.fixes if isinstance(f, FixMoveMesh) and f is not self and f.mesh is self.mesh]
        self.mesh.moving = bool(others)
        self.mesh.turning = any(f.kind == "rotate" for f in others)
