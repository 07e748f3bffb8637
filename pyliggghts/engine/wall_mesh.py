"""Contact of spheres with triangle meshes (fix wall/gran mesh), with LIGGGHTS' face, edge and
corner resolution and per-atom contact history keyed by triangle.

Contacts of atom i live in slots ``partner[i, s]`` (triangle index or -1) with history
``hist[i, s]``.  Each step every slot is unmarked, the triangles are visited in order, and a
contact found again keeps its slot; a new face contact whose coplanar neighbour already holds a
contact this step is dropped (one contact across a flat seam), and otherwise takes over the
history of a coplanar neighbour's slot, so the shear spring survives rolling across the seam.
Unmarked slots are freed at the end of the step.
"""

import math

import numpy as np
from numba import njit

from .models.granular_model import check_law, contact_law, load_shear, store_shear
from .neighbor import bin_atoms, insertion_sort
from .wall_primitive import MC_SHEAR, record_close_wall, record_wall_contact, wall_contact

SMALL = 1.0e-10
LARGE = 1.0e6


@njit(cache=True)
def _dist(px, py, pz, qx, qy, qz):
    dx = qx - px
    dy = qy - py
    dz = qz - pz
    return math.sqrt(dx * dx + dy * dy + dz * dz), dx, dy, dz


# The helpers below take numbers, not arrays: a call that passes arrays costs a reference count
# taken and dropped per array, which at a few thousand candidates per step outweighed the geometry.

@njit(cache=True)
def _node(active, px, py, pz, nx, ny, nz):
    """Contact with a corner, or none where the corner is not active: (dist, dx, dy, dz)."""
    if not active:
        return LARGE, 0.0, 0.0, 0.0
    return _dist(px, py, pz, nx, ny, nz)


@njit(cache=True)
def _on_edge(active, px, py, pz, nx, ny, nz, ex, ey, ez, s):
    """Contact with the point at s along the edge from n in direction e, or none where the edge
    is not active."""
    if not active:
        return LARGE, 0.0, 0.0, 0.0
    return _dist(px, py, pz, nx + s * ex, ny + s * ey, nz + s * ez)


@njit(cache=True)
def _edge(px, py, pz, n0x, n0y, n0z, n1x, n1y, n1z, ex, ey, ez, length, edge_on, c0_on, c1_on):
    """Closest point on the edge from node 0 to node 1 (or its end corners):
    (dist, dx, dy, dz, w0, w1, w2), weights on the edge's first, second and opposite node."""
    s = (px - n0x) * ex + (py - n0y) * ey + (pz - n0z) * ez
    if s < -SMALL:
        d, dx, dy, dz = _node(c0_on, px, py, pz, n0x, n0y, n0z)
        return d, dx, dy, dz, 1.0, 0.0, 0.0
    if s > length + SMALL:
        d, dx, dy, dz = _node(c1_on, px, py, pz, n1x, n1y, n1z)
        return d, dx, dy, dz, 0.0, 1.0, 0.0
    d, dx, dy, dz = _on_edge(edge_on, px, py, pz, n0x, n0y, n0z, ex, ey, ez, s)
    w0 = 1.0 - s / length
    return d, dx, dy, dz, w0, 1.0 - w0, 0.0


@njit(cache=True)
def _corner(px, py, pz, n0x, n0y, n0z, n1x, n1y, n1z, n2x, n2y, n2z, e0x, e0y, e0z, e2x, e2y, e2z,
            len0, len2, edge0_on, edge2_on, c0_on, c1_on, c2_on, obtuse):
    """Closest point near corner 0 of a triangle seen from that corner (nodes 0, 1, 2; edge 0 from
    node 0 to 1, edge 2 from node 2 to 0): (dist, dx, dy, dz, w0, w1, w2).  At an obtuse corner
    the closest point may lie on either edge that meets there."""
    if obtuse:
        tp0 = px - n0x
        tp1 = py - n0y
        tp2 = pz - n0z
        s = tp0 * e2x + tp1 * e2y + tp2 * e2z
        if s < SMALL:
            if s > -len2:
                d, dx, dy, dz = _on_edge(edge2_on, px, py, pz, n0x, n0y, n0z, e2x, e2y, e2z, s)
                w0 = 1.0 + s / len2
                return d, dx, dy, dz, w0, 0.0, 1.0 - w0
            d, dx, dy, dz = _node(c2_on, px, py, pz, n2x, n2y, n2z)
            return d, dx, dy, dz, 0.0, 0.0, 1.0
        s = tp0 * e0x + tp1 * e0y + tp2 * e0z
        if s > -SMALL:
            if s < len0:
                d, dx, dy, dz = _on_edge(edge0_on, px, py, pz, n0x, n0y, n0z, e0x, e0y, e0z, s)
                w0 = 1.0 - s / len0
                return d, dx, dy, dz, w0, 1.0 - w0, 0.0
            d, dx, dy, dz = _node(c1_on, px, py, pz, n1x, n1y, n1z)
            return d, dx, dy, dz, 0.0, 1.0, 0.0
    d, dx, dy, dz = _node(c0_on, px, py, pz, n0x, n0y, n0z)
    return d, dx, dy, dz, 1.0, 0.0, 0.0


