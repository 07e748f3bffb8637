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
from .threads import thread_chunks
from .wall_primitive import MC_FN as WALL_FN
from .wall_primitive import MC_S, primitive_gap

RECORD_EPS = 1e-14  # wall records with |s|^2 below this carry no contact point (LIGGGHTS 3.8)



@njit(cache=True)
def _place(k, s0, s1, s2, floor, cpos, normal):
    """Contact point k and its outward normal."""
    cpos[k, 0] = s0
    cpos[k, 1] = s1
    cpos[k, 2] = s2
    normal[k, 0], normal[k, 1], normal[k, 2] = mc.outward_normal(s0, s1, s2, floor)


@njit(cache=True, inline="always")
def _owner_of(j, n, owner):
    """The atom whose entry a partner j takes: j, or the owner of ghost j (engine/ghosts.py)."""
    return j if j < n else owner[j - n]


@njit(cache=True)
def _count_pairs(x, n, owner, radius, pi, pj, hist, pfactor, pextra, plen, count):
    """Which pairs are listed (plen[m] = centre distance, 0 when not), one entry each for i and
    j (the owner of j where it is a ghost): a pair is listed while it has a record and its centre
    distance is below (ri + rj)*pfactor + pextra."""
    for m in range(pi.shape[0]):
        plen[m] = 0.0
        i = pi[m]
        j = pj[m]
        if not hist[m, MC_RAD_I] > 0.0:
            continue
        dx = x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        dz = x[j, 2] - x[i, 2]
        length = math.sqrt(dx * dx + dy * dy + dz * dz)
        jo = _owner_of(j, n, owner)
        if not length < (radius[i] + radius[jo]) * pfactor + pextra or length <= 0.0:
            continue
        plen[m] = length
        count[i] += 1
        count[jo] += 1


@njit(cache=True)
def _place_pairs(x, n, owner, radius, youngs, pi, pj, hist, plen, scaled, slot, cpos, normal, fn, ratio, dest):
    """The listed pairs' entries at slot[o] (the next free entry of owner o); dest[m] = (entry of
    i, entry of j), -1 for a pair not listed.  ratio: the base overlap, divided by the owner's
    radius when ``scaled`` (max_penetration_ratio needs it; otherwise only its sign is read)."""
    for m in range(pi.shape[0]):
        length = plen[m]
        if length == 0.0:
            dest[m, 0] = -1
            dest[m, 1] = -1
            continue
        i = pi[m]
        j = pj[m]
        jo = _owner_of(j, n, owner)
        ki = slot[i]
        kj = slot[jo]
        slot[i] += 1
        slot[jo] += 1
        dest[m, 0] = ki
        dest[m, 1] = kj
        # (from the ghost's position where j is one: the vector across the side)
        dx = x[j, 0] - x[i, 0]
        dy = x[j, 1] - x[i, 1]
        dz = x[j, 2] - x[i, 2]
        ri = radius[i]
        rj = radius[jo]
        f = hist[m, PAIR_FN]
        r0 = hist[m, MC_RAD_I]
        r1 = hist[m, MC_RAD_J]
        # contact points as pair_surface_positions computes them
        if f > mc.force_epsilon(youngs[i], ri):
            shift = (r0 - r1) * 0.5 / length
            tx = dx * shift
            ty = dy * shift
            tz = dz * shift
            si0, si1, si2 = tx + 0.5 * dx, ty + 0.5 * dy, tz + 0.5 * dz
            sj0, sj1, sj2 = tx - 0.5 * dx, ty - 0.5 * dy, tz - 0.5 * dz
        else:
            a = r0 / length
            b = -r1 / length
            si0, si1, si2 = dx * a, dy * a, dz * a
            sj0, sj1, sj2 = dx * b, dy * b, dz * b
        # (placed after the branch: inside it each call would take a reference count)
        _place(ki, si0, si1, si2, mc.NORMAL_FLOOR * ri, cpos, normal)
        _place(kj, sj0, sj1, sj2, mc.NORMAL_FLOOR * rj, cpos, normal)
        overlap = ri + rj - length
        fn[ki] = f
        fn[kj] = f
        ratio[ki] = overlap / ri if scaled else overlap
        ratio[kj] = overlap / rj if scaled else overlap


