"""Atom-style formulas: one value per atom of a group (LIGGGHTS' Variable::compute_atom).

The formula is the equal-style grammar's tree, evaluated once with numpy arrays for the per-atom
terms, so that every atom of the group is computed in one pass of each operator, not one formula
evaluation per atom.  Per-atom terms are the atom vectors (``x``, ``vx``, ``mass``, ``r``, …),
per-atom computes (``c_ID``, ``c_ID[i]``) and atom-style variables (``v_name``); everything an
equal-style formula knows (numbers, thermo keywords, group functions, equal-style ``v_name``, a
global ``c_ID``) is one value for all of them.  Atoms outside the group get 0, as in LIGGGHTS, and
the formula's checks (divide by 0, sqrt of a negative value, …) look at the group's atoms only.
"""

import numpy as np

from ..errors import DeckError
from .expression import MATH, Evaluator, atof

# Variable::is_atom_vector (the granular atom styles have omega, torque, radius and density)
ATOM_VECTORS = {
    "id": lambda a: a.tag,
    "mass": lambda a: a.rmass,
    "type": lambda a: a.type,
    "x": lambda a: a.x[:, 0],
    "y": lambda a: a.x[:, 1],
    "z": lambda a: a.x[:, 2],
    "vx": lambda a: a.v[:, 0],
    "vy": lambda a: a.v[:, 1],
    "vz": lambda a: a.v[:, 2],
    "fx": lambda a: a.f[:, 0],
    "fy": lambda a: a.f[:, 1],
    "fz": lambda a: a.f[:, 2],
    "omegax": lambda a: a.omega[:, 0],
    "omegay": lambda a: a.omega[:, 1],
    "omegaz": lambda a: a.omega[:, 2],
    "tqx": lambda a: a.torque[:, 0],
    "tqy": lambda a: a.torque[:, 1],
    "tqz": lambda a: a.torque[:, 2],
    "r": lambda a: a.radius,
    "density": lambda a: a.density,
}


def _any(values):
    return bool(np.any(values))


def _where(cond):
    return np.where(cond, 1.0, 0.0) if isinstance(cond, np.ndarray) else (1.0 if cond else 0.0)


class AtomEvaluator(Evaluator):
    """Evaluates one atom-style formula for the atoms ``index`` (the group's, in storage order)."""

    def __init__(self, variables, sim_getter, index, evaluating):
        super().__init__(variables, sim_getter)
        self.index = index
        self._evaluating = evaluating  # the atom-style variables being evaluated (cycle check)

    # ---- per-atom terms ----------------------------------------------------------------------
    def _name(self, ch):
        word = str(ch[0])
        if word in ATOM_VECTORS:
            return np.asarray(ATOM_VECTORS[word](self.sim.atoms), dtype=np.float64)[self.index]
        if word.startswith("c_"):
            return self._compute(word[2:], None)
        if word.startswith("v_"):
            return self.variable_value(word[2:])
        return super()._name(ch)

    def _indexed(self, ch):
        word = str(ch[0])
        idx = [int(t) for t in ch[1:]]
        if word.startswith("c_") and len(idx) == 1:
            if idx[0] <= 0:
                raise DeckError("Index between variable brackets must be positive")
            return self._compute(word[2:], idx[0])
        return super()._indexed(ch)

    def _compute(self, ident, index):
        """``c_ID`` / ``c_ID[i]``: a global scalar or vector element where the compute has one
        (LIGGGHTS looks for those first), else its per-atom vector or array column."""
        comp = self.sim.computes.get(ident)
        if comp is None:
            raise DeckError(f"Invalid compute ID '{ident}' in variable formula")
        cols = getattr(comp, "size_peratom_cols", 0)
        if index is None:
            if getattr(comp, "has_scalar", False):
                return float(comp.scalar())
            if getattr(comp, "peratom_flag", False) and cols == 0:
                return comp.peratom()[self.index]
            raise DeckError("Mismatched compute in variable formula")
        if getattr(comp, "size_vector", 0):
            return float(comp.vector(index))
        if getattr(comp, "peratom_flag", False) and cols > 0:
            if index > cols:
                raise DeckError("Variable formula compute array is accessed out-of-range")
            return comp.peratom(index)[self.index]
        raise DeckError("Mismatched compute in variable formula")

    def variable_value(self, name):
        var = self.variables.table.get(name)
        if var is not None and var.style == "atom":
            return evaluate_atom(self.variables, self._sim, name, self.index, self._evaluating)
        if var is None:
            raise DeckError("Invalid variable name in variable formula")
        text = self.variables.retrieve(name)
        if text is None:
            raise DeckError("Invalid variable evaluation in variable formula")
        return atof(text)

    # ---- operators, element by element --------------------------------------------------------
    def _div(self, ch):
        a, b = self._pair(ch)
        if _any(b == 0.0):
            raise DeckError("Divide by 0 in variable formula")
        return a / b

    def _mod(self, ch):
        a, b = self._pair(ch)
        if _any(b == 0.0):
            raise DeckError("Modulo 0 in variable formula")
        return np.fmod(a, b)

    def _pow_op(self, ch):
        a, b = self._pair(ch)
        if not isinstance(a, np.ndarray) and not isinstance(b, np.ndarray):
            return super()._pow_op(ch)
        if _any(b == 0.0):
            raise DeckError("Power by 0 in variable formula")
        with np.errstate(all="ignore"):
            return np.power(a, b)

    def _not_op(self, ch):
        return _where(self._eval(ch[0]) == 0.0)

    def _cmp(op):  # noqa: N805 -- builds methods
        def method(self, ch):
            a, b = self._pair(ch)
            return _where(op(a, b))

        return method

    _eq = _cmp(lambda a, b: a == b)
    _ne = _cmp(lambda a, b: a != b)
    _lt = _cmp(lambda a, b: a < b)
    _le = _cmp(lambda a, b: a <= b)
    _gt = _cmp(lambda a, b: a > b)
    _ge = _cmp(lambda a, b: a >= b)
    _and_op = _cmp(lambda a, b: np.logical_and(a != 0.0, b != 0.0))
    _or_op = _cmp(lambda a, b: np.logical_or(a != 0.0, b != 0.0))
    del _cmp

    # ---- math functions of per-atom values ----------------------------------------------------
    def _math(self, word, args):
        if word in ("random", "normal"):
            # LIGGGHTS draws them from one generator per processor, seeded anew per formula
            raise DeckError(f"pyliggghts does not evaluate {word}() in atom-style variables yet")
        nargs = _ARRAY_MATH.get(word)
        if nargs is None:
            return super()._math(word, args)
        if len(args) != nargs[0]:
            raise DeckError(MATH)
        v = [self._eval(a) for a in args]
        if not any(isinstance(x, np.ndarray) for x in v):
            return getattr(self, "_f_" + word)(*v)
        check, fn = nargs[1], nargs[2]
        if check is not None and _any(check[0](*v)):
            raise DeckError(check[1])
        with np.errstate(all="ignore"):
            return fn(*v)