@njit(cache=True)
def triangle(nodes, ev, el, normal, rbound, obtuse, ea, ca, t):
    """Triangle t as one tuple of numbers, for ``resolve_tri_sphere``: (nodes, unit edge vectors,
    edge lengths, normal, bounding radius, obtuse-angle node, active edges, active corners).

    Taken once per triangle by the loops that resolve its candidates: a tuple is passed by value,
    where each array argument of a helper costs a reference count taken and dropped per call
    (eight of them made a resolution cost ~140 ns instead of ~67)."""
    return (((nodes[t, 0, 0], nodes[t, 0, 1], nodes[t, 0, 2]),
             (nodes[t, 1, 0], nodes[t, 1, 1], nodes[t, 1, 2]),
             (nodes[t, 2, 0], nodes[t, 2, 1], nodes[t, 2, 2])),
            ((ev[t, 0, 0], ev[t, 0, 1], ev[t, 0, 2]),
             (ev[t, 1, 0], ev[t, 1, 1], ev[t, 1, 2]),
             (ev[t, 2, 0], ev[t, 2, 1], ev[t, 2, 2])),
            (el[t, 0], el[t, 1], el[t, 2]),
            (normal[t, 0], normal[t, 1], normal[t, 2]),
            rbound[t], obtuse[t],
            (ea[t, 0], ea[t, 1], ea[t, 2]),
            (ca[t, 0], ca[t, 1], ca[t, 2]))


@njit(cache=True)
def resolve_tri_sphere(tri, px, py, pz, r):
    """Gap between sphere (p, r) and the triangle ``tri`` (see ``triangle``), the vector from the
    centre to the closest point, barycentric weights of that point, and whether it lies on the
    face (bary sign 7)."""
    nd, ev, el, normal, rbound, obtuse, ea, ca = tri
    a0 = px - nd[0][0]
    a1 = py - nd[0][1]
    a2 = pz - nd[0][2]
    a = a0 * ev[0][0] + a1 * ev[0][1] + a2 * ev[0][2]
    bb = a0 * ev[2][0] + a1 * ev[2][1] + a2 * ev[2][2]
    c = ev[0][0] * ev[2][0] + ev[0][1] * ev[2][1] + ev[0][2] * ev[2][2]
    one_min_csqr = 1.0 - c * c
    b1 = (a - bb * c) / (el[0] * one_min_csqr)
    b2 = (a * c - bb) / (el[2] * one_min_csqr)
    b0 = 1.0 - b1 - b2
    tol = -1e-8 / (2.0 * rbound)
    sign = int(b0 > tol) + 2 * int(b1 > tol) + 4 * int(b2 > tol)
    if sign == 7:
        dnorm = normal[0] * a0 + normal[1] * a1 + normal[2] * a2
        cx = px - normal[0] * dnorm
        cy = py - normal[1] * dnorm
        cz = pz - normal[2] * dnorm
        d, dx, dy, dz = _dist(px, py, pz, cx, cy, cz)
        return d - r, dx, dy, dz, b0, b1, b2, True
    if sign == 0:
        return LARGE - r, 0.0, 0.0, 0.0, b0, b1, b2, False
    # the corner (signs 1, 2, 4) or the edge (3: edge 0, 6: edge 1, 5: edge 2) nearest the atom,
    # seen from its node k
    if sign == 1 or sign == 3:
        k = 0
    elif sign == 2 or sign == 6:
        k = 1
    else:
        k = 2
    k1 = (k + 1) % 3
    k2 = (k + 2) % 3
    nk, nk1, nk2 = nd[k], nd[k1], nd[k2]
    ek, ek2 = ev[k], ev[k2]
    if sign == 3 or sign == 5 or sign == 6:
        d, dx, dy, dz, wk, wk1, wk2 = _edge(
            px, py, pz, nk[0], nk[1], nk[2], nk1[0], nk1[1], nk1[2], ek[0], ek[1], ek[2],
            el[k], ea[k], ca[k], ca[k1])
    else:
        d, dx, dy, dz, wk, wk1, wk2 = _corner(
            px, py, pz, nk[0], nk[1], nk[2], nk1[0], nk1[1], nk1[2], nk2[0], nk2[1], nk2[2],
            ek[0], ek[1], ek[2], ek2[0], ek2[1], ek2[2], el[k], el[k2], ea[k], ea[k2],
            ca[k], ca[k1], ca[k2], obtuse == k)
    if k == 0:
        return d - r, dx, dy, dz, wk, wk1, wk2, False
    if k == 1:
        return d - r, dx, dy, dz, wk2, wk, wk1, False
    return d - r, dx, dy, dz, wk1, wk2, wk, False


