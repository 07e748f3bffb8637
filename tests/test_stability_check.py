"""The per-step check that stops a run at its first non-finite position, velocity or force."""

import numpy as np
import pytest

from pyliggghts.engine.stability import first_non_finite


@pytest.mark.parametrize("which", [0, 1, 2])
@pytest.mark.parametrize("value", [np.inf, -np.inf, np.nan])
def test_the_first_broken_atom_is_named(which, value):
    rng = np.random.default_rng(1)
    arrays = [rng.normal(size=(500, 3)) * 1e300 for _ in range(3)]
    assert first_non_finite(*arrays) == -1
    arrays[which][321, 2] = value
    arrays[(which + 1) % 3][400, 0] = value
    assert first_non_finite(*arrays) == 321


def test_the_largest_finite_numbers_pass():
    big = np.full((7, 3), np.finfo(np.float64).max)
    assert first_non_finite(big, -big, big) == -1
    assert first_non_finite(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3))) == -1
