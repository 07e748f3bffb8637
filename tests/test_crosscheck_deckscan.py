"""The static deck reading behind ``crosscheck --until`` and the scratch copies."""

import pytest

from pyliggghts.crosscheck.deckscan import (
    ScanError,
    Scope,
    apply_until,
    evaluate,
    logical_lines,
    output_patterns,
    split_words,
)

DECK = """\
variable dt equal 0.00001
timestep ${dt}
variable ts_move equal 30000
variable half equal ${ts_move}/2
run 1
dump dmp all custom/vtk 100 post/out*.vtk id x y z
run ${ts_move} upto   # to the first plateau
unfix piston_move
run $(v_half*2)
run 30000 &
  pre no post no
run 30000 every 1000 "print 'step $s'"
write_data final.data
"""


def test_logical_lines_join_continuations_and_strip_comments():
    lines = logical_lines('a 1 & \n  b 2 # comment\nprint "x # not a comment" # yes\n')
    assert [ln.text.split() for ln in lines[:2]] == [
        ["a", "1", "b", "2"],
        ["print", '"x', "#", "not", "a", 'comment"'],
    ]
    assert (lines[0].first, lines[0].last) == (0, 1)
    assert split_words('print "x # y" z') == ["print", "x # y", "z"]


def test_formulas():
    assert evaluate("2^3^2") == 512
    assert evaluate("-2^2") == -4
    assert evaluate("(0.1376-0.1676)/(30000*1e-5)") == pytest.approx(-0.1)
    assert evaluate("sqrt(16)+ln(1)+floor(2.7)+max(1,3)") == 9
    assert evaluate("1 < 2 && 3 >= 3") == 1
    with pytest.raises(ScanError):
        evaluate("count(all)")
    with pytest.raises(ScanError):
        evaluate("c_1 * 2")


def test_substitution_follows_liggghts():
    scope = Scope.from_vars([("n", "7")])
    scope.define(["n", "index", "99"])  # -var wins over a later index definition
    scope.define(["a", "equal", "${n}*2"])  # stored text; ${n} is substituted by the caller
    scope.define(["b", "equal", "v_n*3"])
    scope.define(["s", "string", "hello"])
    assert scope.substitute("run ${n} $s") == "run 7 hello"
    assert scope.substitute("x ${b} $(v_b+1)") == "x 21 22"
    # no substitution inside quotes (LIGGGHTS 3.8)
    assert scope.substitute('print "${n}"') == 'print "${n}"'
    with pytest.raises(ScanError):
        scope.substitute("run ${undefined}")


def _until(tmp_path, text, until, vars_=(), name="in.deck"):
    deck = tmp_path / name
    deck.write_text(text)
    result = apply_until(deck, until, vars_)
    return result, result.files.get(deck.resolve(), text).split("\n")


def test_until_truncates_upto_run_and_drops_later_runs(tmp_path):
    result, lines = _until(tmp_path, DECK, 5000)
    assert lines[4] == "run 1"
    assert lines[6] == "run 5000 upto"  # the comment goes with the rewritten command
    assert lines[8].startswith("# run dropped") and "run $(v_half*2)" in lines[8]
    assert lines[9].startswith("# run dropped") and lines[10] == ""  # continuation line emptied
    assert lines[11].startswith("# run dropped")
    assert lines[12] == "write_data final.data"  # other commands stay
    assert len(lines) == len(DECK.split("\n"))  # line numbers are kept
    s = result.summary()
    assert "truncated 'run ${ts_move} upto' (= 'run 30000 upto') at in.deck:7 to 'run 5000 upto'" in s
    assert "dropped 3 later runs" in s
    assert result.final_step == 5000


def test_until_inside_a_relative_run_keeps_its_keywords(tmp_path):
    result, lines = _until(tmp_path, DECK, 75000)
    # steps: 1, then upto 30000, then 30000 more (60000), then 30000 with pre/post -> cut at 75000
    assert lines[6].startswith("run ${ts_move} upto")
    assert lines[8] == "run $(v_half*2)"
    assert lines[9] == "run 15000 pre no post no" and lines[10] == ""
    assert lines[11].startswith("# run dropped")
    assert "dropped 1 later run" in result.summary()


def test_until_every_keyword_and_var_values(tmp_path):
    text = "variable n index 100\nrun ${n} every 10 \"print 'hi'\"\nrun 50\n"
    result, lines = _until(tmp_path, text, 120, vars_=[("n", "200")])
    assert lines[1] == "run 120 every 10 \"print 'hi'\""
    assert lines[2].startswith("# run dropped")
    result, lines = _until(tmp_path, text, 120)  # without -var: n = 100, then 20 of the second run
    assert lines[1].startswith("run ${n} every") and lines[2] == "run 20"


def test_until_beyond_the_end_changes_nothing(tmp_path):
    result, _ = _until(tmp_path, "run 100\nrun 200\n", 1000)
    assert result.files == {}
    assert "ends at step 300" in result.summary() and "nothing changed" in result.summary()


def test_until_follows_reset_timestep_and_includes(tmp_path):
    (tmp_path / "part.in").write_text("run 500\nrun 500\n")
    result, lines = _until(tmp_path, "reset_timestep 1000\ninclude part.in\nrun 10\n", 1200)
    part = result.files[(tmp_path / "part.in").resolve()].split("\n")
    assert part[0] == "run 200" and part[1].startswith("# run dropped")
    assert lines[2].startswith("# run dropped")
    assert "part.in:1" in result.summary()


@pytest.mark.parametrize(
    "text, what",
    [
        ("label loop\nrun 100\nnext a\njump SELF loop\n", "next"),
        ("label loop\nrun 100\njump SELF loop\n", "jump"),
        ("read_restart x.restart\nrun 100\n", "read_restart"),
        ('if "${a} > 1" then "run 100"\nrun 10\n', "if"),
        ("variable n atom x\nrun ${n}\n", "n"),
    ],
)
def test_until_refuses_what_it_cannot_know(tmp_path, text, what):
    deck = tmp_path / "in.deck"
    deck.write_text("variable a equal 2\n" + text)
    with pytest.raises(ScanError, match=what):
        apply_until(deck, 50)


def test_output_patterns(tmp_path):
    deck = tmp_path / "in.deck"
    deck.write_text(
        DECK
        + "fix f all ave/time 1 100 100 c_1 file post/force_${dt}.txt\n"
        + 'print "hello" append post/p.txt screen no\n'
        + "read_data data/input.data\n"
    )
    patterns, inputs = output_patterns(deck)
    assert "post/out*.vtk" in patterns
    assert "post/force_1e-05.txt" in patterns
    assert "post/p.txt" in patterns and "final.data" in patterns
    assert "data/input.data" in inputs
