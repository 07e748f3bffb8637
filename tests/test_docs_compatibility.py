"""The compatibility table in the docs is the registry's own listing, regenerated, not hand-kept."""

import importlib.util
from pathlib import Path

DOCS = Path(__file__).parent.parent / "docs"


def test_compatibility_table_is_up_to_date():
    spec = importlib.util.spec_from_file_location("make_compatibility", DOCS / "make_compatibility.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    assert (DOCS / "compatibility.md").read_text() == mod.render(), "run: python docs/make_compatibility.py"


def test_list_styles_names_every_registered_style():
    from pyliggghts import registry

    listing = "\n".join(registry.listing())
    for table in registry.STYLES.values():
        for name in table:
            assert f"  {name}" in listing
    assert "  wall/gran" in listing and "  multicontact/halfspace" in listing
