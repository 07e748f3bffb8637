"""How the kernels share their loops among numba's threads, and how many threads a run takes."""

import os

import numba
from numba import njit

from ..numba_support import thread_limit


def thread_chunks():
    """How many parts a kernel cuts its loop into for the threads: 1, a plain loop entering no
    parallel region, on one thread.  numba enters every parallel region by taking the interpreter
    lock for a moment, so a one-thread run would wait there whenever the dump writer formats."""
    n = numba.get_num_threads()
    return 1 if n <= 1 else CHUNKS_PER_THREAD * n


# several chunks per thread even out their shares when some chunks cost more than others
CHUNKS_PER_THREAD = 4


@njit(cache=True)
def threads_of(chunks):
    """The thread count behind ``thread_chunks()``'s ``chunks`` (a compiled kernel cannot ask
    numba for it and still be cached: the call reads a pointer at run time)."""
    return max(1, chunks // CHUNKS_PER_THREAD)


@njit(cache=True)
def chunk_bounds(n, chunks, c):
    """Items lo..hi-1 of chunk c when n items are cut into ``chunks`` contiguous parts."""
    size = (n + chunks - 1) // chunks
    return c * size, min(n, (c + 1) * size)


@njit(cache=True)
def dealt(t, count, threads):
    """The piece that iteration t of ``prange(count)`` stands for, so that the pieces are dealt out
    to the threads in turn: numba gives each thread one contiguous block of the iterations, and
    thread p then takes pieces p, p + threads, p + 2 threads, ... (``count`` a multiple of
    ``threads``).  Where the cost of the pieces drifts along them, as the atoms of a settled bed
    numbered from its bottom up, every thread gets its share of each end."""
    block = count // threads
    return (t % block) * threads + t // block


# below this many atoms a whole-array pass costs less than the few microseconds a parallel
# region takes to start and join (and the start waits for the interpreter lock, see above)
PARALLEL_ATOMS = 8192


@njit(cache=True)
def atom_chunks(chunks, n):
    """The parts a pass over n atoms is cut into: ``chunks`` for a large system, else 1."""
    return chunks if n >= PARALLEL_ATOMS else 1


# The same answers for callers in Python, from the functions' Python source: a kernel costs a
# cache load at start-up (4-9 ms each here), more than these calls ever take.

def chunks_for_atoms(n):
    """``atom_chunks(thread_chunks(), n)``, without a kernel."""
    return atom_chunks.py_func(thread_chunks(), n)


def thread_count():
    """``threads_of(thread_chunks())``, without a kernel."""
    return threads_of.py_func(thread_chunks())


def run_threads(sim):
    """The threads a run takes: what ``package omp N`` asked for (up to numba's limit); numba's
    own count when the user set NUMBA_NUM_THREADS; else one thread below PARALLEL_ATOMS atoms,
    where a step's passes are too short to share (docs/performance.md, "Threads by default"),
    and every thread from there on."""
    limit = thread_limit()
    if sim.package_threads is not None:
        return min(sim.package_threads, limit)
    if os.environ.get("NUMBA_NUM_THREADS"):
        return limit
    return limit if sim.atoms.n >= PARALLEL_ATOMS else 1


def set_run_threads(sim):
    numba.set_num_threads(run_threads(sim))