@njit(cache=True)
def _clear_of_plane(px, py, pz, n0x, n0y, n0z, nx, ny, nz, r, within):
    """Whether a sphere lies farther from the plane of a triangle (node n0, unit normal n) than
    contact or ``within`` of it, by more than rounding could hide.  Every point a contact can be
    resolved to lies in that plane, so such a sphere needs no resolution: the cheap test that
    spares it for most candidates."""
    plane = abs(nx * (px - n0x) + ny * (py - n0y) + nz * (pz - n0z))
    margin = 1e-9 * (abs(px) + abs(py) + abs(pz) + r + abs(within))
    return plane - r > max(within, 0.0) + margin


@njit(cache=True)
def _clear_of_bound(px, py, pz, cx, cy, cz, rb, r, within):
    """Whether a sphere lies farther from a triangle's bounding sphere (centre c, radius rb) than
    contact or ``within`` of it, by more than rounding could hide: then it is clear of every point
    of the triangle (the test that spares the resolution of atoms beside a triangle's plane)."""
    dx = px - cx
    dy = py - cy
    dz = pz - cz
    reach = rb + r + max(within, 0.0)
    reach += 1e-9 * (abs(px) + abs(py) + abs(pz) + reach)
    return dx * dx + dy * dy + dz * dz > reach * reach


@njit(cache=True)
def _beyond_an_edge(px, py, pz, nd, out, by):
    """Whether the centre lies beyond an edge of a face-only triangle (nodes ``nd``, in-plane
    edge normals ``out``, zeros for any other triangle: never beyond) by more than ``by`` and the
    weights' tolerance: LIGGGHTS' face test accepts a centre up to 1e-8 (length units) outside an
    edge, the margin adds twice that and rounding."""
    margin = by + 2e-8 + 1e-9 * (abs(px) + abs(py) + abs(pz) + by)
    beyond = False
    for k in range(3):
        o = out[k]
        n = nd[k]
        beyond |= (px - n[0]) * o[0] + (py - n[1]) * o[1] + (pz - n[2]) * o[2] > margin
    return beyond


@njit(cache=True)
def _edge_normals(face_out, t):
    return ((face_out[t, 0, 0], face_out[t, 0, 1], face_out[t, 0, 2]),
            (face_out[t, 1, 0], face_out[t, 1, 1], face_out[t, 1, 2]),
            (face_out[t, 2, 0], face_out[t, 2, 1], face_out[t, 2, 2]))


@njit(cache=True)
def _centroid(nodes, t):
    return ((nodes[t, 0, 0] + nodes[t, 1, 0] + nodes[t, 2, 0]) / 3.0,
            (nodes[t, 0, 1] + nodes[t, 1, 1] + nodes[t, 2, 1]) / 3.0,
            (nodes[t, 0, 2] + nodes[t, 1, 2] + nodes[t, 2, 2]) / 3.0)


@njit(cache=True)
def _find_slot(partner, i, t, used):
    for s in range(used):
        if partner[i, s] == t:
            return s
    return -1


