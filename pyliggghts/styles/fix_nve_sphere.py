"""fix nve/sphere: constant-energy integration of translation and rotation of spheres."""

from ..deck.signature import Choice, Keyword, Messages, Signature
from ..engine.integrate import nve_sphere_final, nve_sphere_initial
from ..registry import style
from .base import Fix

ILLEGAL = "Illegal fix nve/sphere command"

SIGNATURE = Signature("fix nve/sphere", keywords=(
    Keyword("update", Choice("dipole", message=ILLEGAL), doc="LIGGGHTS' dipole update: refused"),
), messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL))


@style("fix", "nve/sphere")
class FixNVESphere(Fix):
    signature = SIGNATURE

    def style_error(self, text):
        return self.cmd.error(text)

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        if self.params.update == "dipole":
            raise cmd.error("Fix nve/sphere update dipole is not supported by pyliggghts")
        if sim.atom_style not in ("sphere", "granular"):
            raise cmd.error("Fix nve/sphere requires atom style sphere")

    def init(self):
        self.dtv = self.sim.dt
        self.dtf = 0.5 * self.sim.dt

    def compiled_part(self, plan):
        plan.add_integrator(self.groupbit)

    def initial_integrate(self):
        a = self.sim.atoms
        nve_sphere_initial(a.x, a.v, a.omega, a.f, a.torque, a.radius, a.rmass, a.mask, self.groupbit,
                           self.dtv, self.dtf)

    def final_integrate(self):
        a = self.sim.atoms
        nve_sphere_final(a.v, a.omega, a.f, a.torque, a.radius, a.rmass, a.mask, self.groupbit, self.dtf)
