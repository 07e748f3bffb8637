"""fix insert/pack: fill a region up to a target at each insertion step (fix_insert_pack.cpp).

The target is one of a volume fraction, a number of particles or a mass in the region; what is
already in the region (all atoms, not only the fix's group) counts.  Positions are drawn in the
region (its bounding box, each point tried against the region) from the region's generator, reset
to the insertion seed + 12 at the first set-up, right before the region's Monte Carlo volume
(``ntry_mc`` points) that the volume fraction target uses.
"""

import math

import numpy as np

from ..deck.signature import ID, Choice, Keyword
from ..registry import style
from .fix_insert_base import Atof, Atoi, FixInsert, insert_signature, reset_region_random

SEED_OFFSET = 12
SMALL = 1e-8  # region.cpp's margin for bbox_extends_outside_box

OWN_KEYWORDS = (
    Keyword("region", ID(), doc="the insertion region"),
    Keyword("volumefraction_region", Atof(ge=0.0, le=1.0, message="Invalid volumefraction"), default=0.0,
            doc="target: the volume fraction of the region the particles fill"),
    Keyword("particles_in_region", Atoi(gt=0, message="'ntotal_region' > 0 required"), default=0,
            doc="target: the number of particles in the region"),
    Keyword("mass_in_region", Atof(gt=0.0, message="'masstotal_region' > 0 required"), default=0.0,
            doc="target: the mass in the region"),
    Keyword("ntry_mc", Atoi(ge=1000, message="ntry_mc must be > 1000"), default=100000,
            doc="points of the Monte Carlo volume of the region"),
    Keyword("warn_region", Choice("yes", "no", message="expecting 'yes' or 'no' after 'warn_region'"),
            default="yes", doc="refuse a region outside the box with fixed boundaries"),
    Keyword("check_dist_from_subdomain_border",
            Choice("yes", "no", message="expecting 'yes' or 'no' after 'check_dist_from_subdomain_border'"),
            default="yes", doc="no particle closer to the (sub)domain's sides than its radius"),
)

SIGNATURE = insert_signature("insert/pack", OWN_KEYWORDS)