@njit(cache=True)
def _coplanar_held(partner, keep, i, t, cp_ptr, cp_idx, used):
    for s in range(used):
        o = partner[i, s]
        if o >= 0 and o != t and keep[i, s]:
            for q in range(cp_ptr[t], cp_ptr[t + 1]):
                if cp_idx[q] == o:
                    return True
    return False


@njit(cache=True)
def wall_mesh_compute(nodes, node_vel, ev, el, normal, rbound, obtuse, ea, ca, face_out, cp_ptr, cp_idx,
                      cand_ptr, cand_idx, sweep, x, v, omega, radius, rmass, atype, mask, groupbit,
                      f, torque, partner, keep, used, hist, flags, mat, char_vel, wall_type, dt,
                      update_history, f_tri, f_total, torque_total, p_ref, radius_add, close):
    """Forces of one mesh on the atoms listed per triangle in ``cand_ptr``/``cand_idx``; ``sweep``
    lists every atom that may hold a slot (the candidates and the atoms left with a slot when
    they stopped being candidates).  A sphere beyond an edge of a face-only triangle
    (``face_out``, see ``_beyond_an_edge``) is not resolved against it: it cannot touch it.

    ``used[i]`` is one past atom i's last slot in use (its slots from there on are free and
    unmarked), so that looking a slot up reads only those.  Returns -1 on success, or the index
    of an atom that needed more contact slots than ``partner`` has.  ``close = (factor,
    extra)``: a triangle within ``r*factor + extra`` of the atom keeps its slot without a force
    (its shear released).  ``radius_add[i, s]``, when it has
    rows, switches on ``surface multicontact``: atom i is enlarged by it for the contact in slot s,
    and the step's record goes into ``hist[i, s, 0:4]``.
    """
    check_law(flags)
    nslot = partner.shape[1]
    mc = radius_add.shape[0] > 0
    for i in sweep:
        for s in range(used[i]):
            keep[i, s] = False
    # one row per (atom, slot), the shear columns a view: both taken once, outside the loops
    rows = hist.reshape((hist.shape[0] * hist.shape[1], hist.shape[2]))
    shear = rows[:, MC_SHEAR:] if mc else rows[:, 0:]
    for t in range(nodes.shape[0]):
        if cand_ptr[t] == cand_ptr[t + 1]:
            continue
        n0x, n0y, n0z = nodes[t, 0, 0], nodes[t, 0, 1], nodes[t, 0, 2]
        nx, ny, nz = normal[t, 0], normal[t, 1], normal[t, 2]
        gx, gy, gz = _centroid(nodes, t)
        tri = triangle(nodes, ev, el, normal, rbound, obtuse, ea, ca, t)
        out = _edge_normals(face_out, t)
        for q in range(cand_ptr[t], cand_ptr[t + 1]):
            i = cand_idx[q]
            if (mask[i] & groupbit) == 0:
                continue
            radi = radius[i]
            s = -1
            if mc:
                s = _find_slot(partner, i, t, used[i])
                if s >= 0:
                    radi += radius_add[i, s]
            within = radius[i] * close[0] + close[1]
            if (_clear_of_plane(x[i, 0], x[i, 1], x[i, 2], n0x, n0y, n0z, nx, ny, nz, radi, within)
                    or _clear_of_bound(x[i, 0], x[i, 1], x[i, 2], gx, gy, gz, rbound[t], radi, within)
                    or _beyond_an_edge(x[i, 0], x[i, 1], x[i, 2], tri[0], out, 0.0)):
                continue
            gap, dx, dy, dz, b0, b1, b2, face = resolve_tri_sphere(tri, x[i, 0], x[i, 1], x[i, 2], radi)
            touching = gap <= 0.0
            if not touching and not gap < within:
                continue
            if not mc:
                s = _find_slot(partner, i, t, used[i])
            if s < 0:
                if face and _coplanar_held(partner, keep, i, t, cp_ptr, cp_idx, used[i]):
                    continue
                s = _find_slot(partner, i, -1, nslot)
                if s < 0:
                    return i
                partner[i, s] = t
                used[i] = max(used[i], s + 1)
                for d in range(hist.shape[2]):
                    hist[i, s, d] = 0.0
                if face:
                    # take over the history of a coplanar neighbour's contact (rolling over a seam)
                    for s2 in range(used[i]):
                        o = partner[i, s2]
                        if o >= 0 and o != t:
                            for qq in range(cp_ptr[t], cp_ptr[t + 1]):
                                if cp_idx[qq] == o:
                                    for d in range(hist.shape[2]):
                                        hist[i, s, d] = hist[i, s2, d]
            keep[i, s] = True
            k = i * hist.shape[1] + s
            if not touching:
                for d in range(shear.shape[1]):
                    shear[k, d] = 0.0
                if mc and update_history:
                    record_close_wall(rows, k, dx, dy, dz, radi)
                continue
            vw0 = b0 * node_vel[t, 0, 0] + b1 * node_vel[t, 1, 0] + b2 * node_vel[t, 2, 0]
            vw1 = b0 * node_vel[t, 0, 1] + b1 * node_vel[t, 1, 1] + b2 * node_vel[t, 2, 1]
            vw2 = b0 * node_vel[t, 0, 2] + b1 * node_vel[t, 1, 2] + b2 * node_vel[t, 2, 2]
            s0, s1, s2 = load_shear(shear, k)
            Fx, Fy, Fz, t1, t2, t3, _a, _b, _c, Fn, s0, s1, s2 = wall_contact(
                contact_law(flags, mat, atype[i], wall_type), char_vel, radi, -gap, -dx, -dy, -dz,
                v[i, 0] - vw0, v[i, 1] - vw1, v[i, 2] - vw2, omega[i, 0], omega[i, 1], omega[i, 2], rmass[i],
                s0, s1, s2, dt, update_history)
            if update_history:
                store_shear(shear, k, s0, s1, s2)
            # the force on the mesh is what the atom's force changed by, as LIGGGHTS measures it
            f0 = f[i, 0]
            f1 = f[i, 1]
            f2 = f[i, 2]
            f[i, 0] += Fx
            f[i, 1] += Fy
            f[i, 2] += Fz
            torque[i, 0] += t1
            torque[i, 1] += t2
            torque[i, 2] += t3
            fm0 = -(f[i, 0] - f0)
            fm1 = -(f[i, 1] - f1)
            fm2 = -(f[i, 2] - f2)
            f_tri[t, 0] += fm0
            f_tri[t, 1] += fm1
            f_tri[t, 2] += fm2
            f_total[0] += fm0
            f_total[1] += fm1
            f_total[2] += fm2
            # torque about the reference point, applied at the contact point
            rx = x[i, 0] + dx - p_ref[0]
            ry = x[i, 1] + dy - p_ref[1]
            rz = x[i, 2] + dz - p_ref[2]
            torque_total[0] += ry * fm2 - rz * fm1
            torque_total[1] += rz * fm0 - rx * fm2
            torque_total[2] += rx * fm1 - ry * fm0
            if mc and update_history:
                rinv = 1.0 / (radi + gap)
                record_wall_contact(rows, k, dx, dy, dz,
                                    abs(Fx * (-dx * rinv) + Fy * (-dy * rinv) + Fz * (-dz * rinv)))
    for i in sweep:
        last = 0
        for s in range(used[i]):
            if keep[i, s]:
                last = s + 1
            else:
                partner[i, s] = -1
        used[i] = last
    return -1