def _round(x):
    # LIGGGHTS' MYROUND: half away from the floor
    return np.where(x - np.floor(x) >= 0.5, np.ceil(x), np.floor(x))


_LOG = (lambda x: x <= 0.0, "Log of zero/negative value in variable formula")
_ARRAY_MATH = {
    "sqrt": (1, (lambda x: x < 0.0, "Sqrt of negative value in variable formula"), np.sqrt),
    "exp": (1, None, np.exp),
    "ln": (1, _LOG, np.log),
    "log": (1, _LOG, np.log10),
    "abs": (1, None, np.fabs),
    "sin": (1, None, np.sin),
    "cos": (1, None, np.cos),
    "tan": (1, None, np.tan),
    "asin": (1, (lambda x: (x < -1.0) | (x > 1.0), "Arcsin of invalid value in variable formula"), np.arcsin),
    "acos": (1, (lambda x: (x < -1.0) | (x > 1.0), "Arccos of invalid value in variable formula"), np.arccos),
    "atan": (1, None, np.arctan),
    "atan2": (2, None, np.arctan2),
    "ceil": (1, None, np.ceil),
    "floor": (1, None, np.floor),
    "round": (1, None, _round),
}


def evaluate_atom(variables, sim_getter, name, index, evaluating=None):
    """The atom-style variable ``name`` for the atoms ``index``: an array of their values."""
    evaluating = [] if evaluating is None else evaluating
    if name in evaluating:
        raise DeckError("Variable has circular dependency")
    var = variables.table[name]
    evaluating.append(name)
    try:
        from .expression import parse

        value = AtomEvaluator(variables, sim_getter, index, evaluating)._eval(parse(var.values[0]))
    finally:
        evaluating.pop()
    out = np.empty(len(index), dtype=np.float64)
    out[:] = value  # a formula of global values only is the same for every atom
    return out


def compute_atom(variables, sim_getter, name, groupbit):
    """Variable::compute_atom: the values of every atom, 0 outside the group."""
    sim = sim_getter()
    atoms = sim.atoms
    index = np.flatnonzero((atoms.mask & groupbit) != 0)
    result = np.zeros(atoms.n, dtype=np.float64)
    result[index] = evaluate_atom(variables, sim_getter, name, index)
    return result

