"""The table of contact sub-models drives the parser, the material mixing, the kernels' dispatch
and the sizes (pyliggghts/engine/models/table.py)."""

import numpy as np
import pytest
from test_engine_contacts import data_file

from pyliggghts import registry
from pyliggghts.engine.models import table
from pyliggghts.engine.models.entry import KEYWORD, SLOTS, SubModel
from pyliggghts.engine.models.granular_args import INVALID
from pyliggghts.engine.models.granular_model import (
    NORMAL,
    TANGENTIAL,
    check_law,
    contact_law,
    resolve_contact,
)
from pyliggghts.engine.models.normal_hertz import hertz
from pyliggghts.engine.models.normal_hooke import hooke
from pyliggghts.errors import DeckError

HEAD = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region reg block -0.1 0.1 -0.1 0.1 -0.1 0.1 units box
create_box 2 reg
"""
# the line of the deck's first command after HEAD
LINE = HEAD.count("\n") + 1
MATERIALS = """fix m1 all property/global youngsModulus peratomtype 5e6 5e6
fix m2 all property/global poissonsRatio peratomtype 0.45 0.45
fix m3 all property/global coefficientRestitution peratomtypepair 2 0.9 0.9 0.9 0.9
fix m4 all property/global coefficientFriction peratomtypepair 2 0.5 0.5 0.5 0.5
fix m5 all property/global characteristicVelocity scalar 2.0
"""
PAIR = "pair_style gran model hertz tangential history"
WALL_KEYWORDS = "primitive type 1 zplane 0.0"


def words_for(e):
    """The model words that choose entry ``e`` (the other slots at a supported choice)."""
    names = {"normal": "hertz", "tangential": "history"}
    names[e.slot] = e.name
    return " ".join(f"{KEYWORD[slot]} {names[slot]}" for slot in SLOTS if slot in names)


def parse_error(run_text, tmp_path, line):
    with pytest.raises(DeckError) as info:
        run_text(HEAD + line + "\n")
    return str(info.value)


def pair_line(words, settings=""):
    return f"pair_style gran {words} {settings}".rstrip()


def wall_line(words, settings=""):
    return f"fix w all wall/gran {words} {WALL_KEYWORDS} {settings}".rstrip()


def styles(run_text, pair, wall=""):
    interp = run_text(HEAD + pair + "\n" + wall + "\n")
    return interp.sim.pair, (interp.sim.find_fix("w") if wall else None)


# ---- the table itself ------------------------------------------------------------------------------

def test_every_slot_has_codes_zero_to_n_and_the_sizes_follow_the_table():
    for k, slot in enumerate(SLOTS):
        entries = table.BY_SLOT[slot].values()
        assert sorted(e.code for e in entries) == list(range(len(entries))) == list(range(table.N_CODES[k]))
    assert table.N_FLAGS == len(SLOTS) + len(table.SETTINGS)
    assert set(table.SETTING_FLAG.values()) == set(range(len(SLOTS), table.N_FLAGS))
    assert table.N_MAT == len(table.MIXED)


def test_every_entry_is_a_liggghts_sub_model():
    for e in table.ENTRIES:
        assert e.name in registry.liggghts_names(e.keyword), e


def pressed_on_a_wall(normal, tangential, vt=0.0):
    """resolve_contact of a sphere pressed on a wall (and sliding along x at ``vt``)."""
    mat = np.zeros((table.N_MAT, 2, 2))
    mat[:, 1, 1] = [MIXED_VALUES[name] for name in table.MIXED]
    flags = np.zeros(table.N_FLAGS, np.int64)
    flags[NORMAL] = normal
    flags[TANGENTIAL] = tangential
    flags[table.SETTING_FLAG["tangential_damping"]] = 1  # LIGGGHTS' default
    check_law(flags)
    law = contact_law(flags, mat, 1, 1)
    radi, deltan = 0.01, 1e-5
    r = radi - deltan
    return resolve_contact(law, CHAR_VEL, radi, 0.0, deltan, deltan, r, 1.0 / r, 0.0, 0.0, r, vt, 0.0, VN, 0.0,
                           0.0, 0.0, 0.0, 0.0, 0.0, MEFF, 0.0, 0.0, 0.0, 1e-6, True, True)


MIXED_VALUES = {"Yeff": 3e6, "Geff": 1e6, "betaeff": -0.2, "coeffFrict": 0.5, "coeffRestLog": -0.1}
CHAR_VEL, VN, MEFF = 2.0, -0.1, 1e-3
# each normal kernel's arguments for that contact (a new normal entry needs its line here)
NORMAL_ARGS = {"hertz": (3e6, 1e6, -0.2, 0.01, MEFF, 1e-5, VN, True),
               "hooke": (3e6, -0.1, CHAR_VEL, 0.01, MEFF, 1e-5, VN, True, False)}


@pytest.mark.parametrize("name", sorted(table.BY_SLOT["normal"]))
def test_every_normal_entry_is_dispatched_to_its_own_kernel(name):
    e = table.entry("normal", name)
    assert e.kernel in (hertz, hooke)
    got = pressed_on_a_wall(e.code, table.entry("tangential", "off").code)
    assert got[9] == e.kernel(*NORMAL_ARGS[name])[0] > 0.0  # Fn
    assert got[2] == got[9] and got[0] == got[1] == 0.0  # along the wall's normal only


@pytest.mark.parametrize("name", sorted(table.BY_SLOT["tangential"]))
def test_every_tangential_entry_is_dispatched(name):
    e = table.entry("tangential", name)
    got = pressed_on_a_wall(table.entry("normal", "hertz").code, e.code, vt=0.05)
    assert np.all(np.isfinite(got))
    # sliding along x: a tangential model resists it, ``off`` does not
    assert (got[0] < 0.0) == (name != "off") and (got[0] == 0.0) == (name == "off")
    assert (got[10] != 0.0) == (e.history > 0)  # only a model with history keeps a shear


def test_check_law_accepts_every_entry_and_refuses_other_codes():
    for e in table.ENTRIES:
        flags = np.zeros(table.N_FLAGS, np.int64)
        flags[table.SLOT_FLAG[e.slot]] = e.code
        check_law(flags)
    for k, slot in enumerate(SLOTS):
        for code in (-1, table.N_CODES[k]):
            flags = np.zeros(table.N_FLAGS, np.int64)
            flags[table.SLOT_FLAG[slot]] = code
            with pytest.raises(ValueError, match="unknown contact sub-model code"):
                check_law(flags)
    with pytest.raises(ValueError, match="wrong length"):
        check_law(np.zeros(5, np.int64))


# ---- the parser ------------------------------------------------------------------------------------

@pytest.mark.parametrize("e", table.ENTRIES, ids=lambda e: f"{e.keyword} {e.name}")
def test_each_entry_is_accepted_by_the_pair_style_and_the_wall(run_text, e):
    pair, wall = styles(run_text, pair_line(words_for(e)), wall_line(words_for(e)))
    for style in (pair, wall):
        assert style.model.entries[e.slot] is e
        assert style.model.flags()[table.SLOT_FLAG[e.slot]] == e.code


@pytest.mark.parametrize("e", [e for e in table.ENTRIES if e.settings], ids=lambda e: f"{e.keyword} {e.name}")
def test_each_entry_s_settings_are_read_and_validated(run_text, tmp_path, e):
    words = words_for(e)
    for s in e.settings:
        other = "off" if s.default else "on"
        if s.supported:
            pair, wall = styles(run_text, pair_line(words, f"{s.name} {other}"),
                                wall_line(words, f"{s.name} {other}"))
            for style in (pair, wall):
                assert style.model.settings[s.name] == (other == "on")
                assert style.model.flags()[table.SETTING_FLAG[s.name]] == (other == "on")
        else:
            pair, _ = styles(run_text, pair_line(words, f"{s.name} {'on' if s.default else 'off'}"))
            assert pair.model.settings[s.name] == s.default
            text = parse_error(run_text, tmp_path, pair_line(words, f"{s.name} {other}"))
            assert f"{s.name} {other} (" in text
            assert "is a LIGGGHTS setting that pyliggghts does not support yet" in text
        text = parse_error(run_text, tmp_path, pair_line(words, f"{s.name} yes"))
        assert text == (f"ERROR: while parsing '{s.name}' argument: unknown option or wrong keyword order: 'yes' "
                        f"({tmp_path / 'in.deck'}:{LINE})")


def test_settings_default_as_in_liggghts(run_text):
    pair, wall = styles(run_text, pair_line("model hooke tangential history"),
                        wall_line("model hertz tangential history"))
    assert pair.model.settings["tangential_damping"] and not pair.model.settings["limitForce"]
    assert not pair.model.settings["ktToKnUser"] and "ktToKnUser" not in wall.model.settings
    assert wall.model.flags()[table.SETTING_FLAG["ktToKnUser"]] == 0


UNSUPPORTED = [(keyword, name) for keyword in KEYWORD.values() for name in sorted(registry.liggghts_names(keyword))
               if table.entry(next(s for s in SLOTS if KEYWORD[s] == keyword), name) is None]


def test_the_unsupported_liggghts_sub_models_are_listed():
    assert ("cohesion", "sjkr") in UNSUPPORTED and ("rolling_friction", "cdt") in UNSUPPORTED
    assert ("model", "hooke/hysteresis") in UNSUPPORTED and ("model", "off") in UNSUPPORTED


@pytest.mark.parametrize("keyword, name", UNSUPPORTED, ids=lambda v: v)
@pytest.mark.parametrize("where", ["pair", "wall"])
def test_liggghts_sub_models_pyliggghts_lacks_are_refused_as_such(run_text, tmp_path, keyword, name, where):
    slot = next(s for s in SLOTS if KEYWORD[s] == keyword)
    words = words_for(SubModel(slot, name, 0))
    if where == "pair":
        text, prefix = parse_error(run_text, tmp_path, pair_line(words)), ""
    else:
        text, prefix = parse_error(run_text, tmp_path, PAIR + "\n" + wall_line(words)), "Fix wall/gran (id w): "
    line = LINE + (where == "wall")
    assert text == (f"ERROR: {prefix}{keyword} {name} is a LIGGGHTS contact sub-model that pyliggghts does not "
                    f"support yet ({tmp_path / 'in.deck'}:{line})")


@pytest.mark.parametrize(
    "words, message",
    [
        ("model hertzz tangential history", f"{INVALID}: model hertzz (did you mean hertz?)"),
        ("model hertz tangential histroy", f"{INVALID}: tangential histroy (did you mean history?)"),
        ("model hertz tangential history cohesion glue", f"{INVALID}: cohesion glue"),
        ("", INVALID),
        ("tangential history", "model off (no 'model' keyword) is a LIGGGHTS contact sub-model that pyliggghts "
                               "does not support yet"),
        ("model hertz tangential history foo on", "Unknown argument or wrong keyword order: 'foo'"),
        ("model hertz tangential history ktToKnUser on",
         "Unknown argument or wrong keyword order: 'ktToKnUser' (ktToKnUser is a setting of model hooke)"),
        ("model hertz tangential history surface default cohesion off",
         "Unknown argument or wrong keyword order: 'cohesion' (LIGGGHTS reads model, tangential, cohesion, "
         "rolling_friction, surface in this order, before the settings)"),
        ("model hertz tangential history limitForce",
         "while parsing 'limitForce' argument: unknown option or wrong keyword order: ''"),
    ],
)
def test_pair_style_messages(run_text, tmp_path, words, message):
    assert parse_error(run_text, tmp_path, pair_line(words)) == f"ERROR: {message} ({tmp_path / 'in.deck'}:{LINE})"


def test_a_wall_reads_its_settings_after_its_own_keywords_as_liggghts(run_text, tmp_path):
    _, wall = styles(run_text, PAIR, wall_line("model hooke tangential no_history", "limitForce on ktToKnUser on"))
    assert wall.model.settings["limitForce"] and wall.model.settings["ktToKnUser"]
    assert wall.primitive[3] == "zplane"
    text = parse_error(run_text, tmp_path, PAIR + "\nfix w all wall/gran model hertz tangential history limitForce on "
                       + WALL_KEYWORDS)
    assert text == (f"ERROR: Fix wall/gran (id w): Unknown argument or wrong keyword order: 'primitive' "
                    f"({tmp_path / 'in.deck'}:{LINE + 1})")


# ---- the material mixing ---------------------------------------------------------------------------

BODY = """neighbor 0.001 bin
neigh_modify delay 0
{materials}
{pair}
pair_coeff * *
timestep 1e-6
fix w all wall/gran {wall} primitive type 1 zplane -0.05
fix floor all mesh/surface file floor.stl type 1
fix mw all wall/gran {wall} mesh n_meshes 1 meshes floor
fix integr all nve/sphere
thermo 100000
"""
TWO = data_file([(1, 1, 0.01, 2500, 0.0, 0.0, 0.0), (2, 2, 0.01, 2500, 0.0095, 0.0, 0.0)], half=0.05)
FLOOR = """solid floor
  facet normal 0 0 1
    outer loop
      vertex -0.04 -0.04 -0.04
      vertex 0.04 -0.04 -0.04
      vertex 0.04 0.04 -0.04
    endloop
  endfacet
