"""region prism: a parallelepiped, the block xlo..xhi, ylo..yhi, zlo..zhi sheared by the tilts
xy, xz and yz (the edges a = (xhi-xlo, 0, 0), b = (xy, yhi-ylo, 0), c = (xz, yz, zhi-zlo))."""

import math

import numpy as np

from ..deck.signature import Arg, Float
from ..registry import style
from .region_base import BIG, Bound, Region

_SIDES = ("xlo", "xhi", "ylo", "yhi", "zlo", "zhi")
_ILLEGAL = "Illegal region prism command"


def _cross(u, v):
    return np.array([u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]])


def _segment_distance(a, b, p):
    ab = b - a
    t = min(max(float((p - a) @ ab) / float(ab @ ab), 0.0), 1.0)
    return float(np.linalg.norm(p - (a + t * ab)))


@style("region", "prism")
class RegionPrism(Region):
    """region ID prism xlo xhi ylo yhi zlo zhi xy xz yz [keywords]"""

    args = tuple(Arg(name, Bound()) for name in _SIDES) + (Arg("xy", Float()), Arg("xz", Float()),
                                                              Arg("yz", Float()))

    def define(self, params, cmd):
        b = [self.bound(getattr(params, name), k // 2, k % 2, cmd) for k, name in enumerate(_SIDES)]
        xlo, xhi, ylo, yhi, zlo, zhi = (float(v) for v in b)
        xy, xz, yz = (float(self.scale[0] * params.xy), float(self.scale[0] * params.xz),
                      float(self.scale[1] * params.yz))
        if xlo >= xhi or ylo >= yhi or zlo >= zhi:
            raise cmd.error(_ILLEGAL)
        unbounded = [lo == -BIG and hi == BIG for lo, hi in ((xlo, xhi), (ylo, yhi), (zlo, zhi))]
        # a tilt needs both of the dimensions it couples bounded on some side
        for tilt, (i, j) in ((xy, (0, 1)), (xz, (0, 2)), (yz, (1, 2))):
            if tilt != 0.0 and (unbounded[i] or unbounded[j]):
                raise cmd.error(_ILLEGAL)
        ext_xlo = min(xlo, xlo + xy)
        ext_xlo = min(ext_xlo, ext_xlo + xz)
        ext_xhi = max(xhi, xhi + xy)
        ext_xhi = max(ext_xhi, ext_xhi + xz)
        self.set_extent([ext_xlo, min(ylo, ylo + yz), zlo], [ext_xhi, max(yhi, yhi + yz), zhi])
        self.origin = np.array([xlo, ylo, zlo])
        # the edge vectors as the columns of an upper triangular matrix, and its inverse
        h = np.array([[xhi - xlo, xy, xz], [0.0, yhi - ylo, yz], [0.0, 0.0, zhi - zlo]])
        self.hinv = np.zeros((3, 3))
        self.hinv[0, 0] = 1.0 / h[0, 0]
        self.hinv[0, 1] = -h[0, 1] / (h[0, 0] * h[1, 1])
        self.hinv[0, 2] = (h[0, 1] * h[1, 2] - h[0, 2] * h[1, 1]) / (h[0, 0] * h[1, 1] * h[2, 2])
        self.hinv[1, 1] = 1.0 / h[1, 1]
        self.hinv[1, 2] = -h[1, 2] / (h[1, 1] * h[2, 2])
        self.hinv[2, 2] = 1.0 / h[2, 2]
        self._hinv = [[float(v) for v in row] for row in self.hinv]
        self._o = [xlo, ylo, zlo]
        ea, eb, ec = h[:, 0], h[:, 1], h[:, 2]
        self.edges = (ea, eb, ec)
        clo = self.origin
        chi = clo + ea + eb + ec
        # the six faces: a point on it, its unit normal into the prism, and its two edges
        faces = []
        for u, v, w in ((ea, eb, ec), (ea, ec, eb), (eb, ec, ea)):
            n = _cross(u, v)
            n = n / np.linalg.norm(n)
            if n @ w < 0.0:
                n = -n
            faces.append((clo, n, u, v))
            faces.append((chi, -n, -u, -v))
        self.faces = faces

    def _tilt(self, px, py, pz):
        hi, o = self._hinv, self._o
        dx, dy, dz = px - o[0], py - o[1], pz - o[2]
        return (hi[0][0] * dx + hi[0][1] * dy + hi[0][2] * dz, hi[1][1] * dy + hi[1][2] * dz, hi[2][2] * dz)

    def inside(self, x):
        d = x - self.origin
        h = self.hinv
        a = h[0, 0] * d[:, 0] + h[0, 1] * d[:, 1] + h[0, 2] * d[:, 2]
        b = h[1, 1] * d[:, 1] + h[1, 2] * d[:, 2]
        c = h[2, 2] * d[:, 2]
        return (a >= 0.0) & (a <= 1.0) & (b >= 0.0) & (b <= 1.0) & (c >= 0.0) & (c <= 1.0)

    def inside_point(self, px, py, pz):
        a, b, c = self._tilt(px, py, pz)
        return 0.0 <= a <= 1.0 and 0.0 <= b <= 1.0 and 0.0 <= c <= 1.0

    def _heights(self, p):
        p = np.asarray(p, dtype=np.float64)
        return [float((p - corner) @ n) for corner, n, _, _ in self.faces]

    def surface_interior(self, p, cut):
        hs = self._heights(p)
        if min(hs) < 0.0:
            return False
        return min(hs) < cut

    def surface_exterior(self, p, cut):
        hs = self._heights(p)
        if min(hs) <= -cut or min(hs) > 0.0:
            return False
        return self._surface_distance(np.asarray(p, dtype=np.float64)) < cut

    def _surface_distance(self, p):
        """The distance from p to the nearest point of the prism's six faces."""
        best = math.inf
        for corner, n, u, v in self.faces:
            # p projected onto the face's plane, written as corner + s u + t v
            q = p - ((p - corner) @ n) * n
            m = np.array([[u @ u, u @ v], [u @ v, v @ v]])
            s, t = np.linalg.solve(m, np.array([(q - corner) @ u, (q - corner) @ v]))
            if 0.0 <= s <= 1.0 and 0.0 <= t <= 1.0:
                d = abs(float((p - corner) @ n))
            else:
                c0, c1, c2, c3 = corner, corner + u, corner + u + v, corner + v
                d = min(_segment_distance(c0, c1, p), _segment_distance(c1, c2, p),
                        _segment_distance(c2, c3, p), _segment_distance(c3, c0, p))
            best = min(best, d)
        return best
