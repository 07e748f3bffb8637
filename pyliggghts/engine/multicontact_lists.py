"""Gathering the contacts of every particle for the multicontact sums, and handing the corrections
back to the force routines (the pre_force of fix multicontact/halfspace).

Each step the pair and wall force routines leave a record per contact (pair: the radii the contact
was resolved with and |F.n|; wall: the vector from the centre to the wall and |F.n|).  Before the
next force computation ``multicontact_update`` turns the records into contact points at the current
positions, lists each particle's contacts (its pair partners in list order, then the walls in deck
order: a primitive wall's contact, or a mesh wall's contacts in slot order), computes the
corrections (``multicontact.multicontact_delta_sparse``) and scatters them into the ``radius_add``
arrays of the pair style and of every wall.  All of it is compiled, so that the compiled time loop
calls it as it is and the Python step calls the very same function.

Which partners are listed is physics, not bookkeeping: a pair while its centre distance is below
2 (r_i + r_j) (or its gap below ``contact_property_cutOff``), a wall while its gap is below r_i (or
the cut-off); never "whatever the neighbour list holds", so the result does not depend on the skin.

The particle lists are built in two passes over the records (count, then place), so each
particle's entries come out in source order without a sort.
"""

import math

import numpy as np
from numba import njit

from ..errors import SimulationError
from . import multicontact as mc
from .pair_contact import MC_FN as PAIR_FN
from .pair_contact import MC_RAD_I, MC_RAD_J
from .wall_primitive import MC_FN as WALL_FN
from .wall_primitive import MC_S, PLANE

RECORD_EPS = 1e-14  # wall records with |s|^2 below this carry no contact point (LIGGGHTS 3.8)

# where an entry's correction goes: target[k] = (kind, a, b, c)
TO_PAIR, TO_PRIMITIVE, TO_MESH = 0, 1, 2


@njit(cache=True)
def _pair_entries(place, x, radius, youngs, pi, pj, hist, pfactor, pextra, slot, cpos, fn, ratio, target):
    """Count (``place`` False: slot[o] += 1 per entry) or place (slot[o] is the next free entry of
    owner o) the pair entries: for every listed pair, an entry for i and one for j.  A pair is
    listed while it has a record and its centre distance is below (ri + rj)*pfactor + pextra."""
    for m in range(pi.shape[0]):
        i = pi[m]
        j = pj[m]
        if not hist[m, MC_RAD_I] > 0.0:
            continue
        dx = x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        dz = x[j, 2] - x[i, 2]
        length = math.sqrt(dx * dx + dy * dy + dz * dz)
        ri = radius[i]
        rj = radius[j]
        if not length < (ri + rj) * pfactor + pextra or length <= 0.0:
            continue
        ki = slot[i]
        kj = slot[j]
        slot[i] += 1
        slot[j] += 1
        if not place:
            continue
        f = hist[m, PAIR_FN]
        r0 = hist[m, MC_RAD_I]
        r1 = hist[m, MC_RAD_J]
        # contact points as pair_surface_positions computes them
        if f > mc.force_epsilon(youngs[i], ri):
            shift = (r0 - r1) * 0.5 / length
            for c, d in ((0, dx), (1, dy), (2, dz)):
                t = d * shift
                cpos[ki, c] = t + 0.5 * d
                cpos[kj, c] = t - 0.5 * d
        else:
            a = r0 / length
            b = -r1 / length
            for c, d in ((0, dx), (1, dy), (2, dz)):
                cpos[ki, c] = d * a
                cpos[kj, c] = d * b
        overlap = ri + rj - length
        fn[ki] = f
        fn[kj] = f
        ratio[ki] = overlap / ri
        ratio[kj] = overlap / rj
        target[ki, 0] = TO_PAIR
        target[ki, 1] = m
        target[ki, 2] = 0
        target[kj, 0] = TO_PAIR
        target[kj, 1] = m
        target[kj, 2] = 1


@njit(cache=True)
def _primitive_gap(kind, axis, param, x, i, r):
    """Current gap of atom i to a primitive wall (distance minus base radius)."""
    if kind == PLANE:
        return abs(x[i, axis] - param[0]) - r
    ay = (axis + 1) % 3
    az = (axis + 2) % 3
    return abs(math.hypot(x[i, ay] - param[1], x[i, az] - param[2]) - param[0]) - r


