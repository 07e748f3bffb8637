"""Language commands and variable styles, run through the interpreter."""

import io
import os

import pytest

from pyliggghts import registry, run_deck
from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError


def run(tmp_path, text, name="in.test", echo=False, **files):
    for fname, content in files.items():
        (tmp_path / fname).write_text(content)
    (tmp_path / name).write_text(text)
    out = io.StringIO()
    interp = Interpreter(screen=out, log=None, echo_screen=echo)
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        interp.run_file(name)
    finally:
        os.chdir(cwd)
    return out.getvalue().splitlines(), interp


def error_of(tmp_path, text, **files):
    with pytest.raises(DeckError) as info:
        run(tmp_path, text, **files)
    return info.value


# ---- variables ------------------------------------------------------------------------------
def test_index_and_loop_redefinition_is_ignored(tmp_path):
    lines, _ = run(
        tmp_path,
        "variable a index 1 2\nvariable a index 9\nvariable b loop 3\nvariable b loop 9\nprint $a$b\n",
    )
    assert lines == ["11"]


def test_string_equal_redefinition_and_style_change(tmp_path):
    lines, _ = run(tmp_path, "variable s string a\nvariable s string b\nprint $s\n")
    assert lines == ["b"]
    err = error_of(tmp_path, "variable s string a\nvariable s equal 1\n")
    assert err.message == "Cannot redefine variable as a different style" and err.line == 2


def test_loop_pad_and_ranges(tmp_path):
    text = "variable a loop 10 pad\nvariable b loop 98 100 pad\nprint ${a}-${b}\nnext a b\nprint ${a}-${b}\n"
    lines, _ = run(tmp_path, text)
    assert lines == ["01-098", "02-099"]


def test_next_exhausts_and_deletes(tmp_path):
    lines, interp = run(
        tmp_path, "variable a index x y\nnext a\nprint $a\nnext a\nvariable a index z\nprint $a\n"
    )
    assert lines == ["y", "z"]


def test_delete_getenv_file_format(tmp_path, monkeypatch):
    monkeypatch.setenv("PYL_TEST_VALUE", "from-env")
    text = (
        "variable e getenv PYL_TEST_VALUE\nprint $e\n"
        "variable f file vals.txt\nprint $f\nnext f\nprint $f\n"
        "variable x equal 2/3\nvariable fx format x %.4f\nprint ${fx}\n"
        "variable x delete\nvariable x string gone\nprint $x\n"
    )
    lines, _ = run(tmp_path, text, **{"vals.txt": "# header\n\nfirst word\nsecond\n"})
    assert lines == ["from-env", "first", "second", "0.6667", "gone"]


def test_atom_style_is_stored_but_has_no_text(tmp_path):
    _, interp = run(tmp_path, "variable r atom x*2\n")
    assert interp.variables["r"].style == "atom"
    err = error_of(tmp_path, "variable r atom x*2\nprint ${r}\n")
    assert err.message.startswith("Substitution for illegal variable")


@pytest.mark.parametrize(
    "line",
    [
        "variable",
        "variable a",
        "variable a bogus 1",
        "variable a string",
        "variable a equal 1 2",
        "variable a loop 0",
        "variable a loop 5 2",
        "variable a delete extra",
    ],
)
def test_illegal_variable_commands(tmp_path, line):
    assert error_of(tmp_path, line + "\n").message == "Illegal variable command"


def test_variable_name_must_be_alphanumeric(tmp_path):
    err = error_of(tmp_path, "variable a.b string x\n")
    assert err.message == "Variable name must be alphanumeric or underscore characters"


def test_python_api_variables_and_values(tmp_path):
    (tmp_path / "in.api").write_text("variable n index 5\nvariable sq equal v_n*v_n\n")
    interp = run_deck(tmp_path / "in.api", variables={"n": 3}, screen=False)
    assert interp.variable_value("sq") == 9.0
    assert interp.evaluate("v_sq + 1") == 10.0


# ---- flow control ---------------------------------------------------------------------------
def test_if_elif_else(tmp_path):
    text = (
        "variable a equal 2\n"
        'if "${a} == 1" then "print one" elif "${a} == 2" "print two" "print two-b" else "print other"\n'
        'if "${a} > 5" then "print big" else "print small"\n'
        'if "${a} > 5" then "print big"\n'
    )
    lines, _ = run(tmp_path, text)
    assert lines == ["two", "two-b", "small"]


@pytest.mark.parametrize("line", ["if 1", "if 1 else print", 'if 1 then ""', 'if 0 then "print a" elif 1'])
def test_illegal_if(tmp_path, line):
    assert error_of(tmp_path, line + "\n").message == "Illegal if command"


def test_include_inside_if_is_refused(tmp_path):
    err = error_of(tmp_path, 'if 1 then "include other.in"\n', **{"other.in": "print x\n"})
    assert err.message == "Cannot use include command within an if command"


def test_jump_to_label_in_another_file(tmp_path):
    lines, _ = run(
        tmp_path,
        "print start\njump other.in here\nprint never\n",
        **{"other.in": "print skipped\nlabel here\nprint landed\n"},
    )
    assert lines == ["start", "landed"]


