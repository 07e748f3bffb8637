"""The binned half list, what a rebuild learns of its pairs and the history transfer against
brute-force constructions, on one thread and cut into parts for the threads."""

from types import SimpleNamespace

import numpy as np
import pytest

from pyliggghts.engine import threads as engine_threads
from pyliggghts.engine.neighbor import PairList, build_half_list, pair_facts, transfer_history
from pyliggghts.engine.threads import chunk_bounds, dealt


def brute_pairs(x, radius, skin, factor, extra):
    n = len(x)
    out = []
    for i in range(n):
        for j in range(i + 1, n):
            cut = (radius[i] + radius[j]) * factor + extra + skin
            d = x[i] - x[j]
            if d @ d <= cut * cut:
                out.append((i, j))
    return out


@pytest.mark.parametrize("chunks", [1, 3, 8])  # one scan, or parts scanned on the threads and joined
@pytest.mark.parametrize("n, spread, factor, extra", [
    (300, 0.05, 1.0, 0.0),     # a loose gas
    (400, 0.012, 1.0, 0.0),    # dense: stencils hold more atoms than a row starts with
    (400, 0.007, 1.0, 0.0),    # denser: more than 32 partners an atom, past a part's stretch
    (200, 0.03, 2.0, 0.001),   # widened reach (multicontact) with an extra distance
    (1, 0.01, 1.0, 0.0),
])
def test_half_list_equals_brute_force(n, spread, factor, extra, chunks):
    rng = np.random.default_rng(n)
    x = rng.random((n, 3)) * spread
    radius = rng.uniform(0.0008, 0.0015, n)
    pi, pj = build_half_list(x, radius, n, 0.0005, factor, extra, chunks)
    want = brute_pairs(x, radius, 0.0005, factor, extra)
    assert list(zip(pi.tolist(), pj.tolist(), strict=True)) == want
    if n > 1:
        assert len(want) > n // 10


@pytest.mark.parametrize("numbering", ["through space", "reversed", "half of it"])
def test_half_list_of_atoms_numbered_through_space_equals_brute_force(numbering):
    # a lattice numbered layer by layer, as generated decks and sorted files number their atoms:
    # most stencil rows then hold only lower-numbered atoms, and the list skips them
    g = np.arange(9) * 0.0021
    x = np.array([(a, b, c) for c in g for b in g for a in g]) + np.random.default_rng(5).normal(0, 2e-4, (729, 3))
    if numbering == "reversed":
        x = x[::-1].copy()
    elif numbering == "half of it":
        x = np.concatenate([x[::2], x[1::2]])
    radius = np.full(len(x), 0.001)
    pi, pj = build_half_list(x, radius, len(x), 0.0005, 1.0, 0.0)
    want = brute_pairs(x, radius, 0.0005, 1.0, 0.0)
    assert list(zip(pi.tolist(), pj.tolist(), strict=True)) == want
    assert len(want) > 2 * len(x)


@pytest.mark.parametrize("chunks", [1, 3, 8])
def test_history_follows_its_pair_across_a_rebuild(chunks):
    rng = np.random.default_rng(3)
    old_keys = rng.choice(10_000, size=300, replace=False).astype(np.int64)
    old_hist = rng.random((300, 3))
    # the new list: some old pairs (in another order), some new ones
    kept = rng.choice(old_keys, size=150, replace=False)
    fresh = np.setdiff1d(np.arange(10_000, 10_100), old_keys)[:60]
    new_keys = rng.permutation(np.concatenate([kept, fresh])).astype(np.int64)
    overlapping = rng.random(new_keys.size) < 0.7
    new_hist = np.zeros((new_keys.size, 3))
    transfer_history(old_keys, np.argsort(old_keys), old_hist, new_keys, np.argsort(new_keys), overlapping, new_hist,
                     chunks)
    row_of = {int(k): old_hist[m] for m, k in enumerate(old_keys)}
    want = np.array([row_of[int(k)] if ov and int(k) in row_of else np.zeros(3)
                     for k, ov in zip(new_keys, overlapping, strict=True)])
    assert np.array_equal(new_hist, want)
    assert 50 < np.count_nonzero(new_hist[:, 0]) < new_keys.size


@pytest.mark.parametrize("chunks", [1, 3, 8])
def test_keys_that_ascend_need_no_order(chunks):
    # an order without rows stands for keys that ascend as they are, on either side of the merge
    rng = np.random.default_rng(4)
    old_keys = np.sort(rng.choice(5_000, size=400, replace=False)).astype(np.int64)
    old_hist = rng.random((400, 2))
    new_keys = np.sort(np.concatenate([rng.choice(old_keys, 200, replace=False), np.arange(5_000, 5_050)]))
    overlapping = rng.random(new_keys.size) < 0.8
    want = np.zeros((new_keys.size, 2))
    transfer_history(old_keys, np.argsort(old_keys), old_hist, new_keys, np.argsort(new_keys), overlapping, want)
    assert np.count_nonzero(want[:, 0]) > 100
    none = np.empty(0, np.int64)
    for old_order, new_order in [(none, none), (np.argsort(old_keys), none), (none, np.argsort(new_keys))]:
        got = np.zeros_like(want)
        transfer_history(old_keys, old_order, old_hist, new_keys, new_order, overlapping, got, chunks)
        assert np.array_equal(got, want)


