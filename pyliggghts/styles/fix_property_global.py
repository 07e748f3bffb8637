"""fix property/global: named global material properties (scalar, vector, per-type, per-type-pair)."""

import numpy as np

from ..deck import numbers
from ..registry import style
from .base import Fix

STYLES = {
    "scalar": "scalar",
    "vector": "vector",
    "atomtype": "vector",
    "peratomtype": "vector",
    "matrix": "matrix",
    "atomtypepair": "matrix",
    "peratomtypepair": "matrix",
}


@style("fix", "property/global")
class FixPropertyGlobal(Fix):
    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        if len(cmd.args) < 6:
            raise cmd.error("Illegal fix property/global command, not enough arguments")
        self.variable_name = self.args[0]
        kind = self.args[1]
        if kind not in STYLES:
            raise self.fix_error(
                "Unknown style. Valid styles are scalar, vector, atomtype/peratomtype, matrix, "
                "or atomtypepair/peratomtypepair")
        self.data_style = STYLES[kind]
        words = self.args[2:]
        if self.data_style == "matrix":
            ncols = numbers.inumeric(words[0])  # LIGGGHTS reads the count with inumeric
            words = words[1:]
            if ncols <= 0:
                raise self.fix_error("the number of columns must be a positive integer")
            self.ncols = int(ncols)
        values = [self._number(w) for w in words]
        pairs = self.data_style == "matrix" and kind != "matrix"
        if not values and not pairs:
            raise self.fix_error("not enough arguments")
        if self.data_style == "matrix":
            if len(values) % self.ncols:
                raise self.fix_error("the number of default values must be a multiple of nCols.")
            arr = np.array(values).reshape(-1, self.ncols)
            if pairs and arr.shape[0] != arr.shape[1]:  # no values at all included, as in LIGGGHTS
                raise self.fix_error("per-atomtype property matrix must be symmetric, i.e. N atom types require "
                                     "you to define N columns and N rows with N*N total values")
            if pairs and not np.array_equal(arr, arr.T):
                raise self.fix_error("per-atomtype property matrix must be symmetric")
            self.values = arr
        else:
            self.values = np.array(values)
        for other in sim.fixes:
            if getattr(other, "variable_name", None) == self.variable_name and other.id != self.id:
                raise self.fix_error("There is already a fix that registers a variable of the same name")

    def fix_error(self, text):
        return self.cmd.error(f"Fix {self.style_name} (id {self.id}): {text}")

    def _number(self, word):
        return numbers.numeric(word)

    def per_type(self, ntypes, caller):
        """Values for atom types 1..ntypes as an array indexed by type (index 0 unused)."""
        if self.data_style != "vector" or len(self.values) < ntypes:
            raise self.cmd.error(
                f"Property {self.variable_name} must be a per-atomtype vector with at least "
                f"{ntypes} values (requested by {caller})")
        out = np.zeros(ntypes + 1)
        out[1:] = self.values[:ntypes]
        return out

    def per_type_pair(self, ntypes, caller):
        if self.data_style != "matrix" or self.values.shape[0] < ntypes or self.values.shape[1] < ntypes:
            raise self.cmd.error(
                f"Property {self.variable_name} must be a per-atomtype-pair matrix of at least "
                f"{ntypes}x{ntypes} values (requested by {caller})")
        out = np.zeros((ntypes + 1, ntypes + 1))
        out[1:, 1:] = self.values[:ntypes, :ntypes]
        return out

    def scalar(self):
        return float(self.values.flat[0])

    def vector(self, i):
        return float(self.values.flat[i - 1])
