"""The fixes whose forces the compiled loop adds after the pair forces (post_force), in deck order.

``ops`` lists them as rows (kind, index): an atom kernel (row ``index`` of the atom-kernel
bundle: which kernel of the table and its settings, see stage_kernels.py), a primitive wall
(wall ``index`` of the primitive-wall bundle) or a mesh wall.  Atom kernels and primitive walls act
on each atom alone, from that atom's own rows, so a run of them in the deck is taken as one
parallel region over the atoms (``post_force``): each part of the atoms goes through the fixes one
after the other, every atom gets their forces in deck order, and the bits are those of one
whole-array pass per fix.  A parallel region takes a few microseconds to start and join; five
walls and gravity entered six a step.

The bundles are tuples of arrays, unpacked here:

    atoms   (x, v, omega, f, torque, radius, rmass, atype, mask)
    kernels (FunctionTable of the atom kernels, kernel id per row, integer settings per row, float settings per row)
    walls   (kind, axis, param, wall type, group bit, model flags, material table,
             characteristic velocity, history, near_ptr, near, multicontact radius_add, close)
"""

from numba import njit, prange

from .models.granular_model import check_law
from .threads import chunk_bounds
from .wall_primitive import wall_primitive_rows

OP_KERNEL, OP_PRIMITIVE, OP_MESH = 0, 1, 2


@njit(cache=True)
def by_atoms_until(ops, k):
    """The end of the run of atom-kernel and primitive-wall rows of ``ops`` that starts at row k."""
    while k < ops.shape[0] and ops[k, 0] != OP_MESH:
        k += 1
    return k


@njit(cache=True, error_model="numpy")
def post_force_rows(lo, hi, ops, table, settings, walls, atoms, dt):
    """The forces of the fixes ``ops`` (atom kernels and primitive walls only) on atoms lo..hi-1,
    fix after fix; wall w's near atoms are near[near_ptr[w]:near_ptr[w + 1]], ascending, and
    ``char_vel[w]`` its own characteristic velocity (a Hooke wall under a Hertz pair style has one)."""
    kind, axis, param, wall_type, groupbit, flags, mat, char_vel, hist, near_ptr, near, radius_add, close = walls
    x, v, omega, f, torque, radius, rmass, atype, mask = atoms
    kid, ip, fp = settings
    for k in range(ops.shape[0]):
        w = ops[k, 1]
        if ops[k, 0] == OP_KERNEL:
            table[kid[w]](lo, hi, x, v, omega, f, torque, radius, rmass, atype, mask, dt, ip[w], fp[w])
        elif ops[k, 0] == OP_PRIMITIVE:
            wall_primitive_rows(lo, hi, kind[w], axis[w], param[w], x, v, omega, radius, rmass, atype, mask,
                                groupbit[w], f, torque, hist[w], flags[w], mat[w], char_vel[w], wall_type[w], dt, True,
                                radius_add[w], close, near[near_ptr[w]:near_ptr[w + 1]])


# the table of function pointers is a parameter of its own: numba cannot hand a parallel region one
# that it unpacked from a bundle
@njit(cache=True, parallel=True, error_model="numpy")
def _post_force_chunks(ops, table, settings, walls, atoms, dt, chunks):
    n = atoms[0].shape[0]
    for c in prange(chunks):
        lo, hi = chunk_bounds(n, chunks, c)
        post_force_rows(lo, hi, ops, table, settings, walls, atoms, dt)


@njit(cache=True, error_model="numpy")
def post_force(ops, kernels, walls, atoms, dt, chunks):
    """The forces of the fixes ``ops`` (a run of atom-kernel and primitive-wall rows) on all atoms,
    cut into ``chunks`` parts of the atoms on the threads (one loop per fix with ``chunks`` 1)."""
    held, kid, ip, fp = kernels
    table = held.table
    flags = walls[5]  # each primitive wall's model flags (the bundle's order above)
    for k in range(ops.shape[0]):
        if ops[k, 0] == OP_PRIMITIVE:
            check_law(flags[ops[k, 1]])
    if chunks > 1:
        _post_force_chunks(ops, table, (kid, ip, fp), walls, atoms, dt, chunks)
    else:
        post_force_rows(0, atoms[0].shape[0], ops, table, (kid, ip, fp), walls, atoms, dt)

