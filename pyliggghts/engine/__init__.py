"""The numba DEM engine: state, neighbour lists, contact kernels, the time loop."""

from .. import numba_support as _numba_support

_numba_support.check_version()
_numba_support.prefer_openmp()
_numba_support.unliteral_kernel_calls("pyliggghts.")

from . import kernel_cache as _kernel_cache  # noqa: E402

_kernel_cache.refresh()
_kernel_cache.guard()
