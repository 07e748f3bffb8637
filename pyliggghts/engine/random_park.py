"""LIGGGHTS' Park–Miller generator (RanPark), draw for draw.

Regions, particle templates, distributions and insertion fixes each own one, seeded from the
deck; pyliggghts reproduces their streams so that the same seeds insert the same particles as
LIGGGHTS does on one process.  Pure Python: the draws happen once per insertion attempt, not per
step, and the integer arithmetic must be LIGGGHTS' 32-bit one (every intermediate fits in it).
"""

import math

from ..errors import DeckError

_IA = 16807
_IM = 2147483647
_AM = 1.0 / _IM
_IQ = 127773
_IR = 2836

INT_MAX = 2**31 - 1

# the seeds LIGGGHTS' message proposes
SEED_HINTS = ("15485863, 15485867, 32452843, 32452867, 49979687, 49979693, 67867967, 67867979, "
              "86028121, 86028157")


def is_prime(n):
    if n < 2:
        return False
    if n % 2 == 0:
        return n == 2
    k = 3
    while k * k <= n:
        if n % k == 0:
            return False
        k += 2
    return True


def seed_message(seed):
    return ("Random number generation: It is required that the random seed value is > 10000 and a prime "
            f"number.\nThe random seed used was {seed}\n"
            "  Hint 1: start with 'liggghts -echo both < in.script' to find out which command caused this\n"
            f"  Hint 2: possible valid seeds would be the following numbers:\n          {SEED_HINTS}")


def check_seed(seed, cmd=None):
    """LIGGGHTS checks every generator's seed when it is made: a prime above 10000 (and an int)."""
    if seed > INT_MAX:
        text = f"Seed {seed} is larger than INT_MAX ({INT_MAX})"
    elif seed < 10000 or not is_prime(seed):
        text = seed_message(seed)
    else:
        return seed
    raise cmd.error(text) if cmd is not None else DeckError(text)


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
