"""restart 0 | restart N root | restart N file1 file2: restart files written during runs.

As LIGGGHTS: a file every N steps (on multiples of N, never at a run's first step); one name
gets the step in place of its ``*`` (a name without ``*`` gets ``.*`` appended), two names are
written in turn.  ``restart 0`` turns both off.  A run stopped by SIGINT/SIGTERM writes one
more file at the step it stopped at (docs/restart.md).
"""

from ..deck import numbers
from ..deck.signature import Arg, File, Messages, Signature, Value
from ..deck.values import var_name
from ..errors import DeckError
from ..io import restart_state
from ..registry import command


class Every(Value):
    """restart's N: steps between two files (0: none); LIGGGHTS' v_name is not taken yet."""

    meta = "N"

    def read(self, word):
        if var_name(word) is not None:
            raise DeckError("restart with a variable (v_name) is not supported by pyliggghts yet: give a step count")
        return numbers.inumeric(word)


RESTART = Signature("restart", messages=Messages(too_few="Illegal restart command"), args=(Arg("N", Every()),),
                    rest=Arg("file", File(), doc="one name (its * the step) or two written in turn"))


@command("restart", RESTART)
def restart(ctx, cmd, params):
    sim = ctx.sim
    w = (None, *params.file)
    every = params.N
    out = getattr(sim, "restart_output", None)
    if every == 0:
        if len(w) != 1:
            raise cmd.error("Illegal restart command")
        sim.restart_output = None
        return
    if len(w) not in (2, 3):
        raise cmd.error("Illegal restart command")
    if every < 0:
        # LIGGGHTS takes it and writes nothing sensible
        raise cmd.error("Illegal restart command: N must be 0 or positive")
    if any("%" in name for name in w[1:]):
        raise cmd.error("pyliggghts writes one restart file for all atoms: '%' in its name is not supported")
    if out is None:
        out = sim.restart_output = restart_state.RestartOutput()
    if len(w) == 2:
        name = w[1] if "*" in w[1] else w[1] + ".*"
        out.single = (every, name)
    else:
        out.double = (every, w[1], w[2])
        out.toggle = 0
