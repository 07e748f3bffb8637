"""The shared part of LIGGGHTS' insertion fixes (fix_insert.cpp): keywords, schedule, insertion.

A style of insertion (``fix insert/pack``, ``fix insert/stream``, ...) is a subclass of
``FixInsert`` in its own module: its signature is ``insert_signature(name, own)``, LIGGGHTS' base
keywords followed by the style's own (LIGGGHTS reads the base keywords first and the style's
after them, so a base keyword after a style keyword is an unknown keyword there too), and it
defines LIGGGHTS' virtual methods: ``calc_insertion_properties`` (once, at the first set-up),
``calc_ninsert_this``, ``insertion_fraction``, ``is_nearby`` (which atoms the overlap check
looks at) and ``x_v_omega`` (the positions and velocities of the particles of one insertion).

When it inserts: at the step ``next_reneighbor`` names, in LIGGGHTS' pre_exchange, which runs
on the steps that rebuild the neighbour lists: the fix asks the simulation for a rebuild at that
step (``Simulation.request_reneighbor``), the compiled loop hands control back to Python there as
at any rebuild, ``Verlet.rebuild_neighbors`` calls the ``pre_exchange`` hooks, then the lost atoms
go and the lists are built with the new atoms in them.

Random numbers, as LIGGGHTS draws them on one process: the insertion fix's own generator (its
``seed``) draws the number to insert where it is not exact and the random velocities; the
distribution's draws how many particles each template gives; the region's generator, reset to
the insertion seed + an offset of the style, draws the positions.
"""

import math

import numpy as np

from ..deck import numbers
from ..deck.signature import ID, Arg, Choice, Keyword, Messages, Number, Signature, Value
from ..engine.insertion import insert_atoms
from ..engine.random_park import RanPark, check_seed
from .base import Fix

# ---- values read as LIGGGHTS reads them (C's atof/atoi, no check of the characters) ------------

class Atof(Number):
    """A float read with C's ``atof`` (``0.5x`` is 0.5, ``abc`` is 0), as these styles read theirs."""
    meta = "float"
    reader = staticmethod(numbers.atof)


class Atoi(Number):
    """An integer read with C's ``atoi``."""
    meta = "int"
    reader = staticmethod(numbers.atoi)


class OnceOrSteps(Value):
    """``once`` (0) or a number of steps (``atoi``)."""
    meta = "once|N"

    def read(self, word):
        return 0 if word == "once" else numbers.atoi(word)


class OnceOrTime(Value):
    """``once`` or a time (``atof``), for ``insert_every_time``."""
    meta = "once|time"

    def read(self, word):
        return "once" if word == "once" else numbers.atof(word)


class InfOrFloat(Value):
    """``INF`` (no limit: None) or a number (``atof``)."""
    meta = "INF|float"

    def read(self, word):
        return None if word == "INF" else numbers.atof(word)


def _yes_no(message=""):
    return Choice("yes", "no", message=message)


def _vel_values(params, tail):
    if len(tail) < 4:
        return "not enough keyword for 'vel'"
    if tail[0] == "constant":
        return (Choice("constant"),) + (Atof(),) * 3
    if tail[0] in ("uniform", "gaussian"):
        if len(tail) < 7:
            return f"not enough keyword for '{tail[0]}'"
        return (Choice(tail[0]),) + (Atof(),) * 6
    return "expecting keyword 'constant' or 'uniform' or 'gaussian' after keyword 'vel'"


def _omega_values(params, tail):
    if len(tail) < 4:
        return ""
    if tail[0] != "constant":
        return "expecting keyword 'constant' after keyword 'omega'"
    return (Choice("constant"),) + (Atof(),) * 3


