"""pyliggghts: run LIGGGHTS input decks with a numba DEM engine."""

__version__ = "0.1.0"


def run_deck(path, variables=None, log="none", screen=None, echo=None, sim=None):
    """Run the deck at ``path`` as ``pyliggghts -in path`` would and return the Interpreter.

    ``variables``: {name: value or [values]} like ``-var``; ``log``: a path, "none" or an open
    stream; ``screen``: a text stream, None for stdout or False for no screen output;
    ``echo``: none|screen|log|both; ``sim``: a Simulation to run into (a new one by default).
    The returned interpreter holds ``.sim`` and ``.variables``.  Every failure of the deck (a
    missing file included) raises ``pyliggghts.errors.DeckError``; the log is closed and
    ``sim.close()`` called either way.  A deck's text, rather than a path, goes to
    :func:`run_deck_text`.
    """
    from .deck.interpreter import run_deck as _run

    return _run(path, variables=variables, log=log, screen=screen, echo=echo, sim=sim)


def run_deck_text(text, variables=None, log="none", screen=None, echo=None, sim=None, name="<string>"):
    """Run the deck ``text`` (a str) as :func:`run_deck` runs a file; ``name`` stands for the
    file in error locations (``ERROR: ... (<string>:3)``); relative paths in the deck are read
    from the current folder."""
    from .deck.interpreter import run_deck_text as _run

    return _run(text, variables=variables, log=log, screen=screen, echo=echo, sim=sim, name=name)


from .library import LIGGGHTS  # noqa: E402 -- after __version__, which it reads

__all__ = ["LIGGGHTS", "run_deck", "run_deck_text", "__version__"]
