"""``pyliggghts chart``: how fast and how accurate a deck runs as one setting changes.

For every value of the time step (or the skin, or a deck variable) the deck runs through LIGGGHTS
and pyliggghts (:mod:`.runner`, on the machinery of :mod:`pyliggghts.crosscheck`); each run is
timed, checked for failure (:mod:`.failure`) and its output judged against a reference
(:mod:`.quantity`); the deck copies are rewritten by :mod:`.variation`; :mod:`.plot` draws the
chart.
"""

from .variation import ChartError, DeckEdit, Variation, parse_vary

__all__ = ["ChartError", "DeckEdit", "Variation", "main", "parse_vary"]


def main(argv=None) -> int:
    from .cli import main as _main

    return _main(argv)
