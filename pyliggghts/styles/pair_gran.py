"""pair_style gran: granular sphere-sphere contacts composed from sub-models."""

import numpy as np

from ..deck import numbers
from ..engine import materials
from ..engine.models.granular_args import parse_models, parse_settings
from ..engine.neighbor import PairList
from ..engine.pair_contact import MC_SHEAR, pair_gran_compute
from ..engine.threads import thread_chunks
from ..errors import DeckError
from ..registry import command, style

_EMPTY_ADD = np.zeros((0, 2))


@style("pair", "gran")
class PairGran:
    def __init__(self, sim, cmd):
        self.sim = sim
        self.cmd = cmd
        words = list(cmd.args[1:])
        self.model, end = parse_models(words, 0, cmd.error)
        parse_settings(words, end, self.model, cmd.error)
        self.coeff_set = False
        self.list = PairList(self.model.history_values)
        self.mat = None
        self.char_vel = 0.0
        # surface multicontact: per-pair radius corrections (i side, j side), set every step by
        # fix multicontact/halfspace; empty when the model is off
        self.radius_add = _EMPTY_ADD
        self.close = np.array([1.0, 0.0])

    def init(self):
        sim = self.sim
        if not self.coeff_set:
            raise DeckError("All pair coeffs are not set")  # at the run, whose set-up finds it
        self.mat, self.char_vel = materials.mix(sim, self.model)
        self.flags = self.model.flags()
        if self.model.surface == "multicontact" and not sim.fixes_of_style("multicontact/halfspace"):
            raise self.cmd.error("No suitable multicontact fix found.")
        self.multicontact = sim.active_multicontact()
        width = max(self.model.history_values, 1) + (MC_SHEAR if self.multicontact else 0)
        if self.list.hist.shape[1] != width:
            self.list = PairList(width)
        factor, extra = sim.contact_reach()[:2]
        self.close = np.array([factor, extra])
        self._resize_add()

    def _resize_add(self):
        n = self.list.pi.shape[0] if self.multicontact else 0
        if self.radius_add.shape[0] != n:
            self.radius_add = np.zeros((n, 2)) if n else _EMPTY_ADD

    def rebuild(self):
        factor, extra = self.close
        self.list.rebuild(self.sim.atoms, self.sim.neighbor_skin, factor, extra)
        self._resize_add()

    def compute(self, update_history):
        a = self.sim.atoms
        lst = self.list
        pair_gran_compute(a.x, a.v, a.omega, a.radius, a.rmass, a.type, a.f, a.torque,
                          lst.pi, lst.pj, lst.hist, self.flags, self.mat, self.char_vel,
                          self.sim.dt, update_history, self.radius_add, self.close, lst.work, lst.cross, lst.touch,
                          lst.span, lst.cut, lst.cut_age, lst.gap, np.inf, thread_chunks())


def type_bounds(word, ntypes, cmd):
    """LIGGGHTS' Force::bounds: ``n``, ``*``, ``*n``, ``n*`` or ``m*n`` as (lo, hi), read with atoi."""
    lo, star, hi = word.partition("*")
    if not star:
        bounds = (numbers.atoi(word),) * 2
    else:
        bounds = (numbers.atoi(lo) if lo else 1, numbers.atoi(hi) if hi else ntypes)
    if bounds[0] < 1 or bounds[1] > ntypes:
        raise cmd.error("Numeric index is out of bounds")
    return bounds


@command("pair_coeff")
def pair_coeff(ctx, cmd):
    sim = ctx.sim
    if sim.box is None:
        raise cmd.error("Pair_coeff command before simulation box is defined")
    if sim.pair is None:
        raise cmd.error("Pair_coeff command before pair_style is defined")
    if len(cmd.args) > 2:
        raise cmd.error("Incorrect args for pair coefficients")
    if len(cmd.args) < 2:  # LIGGGHTS 3.8 reads the missing second type as one out of bounds
        raise cmd.error("Numeric index is out of bounds")
    (ilo, ihi), (jlo, jhi) = (type_bounds(word, sim.ntypes, cmd) for word in cmd.args)
    if not any(max(jlo, i) <= jhi for i in range(ilo, ihi + 1)):
        raise cmd.error("Incorrect args for pair coefficients")
    sim.pair.coeff_set = True


@command("pair_style")
def pair_style(ctx, cmd):
    from ..registry import lookup_style

    if not cmd.args:
        raise cmd.illegal()
    cls = lookup_style("pair", cmd.args[0], cmd)
    ctx.sim.pair = cls(ctx.sim, cmd)
