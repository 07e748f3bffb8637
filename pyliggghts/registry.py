"""Name → implementation tables for LIGGGHTS commands and styles.

Every module under ``pyliggghts.commands`` and ``pyliggghts.styles`` registers itself by its
LIGGGHTS name with the decorators below; adding a style is adding one file.

* ``@command("run")`` registers ``handler(ctx, cmd)``; ``ctx`` is the running Interpreter
  (``ctx.sim`` is the Simulation, ``ctx.variables`` the variable table).
* ``@style("fix", "wall/gran")`` registers a class built as ``cls(sim, cmd)``; the same for
  ``compute``, ``dump``, ``pair`` (pair_style), ``atom`` (atom_style).
"""

import importlib
import pkgutil

COMMANDS = {}
STYLES = {"fix": {}, "compute": {}, "dump": {}, "pair": {}, "atom": {}}

# LIGGGHTS' wording for an unknown style, per category
UNKNOWN_STYLE = {
    "fix": "Invalid fix style",
    "compute": "Invalid compute style",
    "dump": "Invalid dump style",
    "pair": "Invalid pair style",
    "atom": "Invalid atom style",
}


def command(name):
    def register(handler):
        COMMANDS[name] = handler
        return handler

    return register


def style(category, name):
    def register(cls):
        STYLES[category][name] = cls
        cls.style_name = name
        return cls

    return register


def lookup_style(category, name, cmd):
    load_all()
    try:
        return STYLES[category][name]
    except KeyError:
        raise cmd.error(UNKNOWN_STYLE[category]) from None


_loaded = False


def load_all():
    """Import every command and style module once so that their decorators run."""
    global _loaded
    if _loaded:
        return
    _loaded = True
    for pkg_name in ("pyliggghts.commands", "pyliggghts.styles"):
        pkg = importlib.import_module(pkg_name)
        for info in pkgutil.walk_packages(pkg.__path__, pkg_name + "."):
            importlib.import_module(info.name)


def listing():
    """Lines for ``pyliggghts --list-styles``."""
    load_all()
    lines = ["commands:"] + [f"  {n}" for n in sorted(COMMANDS)]
    for cat, table in STYLES.items():
        if not table:
            continue
        label = "pair_style" if cat == "pair" else f"{cat} styles"
        lines.append(f"{label}:")
        lines += [f"  {n}" for n in sorted(table)]
    return lines