BASE_KEYWORDS = (
    Keyword("distributiontemplate", ID(), doc="the fix particledistribution/discrete of the particles"),
    Keyword("maxattempt", Atoi(), default=50, doc="tries per particle"),
    Keyword("nparticles", InfOrFloat(), doc="particles to insert in all (INF: no limit)"),
    Keyword("mass", InfOrFloat(), doc="mass to insert in all (INF: no limit)"),
    Keyword("massrate", Atof(), default=0.0, doc="mass per time"),
    Keyword("particlerate", Atof(), default=0.0, doc="particles per time"),
    Keyword("insert_every", OnceOrSteps(), doc="steps between insertions, or once"),
    Keyword("every", OnceOrSteps(), doc="the same as insert_every"),
    Keyword("insert_every_time", OnceOrTime(), doc="time between insertions, or once"),
    Keyword("start", Atoi(), doc="step of the first insertion (default: the next step)"),
    Keyword("overlapcheck", _yes_no(), default="yes", doc="check overlaps with atoms and placed particles"),
    Keyword("all_in", _yes_no(), default="no", doc="whole particles inside the region"),
    Keyword("random_distribute", Choice("uncorrelated", "exact", message=""), default="exact",
            doc="how the count of each template is drawn"),
    Keyword("verbose", _yes_no(), default="yes", doc="print each insertion"),
    Keyword("compress_tags", _yes_no("expecting 'yes' or 'no' after 'compress_tags'"), default="no",
            missing="not enough arguments for compress_tags", doc="number all atoms again from 1 at each insertion"),
    Keyword("vel", _vel_values, meta=("constant|uniform|gaussian", "vx", "vy", "vz", "[dvx dvy dvz]"),
            doc="velocity of the inserted particles: constant, or with a uniform or gaussian spread"),
    Keyword("omega", _omega_values, meta=("constant", "wx", "wy", "wz"), doc="angular velocity"),
)

# LIGGGHTS 3.8 keywords of every fix insert/* that pyliggghts does not take yet
BASE_REFUSED = ("set_property", "orientation", "check_obb")

SEED_MESSAGE = "expecting keyword 'seed'"


def insert_signature(name, own_keywords, own_refused=(), own_messages=None):
    """The signature of an insertion style: ``seed N``, the base keywords, then the style's own."""
    from ..deck.signature import Chain

    base = Signature(f"fix {name}", messages=Messages(too_few="not enough arguments", missing="",
                                                      unknown="unknown keyword"),
                     args=(Arg("seed", Choice("seed", message=SEED_MESSAGE), attr="seed_word"),
                           Arg("seed value", Atoi(), attr="seed",
                               doc="seed of the insertion's random generator (a prime > 10000)")),
                     keywords=BASE_KEYWORDS, refused=BASE_REFUSED)
    own = Signature(f"fix {name} (its own keywords)",
                    messages=own_messages or Messages(missing="", unknown="unknown keyword"),
                    keywords=own_keywords, refused=own_refused)
    return Chain(f"fix {name}", (base, own),
                 syntax=f"fix ID group-ID {name} seed N [base keywords ...] [{name} keywords ...]")


# ---- screen and log ---------------------------------------------------------------------------------

def screen(sim, text):
    """A line LIGGGHTS writes to the screen only."""
    write(sim, text, log=False)


def write(sim, text, screen=True, log=True):
    ctx = sim.ctx
    if ctx is not None and hasattr(ctx, "write"):
        ctx.write(f"{text}\n", screen=screen, log=log)
    elif screen:
        print(text)


def reset_region_random(sim, region, seed):
    """Region::reset_random: the region's generator starts again from ``seed`` (on process 0)."""
    screen(sim, f"INFO: Resetting random generator for region {region.id}")
    region.random.reset(seed)


# ---- the overlap check -------------------------------------------------------------------------------

class NearList:
    """The spheres a new particle must not overlap (LIGGGHTS' RegionNeighborList): the atoms near
    the insertion volume, then each particle placed.  Overlap is ``|d|^2 <= (r1 + r2)^2``, the
    squared distance summed over x, y, z in that order, as LIGGGHTS computes it."""

    def __init__(self):
        self.x = np.zeros((64, 3))
        self.r = np.zeros(64)
        self.n = 0

    def reset(self):
        self.n = 0

    def insert_many(self, x, r):
        for k in range(len(r)):
            self.insert(x[k], r[k])

    def insert(self, p, radius):
        if self.n == len(self.r):
            self.x = np.concatenate([self.x, np.zeros_like(self.x)])
            self.r = np.concatenate([self.r, np.zeros_like(self.r)])
        self.x[self.n] = p
        self.r[self.n] = radius
        self.n += 1

    def has_overlap(self, p, radius):
        n = self.n
        if n == 0:
            return False
        x = self.x[:n]
        d0 = p[0] - x[:, 0]
        d1 = p[1] - x[:, 1]
        d2 = p[2] - x[:, 2]
        rsq = d0 * d0 + d1 * d1 + d2 * d2
        radsum = radius + self.r[:n]
        return bool(np.any(rsq <= radsum * radsum))


