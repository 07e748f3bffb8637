"""Equal-style formulas: operators, precedence, functions, references through the simulation."""

import math

import pytest

from pyliggghts.deck.expression import Evaluator, atof
from pyliggghts.deck.random_mars import RanMars
from pyliggghts.deck.variables import Variables
from pyliggghts.errors import DeckError


class FakeSim:
    """Answers the seam's three questions from dictionaries."""

    def __init__(self):
        self.keywords = {"step": 150.0, "dt": 0.001, "atoms": 42.0, "vol": 8.0, "time": 0.15}
        self.refs = {("c", "ke", None): 3.5, ("c", "stress", 2): -1.25, ("f", "ave", (1, 3)): 7.0}
        self.groups = {("count", ("all",)): 42.0, ("xcm", ("all", "z")): 0.5, ("bound", ("top", "zmax")): 2.0}
        self.run_bounds = (100, 200)

    def thermo_keyword(self, name):
        if name not in self.keywords:
            raise DeckError(f"Invalid thermo keyword in variable formula: {name}")
        return self.keywords[name]

    def reference(self, prefix, ident, index):
        return self.refs[(prefix, ident, index)]

    def group_function(self, name, args):
        return self.groups[(name, tuple(args))]


@pytest.fixture
def ev():
    variables = Variables()
    sim = FakeSim()
    evaluator = Evaluator(variables, lambda: sim)
    variables.evaluator = evaluator
    evaluator.fake = sim
    return evaluator


@pytest.mark.parametrize(
    "formula, value",
    [
        ("1+2*3", 7.0),
        ("7/2", 3.5),
        ("2^10", 1024.0),
        ("-2^2", 4.0),  # unary minus binds tighter than ^ in LIGGGHTS
        ("2^-1", 0.5),
        ("2^3^2", 64.0),  # left-associative
        ("7%3", 1.0),
        ("-7%3", -1.0),  # fmod keeps the sign of the dividend
        ("2*-3", -6.0),
        ("!0", 1.0),
        ("!5", 0.0),
        ("3>2", 1.0),
        ("2<=2", 1.0),
        ("1==1 && 0", 0.0),
        ("0 || 2", 1.0),
        ("1 < 2 == 1", 1.0),
        ("(1+2)*(3+4)", 21.0),
        ("1e3", 1000.0),
        (".5", 0.5),
        ("3.", 3.0),
        ("1.5E-3", 0.0015),
        ("PI", math.pi),
        ("sqrt(16)+abs(-2)", 6.0),
        ("exp(0)+ln(1)+log(100)", 3.0),
        ("atan2(1,-1)", 0.75 * math.pi),
        ("ceil(-2.1)", -2.0),
        ("floor(-2.1)", -3.0),
        ("round(2.5)", 3.0),
        ("round(-2.5)", -2.0),  # LIGGGHTS rounds half up
        ("asin(1)", math.pi / 2),
        ("acos(1)", 0.0),
    ],
)
def test_formula_values(ev, formula, value):
    assert ev.evaluate(formula) == pytest.approx(value, rel=1e-15, abs=1e-300)


@pytest.mark.parametrize(
    "formula, message",
    [
        ("1/0", "Divide by 0 in variable formula"),
        ("1%0", "Modulo 0 in variable formula"),
        ("2^0", "Power by 0 in variable formula"),
        ("sqrt(-1)", "Sqrt of negative value in variable formula"),
        ("ln(0)", "Log of zero/negative value in variable formula"),
        ("log(-1)", "Log of zero/negative value in variable formula"),
        ("asin(2)", "Arcsin of invalid value in variable formula"),
        ("acos(-2)", "Arccos of invalid value in variable formula"),
        ("1+", "Invalid syntax in variable formula"),
        ("(1", "Invalid syntax in variable formula"),
        ("1 2", "Invalid syntax in variable formula"),
        ("+1", "Invalid syntax in variable formula"),
        ("1 = 1", "Invalid syntax in variable formula"),
        ("sqrt(1,2)", "Invalid math function in variable formula"),
        ("nosuch(1)", "Invalid math/group/special function in variable formula"),
        ("v_missing", "Invalid variable name in variable formula"),
        ("x", "Atom vector in equal-style variable formula"),
        ("nosuchkeyword", "Invalid thermo keyword in variable formula"),
        ("random(0,1,-5)", "Invalid math function in variable formula"),
        ("stagger(10,20)", "Invalid math function in variable formula"),
        ("gmask(all)", "Gmask function in equal-style variable formula"),
    ],
)
def test_formula_errors(ev, formula, message):
    with pytest.raises(DeckError) as info:
        ev.evaluate(formula)
    assert info.value.message.startswith(message)


