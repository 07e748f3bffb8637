"""Keeping numba's on-disk cache of the engine's kernels consistent with their source.

numba checks a cached function against its own file only: a kernel compiled into a caller in
another file (every kernel is, into the compiled time loop) stays in the caller's cache after the
kernel's source changed, and the stale machine code can crash.  So the engine stamps its cache
folders with a hash of all engine sources and empties them when the sources differ from the
stamp (after an upgrade or an edit); the next run recompiles and says so.

The kernels must also agree with each other: a process that has to compile one compiles afresh
every engine kernel it uses (``guard``, below).
"""

import glob
import hashlib
import os
import sys

from numba import config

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
    """Where numba keeps the kernels of each engine folder: beside the source, or under
    NUMBA_CACHE_DIR (named as numba names it: folder name and a hash of its path)."""
    out = []
    for d in _kernel_dirs():
        out.append(os.path.join(d, "__pycache__"))
        if config.CACHE_DIR:
            tag = hashlib.sha1(d.encode()).hexdigest()
            out.append(os.path.join(config.CACHE_DIR, f"{os.path.basename(d)}_{tag}"))
    return out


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
            for path in glob.glob(os.path.join(d, "*.nbi")) + glob.glob(os.path.join(d, "*.nbc")):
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


# ---- a process that compiles compiles everything it uses ------------------------------------------
#
# A cached kernel compiled in a process that took one of its callees from the cache crashes when it
# is loaded from the cache itself, where the callee holds parallel loops (numba 0.68; numba's issue
# 8578; reproduced with the neighbour list's binning, ``neighbor.bin_atoms``, compiled after a
# rebuild had cached ``bin_atoms_into``).  So from the first engine kernel a process has to
# compile, it takes no more from the cache, and it compiles afresh the kernels it took before: every
# kernel it then caches was compiled with its callees.  The cost is that process's compile time
# (a first run's); the next runs find the whole set in the cache.

ENGINE_MODULES = __name__.rsplit(".", 1)[0] + "."  # the engine's kernels (the dump formatters'
# are left alone: they run on the writer thread, and call no parallel kernel)


class _Guard:
    def __init__(self):
        self.loaded = []  # the engine's kernels this process took from the cache
        self.afresh = False  # set at the first engine kernel this process compiles

    def load_overload(self, load, cache, sig, target_context):
        py_func = getattr(cache, "_py_func", None)
        if py_func is None or not getattr(py_func, "__module__", "").startswith(ENGINE_MODULES):
            return load(cache, sig, target_context)
        if self.afresh:
            return None
        data = load(cache, sig, target_context)
        if data is not None:
            self.loaded.append(py_func)
        else:
            self.compile_loaded_afresh()
        return data

    def compile_loaded_afresh(self):
        self.afresh = True
        dispatchers = []
        for py_func in self.loaded:
            d = getattr(sys.modules.get(py_func.__module__), py_func.__name__, None)
            if getattr(d, "py_func", None) is py_func and d not in dispatchers:
                dispatchers.append(d)
        self.loaded = []
        if dispatchers:
            sys.stderr.write("pyliggghts: compiling the engine's kernels afresh (this run needs one the "
                             "cache does not hold; cached afterwards)\n")
        # all dropped first: a kernel compiled again then compiles its callees again too
        signatures = [(d, list(d.overloads)) for d in dispatchers]
        for d in dispatchers:
            d._make_finalizer()()
            d._reset_overloads()
        for d, sigs in signatures:
            for sig in sigs:
                d.compile(sig)


_guard = _Guard()


def guard():
    """Route numba's cache loads through ``_Guard`` (once per process)."""
    from numba.core import caching

    load = caching.Cache.load_overload
    if getattr(load, "_pyliggghts_guard", False):
        return

    def load_overload(cache, sig, target_context):
        return _guard.load_overload(load, cache, sig, target_context)

    load_overload._pyliggghts_guard = True
    caching.Cache.load_overload = load_overload
