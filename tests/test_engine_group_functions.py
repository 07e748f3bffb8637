"""Group functions in formulas, against what Debian LIGGGHTS prints for the same deck."""

DECK = """atom_style granular
atom_modify map array
boundary f f f
newton off
communicate single vel yes
units si
region reg block 0 1 0 1 0 1 units box
create_box 1 reg
create_atoms 1 single 0.5 0.5 0.5
create_atoms 1 single 0.25 0.5 0.75
group upper id 1
variable n equal count(all)
variable nu equal count(upper)
variable xc equal xcm(all,x)
variable zmax equal bound(all,zmax)
variable m equal mass(all)
print "n=${n} nu=${nu} xc=${xc} zmax=${zmax} m=${m}"
"""


def test_group_functions_match_liggghts(run_text):
    interp = run_text(DECK)
    # LIGGGHTS 3.8 prints: n=2 nu=1 xc=0.375 zmax=0.75 m=1.0471975511966
    assert "n=2 nu=1 xc=0.375 zmax=0.75 m=1.0471975511966" in interp.screen_text
