"""The lattice command: LIGGGHTS' Lattice (lattice.cpp), the points create_atoms fills and the
spacings that ``units lattice`` scales by.

A lattice maps lattice coordinates (unit cells of the primitive vectors a1, a2, a3) to box
coordinates: ``box = R * scale * P * lattice + spacing * origin``, P the primitive vectors as
columns, R the normalised orient vectors as rows.  The sums are written out term by term, in
LIGGGHTS' order, so that the points are LIGGGHTS' to the last bit (a matrix product may sum
otherwise); every method takes an (n, 3) array.
"""

import math

import numpy as np

from ..deck.signature import Arg, Choice, Float, Int, Keyword, Messages, Signature
from ..errors import DeckError
from ..registry import command

ILLEGAL = "Illegal lattice command"
BIG = 1.0e20

# the basis atoms of each style, fractions of the unit cell, in LIGGGHTS' order
BASIS = {
    "sc": ((0.0, 0.0, 0.0),),
    "bcc": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.5)),
    "fcc": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.0), (0.5, 0.0, 0.5), (0.0, 0.5, 0.5)),
    "hcp": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.0), (0.5, 5.0 / 6.0, 0.5), (0.0, 1.0 / 3.0, 0.5)),
    "diamond": ((0.0, 0.0, 0.0), (0.0, 0.5, 0.5), (0.5, 0.0, 0.5), (0.5, 0.5, 0.0),
                (0.25, 0.25, 0.25), (0.25, 0.75, 0.75), (0.75, 0.25, 0.75), (0.75, 0.75, 0.25)),
    "sq": ((0.0, 0.0, 0.0),),
    "sq2": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.0)),
    "hex": ((0.0, 0.0, 0.0), (0.5, 0.5, 0.0)),
    "custom": (),
}
STYLES_2D = ("sq", "sq2", "hex")


def _cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def _dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


