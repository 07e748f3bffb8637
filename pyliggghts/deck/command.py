"""The command object: one executed deck line, already expanded and split into words."""

from dataclasses import dataclass

from ..errors import DeckError


@dataclass(frozen=True)
class Command:
    name: str
    args: tuple
    file: str = "<input>"
    line: int = 0

    def error(self, message):
        return DeckError(message, self.file, self.line)

    def illegal(self, detail=None):
        """LIGGGHTS' generic wording: 'Illegal <name> command' (+ what is wrong)."""
        text = f"Illegal {self.name} command"
        return self.error(f"{text}: {detail}" if detail else text)
