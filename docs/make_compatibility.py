"""Write docs/compatibility.md from the style registry (never edit that file by hand).

    python docs/make_compatibility.py
"""

import inspect
import sys
from pathlib import Path

from pyliggghts import registry
from pyliggghts.engine.models.entry import KEYWORD, SLOTS
from pyliggghts.engine.models.table import BY_SLOT

CATEGORY = {"fix": "fix", "compute": "compute", "dump": "dump", "pair": "pair_style", "atom": "atom_style",
            "region": "region"}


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
    lines += tutorials()
    lines += submodels()
    lines += signatures()
    return "\n".join(lines) + "\n"


def tutorials():
    """The LIGGGHTS tutorials that run unmodified, from benchmarks/RESULTS-tutorials.json."""
    import json

    path = Path(__file__).resolve().parent.parent / "benchmarks" / "RESULTS-tutorials.json"
    lines = ["", "## LIGGGHTS tutorials", "",
             "The tutorials of Debian's `liggghts-doc` (`examples/LIGGGHTS/Tutorials_public`) that run",
             "unmodified, each in `tests/test_tutorials.py` against LIGGGHTS' log of the same deck cut at",
             "a step: the same atom count at every thermo step, the kinetic energy within three times",
             "LIGGGHTS' own spread (its run with a 1.5 times larger neighbour skin). Times from",
             "`python benchmarks/tutorials.py` (`benchmarks/RESULTS-tutorials.md`)."]
    if not path.exists():
        return lines + ["", "(no benchmark results yet)"]
    data = json.loads(path.read_text())
    meta = data["meta"]
    cut = "whole decks" if meta["full"] else "decks cut at the tests' steps"
    lines += ["", f"{meta['date']}, {meta['machine']}, {cut}, wall times of whole processes:", "",
              "| tutorial | deck | runs | agrees | steps | atoms | LIGGGHTS s | pyliggghts s | ratio |",
              "|---|---|---|---|---|---|---|---|---|"]
    for r in data["rows"]:
        lines.append(f"| {r['name']} | `{r['deck']}` | {'yes' if r['runs'] else 'no'} | {r['agrees']} | "
                     f"{r['steps']} | {r['atoms']} | {r['liggghts_s']} | {r['pyliggghts_s']} | {r['ratio']} |")
    lines += ["", f"All together: LIGGGHTS {meta['total_liggghts_s']} s, pyliggghts {meta['total_pyliggghts_s']} s "
              f"(ratio {meta['total_ratio']})."]
    return lines


def _cell(text):
    return text.replace("|", "\\|")


def signature_section(title, sig):
    """One style's or command's syntax, keywords (values, default) and refused LIGGGHTS keywords."""
    lines = ["", f"### {title}", "", "```"] + sig.usage().splitlines() + ["```"]
    keywords = sig.keywords
    if keywords:
        lines += ["", "| keyword | values | default |", "|---|---|---|"]
        for k in keywords:
            values = k.describe() or "(alone)"
            default = "may repeat" if k.repeat == "list" else _fmt_default(k) if k.types or k.dependent else "off"
            lines.append(f"| `{k.name}` | {_cell(values)} | {_cell(default)} |")
    if sig.refused:
        lines += ["", "LIGGGHTS keywords refused (not supported yet): " + ", ".join(f"`{r}`" for r in sig.refused)]
    return lines


def _fmt_default(keyword):
    from pyliggghts.deck.signature import _fmt_default as fmt

    return fmt(keyword.default)


# the commands that name a style: what follows the style's name is the style's signature
STYLE_COMMANDS = ("fix", "compute", "dump", "pair_style", "atom_style", "region")


def signatures():
    """Every signature (``pyliggghts --help-style`` prints the same), then what has none yet."""
    lines = ["", "## Keywords", "",
             "From each style's and command's signature (`pyliggghts/deck/signature.py`), the same as",
             "`pyliggghts --help-style \"fix NAME\"` prints."]
    unconverted = []
    for cat, table in registry.STYLES.items():
        for name in sorted(table):
            sig = getattr(table[name], "signature", None)
            title = f"{CATEGORY[cat]} {name}" if cat in ("pair", "atom") else f"{cat} {name}"
            if sig is None:
                unconverted.append(title)
            else:
                lines += signature_section(title, sig)
    for name in sorted(registry.COMMANDS):
        sig = registry.COMMAND_SIGNATURES.get(name)
        if sig is not None:  # fix, compute, dump: the words before the style's own
            lines += signature_section(name, sig)
        elif name not in STYLE_COMMANDS:
            unconverted.append(name)
    lines += ["", "### Without a signature yet", ""]
    if not unconverted:
        return lines + ["None: every style and command reads its words through its signature."]
    return lines + ["These read their words in their own code, with LIGGGHTS' messages:",
                    ", ".join(f"`{t}`" for t in unconverted) + "."]


def submodels():
    """The contact sub-models of ``pair_style gran`` and ``fix wall/gran``, from their table."""
    lines = ["", "## Contact sub-models (pair_style gran, fix wall/gran)", "",
             "From the table of sub-models (`pyliggghts/engine/models/table.py`); the settings in italics are",
             "LIGGGHTS' that pyliggghts accepts at their default only.", "",
             "| keyword | sub-model | settings (default) | LIGGGHTS 3.8 sub-models not supported yet |",
             "|---|---|---|---|"]
    for slot in SLOTS:
        keyword = KEYWORD[slot]
        lacking = sorted(set(registry.liggghts_names(keyword)) - set(BY_SLOT[slot]))
        for k, e in enumerate(sorted(BY_SLOT[slot].values(), key=lambda e: e.code)):
            settings = ", ".join((f"`{s.name}` ({'on' if s.default else 'off'})" if s.supported
                                  else f"_{s.name}_") for s in e.settings)
            others = ", ".join(f"`{name}`" for name in lacking) if k == 0 else ""
            lines.append(f"| `{keyword}` | `{e.name}` | {settings} | {others} |")
    return lines


if __name__ == "__main__":
    out = Path(__file__).with_name("compatibility.md")
    out.write_text(render())
    print(f"wrote {out}")
