"""Binned half neighbour list with skin, and the transfer of pair contact history across rebuilds.

The list holds every pair (i < j) whose surfaces are closer than ``skin`` (times the contact
distance factor the models ask for).  It is rebuilt only when an atom has moved more than half
the skin since the last build (LIGGGHTS' ``neigh_modify check yes``), or when a fix asks for it
(a moving mesh).  History rows live beside the list; at a rebuild a pair keeps its history only if
it still overlaps, exactly as LIGGGHTS' contact history does.
"""

import math

import numpy as np
from numba import njit, prange

from .pair_contact import WORK_WIDTH
from .threads import chunk_bounds, chunks_for_atoms, dealt, thread_count, threads_of


@njit(cache=True)
def _bin_rows(x, lo, hi, blo, cell, nbins, coord, cell_of):
    """The bin of atoms lo..hi-1 along x, y and z (coord) and as one number (cell_of)."""
    for i in range(lo, hi):
        b = 0
        for d in range(2, -1, -1):
            k = int(np.floor((x[i, d] - blo[d]) / cell))
            if k < 0:
                k = 0
            if k >= nbins[d]:
                k = nbins[d] - 1
            coord[i, d] = k
            b = b * nbins[d] + k
        cell_of[i] = b


@njit(cache=True, parallel=True)
def _bin_chunks(x, n, blo, cell, nbins, coord, cell_of, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(n, chunks, c)
        _bin_rows(x, lo, hi, blo, cell, nbins, coord, cell_of)


@njit(cache=True)
def bin_atoms(x, n, lo, cell, nbins, chunks=1):
    """Atoms sorted by bin (in increasing index order within a bin): returns (order, bin_start,
    coord), the atoms of bin b being ``order[bin_start[b]:bin_start[b + 1]]`` and ``coord[i]``
    the bin of atom i along x, y and z.  Bins are numbered x fastest, so the three bins of a
    stencil row are one contiguous range."""
    nb = nbins[0] * nbins[1] * nbins[2]
    coord = np.empty((n, 3), dtype=np.int64)
    order = np.empty(n, dtype=np.int64)
    bin_start = np.empty(nb + 1, dtype=np.int64)
    bin_atoms_into(x, n, lo, cell, nbins, chunks, coord, np.empty(n, dtype=np.int64), order, bin_start,
                   np.empty(nb, dtype=np.int64))
    return order, bin_start, coord


@njit(cache=True)
def bin_atoms_into(x, n, lo, cell, nbins, chunks, coord, cell_of, order, bin_start, fill):
    """``bin_atoms`` into arrays of the caller's (``cell_of`` and ``fill`` are working space).  With
    ``chunks`` > 1 the bins of the atoms are found on the threads (the divisions are most of the
    work; the counting sort stays one loop)."""
    nb = nbins[0] * nbins[1] * nbins[2]
    if chunks > 1:
        _bin_chunks(x, n, lo, cell, nbins, coord, cell_of, chunks)
    else:
        _bin_rows(x, 0, n, lo, cell, nbins, coord, cell_of)
    bin_start[:] = 0
    for i in range(n):
        bin_start[cell_of[i] + 1] += 1
    for b in range(nb):
        bin_start[b + 1] += bin_start[b]
    fill[:] = bin_start[:nb]
    for i in range(n):
        order[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1


@njit(cache=True)
def at_least(a, need):
    """``a`` where it has room for ``need`` items, else a new array of its type with a quarter more."""
    if a.shape[0] >= need:
        return a
    return np.empty(need + need // 4, a.dtype)


@njit(cache=True)
def insertion_sort(a, n):
    """Sort a[:n] in place (a row of a few dozen partners: no allocation, no recursion)."""
    for k in range(1, n):
        v = a[k]
        m = k - 1
        while m >= 0 and a[m] > v:
            a[m + 1] = a[m]
            m -= 1
        a[m + 1] = v


def build_half_list(x, radius, n, skin, factor, extra, chunks=1):
    """Pairs (i<j) with |xi-xj| <= (ri+rj)*factor + extra + skin, sorted by i then j; with
    ``chunks`` > 1 the scan runs on the threads.

    A Python function, as ``pair_facts``: a cached kernel that calls a cached kernel holding
    parallel loops, compiled in a process that had loaded the callee from numba's cache, crashes
    when it is loaded from the cache itself (numba 0.68; numba's issue 8578).  Every deck loads
    the builder, so a compiled wrapper compiled later by another process met that."""
    pi, pj, npair, _ = build_half_list_into(x, radius, n, n, NO_GHOSTS, skin, factor, extra, chunks,
                                            new_build_work.py_func(), np.empty(0, np.int64), np.empty(0, np.int64))
    return pi[:npair], pj[:npair]


NO_GHOSTS = np.zeros(0, np.int64)


@njit(cache=True)
def new_build_work():
    """Empty working arrays for ``build_half_list_into``: (bins along x, y and z of each atom,
    flat; bin of each atom; atoms in bin order; bin starts; highest atom of each bin (first the
    counting sort's fill); of each stencil row; positions and radii in bin order; the scan's
    pairs, i and j)."""
    e = np.empty(0, np.int64)
    return e, e.copy(), e.copy(), e.copy(), e.copy(), e.copy(), np.empty(0), np.empty(0), e.copy(), e.copy()


@njit(cache=True)
def build_half_list_into(x, radius, n, nown, owner, skin, factor, extra, chunks, work, pi, pj):
    """``build_half_list`` with the working arrays ``work`` (``new_build_work``) and into the
    buffers pi, pj; each is grown where it is too short.  Returns (pi, pj, pair count, work): the
    list is ``pi[:count]``, ``pj[:count]``.

    Atoms ``nown``..n-1 are ghosts (engine/ghosts.py), ghost g the image of atom ``owner[g]``: they
    are binned with the others, but only the owned atoms' partners are listed, and a pair (i,
    ghost of j) only where j > i: the pair (j, ghost of i) is the same contact, seen from j."""
    if n == 0:
        return pi, pj, 0, work
    pi, pj, npair, work = _build_owned(x, radius, n, nown, skin, factor, extra, chunks, work, pi, pj)
    if owner.shape[0] > 0:
        npair = _drop_mirrored(pi, pj, npair, nown, owner)
    return pi, pj, npair, work


@njit(cache=True)
def _drop_mirrored(pi, pj, npair, nown, owner):
    """The pairs (i, ghost of j) with j <= i left out, in place; returns the pairs kept."""
    kept = 0
    for m in range(npair):
        j = pj[m]
        if j >= nown and owner[j - nown] <= pi[m]:
            continue
        pi[kept] = pi[m]
        pj[kept] = j
        kept += 1
    return kept


@njit(cache=True)
def _build_owned(x, radius, n, nown, skin, factor, extra, chunks, work, pi, pj):
    """The list of the pairs (i, j > i) of atoms i < ``nown``, binned over all n."""
    blo, cell, nbins = _bins_of(x, radius, n, skin, factor, extra)
    nbx, nby, nbz = nbins[0], nbins[1], nbins[2]
    nb = nbx * nby * nbz
    coord_f, cell_of, order, bin_start, top, row_top, xs_f, rs, bi, bj = work
    coord_f = at_least(coord_f, 3 * n)
    cell_of = at_least(cell_of, n)
    order = at_least(order, n)
    bin_start = at_least(bin_start, nb + 1)
    top = at_least(top, nb)
    row_top = at_least(row_top, nb)
    xs_f = at_least(xs_f, 3 * n)
    rs = at_least(rs, n)
    coord = coord_f[:3 * n].reshape((n, 3))
    xs = xs_f[:3 * n].reshape((n, 3))
    bin_atoms_into(x, n, blo, cell, nbins, chunks, coord, cell_of[:n], order[:n], bin_start[:nb + 1], top[:nb])
    # the highest atom index in each bin (its last entry, as a bin lists its atoms in index
    # order), and the most atoms a bin holds
    most = 0
    for b in range(nb):
        top[b] = -1
        if bin_start[b + 1] > bin_start[b]:
            top[b] = order[bin_start[b + 1] - 1]
            most = max(most, bin_start[b + 1] - bin_start[b])
    # and in each stencil row: the bin and its neighbours along x (one lookup per row in the scan
    # instead of three, and no branch on how many neighbours a bin at the edge has)
    for b in range(nb):
        cx = b % nbx
        t = top[b]
        if cx > 0:
            t = max(t, top[b - 1])
        if cx < nbx - 1:
            t = max(t, top[b + 1])
        row_top[b] = t
    # positions and radii in bin order: each stencil row is read as one contiguous run
    if chunks > 1:
        _in_bin_order_chunks(x, radius, order[:n], xs, rs, chunks)
    else:
        _in_bin_order(x, radius, order, xs, rs, 0, n)

    grid = (nbx, nby, nbz, min(27 * most, n))  # (the most a stencil can hold)
    args = (x, radius, nown, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid)
    if chunks > 1:
        parts, room = _scan_layout(nown, chunks)
        bi = at_least(bi, parts * room)
        bj = at_least(bj, parts * room)
        count = np.zeros(parts, dtype=np.int64)
        if _scan_chunks(*args, chunks, bi, bj, count):
            npair = count.sum()
            pi = at_least(pi, npair)
            pj = at_least(pj, npair)
            _join_parts(bi, bj, count, room, pi, pj)
            return pi, pj, npair, (coord_f, cell_of, order, bin_start, top, row_top, xs_f, rs, bi, bj)
    pi, pj, npair = _scan_growing(*args, pi, pj)
    return pi, pj, npair, (coord_f, cell_of, order, bin_start, top, row_top, xs_f, rs, bi, bj)


@njit(cache=True)
def _bins_of(x, radius, n, skin, factor, extra):
    """The bins of a build: (origin, width, how many along x, y and z).  A bin is as wide as the
    farthest reach of a pair, so every partner of an atom lies in its bin or the next ones."""
    rmax = 0.0
    for i in range(n):
        if radius[i] > rmax:
            rmax = radius[i]
    cell = 2.0 * rmax * factor + extra + skin
    if cell <= 0.0:
        cell = 1.0
    # bins cover the atoms' extent (atoms may sit outside a fixed box until they are lost)
    blo = np.empty(3)
    extent = np.empty(3)
    for d in range(3):
        mn = x[0, d]
        mx = x[0, d]
        for i in range(n):
            mn = min(mn, x[i, d])
            mx = max(mx, x[i, d])
        blo[d] = mn
        extent[d] = mx - mn
    cell = max(cell, extent.max() / 200.0)  # bounds the bin count for far-flung atoms
    nbins = np.empty(3, dtype=np.int64)
    for d in range(3):
        nbins[d] = int(extent[d] / cell) + 1
    return blo, cell, nbins


@njit(cache=True)
def _in_bin_order(x, radius, order, xs, rs, lo, hi):
    for k in range(lo, hi):
        j = order[k]
        xs[k, 0] = x[j, 0]
        xs[k, 1] = x[j, 1]
        xs[k, 2] = x[j, 2]
        rs[k] = radius[j]


@njit(cache=True, parallel=True)
def _in_bin_order_chunks(x, radius, order, xs, rs, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(order.shape[0], chunks, c)
        _in_bin_order(x, radius, order, xs, rs, lo, hi)


@njit(cache=True)
def _scan_growing(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid, pi, pj):
    """The list of all atoms into the buffers pi, pj, grown as needed: returns (pi, pj, count)."""
    if pi.shape[0] < 4 * n:
        pi = np.empty(16 * n, dtype=np.int64)
        pj = np.empty(16 * n, dtype=np.int64)
    npair = 0
    i = 0
    while True:
        written, i = _scan_rows(i, n, x, radius, skin, factor, extra, coord, order, bin_start, row_top, xs, rs,
                                grid, pi, pj, npair, pi.shape[0] - npair)
        npair += written
        if i == n:
            break
        cap = 2 * pi.shape[0]
        pi2 = np.empty(cap, dtype=np.int64)
        pj2 = np.empty(cap, dtype=np.int64)
        pi2[:npair] = pi[:npair]
        pj2[:npair] = pj[:npair]
        pi, pj = pi2, pj2
    return pi, pj, npair


# parts of the scan per chunk: small parts dealt out to the threads in turn balance a list whose
# cost drifts through the atoms (box_100000 settled: the first eighth of the atoms, at the
# bottom, costs 2.7 times the last, and halves cost 14.7 against 8.7 ms)
SCAN_PARTS = 4


@njit(cache=True)
def _scan_layout(n, chunks):
    """(parts, room): the scan on the threads cuts the atoms into ``parts`` parts, each written
    into its own stretch of ``room`` pairs (32 an atom)."""
    threads = threads_of(chunks)
    parts = SCAN_PARTS * chunks
    parts -= parts % threads
    return parts, 32 * ((n + parts - 1) // parts)


@njit(cache=True, parallel=True)
def _scan_chunks(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid, chunks,
                 bi, bj, count):
    """The atoms cut into parts (``_scan_layout``) scanned on the threads, ``dealt`` out in turn,
    part c into bi, bj from c * room on, its pair count into count[c].  Returns whether every part
    fit (else the list is to be made by ``_scan_growing``)."""
    threads = threads_of(chunks)
    parts, room = _scan_layout(n, chunks)
    full = np.zeros(parts, dtype=np.bool_)
    for t in prange(parts):
        c = dealt(t, parts, threads)
        lo, hi = chunk_bounds(n, parts, c)
        written, stop = _scan_rows(lo, hi, x, radius, skin, factor, extra, coord, order, bin_start, row_top, xs, rs,
                                   grid, bi, bj, c * room, room)
        count[c] = written
        full[c] = stop < hi
    return not full.any()


@njit(cache=True, parallel=True)
def _join_parts(bi, bj, count, room, pi, pj):
    """The parts' pairs one after the other from pi[0], pj[0] on: the same list as one scan."""
    ends = np.cumsum(count)
    for c in prange(count.shape[0]):
        begin = ends[c] - count[c]
        pi[begin:ends[c]] = bi[c * room:c * room + count[c]]
        pj[begin:ends[c]] = bj[c * room:c * room + count[c]]


@njit(cache=True)
def _scan_rows(lo, hi, x, radius, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid,
               pi, pj, start, cap):
    """The partners of atoms lo.. written from pi[start], pj[start] on, up to ``cap`` pairs;
    returns (pairs written, the first atom not scanned: hi, or the one whose row did not fit)."""
    nbx, nby, nbz = grid[0], grid[1], grid[2]
    # made here, not handed in: the compiler then knows that writing it changes none of the
    # arrays the scan reads (about 7 % of the scan)
    row = np.empty(grid[3], dtype=np.int64)
    npair = 0
    for i in range(lo, hi):
        cx = coord[i, 0]
        cy = coord[i, 1]
        cz = coord[i, 2]
        x0 = max(cx - 1, 0)
        x1 = min(cx + 1, nbx - 1)
        xi0 = x[i, 0]
        xi1 = x[i, 1]
        xi2 = x[i, 2]
        ri = radius[i]
        z0 = max(cz - 1, 0)
        z1 = min(cz + 1, nbz - 1)
        y0 = max(cy - 1, 0)
        y1 = min(cy + 1, nby - 1)
        # every atom of the stencil is written to the row and kept (nrow advanced) only when it
        # is a partner: no branch in the scan, whose outcome is too irregular to predict
        nrow = 0
        for z in range(z0, z1 + 1):
            for y in range(y0, y1 + 1):
                base = (z * nby + y) * nbx
                # a row of bins whose atoms all precede i holds no partner (j > i): where the
                # atoms are numbered through space, as a lattice or a sorted file numbers them,
                # that is about half the stencil
                if row_top[base + cx] <= i:
                    continue
                for k in range(bin_start[base + x0], bin_start[base + x1 + 1]):
                    j = order[k]
                    ddx = xi0 - xs[k, 0]
                    ddy = xi1 - xs[k, 1]
                    ddz = xi2 - xs[k, 2]
                    rsq = ddx * ddx + ddy * ddy + ddz * ddz
                    radsum = (ri + rs[k]) * factor
                    cut = radsum + extra + skin
                    row[nrow] = j
                    nrow += (j > i) & (rsq <= cut * cut)
        if npair + nrow > cap:
            return npair, i
        insertion_sort(row, nrow)
        for k in range(nrow):
            pi[start + npair] = i
            pj[start + npair] = row[k]
            npair += 1
    return npair, hi


@njit(cache=True, inline="always")
def _sorted_at(order, q):
    """The q-th index in key order: ``order[q]``, or q where the keys ascend by themselves
    (``order`` then has no rows)."""
    return q if order.shape[0] == 0 else order[q]


@njit(cache=True)
def _transfer_rows(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, lo, hi):
    """The merge of ``transfer_history`` for the new pairs lo..hi-1 in key order, started at the
    first old key not below theirs."""
    if lo >= hi:
        return
    nold = old_keys.shape[0]
    first = new_keys[_sorted_at(new_order, lo)]
    a, b = 0, nold
    while a < b:
        mid = (a + b) // 2
        if old_keys[_sorted_at(old_order, mid)] < first:
            a = mid + 1
        else:
            b = mid
    for q in range(lo, hi):
        m = _sorted_at(new_order, q)
        key = new_keys[m]
        while a < nold and old_keys[_sorted_at(old_order, a)] < key:
            a += 1
        k = _sorted_at(old_order, a) if a < nold else 0
        if a < nold and old_keys[k] == key and overlapping[m]:
            for d in range(new_hist.shape[1]):
                new_hist[m, d] = old_hist[k, d]
        else:
            for d in range(new_hist.shape[1]):
                new_hist[m, d] = 0.0


@njit(cache=True, parallel=True)
def _transfer_chunks(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(new_keys.shape[0], chunks, c)
        _transfer_rows(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, lo, hi)


@njit(cache=True)
def transfer_history(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, chunks=1):
    """Copy the history row of each new pair that overlaps now from the old pair of the same
    (tag, tag) key; every other new row is set to zero (``new_hist`` may hold anything before).
    ``old_order`` and ``new_order`` sort the keys (each key is one pair, so no two are equal; an
    order without rows: the keys ascend as they are): one merge of the two sorted sequences, cut
    into ``chunks`` parts for the threads."""
    if chunks > 1:
        _transfer_chunks(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, chunks)
    else:
        _transfer_rows(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, 0,
                       new_keys.shape[0])


@njit(cache=True)
def _facts_rows(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, lo, hi):
    span = 0
    ascending = True
    for m in range(lo, hi):
        i = pi[m]
        j = pj[m]
        a = tag[i]
        b = tag[j]
        if a > b:
            a, b = b, a
        keys[m] = a * 4294967296 + b
        if m > lo and keys[m] < keys[m - 1]:
            ascending = False
        span = max(span, j - i)
        dx = x[i, 0] - x[j, 0]
        dy = x[i, 1] - x[j, 1]
        dz = x[i, 2] - x[j, 2]
        rsq = dx * dx + dy * dy + dz * dz
        rs = (radius[i] + radius[j]) * factor + extra
        overlapping[m] = rsq < rs * rs
        # less by far more than the rounding of the distances (of positions up to ~1e5 reaches
        # from the origin), so that a pair is never left out that could touch
        reach = max(radius[i] + radius[j], rs)
        margin = 1e-9 * reach + 1e-14 * (abs(x[i, 0]) + abs(x[i, 1]) + abs(x[i, 2]))
        gap[m] = math.sqrt(rsq) - reach - margin
    return span, ascending


@njit(cache=True, parallel=True)
def _facts_chunks(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, chunks):
    spans = np.zeros(chunks, dtype=np.int64)
    ascending = np.zeros(chunks, dtype=np.bool_)
    for c in prange(chunks):
        lo, hi = chunk_bounds(pi.shape[0], chunks, c)
        spans[c], ascending[c] = _facts_rows(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, lo, hi)
    for c in range(1, chunks):
        lo = chunk_bounds(pi.shape[0], chunks, c)[0]
        if 0 < lo < pi.shape[0] and keys[lo] < keys[lo - 1]:
            ascending[c] = False
    return spans.max(), ascending.all()


def pair_facts(tag, pi, pj, x, radius, factor, extra, chunks=1):
    """What a rebuild needs to know of its new pairs, in one pass: each pair's (tag, tag) key, whether
    it overlaps (closer than (ri+rj)*factor + extra: the pairs whose history a rebuild keeps), its
    gap (how much closer its atoms must come before they touch or are close, less a margin for
    rounding), the largest j - i (0 when empty) and whether the keys already ascend (then they
    sort themselves).  (In Python: see ``build_half_list``.)"""
    keys = np.empty(pi.shape[0], dtype=np.int64)
    overlapping = np.empty(pi.shape[0], dtype=np.bool_)
    gap = np.empty(pi.shape[0])
    span, ascending = pair_facts_into(tag, pi, pj, x, radius, factor, extra, chunks, keys, overlapping, gap)
    return keys, overlapping, gap, span, ascending


@njit(cache=True)
def pair_facts_into(tag, pi, pj, x, radius, factor, extra, chunks, keys, overlapping, gap):
    """``pair_facts`` into the caller's arrays (one row per pair); returns (span, ascending)."""
    if chunks > 1:
        return _facts_chunks(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, chunks)
    return _facts_rows(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, 0, pi.shape[0])


MAXSMALLINT = 2**31 - 1
CUT2BIN_RATIO = 100.0


def check_bins(lo, hi, cutneighmax):
    """LIGGGHTS' refusals of neighbour bins (Neighbor::setup_bins, one process, no periodic
    images): a box too large for the bins of half the cutoff, or a box side so much smaller than
    the cutoff that its one bin would be far narrower than the others."""
    from ..errors import DeckError

    size = [float(h - l) for l, h in zip(lo, hi, strict=True)]
    binsize = 0.5 * cutneighmax if cutneighmax > 0.0 else size[0]
    if binsize <= 0.0:
        return
    if any(s / binsize > MAXSMALLINT for s in size):
        raise DeckError("Domain too large for neighbor bins")
    for s in size:
        nbin = max(1, int(s / binsize))
        if s > 0.0 and binsize * nbin / s > CUT2BIN_RATIO:
            raise DeckError("Cannot use neighbor bins - box size << cutoff")


@njit(cache=True)
def outside_fixed_box(x, lo, hi, fixed):
    """Whether an atom lies outside [lo, hi) along a dimension with a fixed boundary."""
    for i in range(x.shape[0]):
        for d in range(3):
            if fixed[d] and not (lo[d] <= x[i, d] < hi[d]):
                return True
    return False


@njit(cache=True)
def _moved_rows(x, xhold, lo, hi, triggersq):
    for i in range(lo, hi):
        dx = x[i, 0] - xhold[i, 0]
        dy = x[i, 1] - xhold[i, 1]
        dz = x[i, 2] - xhold[i, 2]
        if dx * dx + dy * dy + dz * dz > triggersq:
            return True
    return False


@njit(cache=True, parallel=True)
def _moved_chunks(x, xhold, n, triggersq, chunks):
    moved = np.zeros(chunks, dtype=np.bool_)
    for c in prange(chunks):
        lo, hi = chunk_bounds(n, chunks, c)
        moved[c] = _moved_rows(x, xhold, lo, hi, triggersq)
    return moved.any()


@njit(cache=True)
def max_displacement_exceeds(x, xhold, n, triggersq, chunks=1):
    """Whether an atom moved farther than sqrt(triggersq) since ``xhold`` (neigh_modify check)."""
    if chunks > 1:
        return _moved_chunks(x, xhold, n, triggersq, chunks)
    return _moved_rows(x, xhold, 0, n, triggersq)


@njit(cache=True)
def moved_or_grown(x, xhold, radius, rhold, n, triggersq):
    """The check of atoms whose radius changes (LIGGGHTS' radvary, set by fix adapt diameter):
    an atom whose radius changed by more than delta = sqrt(triggersq) since the build, or that
    moved farther than delta less that change, asks for a rebuild."""
    delta = math.sqrt(triggersq)
    for i in range(n):
        dx = x[i, 0] - xhold[i, 0]
        dy = x[i, 1] - xhold[i, 1]
        dz = x[i, 2] - xhold[i, 2]
        dr = radius[i] - rhold[i]
        rsq = dx * dx + dy * dy + dz * dz
        drsq = dr * dr
        if drsq > triggersq or rsq > triggersq - 2.0 * dr * delta + drsq:
            return True
    return False


class PairList:
    """The half list plus its history rows (``hist``, ``dnum`` values per pair).

    Its arrays are views of buffers kept from one rebuild to the next (``_Buffers``), as are the
    builder's working arrays: a fresh array costs a page fault on each 4 KiB page it touches, and
    a rebuild's large ones would be fresh each time.  Those the rebuild reads from the list before
    (keys and history, for the transfer) have a second buffer each, which the two lists take in
    turn."""

    def __init__(self, dnum):
        self.dnum = dnum
        self.pi = np.empty(0, np.int64)
        self.pj = np.empty(0, np.int64)
        self.keys = np.empty(0, np.int64)
        self.order = np.empty(0, np.int64)  # sorts ``keys`` (no rows: they ascend as they are)
        self.hist = np.zeros((0, max(dnum, 1)))
        self.work = np.zeros((0, WORK_WIDTH))  # rows of the pairs the force routine resolves ahead
        self.cross = np.zeros(0, np.int64)  # and their indices
        self.touch = np.zeros(0, np.uint8)  # which pairs touched at the last force call (on threads)
        self.gap = np.zeros(0)  # how much closer each pair's atoms must come to touch (pair_facts)
        self._fresh_cut()
        self.span = 0  # the largest j - i of a pair
        self._build_work = new_build_work.py_func()  # (Python's: see threads.chunks_for_atoms)
        self._bufs = _Buffers()

    def rebuild(self, atoms, skin, factor, extra=0.0, ghosts=None):
        """The list of ``atoms`` (``AtomState``) and, when ``ghosts`` (engine/ghosts.py) has
        rows, of the contacts across the periodic sides through their images."""
        x, r, n, tag = atoms.x, atoms.radius, atoms.n, atoms.tag
        owner = NO_GHOSTS
        if ghosts is not None and ghosts.count:
            owner = ghosts.owner
            x, r, tag = (atoms._data[name][:n + ghosts.count] for name in ("x", "radius", "tag"))
        b = self._bufs
        b.pi, b.pj, npair, self._build_work = build_half_list_into(
            x, r, x.shape[0], n, owner, skin, factor, extra, chunks_for_atoms(n), self._build_work, b.pi, b.pj)
        pi, pj = b.pi[:npair], b.pj[:npair]
        width = self.hist.shape[1]
        keys, overlapping, gap, hist, touch = b.room(npair, width)
        chunks = chunks_for_atoms(npair)
        span, ascending = pair_facts_into(tag, pi, pj, x, r, factor, extra, chunks, keys, overlapping, gap)
        # keys come out sorted when tags grow with the index (the usual case): then no order is
        # kept (an order without rows stands for the identity), for this and the next rebuild
        if self.dnum <= 0 or ascending:
            order = self.order[:0]
        else:
            order = np.argsort(keys, kind="stable")
        old = (self.keys, self.order, self.hist) if self.dnum > 0 else (self.keys[:0], self.order[:0], self.hist[:0])
        transfer_history(*old, keys, order, overlapping, hist, chunks)  # (rows it does not copy it zeroes)
        touch[:] = 0
        self.pi, self.pj, self.keys, self.order, self.hist, self.gap, self.touch = pi, pj, keys, order, hist, gap, touch
        # fresh, not kept: only the rows of pairs that cross between the threads' parts are written,
        # and which those are moves with the cut, so a kept buffer would come to be resident whole
        self.work = np.empty((npair, WORK_WIDTH))
        self.cross = np.empty(npair, np.int64)
        self.span = span
        self._fresh_cut()
        b.turn()

    def _fresh_cut(self):
        """The list's cut into parts for the threads (``pair_contact.pair_gran_compute``), to be made."""
        self.cut = np.zeros((2, thread_count() + 1), np.int64)
        self.cut_age = np.full(1, -1, np.int64)


class _Buffers:
    """The arrays a ``PairList`` is made in, each grown as a list needs; keys and history two each."""

    def __init__(self):
        self.pi = np.empty(0, np.int64)
        self.pj = np.empty(0, np.int64)
        self.overlapping = np.empty(0, np.bool_)
        self.gap = np.empty(0)
        self.touch = np.empty(0, np.uint8)
        self.keys = [np.empty(0, np.int64), np.empty(0, np.int64)]  # [the next list's, the current one's]
        self.hist = [np.empty(0), np.empty(0)]  # rows of ``width`` values, flat

    def room(self, npair, width):
        """(keys, overlapping, gap, hist, touch) of ``npair`` pairs (hist rows of ``width``), views of
        the buffers (grown where they are too short)."""
        grown = at_least.py_func  # (Python's: see threads.chunks_for_atoms)
        self.overlapping = grown(self.overlapping, npair)
        self.gap = grown(self.gap, npair)
        self.touch = grown(self.touch, npair)
        self.keys[0] = grown(self.keys[0], npair)
        self.hist[0] = grown(self.hist[0], npair * width)
        return (self.keys[0][:npair], self.overlapping[:npair], self.gap[:npair],
                self.hist[0][:npair * width].reshape(npair, width), self.touch[:npair])

    def turn(self):
        """The list just made is the current one: the next one takes the other keys and history."""
        self.keys.reverse()
        self.hist.reverse()
