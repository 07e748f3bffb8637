"""Marsaglia's universal random number generator (Marsaglia, Zaman & Tsang 1990).

LIGGGHTS' equal-style ``random()`` and ``normal()`` draw from this generator, seeded once by the
first call; the same seed gives the same stream as LIGGGHTS.
"""

import math

from ..errors import DeckError
from .seeds import check_seed


class RanMars:
    def __init__(self, seed, check=True):
        if check:
            check_seed(seed)
        if seed <= 0 or seed > 900000000:
            raise DeckError("Invalid seed for Marsaglia random # generator")
        self.save = False
        self.second = 0.0
        # the 97-entry lag table comes from two small generators seeded by (ij, kl)
        ij, kl = divmod(seed - 1, 30082)
        i = (ij // 177) % 177 + 2
        j = ij % 177 + 2
        k = (kl // 169) % 178 + 1
        l = kl % 169
        u = [0.0] * 98
        for ii in range(1, 98):
            s, t = 0.0, 0.5
            for _ in range(24):
                m = ((i * j) % 179) * k % 179
                i, j, k = j, k, m
                l = (53 * l + 1) % 169
                if (l * m) % 64 >= 32:
                    s += t
                t *= 0.5
            u[ii] = s
        self.u = u
        self.c = 362436.0 / 16777216.0
        self.cd = 7654321.0 / 16777216.0
        self.cm = 16777213.0 / 16777216.0
        self.i97 = 97
        self.j97 = 33
        self.uniform()

    def uniform(self):
        u = self.u
        uni = u[self.i97] - u[self.j97]
        if uni < 0.0:
            uni += 1.0
        u[self.i97] = uni
        self.i97 -= 1
        if self.i97 == 0:
            self.i97 = 97
        self.j97 -= 1
        if self.j97 == 0:
            self.j97 = 97
        self.c -= self.cd
        if self.c < 0.0:
            self.c += self.cm
        uni -= self.c
        if uni < 0.0:
            uni += 1.0
        return uni

    def gaussian(self):
        """Polar Box-Muller; every second call returns the saved partner value."""
        if self.save:
            self.save = False
            return self.second
        while True:
            v1 = 2.0 * self.uniform() - 1.0
            v2 = 2.0 * self.uniform() - 1.0
            rsq = v1 * v1 + v2 * v2
            if rsq < 1.0 and rsq != 0.0:
                break
        fac = math.sqrt(-2.0 * math.log(rsq) / rsq)
        self.second = v1 * fac
        self.save = True
        return v2 * fac
