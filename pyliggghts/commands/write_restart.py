"""write_restart file: the simulation's state now, in pyliggghts' restart format (docs/restart.md)."""

from ..io import restart_state
from ..registry import command


@command("write_restart")
def write_restart(ctx, cmd):
    sim = ctx.sim
    if sim.box is None:
        raise cmd.error("Write_restart command before simulation box is defined")
    if len(cmd.args) not in (1, 3):
        raise cmd.error("Illegal write_restart command")
    if len(cmd.args) == 3:
        if cmd.args[1] != "region":
            raise cmd.error("Write_restart expects keyword 'region'")
        raise cmd.error("write_restart region is not supported by pyliggghts (the file holds every atom)")
    name = cmd.args[0]
    if "%" in name:
        raise cmd.error("pyliggghts writes one restart file for all atoms: '%' in its name is not supported")
    ctx.message("System init for write_restart ...")
    restart_state.write(sim, restart_state.step_file_name(name, sim.ntimestep))