class Particle:
    """One particle to insert (LIGGGHTS' ParticleToInsert of one sphere)."""

    __slots__ = ("template", "atom_type", "radius", "density", "volume", "mass", "groupbit", "x", "v", "omega")

    def __init__(self, template, radius, density, groupbit):
        self.template = template
        self.atom_type = template.atom_type
        self.radius = radius
        self.density = density
        self.volume = radius * radius * radius * 4.0 * math.pi / 3.0
        self.mass = density * self.volume
        self.groupbit = groupbit
        self.x = np.zeros(3)
        self.v = np.zeros(3)
        self.omega = np.zeros(3)

    @property
    def r_bound(self):
        return self.radius

    def set_x_v_omega(self, x, v, omega):
        self.x = np.array(x, dtype=np.float64)
        self.v = np.array(v, dtype=np.float64)
        self.omega = np.array(omega, dtype=np.float64)
        return 1

    def check_near_set_x_v_omega(self, x, v, omega, near):
        if near.has_overlap(x, self.radius):
            return 0
        self.set_x_v_omega(x, v, omega)
        near.insert(self.x, self.radius)
        return 1


class FixInsert(Fix):
    """LIGGGHTS' FixInsert: what every insertion style shares."""

    size_vector = 2

    def __init__(self, sim, cmd):
        if len(cmd.args) < 7:
            raise cmd.error(f"Fix {cmd.args[2] if len(cmd.args) > 2 else 'insert'} "
                            f"(id {cmd.args[0] if cmd.args else ''}): not enough arguments")
        super().__init__(sim, cmd)
        p = self.params
        check_seed(p.seed, cmd)
        self.seed = p.seed
        if self.seed <= 0:
            raise self.fix_error("illegal seed")
        self.random = RanPark(p.seed)
        # defaults (FixInsert::init_defaults), then the keywords
        self.ninsert_exists = True
        self.ninsert = 0
        self.ninserted = 0
        self.massinsert = 0.0
        self.massinserted = 0.0
        self.nflowrate = p.particlerate
        self.massflowrate = p.massrate
        self.insert_every = -1
        self.ninsert_per = 0.0
        self.first_ins_step = sim.ntimestep + 1
        self.maxattempt = p.maxattempt
        self.check_ol_flag = p.overlapcheck == "yes"
        self.all_in_flag = p.all_in == "yes"
        self.exact_number = p.random_distribute == "exact"
        self.print_stats_during_flag = p.verbose == "yes"
        self.compress_flag = p.compress_tags == "yes"
        self.v_random = "constant"
        self.v_insert = np.zeros(3)
        self.v_insert_fluct = np.zeros(3)
        self.omega_insert = np.zeros(3)
        self.warn_boxextent = True
        self.fix_distribution = None
        for key, value in p.sequence:
            self._base_keyword(key, value)
        self.sanity_check()
        self.type_max = self.fix_distribution.max_type()
        self.type_min = self.fix_distribution.min_type()
        self.next_reneighbor = self.first_ins_step
        self.most_recent_ins_step = -1
        self.setup_flag = False
        self.final_ins_step = -1
        self.maxrad = 0.0
        self.minrad = 1000.0
        for t in range(1, sim.ntypes + 1):
            self.maxrad = max(self.maxrad, self.fix_distribution.max_rad(t))
            self.minrad = min(self.minrad, self.fix_distribution.min_rad(t))
        self.near = NearList()
        self.pti_list = []

    def _base_keyword(self, key, value):
        sim = self.sim
        if key == "distributiontemplate":
            fix = sim.find_fix(value)
            if fix is None or not fix.style_name.startswith("particledistribution/discrete"):
                raise self.fix_error("Fix insert requires you to define a valid ID for a fix of type "
                                     "particledistribution/discrete")
            self.fix_distribution = fix
        elif key == "nparticles":
            if value is None:
                self.ninsert_exists = False
            else:
                self.ninsert = int(value)
        elif key == "mass":
            if value is None:
                self.ninsert_exists = False
            else:
                self.massinsert = value
        elif key in ("insert_every", "every"):
            self.insert_every = value
            if value < 0:
                raise self.fix_error("insert_every must be >= 0")
        elif key == "insert_every_time":
            if value == "once":
                self.insert_every = 0
            else:
                if sim.dt is None:
                    raise self.fix_error("need so set 'timestep' before")
                self.insert_every = int(value / sim.dt)
            if self.insert_every < 0:
                raise self.fix_error("insert_every must be >= 0")
        elif key == "start":
            self.first_ins_step = value
            if value < sim.ntimestep + 1:
                raise self.fix_error("'start' step can not be before current step")
        elif key == "vel":
            self.v_random = value[0]
            self.v_insert = np.array(value[1:4], dtype=np.float64)
            if len(value) > 4:
                self.v_insert_fluct = np.array(value[4:7], dtype=np.float64)
        elif key == "omega":
            self.omega_insert = np.array(value[1:4], dtype=np.float64)

    def sanity_check(self):
        if self.fix_distribution is None:
            raise self.fix_error("have to define a 'distributiontemplate'")
        if self.ninsert > 0 and self.massinsert > 0.0:
            raise self.fix_error("must not define both 'nparticles' and 'mass'")
        if self.nflowrate > 0.0 and self.massflowrate > 0.0:
            raise self.fix_error("must not define both 'particlerate' and 'massrate'")
        if self.insert_every == 0 and (self.massflowrate > 0.0 or self.nflowrate > 0.0):
            raise self.fix_error("must not define 'particlerate' or 'massrate' for 'insert_every' = 0")
        d = self.fix_distribution
        seeds = [self.random.seed, d.random.seed] + [t.random_insertion.seed for t in d.templates]
        if len(set(seeds)) != len(seeds):
            raise self.cmd.error(
                f"Fix {self.style_name}, ID {self.id}: Random number generation: It is required that all the "
                "random seeds of this fix insert/*, \n"
                f"  the random seed of particle distribution fix (id {d.id}) template and all random seeds of the \n"
                f"  fix particletemplate/* commands used by particle distribution fix (id {d.id}) are different\n"
                "  Hint: possible valid (different) seeds would be the following numbers:\n"
                "        15485863, 15485867, 32452843, 32452867, 49979687, 49979693, 67867967, 67867979, "
                "86028121, 86028157")

    # ---- the compiled step: insertion happens between its calls, at a neighbour rebuild ---------
    def compiled_part(self, plan):
        return None

    def init(self):
        sim = self.sim
        if self.next_reneighbor > 0 and self.next_reneighbor < sim.ntimestep:
            raise self.fix_error("'start' step can not be before current step")
        self.request_next()

    def unfix(self):
        """A removed insertion fix no longer forces its rebuild (LIGGGHTS' fix leaves its own
        next_reneighbor with it)."""
        sim = self.sim
        if sim.next_reneighbor == self.next_reneighbor and sim.next_reneighbor > sim.ntimestep:
            sim.next_reneighbor = -1

    def request_next(self):
        """Ask for the neighbour rebuild at the next insertion step (LIGGGHTS' force_reneighbor)."""
        if self.next_reneighbor > self.sim.ntimestep:
            self.sim.request_reneighbor(self.next_reneighbor)

    def setup(self):
        if self.setup_flag:
            return
        self.setup_flag = True
        self.calc_insertion_properties()
        if self.ninsert_exists:
            if self.ninsert <= self.ninsert_per:
                self.final_ins_step = self.first_ins_step
            else:
                self.final_ins_step = self.first_ins_step + int(
                    int(float(self.ninsert) / self.ninsert_per) * float(self.insert_every))
        else:
            self.final_ins_step = -1
        self.print_stats_start()

    def print_stats_start(self):
        sim = self.sim
        if self.ninsert_exists:
            head = f"INFO: Particle insertion {self.id}: {self.ninsert_per:f} particles every {self.insert_every} steps"
            tail = (f"(mass rate {self.massflowrate:e})\n      {self.ninsert} particles (mass {self.massinsert:e}) "
                    f"within {self.final_ins_step - self.first_ins_step} steps")
            write(sim, f"{head} - particle rate {self.nflowrate:f}  {tail}", log=False)
            write(sim, f"{head} - particle rate {self.nflowrate:f}, {tail}", screen=False)
        elif self.massflowrate > 0.0:
            head = f"INFO: Particle insertion {self.id}: {self.ninsert_per:f} particles every {self.insert_every} steps"
            tail = f"(mass rate {self.massflowrate:e})"
            write(sim, f"{head} - particle rate {self.nflowrate:f}  {tail}", log=False)
            write(sim, f"{head} - particle rate {self.nflowrate:f}, {tail}", screen=False)
        else:
            write(sim, f"INFO: Particle insertion {self.id}: inserting every {self.insert_every} steps")

    def print_stats_during(self, ninsert_this, mass_inserted_this):
        if self.print_stats_during_flag:
            write(self.sim, f"INFO: Particle insertion {self.id}: inserted {ninsert_this} particle templates "
                            f"(mass {mass_inserted_this:e}) at step {self.sim.ntimestep}\n"
                            f" - a total of {self.ninserted} particle templates (mass {self.massinserted:e}) "
                            "inserted so far.")

    # ---- LIGGGHTS' virtual methods (a style overrides them) -------------------------------------
    def calc_insertion_properties(self):
        raise NotImplementedError

    def pre_insert(self):
        return True

    def calc_ninsert_this(self):
        if self.ninsert_per == 0.0:
            raise self.fix_error("ninsert_per == 0.")
        n = int(self.ninsert_per + self.random.uniform())
        if self.ninsert_exists and self.ninserted + n > self.ninsert:
            n = self.ninsert - self.ninserted
        return n

    def insertion_fraction(self):
        return 1.0

    def is_nearby(self, x, radius):
        """Which atoms (positions ``x``, radii ``radius``) the overlap check looks at (bool array)."""
        raise NotImplementedError

    def x_v_omega(self, ninsert_this):
        """Place the first particles of ``self.pti_list``; returns (bodies, spheres, mass) placed."""
        raise NotImplementedError

    def finalize_insertion(self, nspheres):
        pass

    def max_r_bound(self):
        return self.fix_distribution.max_r_bound()

    def generate_random_velocity(self, v):
        r = self.random
        if self.v_random == "uniform":
            for k in range(3):
                v[k] = self.v_insert[k] + self.v_insert_fluct[k] * 2.0 * (r.uniform() - 0.50)
        elif self.v_random == "gaussian":
            for k in range(3):
                v[k] = self.v_insert[k] + self.v_insert_fluct[k] * r.gaussian()

    def dist_subbox_borders(self, p):
        """Domain::dist_subbox_borders: the distance to the nearest side of the (sub)domain."""
        lo, hi = self.sim.box
        return min(min(abs(lo[k] - p[k]) for k in range(3)), min(abs(hi[k] - p[k]) for k in range(3)))

    # ---- the insertion (FixInsert::pre_exchange) ----------------------------------------------
    def pre_exchange(self):
        sim = self.sim
        step = sim.ntimestep
        if self.next_reneighbor != step or self.most_recent_ins_step == step:
            self.request_next()
            return
        self.most_recent_ins_step = step
        if not self.pre_insert():
            self.request_next()
            return
        ninsert_this = self.calc_ninsert_this()
        if self.ninsert_exists and self.ninserted + ninsert_this >= self.ninsert:
            ninsert_this = max(self.ninsert - self.ninserted, 0)
            self.exact_number = True
        ninsert_this = self.distribute_ninsert_this(ninsert_this)
        self.pti_list = [Particle(*row) for row in
                         self.fix_distribution.randomize_list(ninsert_this, self.groupbit, self.exact_number)]
        ninsert_this = len(self.pti_list)
        if ninsert_this == 0:
            if self.nflowrate > 0.0 or self.massflowrate > 0.0:
                sim.warning("Particle insertion: Inserting no particle - check particle insertion settings")
            if self.insert_every and (not self.ninsert_exists or self.ninserted < self.ninsert):
                self.next_reneighbor += self.insert_every
            elif self.insert_every == 0:
                self.next_reneighbor = -1
            self.request_next()
            return
        lo, hi = sim.box
        extent = np.asarray(hi, dtype=np.float64) - np.asarray(lo, dtype=np.float64)
        min_dim = int(np.argmin(extent))
        if self.warn_boxextent and extent[min_dim] < 2.2 * self.max_r_bound():
            sim.warning(f"Particle insertion on proc 0: sub-domain is smaller than the bounding radius of insert "
                        f"particles to insert: \nMax. bounding sphere diameter is {2.0 * self.max_r_bound():f}, "
                        f"sub-domain extent in {'xyz'[min_dim]} direction is only {extent[min_dim]:f} ")
        if self.ninsert_exists and self.ninserted + ninsert_this > self.ninsert:
            sim.warning("INFO: Particle insertion: Number of particles to insert was slightly exceeded by random "
                        "process")
        self.near.reset()
        if self.check_ol_flag:
            self.load_xnear()
        nbodies, nspheres, mass = self.x_v_omega(ninsert_this)
        placed = self.pti_list[:nbodies]
        if self.ninsert_exists and self.ninserted + ninsert_this > self.ninsert:
            sim.warning("INFO: Particle insertion: Number of particles to insert was slightly exceeded by random "
                        "process")
        if self.compress_flag:
            screen(sim, f"FixInsertStream: resetting tags @ step {step}. ")  # LIGGGHTS' words, any style
        insert_atoms(sim, {
            "x": np.array([q.x for q in placed]).reshape(-1, 3),
            "v": np.array([q.v for q in placed]).reshape(-1, 3),
            "omega": np.array([q.omega for q in placed]).reshape(-1, 3),
            "radius": np.array([q.radius for q in placed], dtype=np.float64),
            "density": np.array([q.density for q in placed], dtype=np.float64),
            "rmass": np.array([q.mass for q in placed], dtype=np.float64),
            "type": np.array([q.atom_type for q in placed], dtype=np.int32),
            "mask": np.array([1 | q.groupbit for q in placed], dtype=np.int64),
        }, compress=self.compress_flag)
        self.finalize_insertion(nspheres)
        self.ninserted += nbodies
        self.massinserted += mass
        self.print_stats_during(nbodies, mass)
        if nbodies < ninsert_this:
            sim.warning("Particle insertion: Less insertions than requested")
        if self.insert_every and (not self.ninsert_exists or self.ninserted < self.ninsert):
            self.next_reneighbor += self.insert_every
        else:
            self.next_reneighbor = 0
        self.request_next()

    def distribute_ninsert_this(self, ninsert_this):
        """The share of this process (all of it: one process), drawn as LIGGGHTS draws it."""
        fraction = self.insertion_fraction()
        if not self.exact_number:
            return int(fraction * float(ninsert_this) + self.random.uniform())
        # exact: process 0 shares out the remainders of all processes' shares; alone, it has
        # its whole share (its fraction normalised by itself), and no remainder to draw for
        if fraction < 0.02:
            raise self.cmd.error("Internal error distributing particles to processes")
        share = fraction / fraction
        local = int(share * float(ninsert_this))
        gap = math.floor(share * float(ninsert_this) - local + 0.5)  # C's round, half away from 0
        for _ in range(int(gap)):
            self.random.uniform()
            local += 1
        return local

    def load_xnear(self):
        """The atoms near the insertion volume go into the overlap list (LIGGGHTS' load_xnear)."""
        a = self.sim.atoms
        if a.n == 0:
            return
        x, radius = a.x, a.radius
        near = self.is_nearby(x, radius)
        idx = np.flatnonzero(near)
        self.near.insert_many(x[idx], radius[idx])

    # ---- f_ID[1], f_ID[2] ------------------------------------------------------------------------
    def vector(self, i):
        if i == 1:
            return float(self.ninserted)
        if i == 2:
            return float(self.massinserted)
        return 0.0
