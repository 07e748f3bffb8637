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
from ..deck.signature import Arg, Choice, Keyword, Messages, Signature, Value, Variants
from ..errors import DeckError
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


class Threads(Value):
    """package omp's N: a count of threads, 0 or ``*`` for every core."""

    meta = "N|*"

    def read(self, word):
        threads = 0 if word == "*" else numbers.inumeric(word)
        if threads < 0:
            raise DeckError("Illegal number of OpenMP threads requested")
        return threads


def _other_package(style):
    if style in _OTHER_PACKAGES:
        return (f"Package {style} is not available in pyliggghts (it has no {style} styles; "
                "package omp N sets its threads)")
    return "Illegal package command"


_ILLEGAL_OMP = "Illegal package omp command"
PACKAGE = Variants("package", at=0, missing="Illegal package command", unknown=_other_package, table={
    "omp": Signature("package", args=(Arg("style", Choice("omp")), Arg("N", Threads(), doc="the threads of the runs")),
                     keywords=(Keyword("neigh", Choice("yes", "no", message=_ILLEGAL_OMP), repeat="list",
                                       doc="no effect: the neighbour list is built on the same threads"),),
                     messages=Messages(too_few="Illegal package command", missing=_ILLEGAL_OMP,
                                       unknown=_ILLEGAL_OMP)),
})


def _before_box(ctx, cmd):
    if ctx.sim.box is not None:
        raise cmd.error("Package command after simulation box is defined")


@command("package", PACKAGE, before=_before_box)
def package(ctx, cmd, params):
    sim = ctx.sim
    for _ in params.neigh:
        ctx.warning("package omp neigh has no effect in pyliggghts (the neighbour list is built on the "
                    "same threads either way)")
    threads = params.N if params.N > 0 else every_core()
    limit = thread_limit()
    if threads > limit:
        ctx.warning(f"package omp {threads}: numba runs at most {limit} threads in this process "
                    f"(NUMBA_NUM_THREADS); using {limit}")
    sim.package_threads = min(threads, limit)