class Lattice:
    """One lattice: ``style``, ``scale``, ``basis`` (nbasis, 3), ``xlattice`` … (the spacings)."""

    def __init__(self, style, scale, origin=(0.0, 0.0, 0.0), orient=((1, 0, 0), (0, 1, 0), (0, 0, 1)),
                 a=None, basis=(), spacing=None, units="si", error=DeckError):
        self.style = style
        self.basis = np.array(BASIS.get(style, ()) + tuple(basis), dtype=np.float64).reshape(-1, 3)
        self.nbasis = len(self.basis)
        if style == "none":
            self.scale = 1.0
            self.xlattice = self.ylattice = self.zlattice = scale
            return
        self.origin = tuple(float(v) for v in origin)
        self.orient = tuple(tuple(int(c) for c in v) for v in orient)
        if a is None:
            a = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            if style in ("hex", "hcp"):
                a[1][1] = math.sqrt(3.0)
            if style == "hcp":
                a[2][2] = math.sqrt(8.0 / 3.0)
        self.a = [list(map(float, v)) for v in a]
        if self.nbasis == 0:
            raise error("No basis atoms in lattice")
        ox, oy, oz = self.orient
        if _dot(ox, oy) or _dot(oy, oz) or _dot(ox, oz):
            raise error("Lattice orient vectors are not orthogonal")
        if _dot(_cross(ox, oy), oz) <= 0:
            raise error("Lattice orient vectors are not right-handed")
        a1, a2, a3 = self.a
        if any(_dot(c, c) == 0.0 for c in (_cross(a1, a2), _cross(a2, a3), _cross(a1, a3))):
            raise error("Lattice primitive vectors are collinear")
        if spacing is not None and min(spacing) <= 0.0:
            raise error("Lattice spacings are invalid")
        if units == "lj":  # the scale is the reduced density rho*: the lattice constant follows
            volume = _dot(a1, _cross(a2, a3))
            scale = pow(self.nbasis / volume / scale, 1.0 / 3.0)
        self.scale = scale
        self._transform(error)
        if spacing is None:
            # the bounding box of the unit cell in box coordinates (without the origin's shift)
            self.xlattice = self.ylattice = self.zlattice = 0.0
            corners = np.array([(i, j, k) for k in (0.0, 1.0) for j in (0.0, 1.0) for i in (0.0, 1.0)])
            box = self.lattice2box(corners)
            self.xlattice, self.ylattice, self.zlattice = (float(box[:, d].max() - box[:, d].min())
                                                           for d in range(3))
        else:
            self.xlattice, self.ylattice, self.zlattice = (s * scale for s in spacing)

    @property
    def spacings(self):
        return np.array([self.xlattice, self.ylattice, self.zlattice])

    def _transform(self, error):
        a1, a2, a3 = self.a
        p = [[a1[0], a2[0], a3[0]], [a1[1], a2[1], a3[1]], [a1[2], a2[2], a3[2]]]
        det = (p[0][0] * p[1][1] * p[2][2] + p[0][1] * p[1][2] * p[2][0] + p[0][2] * p[1][0] * p[2][1]
               - p[0][0] * p[1][2] * p[2][1] - p[0][1] * p[1][0] * p[2][2] - p[0][2] * p[1][1] * p[2][0])
        if det == 0.0:
            raise error("Degenerate lattice primitive vectors")
        inv = [[0.0] * 3 for _ in range(3)]
        inv[0][0] = (p[1][1] * p[2][2] - p[1][2] * p[2][1]) / det
        inv[1][0] = (p[1][2] * p[2][0] - p[1][0] * p[2][2]) / det
        inv[2][0] = (p[1][0] * p[2][1] - p[1][1] * p[2][0]) / det
        inv[0][1] = (p[0][2] * p[2][1] - p[0][1] * p[2][2]) / det
        inv[1][1] = (p[0][0] * p[2][2] - p[0][2] * p[2][0]) / det
        inv[2][1] = (p[0][1] * p[2][0] - p[0][0] * p[2][1]) / det
        inv[0][2] = (p[0][1] * p[1][2] - p[0][2] * p[1][1]) / det
        inv[1][2] = (p[0][2] * p[1][0] - p[0][0] * p[1][2]) / det
        inv[2][2] = (p[0][0] * p[1][1] - p[0][1] * p[1][0]) / det
        rows = []
        for v in self.orient:
            length = math.sqrt(float(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]))
            if length == 0.0:
                raise error("Zero-length lattice orient vector")
            rows.append([v[0] / length, v[1] / length, v[2] / length])
        self.primitive, self.priminv, self.rotaterow = p, inv, rows
        self.rotatecol = [[rows[c][r] for c in range(3)] for r in range(3)]

    def lattice2box(self, pts):
        """Box coordinates of the lattice points ``pts`` (n, 3)."""
        p, r, s = self.primitive, self.rotaterow, self.scale
        x, y, z = pts[:, 0], pts[:, 1], pts[:, 2]
        x1 = (p[0][0] * x + p[0][1] * y + p[0][2] * z) * s
        y1 = (p[1][0] * x + p[1][1] * y + p[1][2] * z) * s
        z1 = (p[2][0] * x + p[2][1] * y + p[2][2] * z) * s
        out = np.empty((len(pts), 3))
        out[:, 0] = r[0][0] * x1 + r[0][1] * y1 + r[0][2] * z1 + self.xlattice * self.origin[0]
        out[:, 1] = r[1][0] * x1 + r[1][1] * y1 + r[1][2] * z1 + self.ylattice * self.origin[1]
        out[:, 2] = r[2][0] * x1 + r[2][1] * y1 + r[2][2] * z1 + self.zlattice * self.origin[2]
        return out

    def box2lattice(self, pts):
        """Lattice coordinates of the box points ``pts`` (n, 3)."""
        q, c, s = self.priminv, self.rotatecol, self.scale
        x = pts[:, 0] - self.xlattice * self.origin[0]
        y = pts[:, 1] - self.ylattice * self.origin[1]
        z = pts[:, 2] - self.zlattice * self.origin[2]
        x1 = (c[0][0] * x + c[0][1] * y + c[0][2] * z) / s
        y1 = (c[1][0] * x + c[1][1] * y + c[1][2] * z) / s
        z1 = (c[2][0] * x + c[2][1] * y + c[2][2] * z) / s
        out = np.empty((len(pts), 3))
        out[:, 0] = q[0][0] * x1 + q[0][1] * y1 + q[0][2] * z1
        out[:, 1] = q[1][0] * x1 + q[1][1] * y1 + q[1][2] * z1
        out[:, 2] = q[2][0] * x1 + q[2][1] * y1 + q[2][2] * z1
        return out


