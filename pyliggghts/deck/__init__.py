"""The deck language: reading, expanding and splitting lines, variables, formulas, the interpreter."""

from .command import Command

__all__ = ["Command"]
