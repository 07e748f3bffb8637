"""Per-atom stage kernels: the compiled part a fix brings to the time loop.

A fix whose work at a stage is a pass over its group's atoms (fix gravity, fix viscous, …)
declares that pass as an *atom kernel* in its own module, with one signature for all of them:

    kernel(lo, hi, x, v, omega, f, torque, radius, rmass, atype, mask, dt, ip, fp)

acting on atoms lo..hi-1, with the fix's own integer and float settings ``ip`` and ``fp``.  Every
atom kernel of every registered style goes into one table (``kernel_table``), the same for every
deck, so the compiled loop is compiled once: it calls ``table[id](...)`` through a function
pointer and never names a style.  A deck's fixes are rows (kernel id, settings row); a new fix of
this kind is one new file with its kernel and its registration, nothing else edited.

The Python step calls the same kernel over all atoms (``run_atom_kernel``), so both paths give the
same bits.
"""

import warnings

import numpy as np
from numba import njit, types
from numba.core.errors import NumbaExperimentalFeatureWarning

_F2 = types.float64[:, ::1]
_F1 = types.float64[::1]
SIGNATURE = types.void(types.int64, types.int64, _F2, _F2, _F2, _F2, _F2, _F1, _F1, types.int32[::1],
                       types.int64[::1], types.float64, types.int64[::1], _F1)

_KERNELS = {}  # qualified name -> dispatcher, filled as the style modules are imported

# the stages an atom kernel can take part in (LIGGGHTS' setmask); the loop calls them where
# verlet.cpp calls the fixes of that stage
POST_FORCE = "post_force"
STAGES = (POST_FORCE,)


def atom_kernel(func):
    """Compile ``func`` (the signature above, cached) and enter it in the table of atom kernels."""
    kernel = njit(SIGNATURE, cache=True, error_model="numpy")(func)
    _KERNELS[f"{func.__module__}.{func.__qualname__}"] = kernel
    return kernel


def kernel_table():
    """Every registered atom kernel, in one fixed order, and the id of each: the same for every
    deck once every style module is imported (registry.load_all)."""
    from ..registry import load_all

    load_all()
    names = sorted(_KERNELS)
    return tuple(_KERNELS[n] for n in names), {_KERNELS[n]: k for k, n in enumerate(names)}


def settings_rows(rows, dtype):
    """The fixes' settings as one array, a row per fix, padded to the longest."""
    width = max((len(r) for r in rows), default=0)
    out = np.zeros((len(rows), max(width, 1)), dtype=dtype)
    for k, r in enumerate(rows):
        out[k, : len(r)] = r
    return out


def run_atom_kernel(kernel, atoms, dt, ip, fp):
    """The Python step's call of ``kernel`` on every atom."""
    a = atoms
    kernel(0, a.n, a.x, a.v, a.omega, a.f, a.torque, a.radius, a.rmass, a.type, a.mask, dt,
           np.ascontiguousarray(ip, dtype=np.int64), np.ascontiguousarray(fp, dtype=np.float64))


def silence_function_pointer_warning():
    """numba marks the tuple of function pointers as an experimental feature at every compilation
    that meets it; the loop depends on it knowingly (numba is pinned)."""
    warnings.filterwarnings("ignore", category=NumbaExperimentalFeatureWarning)


silence_function_pointer_warning()
