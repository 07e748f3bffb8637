"""Equal-style formulas: parsed by ``grammar/expression.lark``, evaluated with LIGGGHTS' rules.

The evaluator knows numbers, ``PI``, operators, math functions and ``v_name``; everything that
belongs to the simulation is asked of it through the seam in
:mod:`pyliggghts.engine.simulation`: ``thermo_keyword(name)``, ``reference(prefix, id, index)`` and
``group_function(name, args)``.
"""

import math
import re

import lark

from ..errors import DeckError
from .grammar import expression_parser
from .random_mars import RanMars

SYNTAX = "Invalid syntax in variable formula"
MATH = "Invalid math function in variable formula"

# names LIGGGHTS treats as group functions (and the special functions on computes/fixes)
GROUP_FUNCTIONS = {
    "count",
    "mass",
    "charge",
    "xcm",
    "vcm",
    "fcm",
    "bound",
    "gyration",
    "ke",
    "angmom",
    "torque",
    "inertia",
    "omega",
}
SPECIAL_FUNCTIONS = {"sum", "min", "max", "ave", "trap", "next"}
ATOM_MASKS = {"gmask", "rmask", "grmask"}
# per-atom vectors, which an equal-style formula may only use with an atom ID in brackets
ATOM_VECTORS = {"id", "mass", "type", "mol", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "q"}

_ATOF = re.compile(
    r"\s*[+-]?(?:(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf(?:inity)?|nan)", re.IGNORECASE
)


def atof(text):
    """C's atof: the longest numeric prefix of ``text``, 0.0 if there is none."""
    m = _ATOF.match(text)
    return float(m.group(0)) if m else 0.0


def parse(formula, cache={}):  # noqa: B006 -- the cache is meant to persist
    tree = cache.get(formula)
    if tree is None:
        try:
            tree = expression_parser().parse(formula)
        except lark.exceptions.LarkError:
            raise DeckError(SYNTAX) from None
        if len(cache) > 10000:
            cache.clear()
        cache[formula] = tree
    return tree


def _myround(a):
    return math.ceil(a) if a - math.floor(a) >= 0.5 else math.floor(a)


