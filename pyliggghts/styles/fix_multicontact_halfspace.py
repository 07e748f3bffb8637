"""fix multicontact/halfspace: the multicontact model of Brodu et al. (2015).

    fix ID group multicontact/halfspace [geometric_prefactor gamma] [contact_property_cutOff d]
                                         [max_penetration_ratio mpr]

The keywords may come in any order; a repeated keyword keeps its last value.  LIGGGHTS 3.8 knows
only ``geometric_prefactor``; the other two follow the newer manual (docs/multicontact.md gives
their definitions).  With neither of them the model is exactly LIGGGHTS 3.8's.

The checks that need the rest of the deck (a granular pair style with ``surface multicontact``,
the same surface model on every ``fix wall/gran``, Young's modulus and Poisson's ratio) run in
``init()`` at the start of a run; their messages still name this fix's line.  The sums themselves
are ``pyliggghts.engine.multicontact``.
"""


from ..deck.signature import Float, Keyword, Signature
from ..engine import materials
from ..engine.multicontact_lists import MulticontactLists
from ..errors import DeckError
from ..registry import style
from .base import Fix

DEFAULT_GAMMA = 1.125

SIGNATURE = Signature("fix multicontact/halfspace", keywords=(
    Keyword("geometric_prefactor", Float(gt=0.0), default=DEFAULT_GAMMA, meta=("gamma",),
            doc="the prefactor of the contact's geometry (LIGGGHTS 3.8's only keyword)"),
    Keyword("contact_property_cutOff", Float(gt=0.0), default=None, meta=("d",),
            doc="range of the multicontact sums (none: LIGGGHTS 3.8's)"),
    Keyword("max_penetration_ratio", Float(ge=0.0, le=1.0), default=1.0, meta=("mpr",),
            doc="1: the standard model; 0: the base contact law alone"),
), syntax="fix ID group-ID multicontact/halfspace [geometric_prefactor gamma] "
          "[contact_property_cutOff d] [max_penetration_ratio mpr]")


@style("fix", "multicontact/halfspace")
class FixMultiContactHalfSpace(Fix):
    # its material checks come before the pair style's, as LIGGGHTS reports them
    init_before_pair = True
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.gamma = self.params.geometric_prefactor
        self.cutoff = self.params.contact_property_cutOff  # None: LIGGGHTS 3.8's range
        self.mpr = self.params.max_penetration_ratio  # 1: the standard model
        # per-type material of the particle that deforms (index 0 unused), read in init()
        self.youngs = None
        self.poisson = None

    @property
    def standard(self):
        """True when the model is LIGGGHTS 3.8's (no cutoff keyword, mpr = 1)."""
        return self.cutoff is None and self.mpr >= 1.0

    def init(self):
        sim = self.sim
        pair = sim.pair
        if pair is None or "gran" not in (getattr(pair, "style_name", None) or ""):
            raise self.fix_error("Please use a granular pair style before using this fix")
        if getattr(getattr(pair, "model", None), "surface", None) != "multicontact":
            raise self.fix_error("Surface model is not multicontact")
        for wall in sim.fixes_of_style("wall/gran"):
            if getattr(getattr(wall, "model", None), "surface", None) != "multicontact":
                raise self.fix_error("Surface model of wall is not multicontact")
        ntypes = sim.ntypes
        caller = self.style_name
        try:
            self.youngs = materials.require(sim, "youngsModulus", caller).per_type(ntypes, caller)
            self.poisson = materials.require(sim, "poissonsRatio", caller).per_type(ntypes, caller)
        except DeckError as err:
            # the message is LIGGGHTS'; the place, unless known better, is this fix's line
            raise err.located(self.cmd.file, self.cmd.line) from None
        self.lists = MulticontactLists(sim, self) if self.mpr > 0.0 else None

    def setup_pre_force(self):
        # a later run starts from the records the last step left, as the next step would
        self.pre_force()

    def compiled_part(self, plan):
        # with max_penetration_ratio 0 the fix computes nothing: the base law runs unchanged
        return plan.set_multicontact(self) if self.lists is not None else None

    def pre_force(self):
        if self.lists is not None:
            self.lists.update()
