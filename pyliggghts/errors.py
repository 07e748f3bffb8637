"""User-facing errors.

A DeckError is a mistake in the deck (or its data files): it is printed as
``ERROR: <message> (<file>:<line>)`` and ends the run with exit status 1, no traceback.
Anything else that escapes is an internal failure and keeps its traceback.
"""


class DeckError(Exception):
    def __init__(self, message, file=None, line=None):
        super().__init__(message)
        self.message = message
        self.file = file
        self.line = line
        # a hint printed on the line after the error (the keywords a style takes), or None
        self.note = None

    def located(self, file, line):
        """Attach a source location unless a more precise one is already known."""
        if self.file is None:
            self.file, self.line = file, line
        return self

    def __str__(self):
        if self.file is None:
            return f"ERROR: {self.message}"
        return f"ERROR: {self.message} ({self.file}:{self.line})"


class SimulationError(DeckError):
    """The physics broke down (non-finite force, runaway overlap, lost atoms)."""