endsolid floor
"""


def run_body(run_text, pair, wall, materials=MATERIALS, run="run 10"):
    deck = HEAD.split("region")[0] + "read_data data.spheres\n" + BODY.format(materials=materials, pair=pair,
                                                                            wall=wall) + run + "\n"
    return run_text(deck, files={"data.spheres": TWO, "floor.stl": FLOOR})


@pytest.mark.parametrize(
    "pair, drop, message",
    [
        (PAIR, "m4", "coefficientFriction as requested by tangential_model history."),
        ("pair_style gran model hooke tangential history", "m5", "characteristicVelocity as requested by model hooke."),
        ("pair_style gran model hooke tangential no_history", "m3",
         "coefficientRestitution as requested by model hooke."),
    ],
)
def test_each_sub_model_asks_for_its_own_properties_as_liggghts(run_text, pair, drop, message):
    materials = "\n".join(line for line in MATERIALS.splitlines() if f" {drop} " not in line)
    with pytest.raises(DeckError) as info:
        run_body(run_text, pair, "model hertz tangential history", materials)
    assert str(info.value).startswith(f"ERROR: Could not locate a fix/property storing value(s) for {message}")


def test_a_hertz_deck_without_friction_or_velocity_runs_with_tangential_off(run_text):
    materials = "\n".join(line for line in MATERIALS.splitlines() if " m4 " not in line and " m5 " not in line)
    interp = run_body(run_text, "pair_style gran model hertz", "model hertz", materials)
    pair = interp.sim.pair
    assert pair.model.tangential == "off" and pair.char_vel == 0.0
    assert not pair.mat[table.ROW["coeffFrict"]].any() and pair.mat[table.ROW["Yeff"], 1, 2] > 0.0


# ---- the dispatch on every path: an unknown code is an error ----------------------------------------

BOGUS = SubModel("normal", "bogus", 7)


@pytest.mark.parametrize("python_step", [False, True], ids=["compiled", "python"])
@pytest.mark.parametrize("who", ["pair", "w", "mw"])
def test_an_unknown_code_stops_the_run_instead_of_falling_back(run_text, monkeypatch, python_step, who):
    interp = run_body(run_text, "pair_style gran model hertz tangential history",
                      "model hooke tangential history", run="run 5")
    sim = interp.sim
    if python_step:
        monkeypatch.setenv("PYLIGGGHTS_PYTHON_LOOP", "1")
    else:
        monkeypatch.delenv("PYLIGGGHTS_PYTHON_LOOP", raising=False)
    model = sim.pair.model if who == "pair" else sim.find_fix(who).model
    model.entries["normal"] = BOGUS  # a code the table does not have
    assert model.flags()[NORMAL] == 7
    with pytest.raises(ValueError, match="unknown contact sub-model code"):
        interp.one("run 5")


def test_a_code_refused_in_every_kernel(run_text):
    """pair_gran_compute, wall_primitive_compute and wall_mesh_compute check the codes themselves."""
    interp = run_body(run_text, PAIR, "model hertz tangential history")
    sim = interp.sim
    pair, wall, mesh_wall = sim.pair, sim.find_fix("w"), sim.find_fix("mw")
    pair.flags = pair.flags.copy()
    pair.flags[TANGENTIAL] = 5
    with pytest.raises(ValueError, match="unknown contact sub-model code"):
        pair.compute(True)
    for fix in (wall, mesh_wall):
        fix.flags = fix.flags.copy()
        fix.flags[table.SLOT_FLAG["surface"]] = 3
        with pytest.raises(ValueError, match="unknown contact sub-model code"):
            fix.post_force()
