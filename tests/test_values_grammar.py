"""The grammar of values (grammar/values.lark) and its Transformer (deck/values.py).

Each start rule is one of LIGGGHTS' readers; deck/numbers.py reports a refused word with
LIGGGHTS' message.  The old readers (a character check, then C's atof/atoi as regular
expressions) are kept here as the reference the grammar must agree with, word for word.
"""

import math
import re

import lark
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from pyliggghts.deck import numbers
from pyliggghts.deck.grammar import VALUE_RULES, grammar_text, values_parser
from pyliggghts.deck.values import Ref, ValueTransformer, read, reference, var_name
from pyliggghts.errors import DeckError


def refused(word, rule):
    with pytest.raises(lark.exceptions.LarkError):
        read(word, rule)


# ---- float_word: Force::numeric ------------------------------------------------------------------

@pytest.mark.parametrize("word, value", [
    ("1", 1.0), ("-7", -7.0), ("+2e0", 2.0), ("1.", 1.0), (".5", 0.5), ("1.e5", 1e5), ("1e-3", 1e-3),
    ("1.5.3", 1.5),  # atof reads the longest leading number
    ("-.e-5", 0.0), ("e", 0.0), ("", 0.0), ("+", 0.0), ("--5", 0.0),  # no number in front: 0
    ("0.04e", 0.04), ("1e+", 1.0), ("2E3", 2000.0),  # an exponent counts only with its digits
    ("5\r", 5.0), ("\r", 0.0),  # a trailing carriage return is dropped
    ("1e999", math.inf),  # the grammar reads it; numeric refuses it
])
def test_float_words(word, value):
    got = read(word, "float_word")
    assert type(got) is float and got == value


@pytest.mark.parametrize("word", ["nan", "inf", "-inf", "0x10", "1_0", "1e5x", "x1", " 1", "1 ", "1\r2", "1,5",
                                  "١", "1\n"])
def test_float_words_refused(word):
    refused(word, "float_word")
    with pytest.raises(DeckError) as info:
        numbers.numeric(word)
    assert info.value.message == numbers.FLOAT_MESSAGE


def test_numeric_overflow_and_its_message():
    with pytest.raises(DeckError) as info:
        numbers.numeric("1e999", "youngsModulus")
    assert info.value.message == "Floating point parameter 1e999 is out of range for youngsModulus"
    with pytest.raises(DeckError) as info:
        numbers.numeric("-1e400")
    assert info.value.message == "Floating point parameter -1e400 is out of range"


# ---- int_word, steps_word: Force::inumeric / bnumeric, ATOBIGINT -----------------------------------

@pytest.mark.parametrize("word, value", [
    ("5", 5), ("-4", -4), ("+3", 3), ("007", 7), ("5-3", 5), ("-", 0), ("", 0), ("--1", 0), ("7\r", 7),
    ("3000000000", 3000000000),  # the grammar reads it; inumeric's range refuses it
])
def test_int_words(word, value):
    got = read(word, "int_word")
    assert type(got) is int and got == value
    assert numbers.int_word(word) == value


@pytest.mark.parametrize("word", ["1.5", "1e3", "x", "0x10", "1_0", "nan", " 1", "1\r\r", "١"])
def test_int_words_refused(word):
    refused(word, "int_word")
    assert numbers.int_word(word) is None
    with pytest.raises(DeckError) as info:
        numbers.inumeric(word)
    assert info.value.message == numbers.INT_MESSAGE


def test_int_ranges():
    assert numbers.inumeric("2147483647") == numbers.INT_MAX
    assert numbers.inumeric("-2147483648") == -numbers.INT_MAX - 1
    for word in ("2147483648", "-2147483649"):
        with pytest.raises(DeckError) as info:
            numbers.inumeric(word)
        assert info.value.message == f"Integer parameter {word} is out of range"
    assert numbers.bnumeric("3000000000") == 3000000000
    with pytest.raises(DeckError, match="Integer parameter 9223372036854775808 is out of range"):
        numbers.bnumeric("9223372036854775808")
    with pytest.raises(DeckError, match="Integer parameter 5 is out of range"):
        numbers.inumeric("5", lo=0, hi=4)


@pytest.mark.parametrize("word, value", [
    ("2000", 2000), ("2000.5", 2000), ("1e5", 1), ("-3", -3), ("+7", 7), ("12-3", 12), ("4\r", 4),
])
def test_steps_words(word, value):
    assert read(word, "steps_word") == value == numbers.steps(word)


@pytest.mark.parametrize("word", ["", "x", ".5", "e5", "-", "+.1", "nan", "5x", " 5"])
def test_steps_words_refused(word):
    refused(word, "steps_word")
    with pytest.raises(DeckError) as info:
        numbers.steps(word)
    assert info.value.message == numbers.INT_MESSAGE


def test_steps_beyond_a_bigint():
    with pytest.raises(DeckError, match="Integer parameter -9223372036854775808 is out of range"):
        numbers.steps("-9223372036854775808")
    assert numbers.steps("9223372036854775807") == numbers.BIGINT_MAX


# ---- atof_text, atoi_text: C's atof / atoi of any text ----------------------------------------------

@pytest.mark.parametrize("text, f, i", [
    ("  -2", -2.0, -2), ("3.5e2xyz", 350.0, 3), ("1.2.3", 1.2, 1), ("abc", 0.0, 0), ("", 0.0, 0),
    (" ", 0.0, 0), ("\t\n 7 8", 7.0, 7), ("١٢", 12.0, 12), ("2]", 2.0, 2),
    ("nan", 0.0, 0), ("0x10", 0.0, 0), ("- 1", 0.0, 0),
])
def test_atof_and_atoi(text, f, i):
    assert numbers.atof(text) == f and type(numbers.atof(text)) is float
    assert numbers.atoi(text) == i and type(numbers.atoi(text)) is int


