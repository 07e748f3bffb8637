"""The lark parsers, built once from the .lark files shipped in ``pyliggghts.grammar``."""

from functools import cache
from importlib import resources

import lark


def grammar_text(name):
    """Text of ``grammar/<name>.lark``, read through importlib.resources so a wheel works."""
    return resources.files("pyliggghts.grammar").joinpath(f"{name}.lark").read_text(encoding="utf-8")


@cache
def deck_parser():
    return lark.Lark(grammar_text("liggghts"), parser="lalr", start=["strip", "words"], cache=True)


@cache
def expression_parser():
    return lark.Lark(grammar_text("expression"), parser="lalr", propagate_positions=False, cache=True)


# the start rules of grammar/values.lark, one for each of LIGGGHTS' readers of a value
VALUE_RULES = ("float_word", "int_word", "steps_word", "atof_text", "atoi_text", "reference", "var_name")


@cache
def values_parser():
    """The parser of deck values; its Transformer (deck/values.py) runs as the LALR parser reduces,
    so a parse gives the value itself."""
    from .values import ValueTransformer  # deck/values.py reads its words through this parser

    return lark.Lark(grammar_text("values"), parser="lalr", start=list(VALUE_RULES),
                     transformer=ValueTransformer(), cache=True)
