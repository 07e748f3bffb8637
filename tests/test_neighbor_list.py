"""The binned half list and the history transfer against brute-force constructions."""

import numpy as np
import pytest

from pyliggghts.engine.neighbor import build_half_list, transfer_history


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


def test_history_follows_its_pair_across_a_rebuild():
    rng = np.random.default_rng(3)
    old_keys = rng.choice(10_000, size=300, replace=False).astype(np.int64)
    old_hist = rng.random((300, 3))
    # the new list: some old pairs (in another order), some new ones
    kept = rng.choice(old_keys, size=150, replace=False)
    fresh = np.setdiff1d(np.arange(10_000, 10_100), old_keys)[:60]
    new_keys = rng.permutation(np.concatenate([kept, fresh])).astype(np.int64)
    overlapping = rng.random(new_keys.size) < 0.7
    new_hist = np.zeros((new_keys.size, 3))
    transfer_history(old_keys, np.argsort(old_keys), old_hist, new_keys, np.argsort(new_keys), overlapping, new_hist)
    row_of = {int(k): old_hist[m] for m, k in enumerate(old_keys)}
    want = np.array([row_of[int(k)] if ov and int(k) in row_of else np.zeros(3)
                     for k, ov in zip(new_keys, overlapping, strict=True)])
    assert np.array_equal(new_hist, want)
    assert 50 < np.count_nonzero(new_hist[:, 0]) < new_keys.size
