"""fix adapt: atom diameters set from a variable during a run (LIGGGHTS 3.8's fix_adapt.cpp).

    fix ID group adapt N atom diameter v_name [reset yes|no] [scale yes|no]

At the set-up of each run (setup_pre_force) and then at the pre_force stage of every step that is
a multiple of N (N = 0: at the set-up only), the variable is evaluated (an equal-style variable:
one value for the group; an atom-style one: a value per atom) and each atom of the group gets it
as its diameter, its mass following at the density it had (rmass / (4/3 pi r^3) before the
change).  ``scale yes`` multiplies the old diameter by the value instead.  ``reset`` restores
nothing for atom settings in LIGGGHTS 3.8 (its restore step leaves the atoms as they are), so it
is read and has no effect here either.

A fix adapt makes the radii vary during the run (LIGGGHTS' radvary): the neighbour-list rebuild
check then takes each atom's change of radius since the build into account, as LIGGGHTS does.

The compiled step hands the adapt steps back to Python (``FastPlan.add_python_pre_force``): the
variable is a formula of the deck, evaluated by numpy over the atoms, between the step's rebuild
check and its forces.

LIGGGHTS' other forms, ``pair`` (a pair style's coefficient) and ``kspace``, and ``atom charge``,
are refused: the granular pair style has no coefficient fix adapt can reach, there is no kspace
style and the granular atom styles have no charge.
"""

import math

import numpy as np

from ..deck.signature import Arg, Choice, Int, Keyword, Messages, Signature, VarRef, Word
from ..registry import style
from .base import Fix

ILLEGAL = "Illegal fix adapt command"
YES_NO = Choice("yes", "no", message=ILLEGAL)
ADAPTATIONS = ("pair", "kspace", "atom")

SIGNATURE = Signature(
    "fix adapt", messages=Messages(too_few=ILLEGAL, missing=ILLEGAL, unknown=ILLEGAL),
    args=(Arg("N", Int(ge=0, message=ILLEGAL), attr="nevery",
              doc="steps between two adaptations (0: at the set-up of each run only)"),),
    keywords=(
        Keyword("pair", (Word(), Word(), Word(), Word(), VarRef(ILLEGAL)), repeat="list",
                meta=("pstyle", "pparam", "I", "J", "v_name"), doc="refused: a pair style's coefficient"),
        Keyword("kspace", VarRef(ILLEGAL), repeat="list", meta=("v_name",), doc="refused: no kspace style"),
        Keyword("atom", (Choice("diameter", "charge", message=ILLEGAL), VarRef(ILLEGAL)), repeat="list",
                meta=("diameter|charge", "v_name"), doc="diameter: the atoms' diameter (mass follows)"),
        Keyword("reset", YES_NO, default="no", doc="restore the settings after the run (none for atoms)"),
        Keyword("scale", YES_NO, default="no", doc="the value multiplies the old diameter"),
    ))

VOLUME_FACTOR = 4.0 * math.pi / 3.0  # LIGGGHTS' 4.0*MY_PI/3.0, multiplied by r three times


@style("fix", "adapt")
class FixAdapt(Fix):
    signature = SIGNATURE
    rad_mass_vary = True

    def style_error(self, text):
        return self.cmd.error(text)  # LIGGGHTS words fix adapt's messages without the fix's name

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        self.nevery = params.nevery
        words = [key for key, _ in params.sequence]
        # LIGGGHTS reads the adaptations first, then the options
        if not any(w in ADAPTATIONS for w in words) or any(
                w in ADAPTATIONS for k, w in enumerate(words) if any(o not in ADAPTATIONS for o in words[:k])):
            raise cmd.error(ILLEGAL)
        if params.pair:
            raise cmd.error("fix adapt pair is not supported by pyliggghts yet (only 'atom diameter')")
        self.kspace = bool(params.kspace)
        self.adaptations = list(params.atom)  # (diameter|charge, variable name)
        self.scale = params.scale == "yes"
        self.reset = params.reset == "yes"

    # ---- set-up -------------------------------------------------------------------------------
    def init(self):
        table = self.sim.ctx.variables
        for _, name in self.adaptations:
            var = table.table.get(name)
            if var is None:
                raise self.cmd.error("Variable name for fix adapt does not exist")
            if var.style not in ("equal", "atom"):
                raise self.cmd.error("Variable for fix adapt is invalid style")
        if self.kspace:
            raise self.cmd.error("Fix adapt kspace style does not exist")
        for what, _ in self.adaptations:
            if what == "charge":
                raise self.cmd.error("Fix adapt requires atom attribute charge")
        self.sim.radvary = True

    def compiled_part(self, plan):
        return plan.add_python_pre_force(self)

    def next_pre_force(self, step):
        """The first step from ``step`` on at which pre_force adapts (-1: none)."""
        if self.nevery == 0:
            return -1
        return -(-step // self.nevery) * self.nevery

    # ---- the stages ---------------------------------------------------------------------------
    def setup_pre_force(self):
        self.change_settings()

    def pre_force(self):
        if self.nevery == 0 or self.sim.ntimestep % self.nevery:
            return
        self.change_settings()

    def change_settings(self):
        sim = self.sim
        ctx = sim.ctx
        a = sim.atoms
        for _, name in self.adaptations:
            inside = np.flatnonzero((a.mask & self.groupbit) != 0)
            if ctx.variables[name].style == "equal":
                value = np.full(len(inside), ctx.variables.compute_equal(name))
            else:
                value = ctx.atom_variable(name, self.groupbit)[inside]
            r = a.radius[inside]
            density = a.rmass[inside] / (VOLUME_FACTOR * r * r * r)
            if self.scale:
                value = value * (r * 2.0)
            r = 0.5 * value
            a.radius[inside] = r
            a.rmass[inside] = VOLUME_FACTOR * r * r * r * density