@njit(cache=True)
def _primitive_entries(place, w, kind, axis, param, hist, x, radius, slot, cpos, fn, ratio, target):
    for i in range(hist.shape[0]):
        s0 = hist[i, MC_S]
        s1 = hist[i, MC_S + 1]
        s2 = hist[i, MC_S + 2]
        if not s0 * s0 + s1 * s1 + s2 * s2 > RECORD_EPS:
            continue
        k = slot[i]
        slot[i] += 1
        if not place:
            continue
        cpos[k, 0] = s0
        cpos[k, 1] = s1
        cpos[k, 2] = s2
        fn[k] = hist[i, WALL_FN]
        ratio[k] = -_primitive_gap(kind, axis, param, x, i, radius[i]) / radius[i]
        target[k, 0] = TO_PRIMITIVE
        target[k, 1] = w
        target[k, 2] = i


@njit(cache=True)
def _mesh_entries(place, w, partner, hist, radius, slot, cpos, fn, ratio, target):
    for i in range(partner.shape[0]):
        for s in range(partner.shape[1]):
            if partner[i, s] < 0:
                continue
            s0 = hist[i, s, MC_S]
            s1 = hist[i, s, MC_S + 1]
            s2 = hist[i, s, MC_S + 2]
            d2 = s0 * s0 + s1 * s1 + s2 * s2
            if not d2 > RECORD_EPS:
                continue
            k = slot[i]
            slot[i] += 1
            if not place:
                continue
            cpos[k, 0] = s0
            cpos[k, 1] = s1
            cpos[k, 2] = s2
            fn[k] = hist[i, s, WALL_FN]
            ratio[k] = (radius[i] - math.sqrt(d2)) / radius[i]
            target[k, 0] = TO_MESH
            target[k, 1] = w
            target[k, 2] = i
            target[k, 3] = s


@njit(cache=True)
def _entries(place, x, radius, youngs, pfactor, pextra, pi, pj, phist, walls, pw_kind, pw_axis, pw_param,
             pw_hist, m_partner, m_hist, slot, cpos, fn, ratio, target):
    _pair_entries(place, x, radius, youngs, pi, pj, phist, pfactor, pextra, slot, cpos, fn, ratio, target)
    n = x.shape[0]
    for k in range(walls.shape[0]):
        w = walls[k, 1]
        if walls[k, 0] == TO_PRIMITIVE:
            _primitive_entries(place, w, pw_kind[w], pw_axis[w], pw_param[w], pw_hist[w, :n], x, radius, slot,
                               cpos, fn, ratio, target)
        else:
            _mesh_entries(place, w, m_partner[w, :n], m_hist[w, :n], radius, slot, cpos, fn, ratio, target)


@njit(cache=True)
def multicontact_update(x, radius, atype, youngs_type, poisson_type, gamma, mpr, pfactor, pextra,
                        pi, pj, phist, pair_add, walls, pw_kind, pw_axis, pw_param, pw_hist, pw_add,
                        m_partner, m_hist, m_add):
    """Set every correction from the last step's records.

    ``walls[k] = (TO_PRIMITIVE, w)`` or ``(TO_MESH, w)`` in deck order: primitive wall w reads
    ``pw_hist[w]`` (a row per atom) and writes ``pw_add[w]``; mesh wall w reads ``m_partner[w]``,
    ``m_hist[w]`` (slots per atom) and writes ``m_add[w]``.  The pair style's corrections go to
    ``pair_add[m] = (i side, j side)``.

    Returns (worst, owner): the largest |correction| / radius over the contacts that touch and the
    atom it belongs to (-1 when there is none), for the runaway check.
    """
    n = x.shape[0]
    youngs = np.empty(n)
    poisson = np.empty(n)
    for i in range(n):
        youngs[i] = youngs_type[atype[i]]
        poisson[i] = poisson_type[atype[i]]
    slot = np.zeros(n + 1, dtype=np.int64)
    cpos = np.empty((0, 3))
    fn = np.empty(0)
    ratio = np.empty(0)
    target = np.empty((0, 4), dtype=np.int64)
    _entries(False, x, radius, youngs, pfactor, pextra, pi, pj, phist, walls, pw_kind, pw_axis, pw_param,
             pw_hist, m_partner, m_hist, slot[1:], cpos, fn, ratio, target)
    for i in range(n):
        slot[i + 1] += slot[i]
    offsets = slot.copy()
    total = offsets[n]
    cpos = np.empty((total, 3))
    fn = np.empty(total)
    ratio = np.empty(total)
    target = np.zeros((total, 4), dtype=np.int64)
    _entries(True, x, radius, youngs, pfactor, pextra, pi, pj, phist, walls, pw_kind, pw_axis, pw_param,
             pw_hist, m_partner, m_hist, slot[:n], cpos, fn, ratio, target)

    normal = mc.surface_normals(offsets, cpos, radius)
    delta = mc.multicontact_delta_sparse(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, ratio, mpr)

    pair_add[:, :] = 0.0
    pw_add[:, :] = 0.0
    m_add[:, :, :] = 0.0
    worst = 0.0
    owner = -1
    for i in range(n):
        for k in range(offsets[i], offsets[i + 1]):
            kind = target[k, 0]
            if kind == TO_PAIR:
                pair_add[target[k, 1], target[k, 2]] = delta[k]
            elif kind == TO_PRIMITIVE:
                pw_add[target[k, 1], target[k, 2]] = delta[k]
            else:
                m_add[target[k, 1], target[k, 2], target[k, 3]] = delta[k]
            # the model has broken down once the correction of a contact that touches is as large
            # as the particle itself; a partner out of reach may receive any correction unused
            if fn[k] > 0.0 or ratio[k] > 0.0:
                r = abs(delta[k]) / radius[i]
                if owner >= 0 and math.isnan(worst):
                    continue  # the first NaN stands
                if math.isnan(r) or r > worst:
                    worst = r
                    owner = i
    return worst, owner


