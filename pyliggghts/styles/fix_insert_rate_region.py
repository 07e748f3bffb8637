"""fix insert/rate/region: particles into a region at a rate (fix_insert_rate_region.cpp).

    fix ID group insert/rate/region seed N [fix insert keywords ...] region ID [ntry_mc N] ...

LIGGGHTS derives it from fix insert/pack: the same region, positions, overlap check and the
region's generator reset to the seed + 12 before its Monte Carlo volume; what it inserts is a
rate, as fix insert/stream's: ``nparticles`` or ``mass`` in all, ``particlerate`` or ``massrate``
every ``insert_every`` steps (the number of one insertion: ``ninsert_per`` plus the fix's uniform
number, truncated), with ``maxattempt`` tries per particle.
"""

from ..deck.signature import Messages
from ..registry import style
from .fix_insert_base import FixInsert, insert_signature, reset_region_random
from .fix_insert_pack import OWN_KEYWORDS, SEED_OFFSET, FixInsertPack

# the keywords of fix insert/pack (LIGGGHTS reads them for this style too), then its own (none);
# a word that is none of them is LIGGGHTS' "unknown keyword or wrong keyword order"
SIGNATURE = insert_signature("insert/rate/region", OWN_KEYWORDS, (),
                             Messages(missing="", unknown="unknown keyword or wrong keyword order"))

EPSILON = 2.220446049250313e-16  # std::numeric_limits<double>::epsilon()


@style("fix", "insert/rate/region")
class FixInsertRateRegion(FixInsertPack):
    """fix insert/rate/region: particles into a region at a rate, up to a number or a mass."""

    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        # fix insert/pack has no total; this style has one unless nparticles or mass is INF
        self.ninsert_exists = not any(key in ("nparticles", "mass") and value is None
                                      for key, value in self.params.sequence)

    def calc_insertion_properties(self):
        if self.ins_region is None:
            raise self.fix_error("must define an insertion region")
        reset_region_random(self.sim, self.ins_region, self.seed + SEED_OFFSET)
        self.calc_region_volume_local()
        if (self.region_volume <= 0.0 or self.region_volume_local < 0.0
                or self.region_volume_local > self.region_volume + EPSILON):
            raise self.cmd.error("Fix insert: Region volume calculation with MC failed")
        if getattr(self.ins_region, "dynamic", False):
            raise self.fix_error("dynamic regions are not allowed")
        if self.insert_every < 0:
            raise self.fix_error("must define 'insert_every'")
        if self.insert_every == 0:
            raise self.fix_error("'insert_every' = once not allowed")
        if self.nflowrate > 0.0 and self.massflowrate > 0.0:
            raise self.fix_error("both 'nflowrate' and 'massflowrate' not allowed")
        if self.ninsert > 0 and self.massinsert > 0.0:
            raise self.fix_error("must not define both 'nparticles' and 'mass'")
        mass_expect = self.fix_distribution.massexpect
        if self.ninsert == 0 and self.ninsert_exists:
            if self.massinsert > 0.0:
                self.ninsert = int(self.massinsert / mass_expect)
            else:
                raise self.fix_error("must define either 'nparticles' or 'mass'")
        if self.nflowrate == 0.0:
            if self.massflowrate == 0.0:
                raise self.fix_error("must define either 'massrate' or 'particlerate'")
            self.nflowrate = self.massflowrate / mass_expect
        else:
            self.massflowrate = self.nflowrate * mass_expect
        self.ninsert_per = self.nflowrate * (float(self.insert_every) * self.sim.dt)
        if self.ninsert_exists:
            self.massinsert = float(self.ninsert) * mass_expect

    def calc_ninsert_this(self):
        if self.bbox_extends_outside_box() and "f" in "".join(self.sim.boundary):
            raise self.fix_error("Insertion region extends outside simulation box and a fixed boundary is used."
                                 "Please use non-fixed boundaries in this case only")
        return FixInsert.calc_ninsert_this(self)

    def calc_maxtry(self, ninsert_this):
        return ninsert_this * self.maxattempt
