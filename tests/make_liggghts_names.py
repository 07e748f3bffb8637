"""Write pyliggghts/data/liggghts_names.txt: the command and style names of Debian's LIGGGHTS 3.8.0.

The styles are the ones ``liggghts -h`` lists as compiled in; the commands are the manual's command
table (``Section_commands.txt`` of liggghts-doc) plus the command styles of ``liggghts -h``; the
contact sub-models (``model``, ``tangential``, ``cohesion``, ``rolling_friction``, ``surface``: the
words of ``pair_style gran`` and ``fix wall/gran``) are the names the sub-model headers of
libliggghts-dev register, plus ``off`` where LIGGGHTS has one for the slot.  The names let
pyliggghts tell a real LIGGGHTS command, style or sub-model it lacks from a misspelt one.  Run it
on a machine with the ``liggghts``, ``liggghts-doc`` and ``libliggghts-dev`` packages:

    python tests/make_liggghts_names.py
"""

import gzip
import re
import subprocess
from pathlib import Path

OUT = Path(__file__).resolve().parents[1] / "pyliggghts" / "data" / "liggghts_names.txt"
MANUAL = Path("/usr/share/doc/liggghts/doc/Section_commands.txt.gz")
# headings of `liggghts -h` -> category of the names file
HEADERS = Path("/usr/include/liggghts")
# sub-model headers: deck keyword -> (file prefix, registration macro, whether the slot has 'off')
SUBMODELS = {"model": ("normal_model_", "NORMAL_MODEL", True),
             "tangential": ("tangential_model_", "TANGENTIAL_MODEL", True),
             "cohesion": ("cohesion_model_", "COHESION_MODEL", True),
             "rolling_friction": ("rolling_model_", "ROLLING_MODEL", True),
             "surface": ("surface_model_", "SURFACE_MODEL", False)}
HEADINGS = {"Atom styles": "atom", "Integrate styles": "run_style", "Pair styles": "pair",
            "Fix styles": "fix", "Compute styles": "compute", "Region styles": "region",
            "Dump styles": "dump", "Command styles": "command"}


def help_styles():
    text = subprocess.run(["liggghts", "-h"], capture_output=True, text=True).stdout  # (exit status 1)
    names, current = {}, None
    for line in text.splitlines():
        m = re.match(r"\* (.*?):?\s*$", line)
        if m:
            current = HEADINGS.get(m.group(1))
            continue
        if current is not None:
            names.setdefault(current, set()).update(line.split())
    return names


def manual_commands():
    """Entries of the manual's command table whose link is their own page ("neighbor_skin" links
    to neighbor.html: another name for the same page, not a command)."""
    text = gzip.open(MANUAL, "rt", encoding="utf-8", errors="replace").read()
    table = text.split("List of all commands", 1)[-1].split(":tb(", 1)[0]
    found = set()
    for name, page in re.findall(r'"([a-z_0-9/]+)"_([a-z_0-9]+)\.html', table):
        if page == name:
            found.add(name)
    return found


def submodel_names():
    """The sub-model names each slot's headers register (``NORMAL_MODEL(ID, name, code)``)."""
    found = {}
    for keyword, (prefix, macro, off) in SUBMODELS.items():
        names = {"off"} if off else set()
        for header in sorted(HEADERS.glob(prefix + "*.h")):
            names.update(re.findall(macro + r"\(\s*\w+\s*,\s*([\w/]+)\s*,", header.read_text(errors="replace")))
        found[keyword] = names
    return found


def main():
    names = help_styles()
    names["command"] = names.get("command", set()) | manual_commands()
    names.update(submodel_names())
    lines = ["# Command and style names of Debian's LIGGGHTS 3.8.0: styles as `liggghts -h` lists them,",
             "# commands from the manual's command table, contact sub-models from libliggghts-dev's headers;",
             "# written by tests/make_liggghts_names.py."]
    for category in ("command", "atom", "pair", "fix", "compute", "region", "dump", "run_style", *SUBMODELS):
        lines.append(f"[{category}]")
        lines += sorted(names.get(category, ()))
    OUT.write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
