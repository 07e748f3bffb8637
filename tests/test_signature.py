"""The signature mechanism (deck/signature.py): types, defaults, ranges, order, LIGGGHTS' messages."""

import pytest

from pyliggghts.deck.command import Command
from pyliggghts.deck.numbers import FLOAT_MESSAGE, INT_MESSAGE
from pyliggghts.deck.signature import (
    YES_NO,
    Arg,
    BigInt,
    Choice,
    Float,
    Int,
    Keyword,
    Messages,
    Signature,
    VarRef,
    Word,
)
from pyliggghts.errors import DeckError
from pyliggghts.styles.fix_multicontact_halfspace import SIGNATURE as MULTICONTACT

CMD = Command("fix", (), "in.test", 12)


def error_of(signature, *words):
    with pytest.raises(DeckError) as info:
        signature.parse(words, CMD)
    return info.value


def test_the_issue_example():
    params = MULTICONTACT.parse(("geometric_prefactor", "1.125", "max_penetration_ratio", "0.1"), CMD)
    assert params.geometric_prefactor == 1.125
    assert params.contact_property_cutOff is None
    assert params.max_penetration_ratio == 0.1
    assert params.given == ["geometric_prefactor", "max_penetration_ratio"]


def test_numbers_are_liggghts_numbers():
    for word in ("nan", "inf", "1_0", "0x10"):
        err = error_of(MULTICONTACT, "geometric_prefactor", word)
        assert str(err) == f"ERROR: {FLOAT_MESSAGE} (in.test:12)"
    sig = Signature("thing", args=(Arg("n", Int()), Arg("steps", BigInt())))
    assert error_of(sig, "1.5", "3").message == INT_MESSAGE
    assert error_of(sig, "3000000000", "3").message == "Integer parameter 3000000000 is out of range"
    assert sig.parse(("-4", "3000000000")).steps == 3000000000


@pytest.mark.parametrize("kind, bad, text", [
    (Float(gt=0.0), ("0", "-7"), "x > 0 required"),
    (Float(ge=0.0), ("-1e-300",), "x >= 0 required"),
    (Float(lt=1.0), ("1", "2"), "x < 1 required"),
    (Float(ge=0.0, le=1.0), ("-7", "1.01"), "0 <= x <= 1 required"),
    (Float(gt=0.0, lt=0.001), ("0", "0.001"), "0 < x < 0.001 required"),
    (Int(ge=1, message="Illegal thing command"), ("0",), "Illegal thing command"),
])
def test_ranges_and_their_wording(kind, bad, text):
    sig = Signature("thing", keywords=(Keyword("x", kind),))
    for word in bad:
        assert error_of(sig, "x", word).message == text


def test_the_range_limits_themselves():
    sig = Signature("thing", keywords=(Keyword("x", Float(ge=0.0, le=1.0)),))
    assert sig.parse(("x", "0")).x == 0.0 and sig.parse(("x", "1")).x == 1.0


def test_keyword_groups_flags_and_lists():
    sig = Signature("thing", keywords=(
        Keyword("halfstep", ()),
        Keyword("scale", (Int(), Float()), repeat="list"),
        Keyword("warn", YES_NO, default="yes"),
    ))
    params = sig.parse(("scale", "1", "0.5", "halfstep", "scale", "2", "3"))
    assert params.halfstep is True and params.scale == [(1, 0.5), (2, 3.0)] and params.warn == "yes"
    assert sig.parse(()).halfstep is False and sig.parse(()).scale == []
    assert error_of(sig, "scale", "1").message == "not enough arguments for keyword 'scale'"
    assert error_of(sig, "warn", "maybe").message == "expecting one of yes, no, got 'maybe'"


def test_unknown_keyword_names_the_keywords():
    err = error_of(MULTICONTACT, "geometric_prefactor", "1", "1.2")
    assert err.message == "unknown keyword or wrong keyword order: 1.2"
    assert err.note == ("fix multicontact/halfspace takes: geometric_prefactor, contact_property_cutOff, "
                        "max_penetration_ratio")
    # the error line itself stays LIGGGHTS'
    assert str(err) == "ERROR: unknown keyword or wrong keyword order: 1.2 (in.test:12)"


def test_fixed_order():
    sig = Signature("thing", order="fixed", keywords=(Keyword("model"), Keyword("tangential")))
    assert sig.parse(("model", "hertz", "tangential", "history")).tangential == "history"
    assert error_of(sig, "tangential", "history", "model", "hertz").message == (
        "unknown keyword or wrong keyword order: model")
    assert error_of(sig, "model", "a", "model", "b").message == "unknown keyword or wrong keyword order: model"


def test_positional_arguments_and_messages():
    sig = Signature("thing", args=(Arg("nevery", Int(gt=0)), Arg("which", Choice("a", "b", message="bad {word}")),
                                   Arg("var", VarRef())),
                    messages=Messages(too_few="Illegal thing command", unknown="Illegal thing command"))
    params = sig.parse(("5", "b", "v_speed"))
    assert (params.nevery, params.which, params.var) == (5, "b", "speed")
    assert error_of(sig, "5", "b").message == "Illegal thing command"
    assert error_of(sig, "5", "c", "v_x").message == "bad c"
    assert error_of(sig, "0", "a", "v_x").message == "nevery > 0 required"
    assert error_of(sig, "5", "a", "speed").message == "Expected a variable reference (v_name), got speed"
    assert error_of(sig, "5", "a", "v_x", "extra").message == "Illegal thing command"


def test_the_style_prefix_comes_from_the_style():
    def error(text):
        return DeckError(f"Fix thing (id t): {text}")

    sig = Signature("thing", keywords=(Keyword("x", Float(gt=0.0)),))
    with pytest.raises(DeckError) as info:
        sig.parse(("x", "0"), CMD, error)
    assert str(info.value) == "ERROR: Fix thing (id t): x > 0 required (in.test:12)"
    with pytest.raises(DeckError) as info:
        sig.parse(("x", "abc"), CMD, error)
    assert info.value.message == FLOAT_MESSAGE  # Force::numeric's message has no prefix


def test_help_lines():
    text = "\n".join(MULTICONTACT.help_lines())
    assert text.startswith("fix ID group-ID multicontact/halfspace [geometric_prefactor gamma]")
    assert "\n  geometric_prefactor      float, x > 0; default 1.125\n" in text
    assert "\n  contact_property_cutOff  float, x > 0; default none\n" in text
    assert "\n  max_penetration_ratio    float, 0 <= x <= 1; default 1\n" in text


def test_loose_words_come_around_the_keywords():
    """dump mesh/vtk's form: any word that is no keyword is one more loose word, in line order."""
    sig = Signature("thing", args=(Arg("n", Int()),), loose=Arg("item", Word(), attr="items"),
                    keywords=(Keyword("output", Choice("face", "original"), default="face"),))
    params = sig.parse(("3", "a", "output", "original", "b", "c"))
    assert (params.n, params.items, params.output) == (3, ["a", "b", "c"], "original")
    assert sig.parse(("3",)).items == [] and sig.parse(("3",)).output == "face"
    assert error_of(sig, "3", "a", "output").message == "not enough arguments for keyword 'output'"
    assert sig.usage() == "thing n item ... [output face|original]"
