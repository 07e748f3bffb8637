"""Keywords of fix multicontact/halfspace: values, defaults, LIGGGHTS' error wording."""

import shutil
import subprocess
from types import SimpleNamespace

import pytest

from pyliggghts.deck.command import Command
from pyliggghts.engine.simulation import Simulation
from pyliggghts.errors import DeckError
from pyliggghts.registry import lookup_style
from pyliggghts.styles.fix_multicontact_halfspace import FixMultiContactHalfSpace
from pyliggghts.styles.fix_property_global import FixPropertyGlobal

PREFIX = "Fix multicontact/halfspace (id mc): "


def make(*words, line=7):
    sim = Simulation()
    cmd = Command("fix", ("mc", "all", "multicontact/halfspace", *words), "in.test", line)
    return FixMultiContactHalfSpace(sim, cmd)


def error_of(*words):
    with pytest.raises(DeckError) as info:
        make(*words)
    return info.value


def test_registered_under_its_liggghts_name():
    cmd = Command("fix", ("mc", "all", "multicontact/halfspace"))
    assert lookup_style("fix", "multicontact/halfspace", cmd) is FixMultiContactHalfSpace


def test_defaults_are_liggghts_3_8():
    fix = make()
    assert fix.gamma == 1.125
    assert fix.cutoff is None
    assert fix.mpr == 1.0
    assert fix.standard


def test_all_keywords_in_any_order():
    fix = make("geometric_prefactor", "0.96", "contact_property_cutOff", "0.025",
               "max_penetration_ratio", "0.1")
    assert (fix.gamma, fix.cutoff, fix.mpr) == (0.96, 0.025, 0.1)
    assert not fix.standard
    fix = make("max_penetration_ratio", "0.1", "contact_property_cutOff", "0.025",
               "geometric_prefactor", "1.8")
    assert (fix.gamma, fix.cutoff, fix.mpr) == (1.8, 0.025, 0.1)
    # a repeated keyword keeps its last value
    assert make("geometric_prefactor", "2", "geometric_prefactor", "1e-1").gamma == 0.1
    # the limits of max_penetration_ratio are allowed
    assert make("max_penetration_ratio", "0").mpr == 0.0
    assert make("max_penetration_ratio", "1").mpr == 1.0
    assert make("contact_property_cutOff", "1e-3").standard is False


@pytest.mark.parametrize("words, message", [
    (("geometric_prefactor",), PREFIX + "not enough arguments for keyword 'geometric_prefactor'"),
    (("geometric_prefactor", "0"), PREFIX + "geometric_prefactor > 0 required"),
    (("geometric_prefactor", "-1"), PREFIX + "geometric_prefactor > 0 required"),
    (("foo", "1"), PREFIX + "unknown keyword or wrong keyword order: foo"),
    (("geometric_prefactor", "1", "1.2"), PREFIX + "unknown keyword or wrong keyword order: 1.2"),
    (("geometric_prefactor", "abc"), "Expected floating point parameter in input script or data file"),
    (("geometric_prefactor", "1e0x"), "Expected floating point parameter in input script or data file"),
    (("contact_property_cutOff",), PREFIX + "not enough arguments for keyword 'contact_property_cutOff'"),
    (("contact_property_cutOff", "0"), PREFIX + "contact_property_cutOff > 0 required"),
    (("contact_property_cutOff", "-0.01"), PREFIX + "contact_property_cutOff > 0 required"),
    (("max_penetration_ratio",), PREFIX + "not enough arguments for keyword 'max_penetration_ratio'"),
    (("max_penetration_ratio", "-0.1"), PREFIX + "0 <= max_penetration_ratio <= 1 required"),
    (("max_penetration_ratio", "1.01"), PREFIX + "0 <= max_penetration_ratio <= 1 required"),
    (("max_penetration_ratio", "x"), "Expected floating point parameter in input script or data file"),
])
def test_errors(words, message):
    err = error_of(*words)
    assert err.message == message
    assert str(err) == f"ERROR: {message} (in.test:7)"