@style("fix", "insert/pack")
class FixInsertPack(FixInsert):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        p = self.params
        self.ins_region = None
        self.idregion = p.region
        if p.region is not None:
            if p.region not in sim.regions:
                raise self.fix_error("region ID does not exist")
            self.ins_region = sim.regions[p.region]
        self.volumefraction_region = p.volumefraction_region
        self.ntotal_region = p.particles_in_region
        self.masstotal_region = p.mass_in_region
        self.ntry_mc = p.ntry_mc
        self.warn_region = p.warn_region == "yes"
        self.check_dist_from_subdomain_border = p.check_dist_from_subdomain_border == "yes"
        self.region_volume = 0.0
        self.region_volume_local = 0.0
        self.insertion_ratio = 0.0
        self.ninsert_exists = False  # no total: the region is filled again at each insertion

    def init(self):
        super().init()
        if self.ins_region is not None:
            if self.idregion not in self.sim.regions:
                raise self.fix_error("regions used by this command must not be deleted")
            self.ins_region = self.sim.regions[self.idregion]

    def calc_insertion_properties(self):
        if self.ins_region is None:
            raise self.fix_error("must define an insertion region")
        reset_region_random(self.sim, self.ins_region, self.seed + SEED_OFFSET)
        self.calc_region_volume_local()
        if (self.region_volume <= 0.0 or self.region_volume_local < 0.0
                or (self.region_volume_local - self.region_volume) / self.region_volume > 1e-3):
            raise self.cmd.error("Fix insert: Region volume calculation with MC failed")
        if getattr(self.ins_region, "dynamic", False):
            raise self.fix_error("dynamic regions are not allowed")
        if self.insert_every < 0:
            raise self.fix_error("must define 'insert_every'")
        if self.ninsert > 0 or self.massinsert > 0.0:
            raise self.fix_error("specifying 'nparticles' or 'mass' not allowed")
        if self.nflowrate > 0.0 or self.massflowrate > 0.0:
            raise self.fix_error("specifying 'nflowrate' or 'massflowrate' not allowed")
        defined = sum((self.volumefraction_region > 0.0, self.ntotal_region > 0, self.masstotal_region > 0.0))
        if defined != 1:
            raise self.fix_error("must define exactly one keyword out of 'volumefraction_region', "
                                 "'particles_in_region', and 'mass_in_region'")

    def calc_region_volume_local(self):
        self.region_volume, self.region_volume_local = self.ins_region.volume_mc(
            self.sim, self.ntry_mc, self.all_in_flag, self.fix_distribution.max_r_bound())

    def bbox_extends_outside_box(self):
        reg = self.ins_region
        lo, hi = (np.asarray(b, dtype=np.float64) for b in self.sim.box)
        low = np.asarray(reg.extent_lo, dtype=np.float64) + SMALL
        high = np.asarray(reg.extent_hi, dtype=np.float64) - SMALL
        inside = bool(np.all(low >= lo) and np.all(low <= hi) and np.all(high >= lo) and np.all(high <= hi))
        return not inside

    def calc_ninsert_this(self):
        sim = self.sim
        if self.warn_region and self.bbox_extends_outside_box() and "f" in "".join(sim.boundary):
            raise self.fix_error("Insertion region extends outside simulation box and a fixed boundary is used."
                                 "Please use non-fixed boundaries in this case only")
        a = sim.atoms
        inside = self.ins_region.match(a.x) if a.n else np.zeros(0, dtype=bool)
        idx = np.flatnonzero(inside)
        np_region = len(idx)
        vol_region = 0.0
        mass_region = 0.0
        four_pi_3 = 4.0 * math.pi / 3.0
        for i in idx:  # summed in index order, as LIGGGHTS sums them
            r = a.radius[i]
            vol_region += four_pi_3 * r * r * r
            mass_region += a.rmass[i]
        if self.volumefraction_region > 0.0:
            target = self.volumefraction_region * self.region_volume
            n = int((target - vol_region) / self.fix_distribution.volexpect + self.random.uniform())
            self.insertion_ratio = vol_region / target
        elif self.ntotal_region > 0:
            n = self.ntotal_region - np_region
            self.insertion_ratio = float(np_region) / float(self.ntotal_region)
        elif self.masstotal_region > 0.0:
            n = int((self.masstotal_region - mass_region) / self.fix_distribution.massexpect + self.random.uniform())
            self.insertion_ratio = mass_region / self.masstotal_region
        else:
            raise self.cmd.error("Internal error in FixInsertPack::calc_ninsert_this()")
        if n < -200000:
            raise self.fix_error("overflow in particle number calculation: inserting too many particles in one step")
        n = max(n, 0)
        self.insertion_ratio = min(max(self.insertion_ratio, 0.0), 1.0)
        return n

    def insertion_fraction(self):
        if self.sim.box_change:
            self.calc_region_volume_local()
        return self.region_volume_local / self.region_volume

    def is_nearby(self, x, radius):
        """Atoms within reach of the region: within (their radius + the largest inserted radius)
        of it, or within the largest radius with all_in."""
        reg = self.ins_region
        out = np.zeros(len(radius), dtype=bool)
        for i in range(len(radius)):
            cut = self.maxrad if self.all_in_flag else radius[i] + self.maxrad
            out[i] = reg.match_expandby_cut(x[i], cut)
        return out

    def calc_maxtry(self, ninsert_this):
        if self.insertion_ratio >= 1.0:
            return ninsert_this * self.maxattempt
        return int(float(ninsert_this * self.maxattempt) / (1.0 - self.insertion_ratio))

    def _progress(self, done, total):
        if self.print_stats_during_flag and total >= 10 and done % (total // 10) == 0:
            from .fix_insert_base import screen

            screen(self.sim, f"insertion: proc 0 at {10 * done // (total // 10)} %")

    def _random_position(self, rbound):
        reg, sim = self.ins_region, self.sim
        if self.all_in_flag:
            return np.asarray(reg.generate_random_shrinkby_cut(sim, rbound, True), dtype=np.float64)
        return np.asarray(reg.generate_random(sim, True), dtype=np.float64)

    def x_v_omega(self, ninsert_this):
        nbodies = nspheres = 0
        mass = 0.0
        ntry = 0
        maxtry = self.calc_maxtry(ninsert_this)
        v = np.zeros(3)
        if not self.check_ol_flag:
            for itotal in range(ninsert_this):
                pti = self.pti_list[nbodies]
                self._progress(itotal, ninsert_this)
                pos = self._random_position(pti.r_bound)
                v = self.v_insert.copy()
                self.generate_random_velocity(v)
                if pos[0] == 0.0 and pos[1] == 0.0 and pos[2] == 0.0:
                    raise self.cmd.error("FixInsertPack::x_v_omega() illegal position")
                nspheres += pti.set_x_v_omega(pos, v, self.omega_insert)
                mass += pti.mass
                nbodies += 1
            return nbodies, nspheres, mass
        while ntry < maxtry and nbodies < ninsert_this:
            pti = self.pti_list[nbodies]
            rbound = pti.r_bound
            self._progress(nbodies, ninsert_this)
            nins = 0
            while nins == 0 and ntry < maxtry:
                while True:
                    pos = self._random_position(rbound)
                    ntry += 1
                    if not (self.check_dist_from_subdomain_border and ntry < maxtry
                            and self.dist_subbox_borders(pos) < rbound):
                        break
                if ntry == maxtry:
                    break
                v = self.v_insert.copy()
                self.generate_random_velocity(v)
                nins = pti.check_near_set_x_v_omega(pos, v, self.omega_insert, self.near)
            if nins > 0:
                nspheres += nins
                mass += pti.mass
                nbodies += 1
        return nbodies, nspheres, mass
