"""Reading logical lines, stripping comments, substituting and splitting words."""

import pytest

from pyliggghts.deck.lines import Source, split_words, strip_comment
from pyliggghts.deck.substitute import format_immediate, substitute
from pyliggghts.errors import DeckError


def logical(text):
    src = Source("in.t", text)
    out = []
    while (got := src.next_logical()) is not None:
        out.append(got)
    return out


def test_continuation_joins_lines_and_keeps_the_first_line_number():
    assert logical("a &\n  b &\nc\nd\n") == [("a   b c", 1), ("d", 4)]


def test_trailing_whitespace_is_dropped_and_crlf_is_accepted():
    assert logical("print x   \r\nnext &  \r\n y\r\n") == [("print x", 1), ("next  y", 2)]


def test_ampersand_on_the_last_line_is_an_error():
    with pytest.raises(DeckError) as info:
        logical("print a\nprint b &\n")
    assert (info.value.file, info.value.line) == ("in.t", 2)


def test_triple_quotes_span_lines():
    assert logical('print """one\ntwo"""\nnext\n') == [('print """one\ntwo"""', 1), ("next", 3)]


@pytest.mark.parametrize(
    "line, stripped",
    [
        ("print a # comment", "print a "),
        ('print "a # b" # c', 'print "a # b" '),
        ("print 'a # b' # c", "print 'a # b' "),
        ('print """a # b""" # c', 'print """a # b""" '),
        ("a#b", "a"),
        ('print "open # not a comment', 'print "open # not a comment'),
        ("# only", ""),
    ],
)
def test_comments(line, stripped):
    assert strip_comment(line) == stripped


@pytest.mark.parametrize(
    "line, words",
    [
        ("  fix 1 all   nve/sphere ", ["fix", "1", "all", "nve/sphere"]),
        ("print \"a b\" 'c d'", ["print", "a b", "c d"]),
        ('print """say "hi" and \'bye\'"""', ["print", "say \"hi\" and 'bye'"]),
        ('print a"b c"', ["print", 'a"b', 'c"']),  # a quote inside a word is text
        ('print ""', ["print", ""]),
        ("", []),
        ("   \t ", []),
        ("a\tb\fc", ["a", "b", "c"]),
    ],
)
def test_words(line, words):
    assert split_words(line) == words


@pytest.mark.parametrize(
    "line, message",
    [
        ('print "open', "Unbalanced quotes in input line"),
        ("print 'open", "Unbalanced quotes in input line"),
        ('print """open', "Unbalanced quotes in input line"),
        ('print "a"b', "Input line quote not followed by whitespace"),
        ("print 'a'\"b\"", "Input line quote not followed by whitespace"),
    ],
)
def test_word_errors(line, message):
    with pytest.raises(DeckError, match=message):
        split_words(line)


class Table:
    def __init__(self, **values):
        self.values = values

    def retrieve(self, name):
        return self.values.get(name)

    def evaluate(self, formula):
        return {"1+1": 2.0, "1/3": 1 / 3, "v_x": 2.5}[formula.strip()]


@pytest.mark.parametrize(
    "line, expanded",
    [
        ("print $a", "print A"),
        ("print ${abc}x", "print ABCx"),
        ("print $(1+1)", "print 2"),
        ("print $(1/3)", "print 0.33333333333333331483"),
        ("print $(1/3:%.3f)", "print 0.333"),
        ("print $(v_x:%10.4e)", "print 2.5000e+00"),
        ('print "$a"', 'print "$a"'),  # quotes suppress expansion
        ("print '${abc}' $a", "print '${abc}' A"),
        ('print """$a""" $a', 'print """$a""" A'),
        ("print ${ref}", "print $a"),  # the inserted text is not scanned again
        ("no dollars", "no dollars"),
    ],
)
def test_substitution(line, expanded):
    table = Table(a="A", abc="ABC", ref="$a")
    assert substitute(line, table) == expanded


def test_substitution_reports_each_step():
    steps = []
    substitute("v ${a} $a", Table(a="1"), steps.append)
    assert steps == ["v 1 $a", "v 1 1"]


@pytest.mark.parametrize(
    "line, message",
    [
        ("print ${nope}", "Substitution for illegal variable nope"),
        ("print ${}", "Substitution for illegal variable"),
        ("print $", "Substitution for illegal variable"),
        ("print ${open", "Invalid variable name"),
        ("print $(1+1", "Invalid immediate variable"),
    ],
)
def test_substitution_errors(line, message):
    with pytest.raises(DeckError, match=message.replace("$", r"\$")):
        substitute(line, Table())


def test_immediate_format_must_be_a_float_conversion():
    assert format_immediate(1 / 3) == "0.33333333333333331483"
    with pytest.raises(DeckError, match="Incorrect conversion in format string"):
        format_immediate(1.0, "%d")
