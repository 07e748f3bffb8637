"""Stage kernels: the compiled part a fix brings to the time loop.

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

A mesh motion (fix move/mesh) is a *mesh motion kernel* of the same making, one signature for all:

    motion(nodes, node_vel, reference_point, dt, fp)

moving one mesh's nodes by one step and adding its velocity to the nodes' (the first motion of a
mesh in a step finds them zeroed).
"""

import numpy as np
from numba import njit, types

from ..numba_support import quiet_experimental_feature_warnings
from .function_table import hold

_F2 = types.float64[:, ::1]
_F1 = types.float64[::1]
SIGNATURE = types.void(types.int64, types.int64, _F2, _F2, _F2, _F2, _F2, _F1, _F1, types.int32[::1],
                       types.int64[::1], types.float64, types.int64[::1], _F1)

_F3 = types.float64[:, :, ::1]
MOTION_SIGNATURE = types.void(_F3, _F3, _F1, types.float64, _F1)

ATOM, MESH_MOTION = "atom", "mesh motion"
# kind -> qualified name -> dispatcher, filled as the style modules are imported
_KERNELS = {ATOM: {}, MESH_MOTION: {}}

# the stage an atom kernel takes part in (LIGGGHTS' setmask); the compiled loop calls it where
# verlet.cpp calls the post_force fixes (the plan refuses other stages for now)
POST_FORCE = "post_force"


_SIGNATURES = {ATOM: SIGNATURE, MESH_MOTION: MOTION_SIGNATURE}


def _register(kind, func):
    # compiled by compile_registered, at a run's set-up, not at import: importing every style
    # (registry.load_all) then compiles nothing, which a dry run needs with an empty numba cache
    kernel = njit(cache=True, error_model="numpy")(func)
    _KERNELS[kind][f"{func.__module__}.{func.__qualname__}"] = kernel
    return kernel


def atom_kernel(func):
    """Enter ``func`` (the atom-kernel signature) in the table of atom kernels."""
    return _register(ATOM, func)


def mesh_motion_kernel(func):
    """Enter ``func`` (the mesh-motion signature) in the table of mesh motions."""
    return _register(MESH_MOTION, func)


def compile_registered():
    """Compile every registered kernel for its kind's signature (cached) and for no other, as
    ``njit(signature)`` would at import: before a run's first step calls any of them."""
    for kind, table in _KERNELS.items():
        for kernel in table.values():
            if not kernel.signatures:
                kernel.compile(_SIGNATURES[kind])
                kernel.disable_compile()


_held = {}


def kernel_table(kind=ATOM):
    """Every registered kernel of a kind, in one fixed order, held in a FunctionTable (its
    ``table``), and the id of each: the same for every deck once every style module is imported
    (registry.load_all)."""
    from ..registry import load_all

    load_all()
    compile_registered()
    table = _KERNELS[kind]
    names = sorted(table)
    kernels = tuple(table[n] for n in names)
    if _held.get(kind, (None,))[0] != kernels:
        _held[kind] = (kernels, hold(kernels))
    return _held[kind][1], {table[n]: k for k, n in enumerate(names)}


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


# numba marks the tuple of function pointers as an experimental feature at every compilation that
# meets it; the loop depends on it knowingly (numba is pinned)
quiet_experimental_feature_warnings()