@njit(cache=True)
def sweep_atoms(cand_idx, used, n):
    """The atoms a step of the mesh wall visits, in increasing order: every candidate of a
    triangle and every atom still holding a slot (``used`` above zero); and the most candidates
    any one atom has."""
    count = np.zeros(n, dtype=np.int64)
    for q in range(cand_idx.shape[0]):
        count[cand_idx[q]] += 1
    sweep = np.empty(n, dtype=np.int64)
    m = 0
    most = 0
    for i in range(n):
        if count[i] > 0 or (i < used.shape[0] and used[i] > 0):
            sweep[m] = i
            m += 1
        most = max(most, count[i])
    return sweep[:m], most


@njit(cache=True)
def mesh_candidates(nodes, ev, el, normal, rbound, obtuse, face_out, x, radius, n, skin, close):
    """Per triangle, the atoms within reach + skin of it (all edges and corners counted); the
    reach is the radius plus the close range ``radius*close[0] + close[1]``.  A triangle that
    takes face contacts only (``face_out``, see ``_beyond_an_edge``) lists no atom whose centre
    lies beyond one of its edges by more than the skin: with atom and mesh each moving less than
    half the skin before the next rebuild, such an atom cannot reach its face (for a mesh that
    only translates; a turning mesh passes zeros).

    Atoms are binned once; each triangle looks only at the bins its bounding box (grown by the
    largest reach) overlaps, so the cost grows with atoms plus triangles, not their product.
    """
    ntri = nodes.shape[0]
    ea = np.ones((ntri, 3), dtype=np.bool_)
    counts = np.zeros(ntri + 1, dtype=np.int64)
    cand = np.empty(max(n * 4, 16), dtype=np.int64)
    m = 0
    if n == 0 or ntri == 0:
        return np.cumsum(counts), cand[:0].copy()
    rmax = 0.0
    lo = np.empty(3)
    hi = np.empty(3)
    for d in range(3):
        lo[d] = x[0, d]
        hi[d] = x[0, d]
    for i in range(n):
        reach = radius[i] * (1.0 + close[0]) + close[1] + skin
        rmax = max(rmax, reach)
        for d in range(3):
            lo[d] = min(lo[d], x[i, d])
            hi[d] = max(hi[d], x[i, d])
    # bins of the reach: a triangle's grown bounding box then covers little beyond itself
    cell = max(rmax, (hi - lo).max() / 100.0, 1e-12)
    nb = np.empty(3, dtype=np.int64)
    for d in range(3):
        nb[d] = int((hi[d] - lo[d]) / cell) + 1
    order, bin_start, _coord = bin_atoms(x, n, lo, cell, nb)
    row = np.empty(64, dtype=np.int64)
    tlo = np.empty(3, dtype=np.int64)
    thi = np.empty(3, dtype=np.int64)
    for t in range(ntri):
        n0x, n0y, n0z = nodes[t, 0, 0], nodes[t, 0, 1], nodes[t, 0, 2]
        nx, ny, nz = normal[t, 0], normal[t, 1], normal[t, 2]
        gx, gy, gz = _centroid(nodes, t)
        tri = triangle(nodes, ev, el, normal, rbound, obtuse, ea, ea, t)
        out = _edge_normals(face_out, t)
        for d in range(3):
            a = min(nodes[t, 0, d], nodes[t, 1, d], nodes[t, 2, d]) - rmax
            b = max(nodes[t, 0, d], nodes[t, 1, d], nodes[t, 2, d]) + rmax
            tlo[d] = max(int(np.floor((a - lo[d]) / cell)), 0)
            thi[d] = min(int(np.floor((b - lo[d]) / cell)), nb[d] - 1)
        if tlo[0] > thi[0]:  # beside the atoms in x: no bin row to read (the z, y loops are empty)
            thi[1] = tlo[1] - 1
        while True:
            nrow = 0
            for cz in range(tlo[2], thi[2] + 1):
                for cy in range(tlo[1], thi[1] + 1):
                    base = (cz * nb[1] + cy) * nb[0]
                    for k in range(bin_start[base + tlo[0]], bin_start[base + thi[0] + 1]):
                        i = order[k]
                        within = skin + radius[i] * close[0] + close[1]
                        if not (_clear_of_plane(x[i, 0], x[i, 1], x[i, 2], n0x, n0y, n0z, nx, ny, nz,
                                                radius[i], within)
                                or _clear_of_bound(x[i, 0], x[i, 1], x[i, 2], gx, gy, gz, rbound[t],
                                                   radius[i], within)
                                or _beyond_an_edge(x[i, 0], x[i, 1], x[i, 2], tri[0], out, skin)):
                            gap = resolve_tri_sphere(tri, x[i, 0], x[i, 1], x[i, 2], radius[i])[0]
                            if gap <= within:
                                if nrow < row.shape[0]:
                                    row[nrow] = i
                                nrow += 1
            if nrow <= row.shape[0]:
                break
            row = np.empty(2 * nrow, dtype=np.int64)  # (rare) a longer row, the triangle scanned again
        # atoms of one triangle in increasing index order, as a full scan would list them
        insertion_sort(row, nrow)
        if m + nrow > cand.shape[0]:
            bigger = np.empty(max(2 * cand.shape[0], m + nrow), dtype=np.int64)
            bigger[:m] = cand[:m]
            cand = bigger
        cand[m:m + nrow] = row[:nrow]
        m += nrow
        counts[t + 1] = nrow
    return np.cumsum(counts), cand[:m].copy()
