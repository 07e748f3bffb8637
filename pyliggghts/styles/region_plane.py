"""region plane: the half space on the side of a plane its normal points to (no bounding box)."""

import math

import numpy as np

from ..deck.signature import Arg, Float
from ..registry import style
from .region_base import Region


@style("region", "plane")
class RegionPlane(Region):
    """region ID plane px py pz nx ny nz [keywords]"""

    args = (Arg("px", Float()), Arg("py", Float()), Arg("pz", Float()),
            Arg("nx", Float()), Arg("ny", Float()), Arg("nz", Float()))

    def define(self, params, cmd):
        self.point = self.scale * np.array([params.px, params.py, params.pz])
        n = self.scale * np.array([params.nx, params.ny, params.nz])
        length2 = float(n[0] * n[0] + n[1] * n[1] + n[2] * n[2])
        if length2 == 0.0:
            raise cmd.error("Illegal region plane command")
        self.normal = n / math.sqrt(length2)
        self._p = [float(v) for v in self.point]
        self._n = [float(v) for v in self.normal]
        # a half space has no bounding box, whatever its side

    def _height(self, p):
        q, n = self._p, self._n
        return (p[0] - q[0]) * n[0] + (p[1] - q[1]) * n[1] + (p[2] - q[2]) * n[2]

    def inside(self, x):
        q, n = self._p, self._n
        # summed term by term as LIGGGHTS does (a matrix product may round differently)
        h = (x[:, 0] - q[0]) * n[0] + (x[:, 1] - q[1]) * n[1] + (x[:, 2] - q[2]) * n[2]
        return h >= 0.0

    def inside_point(self, px, py, pz):
        return self._height((px, py, pz)) >= 0.0

    def surface_interior(self, p, cut):
        h = self._height(p)
        return 0.0 <= h < cut

    def surface_exterior(self, p, cut):
        h = -self._height(p)
        return 0.0 <= h < cut
