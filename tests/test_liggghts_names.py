"""A real LIGGGHTS command or style that pyliggghts lacks is named as one; a misspelt name keeps
LIGGGHTS' wording and gets the nearest known name."""

import shutil
import subprocess

import pytest

from pyliggghts import registry
from pyliggghts.errors import DeckError

BOX = "region b block 0 1 0 1 0 1\ncreate_box 1 b\n"


@pytest.mark.parametrize(
    "line, message",
    [
        ("fix a all lineforce 1 0 0", "fix style lineforce is a LIGGGHTS style that pyliggghts does not "
                                      "support yet"),
        ("fix a all nve/sphre", 'Invalid fix style: "nve/sphre" (did you mean nve/sphere?)'),
        ("fix a all frobnicate", 'Invalid fix style: "frobnicate"'),
        ("displace_atoms all move 0 0 0", "displace_atoms is a LIGGGHTS command that pyliggghts does not support yet"),
        ("region r wedge z 0 0 1 0 1", "region style wedge is a LIGGGHTS style that pyliggghts does "
                                          "not support yet"),
        ("region r blok 0 1 0 1 0 1", "Invalid region style: blok (did you mean block?)"),
        ("compute c all ke/atom", "compute style ke/atom is a LIGGGHTS style that pyliggghts does not support yet"),
        ("compute c all kee", "Invalid compute style: kee (did you mean ke?)"),
        ("dump d all xyz 1 f.xyz", "dump style xyz is a LIGGGHTS style that pyliggghts does not support yet"),
        ("pair_style soft 1.0", "pair style soft is a LIGGGHTS style that pyliggghts does not support yet"),
        ("pair_style gran/hertz/history", "Invalid pair style: gran/hertz/history"),
    ],
)
def test_style_and_command_messages(run_text, tmp_path, line, message):
    with pytest.raises(DeckError) as info:
        run_text(BOX + line + "\n")
    assert str(info.value) == f"ERROR: {message} ({tmp_path / 'in.deck'}:3)"


@pytest.mark.parametrize(
    "line, message",
    [
        ("atom_style atomic", "atom style atomic is a LIGGGHTS style that pyliggghts does not support yet"),
        ("atom_style spere", "Invalid atom style: spere (did you mean sphere?)"),
    ],
)
def test_atom_style_messages(run_text, tmp_path, line, message):
    with pytest.raises(DeckError) as info:
        run_text(line + "\n")
    assert str(info.value) == f"ERROR: {message} ({tmp_path / 'in.deck'}:1)"


def test_misspelt_command_keeps_liggghts_wording(run_text, tmp_path):
    with pytest.raises(DeckError) as info:
        run_text("velocityy all set 0 0 0\n")
    assert str(info.value) == f"ERROR: Unknown command: velocityy all set 0 0 0 ({tmp_path / 'in.deck'}:1)"


def test_every_registered_name_is_a_liggghts_name():
    """pyliggghts' commands and styles are LIGGGHTS' own names (the list is the real one)."""
    registry.load_all()
    # LIGGGHTS has them (its input.cpp reads them), outside the manual's table
    extra = {"hard_particles", "soft_particles", "comm_modify", "package"}
    assert set(registry.COMMANDS) - registry.liggghts_names("command") <= extra
    for category in ("fix", "compute", "dump", "pair"):
        assert set(registry.STYLES[category]) - registry.liggghts_names(category) <= {"mesh/surface/stress"}


@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
def test_names_match_liggghts_help():
    """The committed list holds every style ``liggghts -h`` lists."""
    text = subprocess.run(["liggghts", "-h"], capture_output=True, text=True).stdout
    fixes = text.split("* Fix styles", 1)[1].split("* Compute styles", 1)[0].split()
    assert set(fixes) == registry.liggghts_names("fix")
