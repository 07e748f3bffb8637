"""The numba DEM engine: state, neighbour lists, contact kernels, the time loop."""

from numba import config as _numba_config

# A parallel loop starts in a few microseconds on numba's OpenMP pool and in a few hundred on
# its TBB pool, longer than a whole step of a small deck.  An explicit NUMBA_THREADING_LAYER
# still wins over this order.
_numba_config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]

from . import kernel_cache as _kernel_cache  # noqa: E402

_kernel_cache.refresh()
_kernel_cache.guard()

