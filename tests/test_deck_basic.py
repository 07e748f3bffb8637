"""The basic deck path: read, expand, split, run language commands, dispatch the rest."""

import io

import pytest

from pyliggghts import registry
from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError


def run(text, tmp_path, name="in.test"):
    deck = tmp_path / name
    deck.write_text(text)
    out = io.StringIO()
    interp = Interpreter(screen=out, log=None)
    interp.run_file(str(deck))
    return out.getvalue().splitlines(), interp


def test_print_and_substitution(tmp_path):
    lines, _ = run(
        'variable a index 1 2 3\nvariable b equal 2*${a} # c\nprint "a=$a b=${b} c=$(v_b/3)"\n', tmp_path
    )
    assert lines == ["a=1 b=2 c=0.66666666666666662966"]


def test_loop_with_next_and_jump(tmp_path):
    lines, _ = run("variable i loop 3\nprint $i\nnext i\njump SELF\n", tmp_path)
    assert lines == ["1", "2", "3"]


def test_unknown_command_has_location(tmp_path):
    with pytest.raises(DeckError) as info:
        run("print ok\nfrobnicate 1 2 # x\n", tmp_path)
    assert str(info.value) == "ERROR: Unknown command: frobnicate 1 2 # x (%s:2)" % (tmp_path / "in.test")


def test_other_commands_dispatch_to_registry(tmp_path, monkeypatch):
    seen = []
    registry.load_all()
    monkeypatch.setitem(
        registry.COMMANDS, "probe_cmd", lambda ctx, cmd: seen.append((cmd.name, cmd.args, cmd.line))
    )
    run("variable x string hello\nprobe_cmd $x 'a b' &\n   c\n", tmp_path)
    assert seen == [("probe_cmd", ("hello", "a b", "c"), 2)]
