"""read_restart file: a simulation saved by write_restart or restart (docs/restart.md).

``*`` in the name stands for a step: the file of the largest step that exists is read, as
LIGGGHTS does.  A LIGGGHTS binary restart file is refused with a message: LIGGGHTS' restart files
are not portable, and pyliggghts writes and reads its own format.
"""

import os
import re

from ..deck.signature import Arg, File, Messages, Signature
from ..io import restart_state
from ..registry import command


def latest(cmd, pattern):
    """The file of the largest step that ``pattern`` (its first ``*`` a step) names."""
    folder, base = os.path.split(pattern)
    head, tail = base.split("*", 1)
    try:
        names = os.listdir(folder or ".")
    except OSError:
        raise cmd.error("Cannot open dir to search for restart file") from None
    match = re.compile(re.escape(head) + r"(\d+)" + re.escape(tail) + r"\Z")
    found = [(int(m.group(1)), name) for name in names if (m := match.match(name))]
    if not found:
        raise cmd.error("Found no restart file matching pattern")
    return os.path.join(folder, max(found)[1])


_ILLEGAL = "Illegal read_restart command"
READ_RESTART = Signature("read_restart", most=1, messages=Messages.wrong_count(_ILLEGAL),
                         args=(Arg("file", File(), doc="its * stands for the largest step found"),))


@command("read_restart", READ_RESTART)
def read_restart(ctx, cmd, params):
    sim = ctx.sim
    if sim.box is not None:
        raise cmd.error("Cannot read_restart after simulation box is defined")
    name = params.file
    if "%" in name:
        raise cmd.error("pyliggghts writes one restart file for all atoms: '%' in its name is not supported")
    path = latest(cmd, name) if "*" in name else name
    ctx.message("Reading restart file ...")
    restart_state.read(ctx, cmd, path)
