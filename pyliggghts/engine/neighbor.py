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

from .threads import atom_chunks, chunk_bounds, dealt, thread_chunks, threads_of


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
    stencil row are one contiguous range.  With ``chunks`` > 1 the bins of the atoms are found on
    the threads (the divisions are most of the work; the counting sort stays one loop)."""
    nb = nbins[0] * nbins[1] * nbins[2]
    coord = np.empty((n, 3), dtype=np.int64)
    cell_of = np.empty(n, dtype=np.int64)
    if chunks > 1:
        _bin_chunks(x, n, lo, cell, nbins, coord, cell_of, chunks)
    else:
        _bin_rows(x, 0, n, lo, cell, nbins, coord, cell_of)
    bin_start = np.zeros(nb + 1, dtype=np.int64)
    for i in range(n):
        bin_start[cell_of[i] + 1] += 1
    for b in range(nb):
        bin_start[b + 1] += bin_start[b]
    fill = bin_start[:nb].copy()
    order = np.empty(n, dtype=np.int64)
    for i in range(n):
        order[fill[cell_of[i]]] = i
        fill[cell_of[i]] += 1
    return order, bin_start, coord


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


@njit(cache=True)
def build_half_list(x, radius, n, skin, factor, extra, chunks=1):
    """Pairs (i<j) with |xi-xj| <= (ri+rj)*factor + extra + skin, sorted by i then j; with
    ``chunks`` > 1 the scan runs on the threads."""
    if n == 0:
        return np.empty(0, np.int64), np.empty(0, np.int64)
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
    order, bin_start, coord = bin_atoms(x, n, blo, cell, nbins, chunks)
    nbx, nby, nbz = nbins[0], nbins[1], nbins[2]
    # the highest atom index in each bin (its last entry, as a bin lists its atoms in index
    # order), and the most atoms a bin holds
    top = np.full(nbx * nby * nbz, -1, dtype=np.int64)
    most = 0
    for b in range(top.shape[0]):
        if bin_start[b + 1] > bin_start[b]:
            top[b] = order[bin_start[b + 1] - 1]
            most = max(most, bin_start[b + 1] - bin_start[b])
    # and in each stencil row: the bin and its neighbours along x (one lookup per row in the scan
    # instead of three, and no branch on how many neighbours a bin at the edge has)
    row_top = np.empty_like(top)
    for b in range(top.shape[0]):
        cx = b % nbx
        t = top[b]
        if cx > 0:
            t = max(t, top[b - 1])
        if cx < nbx - 1:
            t = max(t, top[b + 1])
        row_top[b] = t
    # positions and radii in bin order: each stencil row is read as one contiguous run
    xs = np.empty((n, 3))
    rs = np.empty(n)
    if chunks > 1:
        _in_bin_order_chunks(x, radius, order, xs, rs, chunks)
    else:
        _in_bin_order(x, radius, order, xs, rs, 0, n)

    grid = (nbx, nby, nbz, min(27 * most, n))  # (the most a stencil can hold)
    if chunks > 1:
        return _scan_chunks(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid, chunks)
    return _scan_growing(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid)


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
def _scan_growing(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid):
    """The list of all atoms into buffers that grow as needed."""
    cap = 16 * n
    pi = np.empty(cap, dtype=np.int64)
    pj = np.empty(cap, dtype=np.int64)
    npair = 0
    i = 0
    while True:
        written, i = _scan_rows(i, n, x, radius, skin, factor, extra, coord, order, bin_start, row_top, xs, rs,
                                grid, pi, pj, npair, cap - npair)
        npair += written
        if i == n:
            break
        cap = 2 * cap
        pi2 = np.empty(cap, dtype=np.int64)
        pj2 = np.empty(cap, dtype=np.int64)
        pi2[:npair] = pi[:npair]
        pj2[:npair] = pj[:npair]
        pi, pj = pi2, pj2
    # the prefixes, not copies: the pages of the buffer past them are never touched, so they take
    # no memory, and a copy would hold both at once
    return pi[:npair], pj[:npair]


# parts of the scan per chunk: small parts dealt out to the threads in turn balance a list whose
# cost drifts through the atoms (box_100000 settled: the first eighth of the atoms, at the
# bottom, costs 2.7 times the last, and halves cost 14.7 against 8.7 ms)
SCAN_PARTS = 4


@njit(cache=True, parallel=True)
def _scan_chunks(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid, chunks):
    """The atoms cut into parts scanned on the threads (``dealt`` out in turn), each into its own
    stretch of a buffer (32 pairs an atom), then joined in order: the same list as one scan.  A
    part that does not fit sends the whole list to ``_scan_growing``."""
    threads = threads_of(chunks)
    parts = SCAN_PARTS * chunks
    parts -= parts % threads
    size = (n + parts - 1) // parts
    room = 32 * size
    bi = np.empty(parts * room, dtype=np.int64)
    bj = np.empty(parts * room, dtype=np.int64)
    count = np.zeros(parts, dtype=np.int64)
    full = np.zeros(parts, dtype=np.bool_)
    for t in prange(parts):
        c = dealt(t, parts, threads)
        lo, hi = chunk_bounds(n, parts, c)
        written, stop = _scan_rows(lo, hi, x, radius, skin, factor, extra, coord, order, bin_start, row_top, xs, rs,
                                   grid, bi, bj, c * room, room)
        count[c] = written
        full[c] = stop < hi
    if full.any():
        return _scan_growing(x, radius, n, skin, factor, extra, coord, order, bin_start, row_top, xs, rs, grid)
    ends = np.cumsum(count)
    pi = np.empty(ends[-1], dtype=np.int64)
    pj = np.empty(ends[-1], dtype=np.int64)
    for c in prange(parts):
        begin = ends[c] - count[c]
        pi[begin:ends[c]] = bi[c * room:c * room + count[c]]
        pj[begin:ends[c]] = bj[c * room:c * room + count[c]]
    return pi, pj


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
        if a == nold:
            break
        k = _sorted_at(old_order, a)
        if old_keys[k] == key and overlapping[m]:
            for d in range(old_hist.shape[1]):
                new_hist[m, d] = old_hist[k, d]


@njit(cache=True, parallel=True)
def _transfer_chunks(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, chunks):
    for c in prange(chunks):
        lo, hi = chunk_bounds(new_keys.shape[0], chunks, c)
        _transfer_rows(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, lo, hi)


@njit(cache=True)
def transfer_history(old_keys, old_order, old_hist, new_keys, new_order, overlapping, new_hist, chunks=1):
    """Copy the history row of each new pair that overlaps now from the old pair of the same
    (tag, tag) key; every other new row starts at zero.  ``old_order`` and ``new_order`` sort the
    keys (each key is one pair, so no two are equal; an order without rows: the keys ascend as
    they are): one merge of the two sorted sequences, cut into ``chunks`` parts for the threads."""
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


@njit(cache=True)
def pair_facts(tag, pi, pj, x, radius, factor, extra, chunks=1):
    """What a rebuild needs to know of its new pairs, in one pass: each pair's (tag, tag) key, whether
    it overlaps (closer than (ri+rj)*factor + extra: the pairs whose history a rebuild keeps), its
    gap (how much closer its atoms must come before they touch or are close, less a margin for
    rounding), the largest j - i (0 when empty) and whether the keys already ascend (then they
    sort themselves)."""
    keys = np.empty(pi.shape[0], dtype=np.int64)
    overlapping = np.empty(pi.shape[0], dtype=np.bool_)
    gap = np.empty(pi.shape[0])
    if chunks > 1:
        span, ascending = _facts_chunks(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, chunks)
    else:
        span, ascending = _facts_rows(tag, pi, pj, x, radius, factor, extra, keys, overlapping, gap, 0, pi.shape[0])
    return keys, overlapping, gap, span, ascending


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


class PairList:
    """The half list plus its history rows (``hist``, ``dnum`` values per pair)."""

    def __init__(self, dnum):
        self.dnum = dnum
        self.pi = np.empty(0, np.int64)
        self.pj = np.empty(0, np.int64)
        self.keys = np.empty(0, np.int64)
        self.order = np.empty(0, np.int64)  # sorts ``keys`` (no rows: they ascend as they are)
        self.hist = np.zeros((0, max(dnum, 1)))
        self.work = np.zeros((0, 10))  # rows of the pairs the force routine resolves ahead
        self.cross = np.zeros(0, np.int64)  # and their indices
        self.touch = np.zeros(0, np.uint8)  # which pairs touched at the last force call (on threads)
        self.gap = np.zeros(0)  # how much closer each pair's atoms must come to touch (pair_facts)
        self._fresh_cut()
        self.span = 0  # the largest j - i of a pair

    def rebuild(self, atoms, skin, factor, extra=0.0):
        x, r, n = atoms.x, atoms.radius, atoms.n
        pi, pj = build_half_list(x, r, n, skin, factor, extra, atom_chunks(thread_chunks(), n))
        chunks = atom_chunks(thread_chunks(), pi.shape[0])
        keys, overlapping, gap, span, ascending = pair_facts(atoms.tag, pi, pj, x, r, factor, extra, chunks)
        hist = np.zeros((pi.shape[0], self.hist.shape[1]))
        # keys come out sorted when tags grow with the index (the usual case): then no order is
        # kept (an order without rows stands for the identity), for this and the next rebuild
        if self.dnum <= 0 or ascending:
            order = self.order[:0]
        else:
            order = np.argsort(keys, kind="stable")
        if self.dnum > 0 and self.keys.shape[0] > 0:
            transfer_history(self.keys, self.order, self.hist, keys, order, overlapping, hist, chunks)
        self.pi, self.pj, self.keys, self.order, self.hist, self.gap = pi, pj, keys, order, hist, gap
        self.work = np.empty((pi.shape[0], 10))
        self.cross = np.empty(pi.shape[0], np.int64)
        self.touch = np.zeros(pi.shape[0], np.uint8)
        self.span = span
        self._fresh_cut()

    def _fresh_cut(self):
        """The list's cut into parts for the threads (``pair_contact.pair_gran_compute``), to be made."""
        self.cut = np.zeros((2, threads_of(thread_chunks()) + 1), np.int64)
        self.cut_age = np.full(1, -1, np.int64)