@njit(cache=True)
def _has_point(s0, s1, s2):
    return s0 * s0 + s1 * s1 + s2 * s2 > RECORD_EPS


@njit(cache=True)
def _primitive_entries(place, scaled, kind, axis, param, hist, x, radius, slot, cpos, normal, fn, ratio, dest):
    """Count (``place`` False: slot[i] += 1) or place one primitive wall's entries; dest[i] is
    atom i's entry (-1: none)."""
    for i in range(hist.shape[0]):
        s0 = hist[i, MC_S]
        s1 = hist[i, MC_S + 1]
        s2 = hist[i, MC_S + 2]
        if not _has_point(s0, s1, s2):
            if place:
                dest[i] = -1
            continue
        k = slot[i]
        slot[i] += 1
        if not place:
            continue
        dest[i] = k
        _place(k, s0, s1, s2, mc.NORMAL_FLOOR * radius[i], cpos, normal)
        fn[k] = hist[i, WALL_FN]
        overlap = -primitive_gap(kind, axis, param, x, i, radius[i])
        ratio[k] = overlap / radius[i] if scaled else overlap


@njit(cache=True)
def _mesh_entries(place, scaled, partner, hist, radius, slot, cpos, normal, fn, ratio, dest):
    """The same for one mesh wall, its contacts of each atom in slot order; dest[i, s]."""
    for i in range(partner.shape[0]):
        for s in range(partner.shape[1]):
            s0 = hist[i, s, MC_S]
            s1 = hist[i, s, MC_S + 1]
            s2 = hist[i, s, MC_S + 2]
            if partner[i, s] < 0 or not _has_point(s0, s1, s2):
                if place:
                    dest[i, s] = -1
                continue
            k = slot[i]
            slot[i] += 1
            if not place:
                continue
            dest[i, s] = k
            _place(k, s0, s1, s2, mc.NORMAL_FLOOR * radius[i], cpos, normal)
            fn[k] = hist[i, s, WALL_FN]
            overlap = radius[i] - math.sqrt(s0 * s0 + s1 * s1 + s2 * s2)
            ratio[k] = overlap / radius[i] if scaled else overlap


@njit(cache=True)
def _wall_entries(place, scaled, x, radius, walls, pw_kind, pw_axis, pw_param, pw_hist, m_partner, m_hist, slot, cpos,
                  normal, fn, ratio, pw_dest, m_dest):
    n = x.shape[0]
    for k in range(walls.shape[0]):
        w = walls[k, 1]
        if walls[k, 0] == TO_PRIMITIVE:
            _primitive_entries(place, scaled, pw_kind[w], pw_axis[w], pw_param[w], pw_hist[w, :n], x, radius, slot,
                               cpos, normal, fn, ratio, pw_dest[w])
        else:
            _mesh_entries(place, scaled, m_partner[w, :n], m_hist[w, :n], radius, slot, cpos, normal, fn, ratio,
                          m_dest[w])


@njit(cache=True)
def _gather(dest, delta, out):
    """out = the correction of each destination's entry, 0 where it has none."""
    d = dest.ravel()
    o = out.ravel()
    for k in range(d.shape[0]):
        o[k] = delta[d[k]] if d[k] >= 0 else 0.0