# ---- references -----------------------------------------------------------------------------------

@pytest.mark.parametrize("word, ref", [
    ("v_speed", Ref("v", "speed", None, "v_speed")),
    ("c_ID", Ref("c", "ID", None, "c_ID")),
    ("c_ID[2]", Ref("c", "ID", 2, "c_ID[2]")),
    ("f_piston_m[1]", Ref("f", "piston_m", 1, "f_piston_m[1]")),
    ("f_p[b]", Ref("f", "p", 0, "f_p[b]")),  # LIGGGHTS reads the index with atoi
    ("c_a[2][3]", Ref("c", "a", 2, "c_a[2][3]")),  # atoi stops at the first ']'
    ("c_a[1]x]", Ref("c", "a", 1, "c_a[1]x]")),  # the brackets run to the word's last ']'
    ("c_", Ref("c", "", None, "c_")),
    ("c_a]", Ref("c", "a]", None, "c_a]")),
])
def test_references(word, ref):
    assert reference(word) == ref


@pytest.mark.parametrize("word", ["x_a", "speed", "", "C_a", "c_a[1", "c_a[1]x", "_c"])
def test_references_refused(word):
    refused(word, "reference")
    assert reference(word) is None


@pytest.mark.parametrize("word, name", [
    ("v_speed", "speed"), ("v_", ""), ("v_a[1]x", "a[1]x"), ("v_v_", "v_"), ("c_a", None), ("speed", None), ("", None),
])
def test_variable_names(word, name):
    assert var_name(word) == name


# ---- the parser and its Transformer ---------------------------------------------------------------

def test_the_parser_is_built_once():
    assert values_parser() is values_parser()
    assert values_parser().options.parser == "lalr"


def test_the_transformer_also_works_on_a_tree():
    plain = lark.Lark(grammar_text("values"), parser="lalr", start=list(VALUE_RULES))
    for word, rule, value in (("1.5.3", "float_word", 1.5), ("e", "float_word", 0.0), ("-7x", "atoi_text", -7),
                              ("c_a[3]", "reference", Ref("c", "a", 3, "c_a[3]")), ("v_x", "var_name", "x")):
        assert ValueTransformer().transform(plain.parse(word, start=rule)) == value


def test_a_refused_word_stays_refused():
    for _ in range(2):  # the second reading comes from the words kept
        refused("nan", "float_word")
        assert read("0.25", "float_word") == 0.25


# ---- the grammar agrees with the regular expressions it replaced ------------------------------------

_FLOAT_CHARS = re.compile(r"[0-9eE.+\-]*\r?")
_INT_CHARS = re.compile(r"[0-9+\-]*\r?")
_ATOF = re.compile(r"\s*([+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?)")
_ATOI = re.compile(r"\s*([+-]?\d+)")
_STEP_START = re.compile(r"\s*[+-]?\d")


def old_atof(text):
    m = _ATOF.match(text)
    return float(m.group(1)) if m else 0.0


def old_atoi(text):
    m = _ATOI.match(text)
    return int(m.group(1)) if m else 0


def outcome(fn, word):
    try:
        return fn(word)
    except DeckError as err:
        return err.message


def old_numeric(word):
    if not _FLOAT_CHARS.fullmatch(word):
        raise DeckError(numbers.FLOAT_MESSAGE)
    value = old_atof(word)
    if not math.isfinite(value):
        raise DeckError(f"Floating point parameter {word} is out of range")
    return value


def old_inumeric(word):
    if not _INT_CHARS.fullmatch(word):
        raise DeckError(numbers.INT_MESSAGE)
    value = old_atoi(word)
    if not -numbers.INT_MAX - 1 <= value <= numbers.INT_MAX:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value


def old_steps(word):
    if not _FLOAT_CHARS.fullmatch(word) or not _STEP_START.match(word):
        raise DeckError(numbers.INT_MESSAGE)
    value = old_atoi(word)
    if abs(value) > numbers.BIGINT_MAX:
        raise DeckError(f"Integer parameter {word} is out of range")
    return value


NUMBERISH = st.text(alphabet="0123456789eE.+-\r\n x_na١", max_size=12)


@settings(max_examples=1500, deadline=None)
@given(NUMBERISH)
def test_same_numbers_as_the_regular_expressions(word):
    assert outcome(numbers.numeric, word) == outcome(old_numeric, word)
    assert outcome(numbers.inumeric, word) == outcome(old_inumeric, word)
    assert outcome(numbers.steps, word) == outcome(old_steps, word)
    assert numbers.atof(word) == old_atof(word) and numbers.atoi(word) == old_atoi(word)


@settings(max_examples=500, deadline=None)
@given(st.text(max_size=10))
def test_same_atof_and_atoi_for_any_text(text):
    assert numbers.atof(text) == old_atof(text)
    assert numbers.atoi(text) == old_atoi(text)


def old_ave_time_value(word):
    """fix ave/time's reading of a value before the grammar: (kind, ID, index) or None (illegal)."""
    which, ident, index = word[0], word[2:], 0
    if "[" in ident:
        if not ident.endswith("]"):
            return None
        ident, _, rest = ident.partition("[")
        index = old_atoi(rest[:-1])
    return which, ident, index


@settings(max_examples=800, deadline=None)
@given(st.sampled_from(["c_", "f_", "v_"]), st.text(alphabet="ab_1[]x- \n", max_size=8))
def test_same_references_as_before(prefix, rest):
    word = prefix + rest
    ref = reference(word)
    assert (None if ref is None else (ref.kind, ref.name, ref.index or 0)) == old_ave_time_value(word)
    assert ref is None or ref.word == word
    assert var_name(word) == (rest if prefix == "v_" else None)
