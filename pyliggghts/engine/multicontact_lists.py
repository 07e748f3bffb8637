"""Gathering the contacts of every particle for the multicontact sums, and handing the corrections
back to the force routines (the pre_force of fix multicontact/halfspace).

Each step the pair and wall force routines leave a record per contact (pair: the radii the contact
was resolved with and |F.n|; wall: the vector from the centre to the wall and |F.n|).  Before the
next force computation this module turns the records into contact points at the current
positions, lists each particle's contacts (its pair partners in list order, then every primitive
wall in deck order, then every mesh contact), lets ``multicontact.multicontact_delta`` compute the
corrections, and scatters them into ``radius_add`` of the pair style and of every wall.

Which partners are listed is physics, not bookkeeping: a pair while its centre distance is below
2 (r_i + r_j) (or its gap below ``contact_property_cutOff``), a wall while its gap is below r_i (or
the cut-off); never "whatever the neighbour list holds", so the result does not depend on the skin.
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


@njit(cache=True)
def gather_pairs(x, radius, youngs, pi, pj, hist, pfactor, pextra):
    """Entries of the pair contacts: for every listed pair, i's entry then j's entry.

    Returns (owner, cpos, fn, ratio, pair index) of the entries; a pair is listed while it has
    a record and its centre distance is below (ri + rj)*pfactor + pextra.
    """
    npair = pi.shape[0]
    owner = np.empty(2 * npair, dtype=np.int64)
    cpos = np.empty((2 * npair, 3))
    fn = np.empty(2 * npair)
    ratio = np.empty(2 * npair)
    which = np.empty(npair, dtype=np.int64)
    k = 0
    npl = 0
    for m in range(npair):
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
        f = hist[m, PAIR_FN]
        r0 = hist[m, MC_RAD_I]
        r1 = hist[m, MC_RAD_J]
        # contact points as pair_surface_positions computes them
        if f > mc.force_epsilon(youngs[i], ri):
            shift = (r0 - r1) * 0.5 / length
            for c, d in ((0, dx), (1, dy), (2, dz)):
                t = d * shift
                cpos[k, c] = t + 0.5 * d
                cpos[k + 1, c] = t - 0.5 * d
        else:
            a = r0 / length
            b = -r1 / length
            for c, d in ((0, dx), (1, dy), (2, dz)):
                cpos[k, c] = d * a
                cpos[k + 1, c] = d * b
        overlap = ri + rj - length
        owner[k] = i
        owner[k + 1] = j
        fn[k] = f
        fn[k + 1] = f
        ratio[k] = overlap / ri
        ratio[k + 1] = overlap / rj
        which[npl] = m
        k += 2
        npl += 1
    return owner[:k], cpos[:k], fn[:k], ratio[:k], which[:npl]


@njit(cache=True)
def counting_order(owner, n):
    """Stable order of the entries by owner, and the CSR offsets."""
    offsets = np.zeros(n + 1, dtype=np.int64)
    for o in owner:
        offsets[o + 1] += 1
    for i in range(n):
        offsets[i + 1] += offsets[i]
    fill = offsets[:-1].copy()
    order = np.empty(owner.shape[0], dtype=np.int64)
    for k in range(owner.shape[0]):
        o = owner[k]
        order[fill[o]] = k
        fill[o] += 1
    return offsets, order


def _wall_gap(fix, x, radius):
    """Current gap of every atom to a primitive wall (distance minus base radius)."""
    kind, axis, params, _ = fix.primitive
    if kind == PLANE:
        dist = np.abs(x[:, axis] - params[0])
    else:
        ay, az = (axis + 1) % 3, (axis + 2) % 3
        dist = np.abs(np.hypot(x[:, ay] - params[1], x[:, az] - params[2]) - params[0])
    return dist - radius


class MulticontactLists:
    def __init__(self, sim, fix):
        self.sim = sim
        self.fix = fix

    def update(self):
        sim, fix = self.sim, self.fix
        a = sim.atoms
        n = a.n
        x, radius = a.x, a.radius
        pfactor, pextra, _, _ = sim.contact_reach()
        youngs = fix.youngs[a.type]
        poisson = fix.poisson[a.type]
        owners, cpos, fn, ratio, targets = [], [], [], [], []

        pair = sim.pair
        lst = pair.list
        npair = lst.pi.shape[0]
        o, p, f, r, m = gather_pairs(x, radius, youngs, lst.pi, lst.pj, lst.hist, pfactor, pextra)
        owners.append(o)
        cpos.append(p)
        fn.append(f)
        ratio.append(r)
        targets.append(("pair", m))

        walls = [w for w in sim.fixes_of_style("wall/gran") if w.multicontact is not None]
        for w in walls:
            if w.primitive is not None:
                rec = w.hist[:n]
                s = rec[:, MC_S:MC_S + 3]
                idx = np.flatnonzero(np.einsum("ij,ij->i", s, s) > RECORD_EPS)
                gap = _wall_gap(w, x[idx], radius[idx])
                owners.append(idx)
                cpos.append(s[idx])
                fn.append(rec[idx, WALL_FN])
                ratio.append(-gap / radius[idx])
                targets.append(("prim", w, idx))
            for c in w.contacts:
                live = c.partner[:n] >= 0
                s_all = c.hist[:n, :, MC_S:MC_S + 3]
                live &= np.einsum("ijk,ijk->ij", s_all, s_all) > RECORD_EPS
                ai, si = np.nonzero(live)
                s = s_all[ai, si]
                dist = np.sqrt(np.einsum("ij,ij->i", s, s))
                owners.append(ai)
                cpos.append(s)
                fn.append(c.hist[ai, si, WALL_FN])
                ratio.append((radius[ai] - dist) / radius[ai])
                targets.append(("mesh", c, ai, si))

        if owners:
            owner = np.concatenate(owners).astype(np.int64)
            points = np.concatenate(cpos)
            loads = np.concatenate(fn)
            ratios = np.concatenate(ratio)
        else:
            owner = np.zeros(0, np.int64)
            points = np.zeros((0, 3))
            loads = ratios = np.zeros(0)
        offsets, order = counting_order(owner, n)
        cp = np.ascontiguousarray(points[order])
        normal = mc.surface_normals(offsets, cp, radius)
        delta_sorted = mc.multicontact_delta_sparse(offsets, cp, normal, np.ascontiguousarray(loads[order]), radius,
                                             youngs, poisson, fix.gamma, np.ascontiguousarray(ratios[order]),
                                             fix.mpr)
        delta = np.empty_like(delta_sorted)
        delta[order] = delta_sorted
        self._check_runaway(delta, owner, radius, loads, ratios)
        self._scatter(delta, targets, pair, walls, npair)

    def _check_runaway(self, delta, owner, radius, loads, overlap_ratio):
        """The model has broken down once the correction of a contact is as large as the particle
        itself (the summed displacements feed back into the overlaps that caused them): stop,
        naming it.  Only contacts that touch count: a partner out of reach may receive any
        correction without a force ever using it."""
        if delta.shape[0] == 0:
            return
        touching = (loads > 0.0) | (overlap_ratio > 0.0)
        ratio = np.where(touching, np.abs(delta) / radius[owner], 0.0)
        worst = int(np.argmax(ratio))
        if not ratio[worst] < 1.0:  # also catches NaN
            sim = self.sim
            tag = int(sim.atoms.tag[owner[worst]])
            raise SimulationError(
                f"Multicontact runaway at step {sim.ntimestep}: the corrected radius of atom {tag} is off by "
                f"{ratio[worst]:.3g} times its radius (overlaps run away; try max_penetration_ratio or a "
                "smaller geometric_prefactor)")

    def _scatter(self, delta, targets, pair, walls, npair):
        pair.radius_add[:] = 0.0
        for w in walls:
            if w.radius_add.shape[0]:
                w.radius_add[:] = 0.0
            for c in w.contacts:
                c.radius_add[:] = 0.0
        k = 0
        for target in targets:
            kind = target[0]
            if kind == "pair":
                m = target[1]
                pair.radius_add[m] = delta[k:k + 2 * len(m)].reshape(-1, 2)
                k += 2 * len(m)
            elif kind == "prim":
                w, idx = target[1], target[2]
                w.radius_add[idx] = delta[k:k + len(idx)]
                k += len(idx)
            else:
                c, ai, si = target[1], target[2], target[3]
                c.radius_add[ai, si] = delta[k:k + len(ai)]
                k += len(ai)
