"""Keeping numba's on-disk cache of the engine's kernels consistent with their source.

numba checks a cached function against its own file only: a kernel compiled into a caller in
another file (every kernel is, into the compiled time loop) stays in the caller's cache after the
kernel's source changed, and the stale machine code can crash.  So the engine stamps its cache
folders with a hash of all engine sources and empties them when the sources differ from the
stamp (after an upgrade or an edit); the next run recompiles and says so.

The kernels must also agree with each other: a process that has to compile one compiles afresh
every engine kernel it uses (``guard``).  Where numba keeps its files, and the guard itself, are
numba's internals: they live in ``pyliggghts.numba_support``.
"""

import hashlib
import os

from .. import numba_support

ENGINE = os.path.dirname(os.path.abspath(__file__))
# the styles' atom kernels (stage_kernels.py) inline engine code, so their caches follow the stamp too
STYLES = os.path.join(os.path.dirname(ENGINE), "styles")
STAMP = "pyliggghts-kernels.sha1"


def _kernel_dirs():
    return [d for top in (ENGINE, STYLES) for d, _, files in os.walk(top)
            if "__pycache__" not in d and any(f.endswith(".py") for f in files)]


def source_hash():
    h = hashlib.sha1()
    for d in sorted(_kernel_dirs()):
        for name in sorted(os.listdir(d)):
            if name.endswith(".py"):
                h.update(name.encode())
                with open(os.path.join(d, name), "rb") as f:
                    h.update(f.read())
    return h.hexdigest()


def cache_dirs():
    """Where numba keeps the kernels of each engine folder."""
    return [folder for d in _kernel_dirs() for folder in numba_support.cache_folders(d)]


def refresh():
    """Empty every cache folder whose stamp is not the current source hash."""
    digest = source_hash()
    for d in cache_dirs():
        stamp = os.path.join(d, STAMP)
        try:
            with open(stamp) as f:
                if f.read().strip() == digest:
                    continue
        except OSError:
            pass
        try:
            for path in numba_support.cache_files(d):
                try:
                    os.remove(path)
                except FileNotFoundError:
                    pass  # another process starting at the same time removed it
            # a folder numba has not made yet gets its stamp now: otherwise the run that fills it
            # leaves it unstamped, and the next run would empty it and compile everything again
            os.makedirs(d, exist_ok=True)
            with open(stamp, "w") as f:
                f.write(digest + "\n")
        except OSError:
            pass  # a read-only install: numba then caches elsewhere or not at all


def guard():
    """A process that compiles one engine kernel compiles afresh every engine kernel it uses."""
    numba_support.install_cache_guard(__name__.rsplit(".", 1)[0] + ".")
