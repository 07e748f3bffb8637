"""fix property/global: named global material properties (scalar, vector, per-type, per-type-pair)."""

import numpy as np

from ..deck.signature import Arg, Choice, Float, Int, Plain, Signature, Variants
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
NAME = Arg("variablename", doc="the property's name (youngsModulus, coefficientFriction, ...)")
VALUES = Arg("values", Float(), missing="not enough arguments")
PAIR_VALUES = Arg("values", Float())


def _group(kind):
    """How the values after ``kind`` are read: as a vector (a scalar's too), a matrix, or a
    per-type-pair matrix."""
    if STYLES[kind] != "matrix":
        return "vector"
    return "matrix" if kind == "matrix" else "pairs"


def data_signature(kind):
    """The words after ``variablename style``: the values, a matrix's column count first.  The style
    word was checked by the Variants that chose this signature.  A per-type-pair matrix may come
    without values: LIGGGHTS then finds it not square."""
    args = (NAME, Arg("style", Choice(*(k for k in STYLES if _group(k) == _group(kind)))))
    if STYLES[kind] == "matrix":
        args += (Arg("nCols", Int(gt=0, message="the number of columns must be a positive integer")),)
    return Signature("fix property/global", args=args, rest=PAIR_VALUES if _group(kind) == "pairs" else VALUES)


_SIGNATURES = {_group(kind): data_signature(kind) for kind in ("peratomtype", "matrix", "peratomtypepair")}
SIGNATURE = Variants("fix property/global", at=1, least=3,
                     missing=Plain("Illegal fix property/global command, not enough arguments"),
                     table={kind: _SIGNATURES[_group(kind)] for kind in STYLES},
                     unknown="Unknown style. Valid styles are scalar, vector, atomtype/peratomtype, matrix, "
                             "or atomtypepair/peratomtypepair",
                     syntax="fix ID group-ID property/global variablename scalar|vector|peratomtype value ...\n"
                            "fix ID group-ID property/global variablename matrix|peratomtypepair nCols value ...")


@style("fix", "property/global")
class FixPropertyGlobal(Fix):
    signature = SIGNATURE

    def __init__(self, sim, cmd):
        super().__init__(sim, cmd)
        params = self.params
        self.variable_name = params.variablename
        kind = params.variant
        self.data_style = STYLES[kind]
        values = params.values
        pairs = self.data_style == "matrix" and kind != "matrix"
        if self.data_style == "matrix":
            self.ncols = params.nCols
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
