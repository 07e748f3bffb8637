"""Base classes of fix and compute styles.

A fix takes part in the time step through the hooks it defines; the simulation calls, for each
hook, only the fixes that override it, in the order the fixes were defined (LIGGGHTS' Modify):

    setup_pre_force / setup         once per run, around the setup force computation
    initial_integrate               first half of velocity Verlet
    post_integrate
    pre_exchange                    on steps that rebuild the neighbour list, before the lost
                                    atoms go (insertion fixes add their atoms here)
    pre_neighbor                    only on steps that rebuild the neighbour list
    pre_force                       after force_clear, before the pair force (multicontact)
    post_force                      walls, gravity, … in deck order
    final_integrate                 second half of velocity Verlet
    end_of_step                     ave/time, check/timestep/gran, …

``scalar()``/``vector(i)`` (i is 1-based) answer ``f_ID`` / ``f_ID[i]`` references.
"""

from ..deck.signature import ID, Arg, GroupID, Messages, Signature, StyleName, Word


def head_signature(category):
    """Modify::add_fix / add_compute: the three words every fix and compute line starts with;
    the words after them are the style's own (its ``signature``)."""
    return Signature(category, messages=Messages(too_few=f"Illegal {category} command"), args=(
        Arg("ID", ID(), attr="id"), Arg("group-ID", GroupID(), attr="group"), Arg("style", StyleName())),
        rest=Arg("args", Word()), syntax=f"{category} ID group-ID style args ...")


FIX_HEAD = head_signature("fix")
COMPUTE_HEAD = head_signature("compute")

HOOKS = (
    "setup_pre_force",
    "setup",
    "initial_integrate",
    "post_integrate",
    "pre_exchange",
    "pre_neighbor",
    "pre_force",
    "post_force",
    "final_integrate",
    "end_of_step",
)

# the hooks called inside the time loop (the others run once per run, before it)
STEP_HOOKS = HOOKS[2:]


class Fix:
    style_name = None
    signature = None
    # how many values f_ID[i] can take (0 = none), and whether f_ID alone is a scalar
    size_vector = 0
    has_scalar = False

    def __init__(self, sim, cmd):
        head = FIX_HEAD.parse(cmd.args, cmd, cmd.error)
        self.sim = sim
        self.cmd = cmd
        self.id = head.id
        self.group = head.group
        self.groupbit = sim.group_bit(self.group, cmd)
        self.args = list(head.args)
        # a style with a signature (deck/signature.py) reads its words through it, into params
        if self.signature is not None:
            self.params = self.signature.parse(self.args, cmd, self.style_error)

    def overrides(self, hook):
        return getattr(type(self), hook) is not getattr(Fix, hook)

    def compiled_part(self, plan):
        """Hand the compiled step (engine/fastloop.py's FastPlan) this fix's part of a step, or
        return why it has none (the deck then takes the Python step).  A fix that takes part in
        no stage of the step has nothing to hand over."""
        if any(self.overrides(h) for h in STEP_HOOKS):
            return f"fix {self.style_name}"
        return None

    # LIGGGHTS' error->fix_error wording; a signature's messages get it through style_error
    def fix_error(self, text):
        return self.cmd.error(f"Fix {self.style_name} (id {self.id}): {text}")

    def style_error(self, text):
        return self.fix_error(text)

    # hooks (no-ops unless a style overrides them)
    def init(self):
        pass

    def setup_pre_force(self):
        pass

    def setup(self):
        pass

    def initial_integrate(self):
        pass

    def post_integrate(self):
        pass

    def pre_exchange(self):
        pass

    def pre_neighbor(self):
        pass

    def pre_force(self):
        pass

    def post_force(self):
        pass

    def final_integrate(self):
        pass

    def end_of_step(self):
        pass

    def unfix(self):
        """Called when the fix is removed (``unfix``) or the simulation is cleared."""

    def close(self):
        """Flush and close any file this fix writes (also on error)."""

    # values for f_ID references
    def scalar(self):
        raise self.cmd.error(f"Fix {self.id} does not compute a scalar")

    def vector(self, i):
        raise self.cmd.error(f"Fix {self.id} does not compute a vector")


class Compute:
    style_name = None
    signature = None
    size_vector = 0
    has_scalar = False

    def __init__(self, sim, cmd):
        head = COMPUTE_HEAD.parse(cmd.args, cmd, cmd.error)
        self.sim = sim
        self.cmd = cmd
        self.id = head.id
        self.group = head.group
        self.groupbit = sim.group_bit(self.group, cmd)
        self.args = list(head.args)
        # a style with a signature (deck/signature.py) reads its words through it, into params
        if self.signature is not None:
            self.params = self.signature.parse(self.args, cmd, self.style_error)

    def style_error(self, text):
        """A signature's message as LIGGGHTS' compute styles word theirs: the message alone."""
        return self.cmd.error(text)

    def modify(self, cmd, words):
        """compute_modify keywords; unknown ones are a user error."""
        raise cmd.error(f"Illegal compute_modify command: {' '.join(words)}")

    def scalar(self):
        raise self.cmd.error(f"Compute {self.id} does not compute a scalar")

    def vector(self, i):
        raise self.cmd.error(f"Compute {self.id} does not compute a vector")