@pytest.mark.parametrize("chunks", [1, 3, 8])
@pytest.mark.parametrize("tags", ["in index order", "shuffled", "one descent at a part's start"])
def test_pair_facts_equal_their_definitions(chunks, tags):
    rng = np.random.default_rng(6)
    n = 400
    x = rng.random((n, 3)) * 0.012
    radius = rng.uniform(0.0008, 0.0015, n)
    pi, pj = build_half_list(x, radius, n, 0.0005, 1.0, 0.0001)
    tag = np.arange(1, n + 1)
    if tags == "shuffled":
        tag = rng.permutation(tag)
    elif tags == "one descent at a part's start":
        # the pairs either side of where the second part starts swapped: the keys descend there
        # and nowhere else, which only the check across the parts' bounds can see
        start = chunk_bounds(len(pi), chunks, 1)[0] if chunks > 1 else len(pi) // 2
        pi[[start - 1, start]] = pi[[start, start - 1]]
        pj[[start - 1, start]] = pj[[start, start - 1]]
    keys, overlapping, gap, span, ascending = pair_facts(tag, pi, pj, x, radius, 1.0, 0.0001, chunks)
    lo, hi = np.minimum(tag[pi], tag[pj]), np.maximum(tag[pi], tag[pj])
    assert np.array_equal(keys, lo * 2**32 + hi)
    d = x[pi] - x[pj]
    reach = radius[pi] + radius[pj] + 0.0001
    assert np.array_equal(overlapping, np.einsum("ij,ij->i", d, d) < reach * reach)
    assert 0 < overlapping.sum() < len(pi)
    # how much closer the atoms must come to touch or be close, less a margin far below the gaps
    dist = np.sqrt(np.einsum("ij,ij->i", d, d))
    reach_max = np.maximum(radius[pi] + radius[pj], reach)
    assert np.all(gap <= dist - reach_max) and np.allclose(gap, dist - reach_max, rtol=0, atol=1e-11)
    assert span == (pj - pi).max()
    assert ascending == bool((np.diff(keys) >= 0).all())
    assert ascending == (tags == "in index order")
    if tags == "one descent at a part's start":
        assert np.flatnonzero(np.diff(keys) < 0).tolist() == [start - 1]


@pytest.mark.parametrize("count, threads", [(8, 2), (32, 2), (12, 3), (5, 1)])
def test_parts_are_dealt_to_the_threads_in_turn(count, threads):
    # numba hands each thread one contiguous block of a prange's iterations
    block = count // threads
    dealt_to = [[dealt(t, count, threads) for t in range(p * block, (p + 1) * block)] for p in range(threads)]
    assert sorted(sum(dealt_to, [])) == list(range(count))
    for p, pieces in enumerate(dealt_to):
        assert pieces == list(range(p, count, threads))


@pytest.mark.parametrize("chunks", [1, 8])  # (8: the builder's parts on the threads, from 8192 atoms on)
def test_a_list_rebuilt_into_kept_buffers_is_the_one_made_afresh(chunks, monkeypatch):
    # a rebuild writes into the arrays of the rebuilds before it: whatever they held must not show,
    # the history of the pairs that go on must follow them, and the arrays must be the same ones
    monkeypatch.setattr(engine_threads, "thread_chunks", lambda: chunks)
    rng = np.random.default_rng(11)
    n, skin = 9000, 0.0005
    x = rng.random((n, 3)) * 0.07
    radius = rng.uniform(0.0008, 0.0015, n)
    atoms = SimpleNamespace(x=x, radius=radius, n=n, tag=np.arange(1, n + 1))
    lst = PairList(3)
    old_keys, old_hist, none = np.empty(0, np.int64), np.zeros((0, 3)), np.empty(0, np.int64)
    buffers = []
    for _ in range(5):
        lst.rebuild(atoms, skin, 1.0, 0.0)
        pi, pj = build_half_list(x, radius, n, skin, 1.0, 0.0)
        keys, overlapping, gap, span, _ = pair_facts(atoms.tag, pi, pj, x, radius, 1.0, 0.0)
        hist = np.zeros((len(pi), 3))
        transfer_history(old_keys, none, old_hist, keys, none, overlapping, hist)
        assert np.array_equal(lst.pi, pi) and np.array_equal(lst.pj, pj)
        assert np.array_equal(lst.keys, keys) and np.array_equal(lst.gap, gap) and lst.span == span
        assert np.array_equal(lst.hist, hist) and not lst.touch.any()
        assert overlapping.sum() > 1000 and ((hist != 0).any(axis=1).sum() > 500 or len(old_keys) == 0)
        buffers.append((lst.pi.base, lst.keys.base, lst.hist.base))
        # what the forces would leave in every row, then the atoms move a little
        lst.hist[:] = rng.random(lst.hist.shape)
        lst.touch[:] = 1
        old_keys, old_hist = lst.keys.copy(), lst.hist.copy()
        x += rng.normal(0.0, skin / 4, x.shape)
    # (the pair count changes by less than the room a buffer is grown by)
    assert all(b[0] is buffers[0][0] for b in buffers)
    assert buffers[2][1] is buffers[0][1] and buffers[3][2] is buffers[1][2] and buffers[1][1] is not buffers[0][1]
