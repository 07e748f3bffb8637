"""Shared helpers: run a deck given as text in a scratch folder and hand back the interpreter."""

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

from pyliggghts import run_deck

DATA = Path(__file__).parent / "data"
EXAMPLES = Path(__file__).parent.parent / "examples"


@pytest.fixture
def run_text(tmp_path, monkeypatch):
    """``run_text(deck, files={name: text})`` runs the deck in tmp_path; returns the Interpreter."""

    def run(deck, files=None):
        for name, text in (files or {}).items():
            (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
            (tmp_path / name).write_text(text)
        (tmp_path / "post").mkdir(exist_ok=True)
        (tmp_path / "in.deck").write_text(deck)
        monkeypatch.chdir(tmp_path)
        screen = io.StringIO()
        interp = run_deck(str(tmp_path / "in.deck"), screen=screen)
        interp.screen_text = screen.getvalue()
        return interp

    return run


def copy_example(name, dest):
    shutil.copytree(EXAMPLES / name, dest, dirs_exist_ok=True)
    (dest / "post").mkdir(exist_ok=True)
    return dest


def read_text_dump(path):
    """A LIGGGHTS text dump of one step -> (column names, array sorted by id)."""
    lines = Path(path).read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("ITEM: ATOMS"))
    cols = lines[k].split()[2:]
    arr = np.loadtxt(lines[k + 1:], ndmin=2)
    return cols, arr[np.argsort(arr[:, 0])]
