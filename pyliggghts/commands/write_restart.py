"""write_restart file: the simulation's state now, in pyliggghts' restart format (docs/restart.md)."""

from ..deck.signature import Arg, File, Messages, Signature, Word
from ..io import restart_state
from ..registry import command

_ILLEGAL = "Illegal write_restart command"
WRITE_RESTART = Signature("write_restart", messages=Messages(too_few=_ILLEGAL), args=(Arg("file", File()),),
                          rest=Arg("region", Word(), doc="region ID: refused, the file holds every atom"))


def _box_to_write(ctx, cmd):
    if ctx.sim.box is None:
        raise cmd.error("Write_restart command before simulation box is defined")


@command("write_restart", WRITE_RESTART, before=_box_to_write)
def write_restart(ctx, cmd, params):
    sim = ctx.sim
    if len(params.region) not in (0, 2):
        raise cmd.error(_ILLEGAL)
    if params.region:
        if params.region[0] != "region":
            raise cmd.error("Write_restart expects keyword 'region'")
        raise cmd.error("write_restart region is not supported by pyliggghts (the file holds every atom)")
    name = params.file
    if "%" in name:
        raise cmd.error("pyliggghts writes one restart file for all atoms: '%' in its name is not supported")
    ctx.message("System init for write_restart ...")
    restart_state.write(sim, restart_state.step_file_name(name, sim.ntimestep))
