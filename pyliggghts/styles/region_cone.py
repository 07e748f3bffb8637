"""region cone: a truncated cone along x, y or z whose radius goes linearly from radlo at lo to
radhi at hi, closed by its two end planes.

LIGGGHTS 3.8 reads the hi bound oddly, and so does pyliggghts: when lo is EDGE, hi is the box's
side whatever number it is (INF stays INF, except along y, where it too is the box's side)."""

import math

import numpy as np

from ..deck import numbers
from ..deck.signature import Arg, Choice, Float, Word
from ..registry import style
from .region_base import BIG, Bound, Region

_OTHERS = {"x": (1, 2), "y": (0, 2), "z": (0, 1)}
_RADIUS = "Illegal radius in region cone command"


def _nearest_on_segment(a, b, p):
    """The point of the segment a-b nearest to p (all 3-tuples)."""
    ab = [b[k] - a[k] for k in range(3)]
    len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2]
    if len2 == 0.0:
        return a
    t = ((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1] + (p[2] - a[2]) * ab[2]) / len2
    t = min(max(t, 0.0), 1.0)
    return [a[k] + t * ab[k] for k in range(3)]


def _distance(p, q):
    return math.sqrt((p[0] - q[0]) ** 2 + (p[1] - q[1]) ** 2 + (p[2] - q[2]) ** 2)


@style("region", "cone")
class RegionCone(Region):
    """region ID cone dim c1 c2 radlo radhi lo hi [keywords]"""

    args = (Arg("dim", Choice("x", "y", "z", message="Illegal region cylinder command")), Arg("c1", Float()),
            Arg("c2", Float()), Arg("radlo", Float()), Arg("radhi", Float()), Arg("lo", Bound()),
            Arg("hi", Word()))

    def define(self, params, cmd):
        axis = "xyz".index(params.dim)
        b1, b2 = _OTHERS[params.dim]
        self.axis, self.b1, self.b2 = axis, b1, b2
        self.c1 = float(self.scale[b1] * params.c1)
        self.c2 = float(self.scale[b2] * params.c2)
        # the radii scale with the first of the two other dimensions' spacings
        self.radlo = float(self.scale[b1] * params.radlo)
        self.radhi = float(self.scale[b1] * params.radhi)
        self.lo = float(self.bound(params.lo, axis, 0, cmd))
        if params.hi == "INF" or params.lo == "EDGE":
            if self.sim.box is None:
                raise cmd.error("Cannot use region INF or EDGE when box does not exist")
            if params.hi == "INF" and params.dim != "y":
                self.hi = BIG
            else:
                self.hi = float(self.sim.box[1][axis])
        else:
            self.hi = float(self.scale[axis] * numbers.numeric(params.hi))
        if self.radlo < 0.0 or self.radhi < 0.0 or (self.radlo == 0.0 and self.radhi == 0.0):
            raise cmd.error(_RADIUS)
        if self.hi == self.lo:
            raise cmd.error("Illegal cone length in region cone command")
        self.maxradius = max(self.radlo, self.radhi)
        lo, hi = np.zeros(3), np.zeros(3)
        lo[axis], hi[axis] = self.lo, self.hi
        lo[b1], hi[b1] = self.c1 - self.maxradius, self.c1 + self.maxradius
        lo[b2], hi[b2] = self.c2 - self.maxradius, self.c2 + self.maxradius
        self.set_extent(lo, hi)

    def _radius_at(self, a):
        return self.radlo + (a - self.lo) * (self.radhi - self.radlo) / (self.hi - self.lo)

    def inside(self, x):
        d1 = x[:, self.b1] - self.c1
        d2 = x[:, self.b2] - self.c2
        a = x[:, self.axis]
        return (np.sqrt(d1 * d1 + d2 * d2) <= self._radius_at(a)) & (a >= self.lo) & (a <= self.hi)

    def _polar(self, p):
        d1 = p[self.b1] - self.c1
        d2 = p[self.b2] - self.c2
        return d1, d2, math.sqrt(d1 * d1 + d2 * d2), p[self.axis]

    def inside_point(self, px, py, pz):
        _, _, r, a = self._polar((px, py, pz))
        return r <= self._radius_at(a) and self.lo <= a <= self.hi

    def _point(self, a, d1, d2):
        q = [0.0, 0.0, 0.0]
        q[self.axis], q[self.b1], q[self.b2] = a, self.c1 + d1, self.c2 + d2
        return q

    def _rims(self, d1, d2, r):
        """The points of the low and high rims in the half plane of (d1, d2) off the axis."""
        u1, u2 = d1 / r, d2 / r
        return (self._point(self.lo, u1 * self.radlo, u2 * self.radlo),
                self._point(self.hi, u1 * self.radhi, u2 * self.radhi))

    def surface_interior(self, p, cut):
        d1, d2, r, a = self._polar(p)
        if r > self._radius_at(a) or a < self.lo or a > self.hi:
            return False
        if a - self.lo < cut or self.hi - a < cut:
            return True
        if r > 0.0:
            rim_lo, rim_hi = self._rims(d1, d2, r)
            return _distance(p, _nearest_on_segment(rim_lo, rim_hi, p)) < cut
        return False

    def surface_exterior(self, p, cut):
        d1, d2, r, a = self._polar(p)
        if r >= self.maxradius + cut or a <= self.lo - cut or a >= self.hi + cut:
            return False
        if r < self._radius_at(a) and self.lo < a < self.hi:
            return False
        if r == 0.0:
            # on the axis beyond an end: the end plane is nearest
            return min(abs(a - self.lo), abs(a - self.hi)) < cut
        # nearest of the mantle line and the two end radii in the half plane of p
        rim_lo, rim_hi = self._rims(d1, d2, r)
        axis_lo, axis_hi = self._point(self.lo, 0.0, 0.0), self._point(self.hi, 0.0, 0.0)
        dist = min(_distance(p, _nearest_on_segment(s, e, p))
                   for s, e in ((rim_lo, rim_hi), (rim_lo, axis_lo), (rim_hi, axis_hi)))
        return dist < cut
