"""The numba DEM engine: state, neighbour lists, contact kernels, the time loop."""

import numba as _numba
from numba import config as _numba_config

# A parallel loop starts in a few microseconds on numba's OpenMP pool and in a few hundred on
# its TBB pool, longer than a whole step of a small deck.  An explicit NUMBA_THREADING_LAYER
# still wins over this order.
_numba_config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]

from . import kernel_cache as _kernel_cache  # noqa: E402

_kernel_cache.refresh()


def thread_chunks():
    """How many parts a kernel cuts its loop into for the threads: 1, a plain loop entering no
    parallel region, on one thread.  numba enters every parallel region by taking the interpreter
    lock for a moment, so a one-thread run would wait there whenever the dump writer formats."""
    n = _numba.get_num_threads()
    return 1 if n <= 1 else 4 * n
