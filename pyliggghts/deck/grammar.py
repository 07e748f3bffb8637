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
