"""pair_style gran: granular sphere-sphere contacts composed from sub-models."""

import numpy as np

from ..deck import numbers
from ..deck.signature import Arg, Chain, Messages, Signature, Value
from ..engine import materials
from ..engine.models.granular_args import MODELS, SETTINGS_HELP, apply_settings, chosen_model, settings_of
from ..engine.neighbor import PairList
from ..engine.pair_contact import MC_SHEAR, pair_gran_compute
from ..engine.threads import thread_chunks
from ..errors import DeckError
from ..registry import command, style

_EMPTY_ADD = np.zeros((0, 2))


SIGNATURE = Chain("pair_style gran", (MODELS, lambda params, error: settings_of(chosen_model(params, error))),
                  syntax="pair_style gran model M [tangential T] [cohesion C] [rolling_friction R] [surface S] "
                         "[setting on|off ...]", later=SETTINGS_HELP)


@style("pair", "gran")
class PairGran:
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        self.sim = sim
        self.cmd = cmd
        params = SIGNATURE.parse(cmd.args[1:], cmd, cmd.error)
        self.model = params.model
        apply_settings(params, self.model, cmd.error)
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
        self.list.rebuild(self.sim.atoms, self.sim.neighbor_skin, factor, extra, self.sim.ghosts)
        self._resize_add()

    def compute(self, update_history):
        sim = self.sim
        a = sim.atoms
        lst = self.list
        ghosts = sim.ghosts
        if ghosts.count:
            # the ghost images of the periodic sides take part as atoms of their own
            # (engine/ghosts.py): their owners' state before, their forces back to them after
            ghosts.forward_all(sim)
            atoms = [ghosts.extended(sim, name) for name in ("x", "v", "omega", "radius", "rmass", "type", "f",
                                                              "torque")]
        else:
            atoms = [a.x, a.v, a.omega, a.radius, a.rmass, a.type, a.f, a.torque]
        pair_gran_compute(*atoms, lst.pi, lst.pj, lst.hist, self.flags, self.mat, self.char_vel,
                          sim.dt, update_history, self.radius_add, self.close, lst.work, lst.cross, lst.touch,
                          lst.span, lst.cut, lst.cut_age, lst.gap, np.inf, thread_chunks())
        if ghosts.count:
            ghosts.reverse_all(sim)


INCORRECT = "Incorrect args for pair coefficients"
OUT_OF_BOUNDS = "Numeric index is out of bounds"


class TypeRange(Value):
    """An atom type range of ``pair_coeff`` as LIGGGHTS' Force::bounds reads it, with atoi:
    ``n``, ``*``, ``*n``, ``n*`` or ``m*n``, read as (lo, hi), hi None for the last type; the
    command checks it against the box's types."""

    meta = "n|*|*n|n*|m*n"

    def read(self, word):
        lo, star, hi = word.partition("*")
        if not star:
            return (numbers.atoi(word),) * 2
        return (numbers.atoi(lo) if lo else 1, numbers.atoi(hi) if hi else None)


# LIGGGHTS 3.8 reads a missing second type as one out of bounds
PAIR_COEFF = Signature("pair_coeff", most=2, messages=Messages(too_few=OUT_OF_BOUNDS, too_many=INCORRECT),
                       args=(Arg("I", TypeRange()), Arg("J", TypeRange())))


def pair_coeff_order(ctx, cmd):
    if ctx.sim.box is None:
        raise cmd.error("Pair_coeff command before simulation box is defined")
    if ctx.sim.pair is None:
        raise cmd.error("Pair_coeff command before pair_style is defined")


@command("pair_coeff", PAIR_COEFF, before=pair_coeff_order)
def pair_coeff(ctx, cmd, params):
    ntypes = ctx.sim.ntypes
    (ilo, ihi), (jlo, jhi) = ((lo, ntypes if hi is None else hi) for lo, hi in (params.I, params.J))
    if ilo < 1 or ihi > ntypes or jlo < 1 or jhi > ntypes:
        raise cmd.error(OUT_OF_BOUNDS)
    if not any(max(jlo, i) <= jhi for i in range(ilo, ihi + 1)):
        raise cmd.error(INCORRECT)
    ctx.sim.pair.coeff_set = True


@command("pair_style")
def pair_style(ctx, cmd):
    from ..registry import lookup_style

    if not cmd.args:
        raise cmd.illegal()
    cls = lookup_style("pair", cmd.args[0], cmd)
    ctx.sim.pair = cls(ctx.sim, cmd)
