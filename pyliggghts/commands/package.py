"""The ``package`` command: LAMMPS' way to ask for threads (``package omp N``), which pyliggghts
honours with numba's threads.  Also what ``-package``/``-pk`` and ``-suffix omp`` do on the
command line.

    package omp Nthreads [neigh yes|no]

``Nthreads`` 0 or ``*`` asks for every core (LAMMPS: OMP_NUM_THREADS, which pyliggghts reads
first).  The kernels give the same bits on any number of threads, so the count changes only the
speed.
"""

import os

from ..deck import numbers
from ..numba_support import thread_limit
from ..registry import command

# LAMMPS' other accelerator packages, which pyliggghts has no styles of
_OTHER_PACKAGES = ("gpu", "cuda", "kokkos", "intel")


def every_core():
    """What ``package omp 0`` asks for: OMP_NUM_THREADS when set, else this process's cores."""
    env = os.environ.get("OMP_NUM_THREADS", "")
    if env.strip().isdigit() and int(env) > 0:
        return int(env)
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


@command("package")
def package(ctx, cmd):
    sim = ctx.sim
    if sim.box is not None:
        raise cmd.error("Package command after simulation box is defined")
    if not cmd.args:
        raise cmd.error("Illegal package command")
    style = cmd.args[0]
    if style in _OTHER_PACKAGES:
        raise cmd.error(f"Package {style} is not available in pyliggghts (it has no {style} styles; "
                        "package omp N sets its threads)")
    if style != "omp" or len(cmd.args) < 2:
        raise cmd.error("Illegal package command")
    word = cmd.args[1]
    threads = 0 if word == "*" else numbers.inumeric(word)
    if threads < 0:
        raise cmd.error("Illegal number of OpenMP threads requested")
    rest = cmd.args[2:]
    while rest:
        if len(rest) < 2 or rest[0] != "neigh" or rest[1] not in ("yes", "no"):
            raise cmd.error("Illegal package omp command")
        ctx.warning("package omp neigh has no effect in pyliggghts (the neighbour list is built on the "
                    "same threads either way)")
        rest = rest[2:]
    threads = threads if threads > 0 else every_core()
    limit = thread_limit()
    if threads > limit:
        ctx.warning(f"package omp {threads}: numba runs at most {limit} threads in this process "
                    f"(NUMBA_NUM_THREADS); using {limit}")
    sim.package_threads = min(threads, limit)
