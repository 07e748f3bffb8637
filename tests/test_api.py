"""pyliggghts.run_deck takes a path and run_deck_text a deck's text; every failure is a DeckError."""

import io

import pytest

import pyliggghts
from pyliggghts.errors import DeckError


def test_run_deck_text_runs_and_names_its_source(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    screen = io.StringIO()
    interp = pyliggghts.run_deck_text("variable a equal 6*7\nprint ${a}\n", screen=screen)
    assert screen.getvalue().splitlines()[-1] == "42"
    assert interp.variables.value("a") == 42.0
    with pytest.raises(DeckError) as err:
        pyliggghts.run_deck_text("print ok\nnot_a_command\n", screen=False, name="inline")
    assert str(err.value) == "ERROR: Unknown command: not_a_command (inline:2)"


def test_a_deck_text_given_as_a_path_is_refused_with_a_hint(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(DeckError) as err:
        pyliggghts.run_deck("print hello\nprint world\n", screen=False)
    assert str(err.value) == "ERROR: Cannot open input script print hello (a deck's text goes to run_deck_text)"


@pytest.mark.parametrize("call", [
    lambda: pyliggghts.run_deck("does_not_exist.in", screen=False),
    lambda: pyliggghts.run_deck(".", screen=False),
    lambda: pyliggghts.run_deck(None, screen=False),
    lambda: pyliggghts.run_deck(b"in.deck", screen=False),
    lambda: pyliggghts.run_deck_text(b"print x\n", screen=False),
    lambda: pyliggghts.run_deck_text("print x\n", screen=False, variables={"n": None}),
    lambda: pyliggghts.run_deck_text("print x\n", screen=False, variables=["n", 1]),
    lambda: pyliggghts.run_deck_text("print x\n", screen=False, echo="loud"),
    lambda: pyliggghts.run_deck_text("print x\n", screen=False, log="no_such_folder/log.x"),
    lambda: pyliggghts.run_deck_text("timestep nan\n", screen=False),
    lambda: pyliggghts.run_deck_text("neigh_modify delay 99999999999999999999\n", screen=False),
    lambda: pyliggghts.run_deck_text('variable a equal 1\nprint "$(v_a:%.99999999999f)"\n', screen=False),
])
def test_every_failure_is_a_deck_error(tmp_path, monkeypatch, call):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(DeckError):
        call()


def test_run_deck_takes_a_path_object(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.p").write_text("print ok\n")
    screen = io.StringIO()
    pyliggghts.run_deck(tmp_path / "in.p", screen=screen, variables={"n": [1, 2]})
    assert screen.getvalue().splitlines()[-1] == "ok"
