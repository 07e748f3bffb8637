"""pyliggghts --help-style: a style's or a command's syntax, keywords, defaults and ranges, printed
from its signature; an unknown keyword's error names the keywords on the next line."""

import pytest

from pyliggghts import cli, registry


def main(capsys, *argv):
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize("argv", [("--help-style", "fix multicontact/halfspace"),
                                  ("--help-style", "fix", "multicontact/halfspace")])
def test_help_style_prints_the_signature(capsys, argv):
    status, out, err = main(capsys, *argv)
    assert status == 0 and err == ""
    lines = out.splitlines()
    assert lines[0] == ("fix ID group-ID multicontact/halfspace [geometric_prefactor gamma] "
                        "[contact_property_cutOff d] [max_penetration_ratio mpr]")
    assert "  geometric_prefactor      float, x > 0; default 1.125" in lines
    assert "  max_penetration_ratio    float, 0 <= x <= 1; default 1" in lines


def test_help_style_of_an_unknown_style(capsys):
    status, out, err = main(capsys, "--help-style", "fix multicontact/halfspac")
    assert status == 1 and out == ""
    assert err == 'ERROR: Invalid fix style: "multicontact/halfspac" (did you mean multicontact/halfspace?)\n'
    status, _, err = main(capsys, "--help-style", "runn")
    assert status == 1 and err == "ERROR: Unknown command: runn\n"
    assert main(capsys, "--help-style")[0] == 1


def test_every_signature_prints(capsys):
    registry.load_all()
    names = [f"{cat} {name}" for cat, table in registry.STYLES.items() for name, cls in table.items()
             if getattr(cls, "signature", None) is not None]
    names += sorted(registry.COMMAND_SIGNATURES)
    assert "fix multicontact/halfspace" in names
    for text in names:
        text = text.replace("pair ", "pair_style ").replace("atom ", "atom_style ")
        status, out, _ = main(capsys, "--help-style", text)
        assert status == 0 and out.strip(), text


def test_an_unknown_keyword_names_the_keywords(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "in.deck").write_text("atom_style sphere\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
                                      "fix mc all multicontact/halfspace geometric_prefactor 1 foo 2\n")
    status, _, err = main(capsys, "-in", "in.deck", "-log", "none")
    assert status == 1
    assert err.splitlines()[-2:] == [
        "ERROR: Fix multicontact/halfspace (id mc): unknown keyword or wrong keyword order: foo (in.deck:4)",
        "fix multicontact/halfspace takes: geometric_prefactor, contact_property_cutOff, max_penetration_ratio"]