def test_thermo_keywords_and_references_go_through_the_simulation(ev):
    assert ev.evaluate("step*dt") == pytest.approx(0.15)
    assert ev.evaluate("atoms/vol") == pytest.approx(42 / 8)
    assert ev.evaluate("c_ke + c_stress[2]") == pytest.approx(2.25)
    assert ev.evaluate("f_ave[1][3]") == 7.0
    assert ev.evaluate("count(all) + xcm(all,z) + bound(top,zmax)") == pytest.approx(44.5)


def test_group_function_arguments_must_be_names(ev):
    with pytest.raises(DeckError, match="Invalid group function"):
        ev.evaluate("xcm(1+1,z)")


def test_time_functions_follow_the_current_run(ev):
    # step 150 of a run from 100 to 200, dt 0.001
    assert ev.evaluate("ramp(0,10)") == pytest.approx(5.0)
    assert ev.evaluate("vdisplace(1,2)") == pytest.approx(1 + 2 * 50 * 0.001)
    assert ev.evaluate("swiggle(0,1,0.2)") == pytest.approx(math.sin(2 * math.pi / 0.2 * 0.05))
    assert ev.evaluate("cwiggle(0,1,0.2)") == pytest.approx(1 - math.cos(2 * math.pi / 0.2 * 0.05))
    assert ev.evaluate("stagger(100,10)") == 200.0
    assert ev.evaluate("logfreq(10,3,10)") == 200.0
    assert ev.evaluate("stride(0,1000,40)") == 160.0
    ev.fake.run_bounds = None
    with pytest.raises(DeckError, match="Cannot use ramp in variable formula between runs"):
        ev.evaluate("ramp(0,1)")


def test_variables_in_formulas_are_read_back_from_fifteen_digits(ev):
    ev.variables.set(["third", "equal", "1/3"])
    ev.variables.set(["use", "equal", "v_third*3"])
    # LIGGGHTS formats v_third with %.15g and reads that text back
    assert ev.evaluate("v_use") == 0.999999999999999
    ev.variables.set(["word", "string", "12abc"])
    assert ev.evaluate("v_word") == 12.0


def test_circular_variables_are_an_error(ev):
    ev.variables.set(["a", "equal", "v_b+1"])
    ev.variables.set(["b", "equal", "v_a+1"])
    with pytest.raises(DeckError, match="circular"):
        ev.evaluate("v_a")


def test_random_stream_matches_liggghts_marsaglia_generator(ev):
    # LIGGGHTS 3.8 prints these for random(0,1,15485863) twice, then normal(0,1,15485863)
    got = [ev.evaluate("random(0,1,15485863)") for _ in range(2)] + [ev.evaluate("normal(0,1,15485863)")]
    assert [f"{v:.20g}" for v in got] == [
        "0.86316907405853271484",
        "0.6564229130744934082",
        "-0.07343932932251691359",
    ]


def test_random_seed_must_be_a_large_prime():
    with pytest.raises(DeckError, match="prime"):
        RanMars(12)


def test_boolean_tests_of_the_if_command(ev):
    assert ev.evaluate_boolean("-1 < 0") == 1.0
    assert ev.evaluate_boolean("!(3 == 3)") == 0.0
    assert ev.evaluate_boolean("2 == 2 && 3 == 3 || 0") == 1.0
    for bad in ["1 + 1 > 1", "abc == abc", "1 >", ""]:
        with pytest.raises(DeckError, match="Invalid Boolean syntax in if command"):
            ev.evaluate_boolean(bad)


def test_atof_reads_the_numeric_prefix():
    assert atof("3.5e2xyz") == 350.0
    assert atof("  -2") == -2.0
    assert atof("abc") == 0.0
    assert atof("1.2.3") == 1.2


def test_deep_nesting_is_not_a_crash(ev):
    assert ev.evaluate("(" * 200 + "1" + ")" * 200) == 1.0