def test_jump_to_missing_label_names_the_file(tmp_path):
    err = error_of(tmp_path, "jump SELF nowhere\nprint x\n")
    assert err.message == "Label wasn't found in input script"
    assert (err.file, err.line) == ("in.test", 1)


def test_include_recursion_is_an_error_not_a_crash(tmp_path):
    err = error_of(tmp_path, "include in.test\n")
    assert "nested" in err.message and err.file == "in.test"


def test_quit_stops_reading(tmp_path):
    lines, _ = run(tmp_path, "print a\ninclude q.in\nprint never\n", **{"q.in": "print b\nquit\nprint c\n"})
    assert lines == ["a", "b"]


def test_label_scan_skips_undefined_variables(tmp_path):
    lines, _ = run(tmp_path, "jump SELF end\nprint ${undefined}\nlabel end\nprint ok\n")
    assert lines == ["ok"]


# ---- output commands ------------------------------------------------------------------------
def test_print_keywords(tmp_path):
    text = (
        'print "one" file out.txt\nprint two append out.txt screen no\nprint three newline no\nprint four\n'
    )
    lines, _ = run(tmp_path, text)
    assert lines == ["one", "threefour"]
    assert (tmp_path / "out.txt").read_text() == "one\ntwo\n"


@pytest.mark.parametrize(
    "line, keyword",
    [("print a screen maybe", "screen"), ("print a file", "file"), ("print a bogus 1", "bogus")],
)
def test_print_errors_name_the_keyword(tmp_path, line, keyword):
    err = error_of(tmp_path, line + "\n")
    assert err.message.startswith("Illegal print command") and keyword in err.message


def test_log_and_log_append(tmp_path):
    run(tmp_path, "log a.log\nprint first\nlog a.log append\nprint second\nlog none\nprint third\n")
    # the log command itself is echoed to the log it closes, as in LIGGGHTS
    text = (tmp_path / "a.log").read_text()
    assert text == "print first\nfirst\nlog a.log append\nprint second\nsecond\nlog none\n"


def test_echo_modes_and_substitution_steps(tmp_path):
    lines, _ = run(tmp_path, "variable a string A\nprint ${a}$a\necho none\nprint quiet\n", echo=True)
    assert lines == [
        "variable a string A",
        "print ${a}$a",
        "print A$a",
        "print AA",
        "AA",
        "echo none",
        "quiet",
    ]


def test_shell_cd_mkdir_and_command(tmp_path):
    run(
        tmp_path,
        "shell mkdir d1 d2\nshell cd d1\nprint x file f.txt screen no\nshell cd ..\nshell touch made.txt\n",
    )
    assert (tmp_path / "d1" / "f.txt").exists() and (tmp_path / "d2").is_dir()
    assert (tmp_path / "made.txt").exists()


def test_clear_resets_the_simulation_but_keeps_variables(tmp_path):
    calls = []

    class Sim:
        def clear(self):
            calls.append("clear")

    deck = tmp_path / "in.c"
    deck.write_text("variable a string kept\nclear\nprint $a\n")
    out = io.StringIO()
    interp = Interpreter(sim=Sim(), screen=out)
    interp.run_file(str(deck))
    assert calls == ["clear"] and out.getvalue() == "kept\n"


# ---- dispatch -------------------------------------------------------------------------------
def test_every_language_command_is_registered():
    registry.load_all()
    for name in [
        "clear",
        "echo",
        "if",
        "include",
        "jump",
        "label",
        "log",
        "next",
        "partition",
        "print",
        "quit",
        "shell",
        "variable",
    ]:
        assert name in registry.COMMANDS


def test_handlers_receive_a_command_with_location(tmp_path, monkeypatch):
    registry.load_all()
    got = []
    monkeypatch.setitem(registry.COMMANDS, "probe_cmd", lambda ctx, cmd: got.append(cmd))
    run(tmp_path, "\n# c\nprobe_cmd 'a b' $(2*3)\n", name="in.p")
    (cmd,) = got
    assert (cmd.name, cmd.args, cmd.file, cmd.line) == ("probe_cmd", ("a b", "6"), "in.p", 3)


def test_errors_from_handlers_get_the_line(tmp_path, monkeypatch):
    registry.load_all()

    def bad(ctx, cmd):
        raise cmd.illegal("keyword 'foo' needs a value")

    monkeypatch.setitem(registry.COMMANDS, "probe_bad", bad)
    err = error_of(tmp_path, "print a\nprobe_bad foo\n")
    assert str(err) == "ERROR: Illegal probe_bad command: keyword 'foo' needs a value (in.test:2)"


def test_ctx_message_and_warning_go_to_screen_and_log(tmp_path):
    log = io.StringIO()
    screen = io.StringIO()
    interp = Interpreter(screen=screen, log=log)
    interp.message("hello")
    interp.warning("careful")
    assert screen.getvalue() == log.getvalue() == "hello\nWARNING: careful\n"
