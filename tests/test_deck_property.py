"""Property: any deck, valid or mangled, either runs or stops with a DeckError that has a place.

Thousands of decks are built from deck fragments, then mutated character by character.  The
commands that reach outside the front end are replaced: shell does nothing and every other
command name is a stub, so what is tested is reading, substitution, splitting, variables,
formulas and flow control.  A deck that loops forever is cut off after a budget of lines.
"""

import io
import os
import tempfile
from unittest import mock

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pyliggghts import registry
from pyliggghts.deck.interpreter import Interpreter
from pyliggghts.errors import DeckError

FRAGMENTS = [
    "variable a index 1 2 3",
    "variable b loop 3",
    "variable b loop 2 5 pad",
    "variable c equal 2*v_x+1",
    "variable x equal 0.5",
    "variable s string hello",
    "variable s delete",
    "variable f file vals.txt",
    "variable g getenv HOME",
    "variable fm format x %.3f",
    "variable e equal v_e+1",
    'print "a=$a b=${b} c=$(v_x*2)"',
    "print ${s} screen no",
    "print 'x' file out.txt",
    "print y append out.txt",
    "print $(sqrt(v_x)) $(random(0,1,15485863)) ${fm}",
    "next a",
    "next b",
    "next f",
    "jump SELF",
    "jump SELF top",
    "jump inc.b here",
    "label top",
    "label here",
    "include inc.a",
    "include in.deck",
    'if "${a} > 1" then "print big" elif "$b == 2" "next b" else "print small"',
    'if "$(v_x) < 1" then "jump SELF top"',
    "echo both",
    "echo none",
    "log run.log append",
    "log none",
    "shell mkdir d",
    "quit",
    "clear",
    "partition yes 1 print p",
    "fix 1 all nve/sphere",
    "run 100",
    "# comment $x",
    "print a &",
    '"""',
    "print $(1/0)",
    "print ${undefined}",
    "",
]
MUTATION_CHARS = "$&#\"'(){}[]\\ \t\n!=<>|^%*+-_.,:0123456789abcxyzvf\x00é"


class Budget(Exception):
    pass


class BoundedInterpreter(Interpreter):
    LIMIT = 400

    def execute_line(self, text, file="<input>", line=0):
        self.executed = getattr(self, "executed", 0) + 1
        if self.executed > self.LIMIT:
            raise Budget()
        super().execute_line(text, file, line)


class NullSim:
    def clear(self):
        pass

    def thermo_keyword(self, name):
        raise DeckError(f"Invalid thermo keyword in variable formula: {name}")

    def reference(self, prefix, ident, index):
        raise DeckError("Invalid compute ID in variable formula")

    def group_function(self, name, args):
        raise DeckError("Invalid group function in variable formula")


def _stub(ctx, cmd):
    pass


@st.composite
def decks(draw):
    lines = draw(st.lists(st.sampled_from(FRAGMENTS), min_size=0, max_size=12))
    text = "\n".join(lines) + draw(st.sampled_from(["\n", ""]))
    for _ in range(draw(st.integers(0, 6))):
        if not text:
            break
        i = draw(st.integers(0, len(text) - 1))
        kind = draw(st.integers(0, 2))
        ch = draw(st.sampled_from(MUTATION_CHARS))
        if kind == 0:
            text = text[:i] + ch + text[i:]
        elif kind == 1:
            text = text[:i] + text[i + 1 :]
        else:
            text = text[:i] + ch + text[i + 1 :]
    return text


def run_front_end(text):
    registry.load_all()
    language = {n: registry.COMMANDS[n] for n in registry.COMMANDS if n in _LANGUAGE}
    table = {"shell": _stub, **{n: h for n, h in language.items() if n != "shell"}}
    cwd = os.getcwd()
    with tempfile.TemporaryDirectory() as tmp, mock.patch.dict(registry.COMMANDS, clear=True):
        registry.COMMANDS.update(table)
        # every other command the fragments name is accepted by a stub
        for name in ("fix", "run"):
            registry.COMMANDS[name] = _stub
        os.chdir(tmp)
        try:
            with open("in.deck", "w", encoding="utf-8", errors="surrogateescape") as fh:
                fh.write(text)
            with open("inc.a", "w") as fh:
                fh.write("print in-a\nvariable ia string 1\n")
            with open("inc.b", "w") as fh:
                fh.write("print skipped\nlabel here\nprint landed\n")
            with open("vals.txt", "w") as fh:
                fh.write("1\n2\n")
            interp = BoundedInterpreter(sim=NullSim(), screen=io.StringIO(), log=None)
            try:
                interp.run_file("in.deck")
            except Budget:
                return "budget"
            except DeckError as err:
                return err
            finally:
                interp.close()
            return "ok"
        finally:
            os.chdir(cwd)


_LANGUAGE = {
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
}


def check(outcome):
    if isinstance(outcome, DeckError):
        assert isinstance(outcome.file, str) and outcome.file, outcome
        assert isinstance(outcome.line, int) and outcome.line >= 1, outcome
        assert str(outcome).startswith("ERROR: ")
    else:
        assert outcome in ("ok", "budget")


@settings(max_examples=2000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(decks())
def test_mutated_decks_succeed_or_fail_with_a_located_deck_error(text):
    check(run_front_end(text))


@settings(max_examples=1000, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.text(alphabet=st.characters(codec="utf-8", exclude_categories=["Cs"]), max_size=200))
def test_random_text_succeeds_or_fails_with_a_located_deck_error(text):
    check(run_front_end(text))


def test_the_property_sees_both_outcomes():
    # the property would be empty if every deck failed the same way: check both kinds occur
    assert run_front_end("variable a index 1 2\nprint $a\nnext a\njump SELF\n") == "ok"
    err = run_front_end("print ok\nprint ${nope}\n")
    assert isinstance(err, DeckError) and (err.file, err.line) == ("in.deck", 2)