def runaway_error(sim, worst, owner):
    """Stop, naming the step and the atom, when ``multicontact_update`` found a runaway."""
    if owner >= 0 and not worst < 1.0:  # also catches NaN
        tag = int(sim.atoms.tag[owner])
        raise SimulationError(
            f"Multicontact runaway at step {sim.ntimestep}: the corrected radius of atom {tag} is off by "
            f"{worst:.3g} times its radius (overlaps run away; try max_penetration_ratio or a "
            "smaller geometric_prefactor)")


def _stack(arrays, tail, dtype, fill):
    """Stack arrays of different trailing extents, padding each with ``fill``."""
    shape = [len(arrays)] + [max((a.shape[d] for a in arrays), default=tail[d]) for d in range(len(tail))]
    out = np.full(shape, fill, dtype=dtype)
    for k, a in enumerate(arrays):
        out[(k,) + tuple(slice(0, s) for s in a.shape)] = a
    return out


class MulticontactLists:
    """The Python step's call of ``multicontact_update``: the walls' records stacked, the
    corrections copied back to each wall."""

    def __init__(self, sim, fix):
        self.sim = sim
        self.fix = fix

    def update(self):
        sim, fix = self.sim, self.fix
        a = sim.atoms
        n = a.n
        pfactor, pextra, _, _ = sim.contact_reach()
        pair = sim.pair
        lst = pair.list
        walls = [w for w in sim.fixes_of_style("wall/gran") if w.multicontact is not None]
        order, prims, meshes = [], [], []
        for w in walls:
            if w.primitive is not None:
                order.append((TO_PRIMITIVE, len(prims)))
                prims.append(w)
            for c in w.contacts:
                order.append((TO_MESH, len(meshes)))
                meshes.append(c)
        kinds = np.array([w.primitive[0] for w in prims], dtype=np.int64)
        axes = np.array([w.primitive[1] for w in prims], dtype=np.int64)
        params = _stack([np.asarray(w.primitive[2], dtype=np.float64) for w in prims], (3,), np.float64, 0.0)
        pw_hist = _stack([w.hist[:n] for w in prims], (n, MC_S + 4), np.float64, 0.0)
        pw_add = np.zeros((len(prims), n))
        m_partner = _stack([c.partner[:n] for c in meshes], (n, 1), np.int64, -1)
        m_hist = _stack([c.hist[:n] for c in meshes], (n, 1, MC_S + 4), np.float64, 0.0)
        m_add = np.zeros(m_partner.shape)
        worst, owner = multicontact_update(
            a.x, a.radius, a.type, fix.youngs, fix.poisson, fix.gamma, fix.mpr, pfactor, pextra,
            lst.pi, lst.pj, lst.hist, pair.radius_add, np.array(order, dtype=np.int64).reshape(-1, 2),
            kinds, axes, params, pw_hist, pw_add, m_partner, m_hist, m_add)
        for k, w in enumerate(prims):
            w.radius_add[:n] = pw_add[k]
        for k, c in enumerate(meshes):
            c.radius_add[:n] = m_add[k, :, : c.radius_add.shape[1]]
        runaway_error(sim, worst, owner)
