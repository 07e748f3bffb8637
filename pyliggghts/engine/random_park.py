"""LIGGGHTS' Park–Miller generator (RanPark), draw for draw.

Regions, particle templates, distributions and insertion fixes each own one, seeded from the
deck; pyliggghts reproduces their streams so that the same seeds insert the same particles as
LIGGGHTS does on one process.  Pure Python: the draws happen once per insertion attempt, not per
step, and the integer arithmetic must be LIGGGHTS' 32-bit one (every intermediate fits in it).
"""

import math

from ..deck.seeds import check_seed, is_prime  # noqa: F401 -- the generators' seed rule, re-exported
from ..errors import DeckError

_IA = 16807
_IM = 2147483647
_AM = 1.0 / _IM
_IQ = 127773
_IR = 2836

class RanPark:
    """``uniform()`` in (0, 1) and ``gaussian()`` (polar Box–Muller, one value kept for the next
    call), as LIGGGHTS' random_park draws them."""

    def __init__(self, seed):
        if seed <= 0:
            raise DeckError("Invalid seed for Park random # generator")
        self.seed = int(seed)
        self._second = None

    def uniform(self):
        s = self.seed
        k = s // _IQ  # s > 0: floor division is C's truncation
        s = _IA * (s - k * _IQ) - _IR * k
        if s < 0:
            s += _IM
        self.seed = s
        return _AM * s

    def gaussian(self):
        if self._second is not None:
            first, self._second = self._second, None
            return first
        while True:
            v1 = 2.0 * self.uniform() - 1.0
            v2 = 2.0 * self.uniform() - 1.0
            rsq = v1 * v1 + v2 * v2
            if rsq < 1.0 and rsq != 0.0:
                break
        fac = math.sqrt(-2.0 * math.log(rsq) / rsq)
        self._second = v1 * fac
        return v2 * fac

    def reset(self, seed):
        if seed <= 0:
            raise DeckError("Invalid seed for Park random # generator")
        self.seed = int(seed)
        self._second = None