class Evaluator:
    """Evaluates formulas for one interpreter (one variable table, one simulation)."""

    def __init__(self, variables, sim_getter):
        self.variables = variables
        self._sim = sim_getter
        self.random = None  # LIGGGHTS keeps one RanMars for all equal-style random()/normal()

    @property
    def sim(self):
        return self._sim()

    # ---- entry points ------------------------------------------------------------------
    def evaluate(self, formula):
        return float(self._eval(parse(formula)))

    def evaluate_boolean(self, text):
        """The ``if`` test: numbers, comparisons, && || ! and parentheses only (LIGGGHTS 3.8)."""
        try:
            tree = expression_parser().parse(text)
        except lark.exceptions.LarkError:
            raise DeckError("Invalid Boolean syntax in if command") from None
        return float(self._boolean(tree))

    # ---- booleans ------------------------------------------------------------------------
    _BOOL_OPS = {
        "eq": lambda a, b: a == b,
        "ne": lambda a, b: a != b,
        "lt": lambda a, b: a < b,
        "le": lambda a, b: a <= b,
        "gt": lambda a, b: a > b,
        "ge": lambda a, b: a >= b,
        "and_op": lambda a, b: a != 0.0 and b != 0.0,
        "or_op": lambda a, b: a != 0.0 or b != 0.0,
    }

    def _boolean(self, node):
        if isinstance(node, lark.Tree):
            kind = node.data
            if kind == "number":
                return atof(node.children[0])
            if kind == "neg" and node.children[0].data == "number":
                return -atof(node.children[0].children[0])
            if kind == "not_op":
                return 1.0 if self._boolean(node.children[0]) == 0.0 else 0.0
            op = self._BOOL_OPS.get(kind)
            if op is not None:
                a, b = (self._boolean(c) for c in node.children)
                return 1.0 if op(a, b) else 0.0
        raise DeckError("Invalid Boolean syntax in if command")

    # ---- formulas --------------------------------------------------------------------------
    def _eval(self, node):
        kind = node.data
        method = getattr(self, "_" + kind, None)
        if method is None:
            raise DeckError(SYNTAX)
        return method(node.children)

    def _number(self, ch):
        return atof(ch[0])

    def _neg(self, ch):
        return -self._eval(ch[0])

    def _not_op(self, ch):
        return 1.0 if self._eval(ch[0]) == 0.0 else 0.0

    def _pair(self, ch):
        return self._eval(ch[0]), self._eval(ch[1])

    def _add(self, ch):
        a, b = self._pair(ch)
        return a + b

    def _sub(self, ch):
        a, b = self._pair(ch)
        return a - b

    def _mul(self, ch):
        a, b = self._pair(ch)
        return a * b

    def _div(self, ch):
        a, b = self._pair(ch)
        if b == 0.0:
            raise DeckError("Divide by 0 in variable formula")
        return a / b

    def _mod(self, ch):
        a, b = self._pair(ch)
        if b == 0.0:
            raise DeckError("Modulo 0 in variable formula")
        return math.fmod(a, b)

    def _pow_op(self, ch):
        a, b = self._pair(ch)
        if b == 0.0:
            # LIGGGHTS 3.8 refuses a zero exponent
            raise DeckError("Power by 0 in variable formula")
        try:
            return math.pow(a, b)
        except OverflowError:
            return math.copysign(math.inf, a) if b == int(b) and int(b) % 2 else math.inf
        except ValueError:
            return math.nan

    def _cmp(op):  # noqa: N805 -- builds methods
        def method(self, ch):
            a, b = self._pair(ch)
            return 1.0 if op(a, b) else 0.0

        return method

    _eq = _cmp(lambda a, b: a == b)
    _ne = _cmp(lambda a, b: a != b)
    _lt = _cmp(lambda a, b: a < b)
    _le = _cmp(lambda a, b: a <= b)
    _gt = _cmp(lambda a, b: a > b)
    _ge = _cmp(lambda a, b: a >= b)
    _and_op = _cmp(lambda a, b: a != 0.0 and b != 0.0)
    _or_op = _cmp(lambda a, b: a != 0.0 or b != 0.0)
    del _cmp

    def _name(self, ch):
        word = str(ch[0])
        if word.startswith("v_"):
            return self.variable_value(word[2:])
        if word.startswith("c_") or word.startswith("f_"):
            return float(self.sim.reference(word[0], word[2:], None))
        if word == "PI":
            return math.pi
        if word in ATOM_VECTORS:
            raise DeckError("Atom vector in equal-style variable formula")
        return float(self.sim.thermo_keyword(word))

    def _indexed(self, ch):
        word = str(ch[0])
        idx = [int(t) for t in ch[1:]]
        if any(i <= 0 for i in idx):
            raise DeckError("Index between variable brackets must be positive")
        index = idx[0] if len(idx) == 1 else tuple(idx)
        if word.startswith("c_") or word.startswith("f_"):
            return float(self.sim.reference(word[0], word[2:], index))
        if word.startswith("v_"):
            # v_name[i] reads an atom-style variable; the engine owns atom values
            fn = getattr(self.sim, "atom_variable_value", None)
            if fn is None or len(idx) != 1:
                raise DeckError("Mismatched variable in variable formula")
            return float(fn(word[2:], idx[0], self))
        if len(idx) == 1:
            fn = getattr(self.sim, "atom_value", None)
            if fn is not None:
                return float(fn(word, idx[0]))
            raise DeckError("Variable evaluation before simulation box is defined")
        raise DeckError(SYNTAX)

    def variable_value(self, name):
        """Value of ``v_name`` in a formula: LIGGGHTS retrieves the text and reads it back."""
        text = self.variables.retrieve_for_formula(name)
        return atof(text)

    # ---- functions ----------------------------------------------------------------------
    def _call(self, ch):
        word = str(ch[0])
        args = [a for a in ch[1:] if a is not None]
        if word in _MATH:
            return self._math(word, args)
        if word in GROUP_FUNCTIONS or word in SPECIAL_FUNCTIONS:
            names = []
            for a in args:
                if not (isinstance(a, lark.Tree) and a.data == "name"):
                    if word in GROUP_FUNCTIONS:
                        raise DeckError("Invalid group function in variable formula")
                    raise DeckError("Invalid special function in variable formula")
                names.append(str(a.children[0]))
            return float(self.sim.group_function(word, names))
        if word in ATOM_MASKS:
            raise DeckError(f"{word.capitalize()} function in equal-style variable formula")
        raise DeckError("Invalid math/group/special function in variable formula")

    def _math(self, word, args):
        nargs = _MATH[word]
        if len(args) != nargs:
            raise DeckError(MATH)
        v = [self._eval(a) for a in args]
        return getattr(self, "_f_" + word)(*v)

    def _f_sqrt(self, x):
        if x < 0.0:
            raise DeckError("Sqrt of negative value in variable formula")
        return math.sqrt(x)

    def _f_exp(self, x):
        try:
            return math.exp(x)
        except OverflowError:
            return math.inf

    def _f_ln(self, x):
        if x <= 0.0:
            raise DeckError("Log of zero/negative value in variable formula")
        return math.log(x)

    def _f_log(self, x):
        if x <= 0.0:
            raise DeckError("Log of zero/negative value in variable formula")
        return math.log10(x)

    def _f_abs(self, x):
        return math.fabs(x)

    def _f_sin(self, x):
        return _nan_safe(math.sin, x)

    def _f_cos(self, x):
        return _nan_safe(math.cos, x)

    def _f_tan(self, x):
        return _nan_safe(math.tan, x)

    def _f_asin(self, x):
        if x < -1.0 or x > 1.0:
            raise DeckError("Arcsin of invalid value in variable formula")
        return math.asin(x)

    def _f_acos(self, x):
        if x < -1.0 or x > 1.0:
            raise DeckError("Arccos of invalid value in variable formula")
        return math.acos(x)

    def _f_atan(self, x):
        return math.atan(x)

    def _f_atan2(self, y, x):
        return math.atan2(y, x)

    def _rng(self, seed):
        if self.random is None:
            iseed = _int(seed)
            if iseed <= 0:
                raise DeckError(MATH)
            self.random = RanMars(iseed)
        return self.random

    def _f_random(self, lo, hi, seed):
        return self._rng(seed).uniform() * (hi - lo) + lo

    def _f_normal(self, mu, sigma, seed):
        if sigma < 0.0:
            raise DeckError(MATH)
        return mu + sigma * self._rng(seed).gaussian()

    def _f_ceil(self, x):
        return float(math.ceil(x)) if math.isfinite(x) else x

    def _f_floor(self, x):
        return float(math.floor(x)) if math.isfinite(x) else x

    def _f_round(self, x):
        return float(_myround(x)) if math.isfinite(x) else x

    # -- time-dependent functions: need the current step and the bounds of the current run
    def _run_bounds(self, what):
        # LIGGGHTS' update->beginstep/endstep, valid only while a run is in progress: the
        # simulation gives them as run_bounds, or as beginstep/endstep (else firststep/laststep)
        # with a true ``running`` flag
        sim = self.sim
        bounds = getattr(sim, "run_bounds", None)
        b = bounds() if callable(bounds) else bounds
        if b is None and getattr(sim, "running", False):
            b = (
                getattr(sim, "beginstep", getattr(sim, "firststep", 0)),
                getattr(sim, "endstep", getattr(sim, "laststep", 0)),
            )
        if not b:
            raise DeckError(f"Cannot use {what} in variable formula between runs")
        return b

    def _step(self):
        return int(self.sim.thermo_keyword("step"))

    def _f_ramp(self, x, y):
        begin, end = self._run_bounds("ramp")
        delta = float(self._step() - begin)
        if delta != 0.0:
            delta /= end - begin
        return x + delta * (y - x)

    def _f_stagger(self, x, y):
        i1, i2 = _int(x), _int(y)
        if i1 <= 0 or i2 <= 0 or i1 <= i2:
            raise DeckError(MATH)
        step = self._step()
        lower = step // i1 * i1
        delta = step - lower
        return float(lower + i2 if delta < i2 else lower + i1)

    def _f_logfreq(self, x, y, z):
        i1, i2, i3 = _int(x), _int(y), _int(z)
        if i1 <= 0 or i2 <= 0 or i3 <= 0 or i2 >= i3:
            raise DeckError(MATH)
        step = self._step()
        if step < i1:
            return float(i1)
        lower = i1
        while step >= i3 * lower:
            lower *= i3
        multiple = step // lower
        return float((multiple + 1) * lower if multiple < i2 else lower * i3)

    def _f_stride(self, x, y, z):
        i1, i2, i3 = _int(x), _int(y), _int(z)
        if i1 < 0 or i2 < 0 or i3 <= 0 or i1 > i2:
            raise DeckError(MATH)
        step = self._step()
        if step < i1:
            return float(i1)
        if step < i2:
            value = i1 + ((step - i1) // i3) * i3 + i3
            return 9.0e18 if value > i2 else float(value)
        return 9.0e18

    def _dt(self):
        return float(self.sim.thermo_keyword("dt"))

    def _f_vdisplace(self, x, y):
        begin, _ = self._run_bounds("vdisplace")
        return x + y * (self._step() - begin) * self._dt()

    def _f_swiggle(self, x, y, z):
        begin, _ = self._run_bounds("swiggle")
        if z == 0.0:
            raise DeckError(MATH)
        omega = 2.0 * math.pi / z
        return x + y * math.sin(omega * (self._step() - begin) * self._dt())

    def _f_cwiggle(self, x, y, z):
        begin, _ = self._run_bounds("cwiggle")
        if z == 0.0:
            raise DeckError(MATH)
        omega = 2.0 * math.pi / z
        return x + y * (1.0 - math.cos(omega * (self._step() - begin) * self._dt()))


_MATH = {
    "sqrt": 1,
    "exp": 1,
    "ln": 1,
    "log": 1,
    "abs": 1,
    "sin": 1,
    "cos": 1,
    "tan": 1,
    "asin": 1,
    "acos": 1,
    "atan": 1,
    "atan2": 2,
    "random": 3,
    "normal": 3,
    "ceil": 1,
    "floor": 1,
    "round": 1,
    "ramp": 2,
    "stagger": 2,
    "logfreq": 3,
    "stride": 3,
    "vdisplace": 2,
    "swiggle": 3,
    "cwiggle": 3,
}


def _int(x):
    """C's static_cast<int>: truncation toward zero (non-finite values are invalid)."""
    if not math.isfinite(x):
        raise DeckError(MATH)
    return int(x)


def _nan_safe(fn, x):
    try:
        return fn(x)
    except ValueError:
        return math.nan
