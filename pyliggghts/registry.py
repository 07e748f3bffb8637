"""Name → implementation tables for LIGGGHTS commands and styles.

Every module under ``pyliggghts.commands`` and ``pyliggghts.styles`` registers itself by its
LIGGGHTS name with the decorators below; adding a style is adding one file.

* ``@command("run")`` registers ``handler(ctx, cmd)``; ``ctx`` is the running Interpreter
  (``ctx.sim`` is the Simulation, ``ctx.variables`` the variable table).
* ``@style("fix", "wall/gran")`` registers a class built as ``cls(sim, cmd)``; the same for
  ``compute``, ``dump``, ``pair`` (pair_style), ``atom`` (atom_style).
"""

import difflib
import importlib
import pkgutil
from pathlib import Path

from .errors import DeckError

COMMANDS = {}
COMMAND_SIGNATURES = {}  # name -> deck/signature.Signature, for the commands that declare one
STYLES = {"fix": {}, "compute": {}, "dump": {}, "pair": {}, "atom": {}, "region": {}}

# LIGGGHTS' wording for an unknown style, per category
UNKNOWN_STYLE = {
    "fix": "Invalid fix style",
    "compute": "Invalid compute style",
    "dump": "Invalid dump style",
    "pair": "Invalid pair style",
    "atom": "Invalid atom style",
    "region": "Invalid region style",
}
# how the messages name a category ("pair" is the pair_style command's)
CATEGORY_WORD = {"pair": "pair", "atom": "atom", "region": "region"}


def command(name, signature=None, before=None, counted=None, parses=True):
    """Register ``handler(ctx, cmd)``; with a ``signature``, ``handler(ctx, cmd, params)``, params
    being the command's words parsed by it.  ``before(ctx, cmd)`` and ``counted(ctx, cmd)`` are
    the checks of the state that LIGGGHTS makes before it looks at the words (``pair_coeff``
    before a box) or once it counted them (``create_box`` after a box).  ``parses=False``: the
    handler hands the words to the object that reads them through ``signature`` (thermo_modify's
    Thermo), which is recorded for the help only."""

    def register(handler):
        if signature is None or not parses:
            COMMANDS[name] = handler
            if signature is not None:
                COMMAND_SIGNATURES[name] = signature
        else:
            COMMAND_SIGNATURES[name] = signature

            def parsed(ctx, cmd):
                if before is not None:
                    before(ctx, cmd)
                state = (lambda: counted(ctx, cmd)) if counted is not None else None
                return handler(ctx, cmd, signature.parse(cmd.args, cmd, cmd.error, state))

            parsed.__module__, parsed.__doc__, parsed.__wrapped__ = handler.__module__, handler.__doc__, handler
            COMMANDS[name] = parsed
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
        raise cmd.error(unknown_style_message(category, name)) from None


# ---- names LIGGGHTS has ------------------------------------------------------------------------
# A real LIGGGHTS command or style that pyliggghts lacks is not a typo, and the messages say which
# one a name is.  The names of Debian's LIGGGHTS 3.8.0 are data (tests/make_liggghts_names.py).

NAMES_FILE = Path(__file__).resolve().parent / "data" / "liggghts_names.txt"
_liggghts_names = None


def liggghts_names(category):
    """The set of LIGGGHTS 3.8.0 names of ``category`` (command, fix, compute, dump, pair, atom,
    region, run_style; and the contact sub-models by their deck keyword: model, tangential,
    cohesion, rolling_friction, surface)."""
    global _liggghts_names
    if _liggghts_names is None:
        table, current = {}, None
        for line in NAMES_FILE.read_text(encoding="utf-8").splitlines():
            if not line or line.startswith("#"):
                continue
            if line.startswith("["):
                current = table.setdefault(line.strip("[]"), set())
            else:
                current.add(line)
        _liggghts_names = table
    return _liggghts_names.get(category, set())


def _known(category):
    load_all()
    return set(COMMANDS) if category == "command" else set(STYLES.get(category, ()))


def nearest_name(category, name):
    """The known name (pyliggghts' first, then LIGGGHTS') closest to a misspelt ``name``, or None."""
    for pool in (_known(category), liggghts_names(category)):
        match = difflib.get_close_matches(name, sorted(pool), n=1, cutoff=0.6)
        if match:
            return match[0]
    return None


def unknown_style_message(category, name):
    """The message for a style name pyliggghts does not have: a LIGGGHTS style it lacks is named
    as one; any other name keeps LIGGGHTS' ``Invalid ... style`` and gets the nearest name."""
    if name in liggghts_names(category):
        word = CATEGORY_WORD.get(category, category)
        return f"{word} style {name} is a LIGGGHTS style that pyliggghts does not support yet"
    shown = f'"{name}"' if category == "fix" else name  # LIGGGHTS 3.8 quotes a fix style's name
    text = f"{UNKNOWN_STYLE[category]}: {shown}"
    near = nearest_name(category, name)
    if near is not None:
        text += f" (did you mean {near}?)"
    return text


def unsupported_command_message(name):
    """The message for a LIGGGHTS command pyliggghts lacks, or None when ``name`` is no LIGGGHTS
    command (then LIGGGHTS' ``Unknown command`` applies)."""
    if name in liggghts_names("command"):
        return f"{name} is a LIGGGHTS command that pyliggghts does not support yet"
    return None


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


# the words a user may put before a style's name in --help-style
HELP_CATEGORY = {"fix": "fix", "compute": "compute", "dump": "dump", "pair_style": "pair", "pair": "pair",
                 "atom_style": "atom", "region": "region"}


def signature_of(text):
    """The signature that ``pyliggghts --help-style TEXT`` prints: TEXT is ``fix wall/gran``,
    ``pair_style gran``, ``compute ke``, … or a command's name (``timestep``).  Raises a
    DeckError naming what is not known, or what has no signature."""
    load_all()
    words = text.split()
    if len(words) == 2 and words[0] in HELP_CATEGORY:
        category, name = HELP_CATEGORY[words[0]], words[1]
        cls = STYLES[category].get(name)
        if cls is None:
            raise DeckError(unknown_style_message(category, name))
        found = getattr(cls, "signature", None)
    elif len(words) == 1 and words[0] in COMMANDS:
        found = COMMAND_SIGNATURES.get(words[0])
    elif len(words) == 1:
        raise DeckError(unsupported_command_message(words[0]) or f"Unknown command: {words[0]}")
    else:
        raise DeckError(f"--help-style takes a command or a category and a style name, not '{text}'")
    if found is None:
        raise DeckError(f"{text} has no signature yet: it reads its words in its own code")
    return found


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
