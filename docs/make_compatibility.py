"""Write docs/compatibility.md from the style registry (never edit that file by hand).

    python docs/make_compatibility.py
"""

import inspect
import sys
from pathlib import Path

from pyliggghts import registry

CATEGORY = {"fix": "fix", "compute": "compute", "dump": "dump", "pair": "pair_style", "atom": "atom_style"}


def summary(obj):
    doc = inspect.getdoc(obj) or inspect.getdoc(sys.modules[obj.__module__]) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def render():
    registry.load_all()
    lines = ["# What pyliggghts runs", "",
             "Generated from the registry by `python docs/make_compatibility.py`; every name here is",
             "what `pyliggghts --list-styles` prints.", "", "## Commands", "", "| command | module |", "|---|---|"]
    for name in sorted(registry.COMMANDS):
        module = registry.COMMANDS[name].__module__.replace(".", "/") + ".py"
        lines.append(f"| `{name}` | `{module}` |")
    for cat, table in registry.STYLES.items():
        if not table:
            continue
        lines += ["", f"## {CATEGORY[cat]} styles", "", "| style | |", "|---|---|"]
        for name in sorted(table):
            lines.append(f"| `{name}` | {summary(table[name])} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    out = Path(__file__).with_name("compatibility.md")
    out.write_text(render())
    print(f"wrote {out}")
