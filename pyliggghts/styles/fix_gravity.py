"""fix gravity: a constant acceleration on every atom of the group."""

import math

from ..deck.signature import Arg, Choice, Float, Messages, Signature, Variants
from ..deck.values import var_name
from ..engine.integrate import gravity_rows
from ..engine.stage_kernels import POST_FORCE, atom_kernel, run_atom_kernel
from ..errors import DeckError
from ..registry import style
from .base import Fix


@atom_kernel
def gravity_post_force(lo, hi, x, v, omega, f, torque, radius, rmass, atype, mask, dt, ip, fp):
    """ip: the group bit; fp: the acceleration."""
    gravity_rows(lo, hi, f, rmass, mask, ip[0], fp[0], fp[1], fp[2])


ILLEGAL = "Illegal fix gravity command"


class Constant(Float):
    """A number of fix gravity: LIGGGHTS also takes a variable (v_name), pyliggghts does not yet."""

    def read(self, word):
        if var_name(word) is not None:
            raise DeckError("Fix gravity with variables is not supported by pyliggghts")
        return super().read(word)


def _style(name, *values):
    return Signature("fix gravity", most=2 + len(values), messages=Messages.wrong_count(ILLEGAL),
                     args=(Arg("magnitude", Constant(), doc="the acceleration"), Arg("style", Choice(name)))
                     + tuple(Arg(v, Constant()) for v in values))


SIGNATURE = Variants("fix gravity", at=1, least=2, missing=ILLEGAL, unknown=ILLEGAL, table={
    "chute": _style("chute", "angle"),
    "spherical": _style("spherical", "phi", "theta"),
    "vector": _style("vector", "x", "y", "z"),
})


@style("fix", "gravity")
class FixGravity(Fix):
    compiled_kernel = staticmethod(gravity_post_force)
    signature = SIGNATURE

    def style_error(self, text):
        return self.cmd.error(text)  # LIGGGHTS' fix gravity words its messages without the fix's name

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        if params.variant == "vector":
            xdir, ydir, zdir = params.x, params.y, params.z
            length = math.sqrt(xdir * xdir + ydir * ydir + zdir * zdir)
            if length == 0.0:
                raise cmd.error("Gravity direction vector = 0")
            g = (xdir / length, ydir / length, zdir / length)
        elif params.variant == "chute":
            g = self._spherical(0.0, 180.0 - params.angle)
        else:
            g = self._spherical(params.phi, params.theta)
        self.acc = tuple(params.magnitude * c for c in g)

    @staticmethod
    def _spherical(phi, theta):
        d = math.pi / 180.0
        return (math.sin(d * theta) * math.cos(d * phi), math.sin(d * theta) * math.sin(d * phi),
                math.cos(d * theta))

    def setup(self):
        self.post_force()

    def compiled_part(self, plan):
        return plan.add_atom_kernel(POST_FORCE, self.compiled_kernel, (self.groupbit,), self.acc)

    def post_force(self):
        run_atom_kernel(self.compiled_kernel, self.sim.atoms, self.sim.dt, (self.groupbit,), self.acc)
