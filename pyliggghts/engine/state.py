"""Per-atom state as structure-of-arrays float64 numpy arrays (one process, no ghosts).

Arrays are sized to ``capacity`` and grown by doubling; the live atoms are ``[:n]``.
Use the properties (``x``, ``v``…) for views of the live atoms.
"""

import numpy as np

# per-atom fields: name -> (components, dtype)
FIELDS = {
    "x": (3, np.float64),
    "v": (3, np.float64),
    "f": (3, np.float64),
    "omega": (3, np.float64),
    "torque": (3, np.float64),
    "radius": (1, np.float64),
    "density": (1, np.float64),
    "rmass": (1, np.float64),
    "type": (1, np.int32),
    "tag": (1, np.int64),
    "mask": (1, np.int64),
    "image": (3, np.int32),
}


class AtomState:
    def __init__(self, capacity=16):
        self.n = 0
        self.capacity = capacity
        self._data = {}
        for name, (ncomp, dtype) in FIELDS.items():
            shape = (capacity, ncomp) if ncomp > 1 else (capacity,)
            self._data[name] = np.zeros(shape, dtype=dtype)
        self._refresh_views()

    def grow(self, needed):
        if needed <= self.capacity:
            return
        cap = self.capacity
        while cap < needed:
            cap *= 2
        for name, arr in self._data.items():
            new = np.zeros((cap,) + arr.shape[1:], dtype=arr.dtype)
            new[: self.n] = arr[: self.n]
            self._data[name] = new
        self.capacity = cap
        self._refresh_views()

    def add(self, **fields):
        """Append atoms; every given field is an array of the same length."""
        count = len(next(iter(fields.values())))
        self.grow(self.n + count)
        lo, hi = self.n, self.n + count
        for name, values in fields.items():
            self._data[name][lo:hi] = values
        self.n = hi
        self._refresh_views()
        return lo, hi

    def remove(self, keep):
        """Keep only atoms where the boolean array ``keep`` is true (order preserved)."""
        idx = np.flatnonzero(keep)
        for arr in self._data.values():
            arr[: len(idx)] = arr[idx]
        self.n = len(idx)
        self._refresh_views()

    def field(self, name):
        return self._data[name][: self.n]

    def _refresh_views(self):
        # plain attributes (not __getattr__) so that the time loop reads them at no cost
        for name, arr in self._data.items():
            setattr(self, name, arr[: self.n])

    @property
    def natoms(self):
        return self.n
