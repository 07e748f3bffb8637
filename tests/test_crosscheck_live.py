"""``crosscheck`` against Debian's LIGGGHTS on a two-sphere Hertz collision.

The ``--pyliggghts liggghts`` runs put LIGGGHTS on both sides: they check the LIGGGHTS side, the
scratch copies and the comparison today.  The last two tests run the real pyliggghts engine; they
are expected to fail until the engine runs this deck.
"""

import json
import shutil
from pathlib import Path

import pytest

from pyliggghts.crosscheck.cli import main
from pyliggghts.crosscheck.readers import read_dump

pytestmark = pytest.mark.liggghts
if shutil.which("liggghts") is None:
    pytestmark = [pytest.mark.liggghts, pytest.mark.skip(reason="liggghts is not on PATH")]

DATA = Path(__file__).parent / "data" / "crosscheck"
DECK = str(DATA / "in.two_spheres")
DECK_E05 = str(DATA / "in.two_spheres_e05")
DUMP = "post/dump.two_spheres"


def run(tmp_path, *args):
    out = tmp_path / "cc"
    rc = main([*args, "--out", str(out)])
    doc = json.loads((out / "crosscheck.json").read_text())
    return rc, doc, out


def quantities(doc, passed=None):
    return {(q["file"], q["quantity"]) for q in doc["quantities"] if passed is None or q["passed"] == passed}


def test_liggghts_against_itself_is_identical(tmp_path):
    rc, doc, out = run(tmp_path, DECK, "--pyliggghts", "liggghts")
    assert rc == 0
    assert doc["passed"] and not doc["issues"]
    assert {(DUMP, q) for q in ("x", "v", "omega", "f", "radius")} <= quantities(doc)
    assert {("thermo", "KinEng"), ("thermo", "Atoms")} <= quantities(doc)
    for q in doc["quantities"]:
        assert q["max_abs"] == 0.0, q["quantity"]
    # the deck really ran: 31 snapshots, the spheres spin after the oblique contact
    frames = read_dump(out / "liggghts" / DUMP)
    assert [f.step for f in frames] == list(range(0, 3001, 100))
    omegaz = frames[-1].data[:, frames[-1].columns.index("omegaz")]
    assert abs(omegaz).min() > 1.0
    assert (out / "crosscheck.png").exists()


def test_changed_restitution_fails_in_velocity_and_position(tmp_path, capsys):
    rc, doc, _ = run(tmp_path, DECK, "--pyliggghts", "liggghts", "--liggghts-deck", DECK_E05)
    assert rc == 1
    failing = quantities(doc, passed=False)
    assert {(DUMP, "x"), (DUMP, "v"), ("thermo", "KinEng")} <= failing
    assert not {(DUMP, "radius"), (DUMP, "type"), ("thermo", "Atoms")} & failing
    v = next(q for q in doc["quantities"] if (q["file"], q["quantity"]) == (DUMP, "v"))
    # nothing differs before the spheres touch (step ~1340); the restitution acts during contact
    first_diff = next(s for s, d in zip(v["steps"], v["max_abs_per_step"], strict=True) if d > 0)
    assert 1300 <= first_diff <= 1500
    assert v["max_abs"] > 0.05  # m/s: the rebound speed changes a lot
    out = capsys.readouterr().out
    assert any(ln.startswith("v ") and "FAIL" in ln for ln in out.splitlines())


def test_var_reaches_both_engines(tmp_path):
    # -var e 0.5 overrides 'variable e index 0.9' in the tested deck: it then equals the e05 deck
    rc, doc, _ = run(
        tmp_path, DECK, "-var", "e", "0.5", "--pyliggghts", "liggghts", "--liggghts-deck", DECK_E05
    )
    assert rc == 0, doc


def test_until_stops_both_engines(tmp_path, capsys):
    rc, doc, out = run(tmp_path, DECK, "--until", "1000", "--pyliggghts", "liggghts")
    assert rc == 0
    assert "--until 1000: truncated 'run 3000' at in.two_spheres:40 to 'run 1000'" in capsys.readouterr().out
    for side in ("liggghts", "pyliggghts"):
        assert read_dump(out / side / DUMP)[-1].step == 1000


def test_pyliggghts_matches_liggghts(tmp_path):
    rc, doc, _ = run(tmp_path, DECK)
    assert rc == 0, [q["quantity"] for q in doc["quantities"] if not q["passed"]] or doc.get("error")


def test_pyliggghts_against_changed_restitution_fails_in_v_and_x(tmp_path):
    rc, doc, _ = run(tmp_path, DECK, "--liggghts-deck", DECK_E05)
    assert rc == 1, doc.get("error")
    assert {(DUMP, "x"), (DUMP, "v")} <= quantities(doc, passed=False)