def test_numbers_are_read_like_liggghts():
    # LIGGGHTS checks the characters, then reads the longest number at the front (atof)
    assert make("geometric_prefactor", "1.5.3").gamma == 1.5
    assert make("geometric_prefactor", "+2e0").gamma == 2.0
    err = error_of("geometric_prefactor", "e")  # atof("e") is 0
    assert err.message == PREFIX + "geometric_prefactor > 0 required"


# ---- checks at init(): they need the pair style, walls and materials ------------------------------

def gran_pair(surface):
    return SimpleNamespace(style_name="gran", model=SimpleNamespace(surface=surface))


def with_materials(sim, youngs="5e6", poisson="0.45"):
    sim.ntypes = 1
    for ident, name, value in (("m1", "youngsModulus", youngs), ("m2", "poissonsRatio", poisson)):
        if value is not None:
            cmd = Command("fix", (ident, "all", "property/global", name, "peratomtype", value), "in.test", 3)
            sim.fixes.append(FixPropertyGlobal(sim, cmd))


def init_error(fix):
    with pytest.raises(DeckError) as info:
        fix.init()
    return info.value


def test_init_requires_a_granular_pair_style():
    fix = make()
    err = init_error(fix)
    assert str(err) == f"ERROR: {PREFIX}Please use a granular pair style before using this fix (in.test:7)"


def test_init_requires_surface_multicontact_on_pair_and_walls():
    fix = make()
    fix.sim.pair = gran_pair("default")
    assert init_error(fix).message == PREFIX + "Surface model is not multicontact"
    fix.sim.pair = gran_pair("multicontact")
    fix.sim.fixes.append(SimpleNamespace(style_name="wall/gran", id="w",
                                         model=SimpleNamespace(surface="default")))
    assert init_error(fix).message == PREFIX + "Surface model of wall is not multicontact"


def test_init_reads_the_material_of_each_type():
    fix = make()
    fix.sim.pair = gran_pair("multicontact")
    with_materials(fix.sim, poisson=None)
    err = init_error(fix)
    assert str(err) == ("ERROR: Could not locate a fix/property storing value(s) for poissonsRatio as "
                        "requested by multicontact/halfspace. (in.test:7)")
    fix = make()
    fix.sim.pair = gran_pair("multicontact")
    fix.sim.fixes.append(SimpleNamespace(style_name="wall/gran", id="w",
                                         model=SimpleNamespace(surface="multicontact")))
    with_materials(fix.sim)
    fix.init()
    assert fix.youngs[1] == 5e6 and fix.poisson[1] == 0.45


# ---- the same mistakes through Debian's LIGGGHTS ---------------------------------------------------

DECK = """atom_style sphere
region b block 0 1 0 1 0 1
create_box 1 b
fix mc all multicontact/halfspace {}
"""


@pytest.mark.liggghts
@pytest.mark.skipif(shutil.which("liggghts") is None, reason="needs Debian's liggghts")
@pytest.mark.parametrize("words", [
    ("geometric_prefactor",), ("geometric_prefactor", "0"), ("foo", "1"), ("geometric_prefactor", "abc"),
])
def test_wording_matches_liggghts(tmp_path, words):
    deck = tmp_path / "in.deck"
    deck.write_text(DECK.format(" ".join(words)))
    run = subprocess.run(["liggghts", "-in", str(deck), "-log", "none", "-echo", "none"], cwd=tmp_path,
                         capture_output=True, text=True, errors="replace", timeout=60)
    lines = [ln for ln in (run.stdout + run.stderr).splitlines() if ln.startswith("ERROR: ")]
    assert lines, run.stdout + run.stderr
    theirs = lines[0][len("ERROR: "):].rsplit(" (", 1)[0]
    assert theirs == error_of(*words).message