def current_lattice(sim):
    """The deck's lattice, or LIGGGHTS' default ``lattice none 1.0``."""
    lattice = getattr(sim, "lattice", None)
    return lattice if lattice is not None else Lattice("none", 1.0)


_STYLE = Choice(*BASIS, "none", message=ILLEGAL)
_FRACTION = Float(ge=0.0, lt=1.0, message=ILLEGAL)
_XYZ = (Float(), Float(), Float())
_NON_CUSTOM = "Invalid option in lattice command for non-custom style"
LATTICE = Signature("lattice", messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL),
                    args=(Arg("style", _STYLE), Arg("scale", Float(), doc="lattice constant (si, cgs) or "
                                                                          "reduced density (lj)")),
                    keywords=(
                        Keyword("origin", (_FRACTION,) * 3, meta=("x", "y", "z"), default=(0.0, 0.0, 0.0)),
                        Keyword("orient", (Choice("x", "y", "z", message=ILLEGAL), Int(), Int(), Int()),
                                meta=("dim", "i", "j", "k"), repeat="list"),
                        Keyword("spacing", _XYZ, meta=("dx", "dy", "dz")),
                        Keyword("a1", _XYZ, meta=("x", "y", "z"), doc="custom only"),
                        Keyword("a2", _XYZ, meta=("x", "y", "z"), doc="custom only"),
                        Keyword("a3", _XYZ, meta=("x", "y", "z"), doc="custom only"),
                        Keyword("basis", (_FRACTION,) * 3, meta=("x", "y", "z"), repeat="list",
                                doc="custom only"),
                    ))


def _words_before_box(ctx, cmd):
    if not cmd.args:
        raise cmd.error(ILLEGAL)
    if cmd.args[0] == "none":
        if len(cmd.args) != 2:
            raise cmd.error(ILLEGAL)
        return
    if cmd.args[0] in STYLES_2D:  # pyliggghts' simulations are 3d
        raise cmd.error("Lattice style incompatible with simulation dimension")


@command("lattice", LATTICE, before=_words_before_box)
def lattice(ctx, cmd, params):
    sim = ctx.sim
    if params.style == "none":
        if params.scale <= 0.0:
            raise cmd.error(ILLEGAL)
        sim.lattice = Lattice("none", params.scale)
        return
    if params.scale <= 0.0:
        raise cmd.error(ILLEGAL)
    if params.style != "custom":
        for name in ("a1", "a2", "a3", "basis"):
            if name in params.given:
                raise cmd.error(_NON_CUSTOM)
    orient = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]
    for dim, i, j, k in params.orient:
        orient["xyz".index(dim)] = [i, j, k]
    a = None
    if params.style == "custom":
        a = [list(getattr(params, n) or default) for n, default in
             (("a1", (1.0, 0.0, 0.0)), ("a2", (0.0, 1.0, 0.0)), ("a3", (0.0, 0.0, 1.0)))]
    sim.lattice = Lattice(params.style, params.scale, origin=params.origin, orient=orient, a=a,
                          basis=tuple(params.basis), spacing=params.spacing, units=sim.units, error=cmd.error)
    lat = sim.lattice
    ctx.message(f"Lattice spacing in x,y,z = {lat.xlattice:g} {lat.ylattice:g} {lat.zlattice:g}")