@njit(cache=True)
def _worst(offsets, delta, fn, ratio, radius):
    """The largest |correction| / radius over the contacts that touch (the first NaN wins), and
    whose it is: the model has broken down once a touching contact's correction is as large as
    the particle itself.  A partner out of reach may receive any correction unused.  A step where
    every correction stays below half its radius returns (0, -1) without dividing."""
    n = offsets.shape[0] - 1
    suspect = False
    for i in range(n):
        half = 0.5 * radius[i]
        for k in range(offsets[i], offsets[i + 1]):
            if not abs(delta[k]) < half and (fn[k] > 0.0 or ratio[k] > 0.0):
                suspect = True
    if not suspect:
        return 0.0, -1
    worst = 0.0
    owner = -1
    for i in range(n):
        for k in range(offsets[i], offsets[i + 1]):
            if fn[k] > 0.0 or ratio[k] > 0.0:
                r = abs(delta[k]) / radius[i]
                if math.isnan(r):
                    return r, i
                if r > worst:
                    worst = r
                    owner = i
    return worst, owner


TO_PRIMITIVE, TO_MESH = 1, 2


@njit(cache=True)
def multicontact_update(x, xe, owner, radius, atype, youngs_type, poisson_type, gamma, mpr, pfactor, pextra,
                        pi, pj, phist, pair_add, walls, pw_kind, pw_axis, pw_param, pw_hist, pw_add,
                        m_partner, m_hist, m_add, chunks):
    """Set every correction from the last step's records.

    ``xe``: the positions of the atoms and then of their ghost images, which the pair list's j
    may be (engine/ghosts.py), ghost g the image of atom ``owner[g]``, whose entry its contact
    takes (without ghosts ``xe`` is ``x`` and ``owner`` has no rows).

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
    npair = pi.shape[0]
    plen = np.empty(npair)
    offsets = np.zeros(n + 1, dtype=np.int64)
    e3 = np.empty((0, 3))
    e1 = np.empty(0)
    pw_dest = np.full(pw_add.shape, -1, dtype=np.int64)
    m_dest = np.full(m_add.shape, -1, dtype=np.int64)
    _count_pairs(xe, n, owner, radius, pi, pj, phist, pfactor, pextra, plen, offsets[1:])
    _wall_entries(False, False, x, radius, walls, pw_kind, pw_axis, pw_param, pw_hist, m_partner, m_hist,
                  offsets[1:], e3, e3, e1, e1, pw_dest, m_dest)
    for i in range(n):
        offsets[i + 1] += offsets[i]
    total = offsets[n]
    cpos = np.empty((total, 3))
    normal = np.empty((total, 3))
    fn = np.empty(total)
    ratio = np.empty(total)
    pair_dest = np.empty((npair, 2), dtype=np.int64)
    slot = offsets[:n].copy()
    scaled = 0.0 < mpr < 1.0
    _place_pairs(xe, n, owner, radius, youngs, pi, pj, phist, plen, scaled, slot, cpos, normal, fn, ratio,
                 pair_dest)
    _wall_entries(True, scaled, x, radius, walls, pw_kind, pw_axis, pw_param, pw_hist, m_partner, m_hist,
                  slot, cpos, normal, fn, ratio, pw_dest, m_dest)

    delta = mc.multicontact_delta_sparse(offsets, cpos, normal, fn, radius, youngs, poisson, gamma, ratio, mpr,
                                         chunks)
    _gather(pair_dest, delta, pair_add)
    _gather(pw_dest, delta, pw_add)
    _gather(m_dest, delta, m_add)
    return _worst(offsets, delta, fn, ratio, radius)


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
        ghosts = sim.ghosts
        xe = a.x
        if ghosts.count:
            ghosts.forward_all(sim)  # the ghosts at their owners' positions of this step
            xe = ghosts.extended(sim, "x")
        worst, owner = multicontact_update(
            a.x, xe, ghosts.owner, a.radius, a.type, fix.youngs, fix.poisson, fix.gamma, fix.mpr, pfactor, pextra,
            lst.pi, lst.pj, lst.hist, pair.radius_add, np.array(order, dtype=np.int64).reshape(-1, 2),
            kinds, axes, params, pw_hist, pw_add, m_partner, m_hist, m_add, thread_chunks())
        for k, w in enumerate(prims):
            w.radius_add[:n] = pw_add[k]
        for k, c in enumerate(meshes):
            c.radius_add[:n] = m_add[k, :, : c.radius_add.shape[1]]
        runaway_error(sim, worst, owner)
