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


from ..deck import numbers
from ..engine import materials
from ..engine.multicontact_lists import MulticontactLists
from ..errors import DeckError
from ..registry import style
from .base import Fix

DEFAULT_GAMMA = 1.125

def numeric(word, cmd):
    """A floating point parameter the way LIGGGHTS reads one (force->numeric)."""
    try:
        return numbers.numeric(word)
    except DeckError as err:
        raise cmd.error(err.message) from None


@style("fix", "multicontact/halfspace")
class FixMultiContactHalfSpace(Fix):
    # its material checks come before the pair style's, as LIGGGHTS reports them
    init_before_pair = True
    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        self.gamma = DEFAULT_GAMMA
        self.cutoff = None  # contact_property_cutOff; None: LIGGGHTS 3.8's range
        self.mpr = 1.0  # max_penetration_ratio; 1: the standard model
        words = self.args
        i = 0
        while i < len(words):
            key = words[i]
            if key not in ("geometric_prefactor", "contact_property_cutOff", "max_penetration_ratio"):
                raise self.fix_error(f"unknown keyword or wrong keyword order: {key}")
            if i + 2 > len(words):
                raise self.fix_error(f"not enough arguments for keyword '{key}'")
            value = numeric(words[i + 1], cmd)
            if key == "geometric_prefactor":
                if value <= 0.0:
                    raise self.fix_error("geometric_prefactor > 0 required")
                self.gamma = value
            elif key == "contact_property_cutOff":
                if value <= 0.0:
                    raise self.fix_error("contact_property_cutOff > 0 required")
                self.cutoff = value
            else:
                if not 0.0 <= value <= 1.0:
                    raise self.fix_error("0 <= max_penetration_ratio <= 1 required")
                self.mpr = value
            i += 2
        # per-type material of the particle that deforms (index 0 unused), read in init()
        self.youngs = None
        self.poisson = None

    def fix_error(self, text):
        return self.cmd.error(f"Fix {self.style_name} (id {self.id}): {text}")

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
