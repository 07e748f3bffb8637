"""Everything pyliggghts does with numba's internals, in one place, checked against the numba
versions it was tested with.

The engine relies on more of numba than its public ``@njit``:

* the cache guard (``install_cache_guard``) wraps ``numba.core.caching.Cache.load_overload``;
* calls between kernels (``unliteral_kernel_calls``) wrap ``numba.core.types.Dispatcher.get_call_type``;
* the cache's layout: the folders numba keeps a source folder's kernels in (beside it, or under
  ``NUMBA_CACHE_DIR`` named by ``UserProvidedCacheLocator``) and its index/data file names
  (``<module>.<function>-<line>.pyXY.nbi`` / ``.nbc``);
* the threading layers' order of preference (``numba.config.THREADING_LAYER_PRIORITY``);
* the class of numba's warnings about experimental features, silenced where the engine uses one;
* what numba imports on its way in (SciPy, cffi, PyYAML), hidden from that import by the
  command line;
* an intrinsic (``monotonic_clock``) that reads the C library's monotonic clock from compiled
  code, for LIGGGHTS' time breakdown of a run.

Any of these may change in another numba release.  ``check_version`` says so, once, when the
installed numba is not one the tests ran on (pyproject.toml pins the same range).

numba itself is imported by the functions, not by this module: the command line calls
``hide_optional_imports`` before numba is loaded.
"""

import gc
import glob
import hashlib
import os
import sys

# numba releases (major, minor) the tests ran on; pyproject.toml pins the same range
TESTED = ((0, 68), (0, 68))

_warned = False


def numba_version():
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("numba")
    except PackageNotFoundError:
        import numba

        return numba.__version__


def _major_minor(text):
    parts = []
    for word in text.split(".")[:2]:
        digits = "".join(ch for ch in word if ch.isdigit())
        parts.append(int(digits) if digits else 0)
    return tuple(parts)


def tested_range_text():
    (a, b), (c, d) = TESTED
    return f"{a}.{b}.x" if (a, b) == (c, d) else f"{a}.{b}.x to {c}.{d}.x"


def version_problem(text=None):
    """The message for a numba version outside TESTED, or None."""
    text = numba_version() if text is None else text
    if TESTED[0] <= _major_minor(text) <= TESTED[1]:
        return None
    return (f"pyliggghts: numba {text} is not a version pyliggghts was tested with "
            f"({tested_range_text()}). Its engine relies on numba's cache internals (the loader of "
            "cached kernels and the cache's file names) and may recompile at every run or fail; "
            f"install a tested numba (pip install 'numba>={TESTED[0][0]}.{TESTED[0][1]},"
            f"<{TESTED[1][0]}.{TESTED[1][1] + 1}').")


def check_version(stream=None):
    """Say once per process, on stderr, when numba is outside the tested range."""
    global _warned
    problem = version_problem()
    if problem is not None and not _warned:
        _warned = True
        (stream or sys.stderr).write(problem + "\n")
    return problem


# ---- import and threads ---------------------------------------------------------------------------

def hide_optional_imports():
    """Import numba's array functions and its cffi typing with what no kernel needs out of sight,
    and take numba's objects out of the garbage collector's rounds, when numba is not loaded yet.

    numba imports SciPy, when it is installed, only to find BLAS for ``np.dot`` and
    ``np.linalg`` inside compiled code (0.3 s of a run's start-up here), cffi with its C parser to
    type cffi functions (25 ms and 1.5 MB before the first kernel loads), and PyYAML to read a
    ``.numba_config.yaml`` (24 ms), which is only hidden where the folder has no such file.  No
    kernel of the engine calls the first two, so the command line hides them for those imports;
    all can be imported normally afterwards.

    The objects numba made by then live as long as the process.  Frozen, they are no longer
    traversed by each full collection of the start-up (two of 30-80 ms each while the deck's
    kernels load, one of 17-39 ms instead).
    """
    if "numba" in sys.modules:
        return
    hidden = [name for name in ("scipy", "cffi") if name not in sys.modules]
    if "yaml" not in sys.modules and not os.path.exists(".numba_config.yaml"):
        hidden.append("yaml")
    for name in hidden:
        sys.modules[name] = None  # makes "import scipy" fail at once
    try:
        import numba.core.typing.cffi_utils  # noqa: F401
        import numba.np.arraymath  # noqa: F401
    finally:
        for name in hidden:
            del sys.modules[name]
    gc.freeze()


def prefer_openmp():
    """A parallel loop starts in a few microseconds on numba's OpenMP pool and in a few hundred on
    its TBB pool, longer than a whole step of a small deck.  An explicit NUMBA_THREADING_LAYER
    still wins over this order."""
    from numba import config

    config.THREADING_LAYER_PRIORITY = ["omp", "tbb", "workqueue"]


def thread_limit():
    """The most threads numba can run (NUMBA_NUM_THREADS as numba read it at its import)."""
    from numba import config

    return int(config.NUMBA_NUM_THREADS)


def quiet_experimental_feature_warnings():
    """numba warns at every compilation that meets an experimental feature (a tuple of function
    pointers, for one); the engine uses such features knowingly, on a pinned numba."""
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning

    warnings.filterwarnings("ignore", category=NumbaExperimentalFeatureWarning)


_clock = None


def monotonic_clock():
    """A compiled function of no arguments that returns CLOCK_MONOTONIC in seconds (the clock of
    Python's ``time.monotonic``).  It calls ``clock_gettime`` by its symbol name, so the kernels
    that use it stay cacheable (a ctypes function pointer would make numba refuse to cache them)."""
    global _clock
    if _clock is not None:
        return _clock
    from llvmlite import ir
    from numba import types
    from numba.core import cgutils
    from numba.extending import intrinsic

    clock_monotonic = 1  # Linux's CLOCK_MONOTONIC

    @intrinsic
    def monotonic_seconds(typingctx):
        def codegen(context, builder, signature, args):
            i64, f64 = ir.IntType(64), ir.DoubleType()
            timespec = ir.LiteralStructType([i64, i64])
            fnty = ir.FunctionType(ir.IntType(32), [ir.IntType(32), timespec.as_pointer()])
            clock_gettime = cgutils.get_or_insert_function(builder.module, fnty, "clock_gettime")
            ts = cgutils.alloca_once(builder, timespec)
            builder.call(clock_gettime, [ir.Constant(ir.IntType(32), clock_monotonic), ts])
            sec = builder.sitofp(builder.load(cgutils.gep_inbounds(builder, ts, 0, 0)), f64)
            nsec = builder.sitofp(builder.load(cgutils.gep_inbounds(builder, ts, 0, 1)), f64)
            return builder.fadd(sec, builder.fmul(nsec, ir.Constant(f64, 1e-9)))

        return types.float64(), codegen

    _clock = monotonic_seconds
    return _clock


# ---- the cache's layout ---------------------------------------------------------------------------

def cache_dir_setting():
    """NUMBA_CACHE_DIR as numba read it ('' when unset)."""
    from numba import config

    return config.CACHE_DIR


def cache_folders(source_dir):
    """Where numba keeps the kernels of the sources in ``source_dir``: beside them, or under
    NUMBA_CACHE_DIR (named as numba names it: folder name and a hash of its path)."""
    out = [os.path.join(source_dir, "__pycache__")]
    base = cache_dir_setting()
    if base:
        tag = hashlib.sha1(source_dir.encode()).hexdigest()
        out.append(os.path.join(base, f"{os.path.basename(source_dir)}_{tag}"))
    return out


def cache_files(folder):
    """numba's index and data files in a cache folder."""
    return glob.glob(os.path.join(folder, "*.nbi")) + glob.glob(os.path.join(folder, "*.nbc"))


def is_cached(module_file, function):
    """Whether numba's cache holds an index for ``function`` of the module at ``module_file``: in
    the one folder numba reads, NUMBA_CACHE_DIR's when it is set (files left beside the sources
    by runs without it do not count: numba does not read them then)."""
    stem = os.path.splitext(os.path.basename(module_file))[0]
    folder = cache_folders(os.path.dirname(os.path.abspath(module_file)))[-1]
    return bool(glob.glob(os.path.join(folder, f"{stem}.{function}-*.nbi")))


def listen_to_compilations(started, ended):
    """Call ``started(event)`` and ``ended(event)`` around every compilation numba makes (its
    ``numba:compile`` events: one per kernel compiled, none for one loaded from the cache); returns
    the function that stops listening."""
    from numba.core import event

    class Listener(event.Listener):
        def on_start(self, ev):
            started(ev)

        def on_end(self, ev):
            ended(ev)

    listener = Listener()
    event.register("numba:compile", listener)
    return lambda: event.unregister("numba:compile", listener)


# ---- a process that compiles compiles everything it uses ------------------------------------------
#
# A cached kernel compiled in a process that took one of its callees from the cache crashes when it
# is loaded from the cache itself, where the callee holds parallel loops (numba 0.68; numba's issue
# 8578; reproduced with the neighbour list's binning, ``neighbor.bin_atoms``, compiled after a
# rebuild had cached ``bin_atoms_into``).  So from the first engine kernel a process has to
# compile, it takes no more from the cache, and it compiles afresh the kernels it took before: every
# kernel it then caches was compiled with its callees.  The cost is that process's compile time
# (a first run's); the next runs find the whole set in the cache.

class _Guard:
    def __init__(self, prefix):
        self.prefix = prefix  # the modules whose kernels are guarded
        self.loaded = []  # the guarded kernels this process took from the cache
        self.afresh = False  # set at the first guarded kernel this process compiles

    def load_overload(self, load, cache, sig, target_context):
        py_func = getattr(cache, "_py_func", None)
        if py_func is None or not getattr(py_func, "__module__", "").startswith(self.prefix):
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
        # all dropped first: a kernel compiled again then compiles its callees again too.  Each
        # compiles again at its next call, outside the compilation that asked for this: compiled
        # here, one that calls the kernel being compiled would find it half made (numba's
        # "unsupported recursion").  A kernel of fixed signatures cannot compile at a call, so
        # it compiles here (none of those calls another engine kernel).
        signatures = [(d, list(d.overloads)) for d in dispatchers]
        for d in dispatchers:
            d._make_finalizer()()
            d._reset_overloads()
        for d, sigs in signatures:
            if d._can_compile:
                continue
            for sig in sigs:
                d.compile(sig)


def install_cache_guard(prefix):
    """Route numba's cache loads of the kernels of modules named ``prefix...`` through
    ``_Guard`` (once per process).  Without the internals it wraps (another numba), the guard is
    left out and ``check_version`` has said why."""
    from numba.core import caching

    load = getattr(caching.Cache, "load_overload", None)
    if load is None or getattr(load, "_pyliggghts_guard", False):
        return
    guard = _Guard(prefix)

    def load_overload(cache, sig, target_context):
        return guard.load_overload(load, cache, sig, target_context)

    load_overload._pyliggghts_guard = True
    caching.Cache.load_overload = load_overload


# ---- calls between kernels ------------------------------------------------------------------------

def unliteral_kernel_calls(prefix):
    """Have a kernel of the modules named ``prefix...`` that calls another one type a constant
    argument by its type, not by its value.

    numba types ``f(0, n)`` or ``f(x, True)`` in compiled code with the literal types ``Literal[int](0)``
    and ``Literal[bool](True)``, and compiles ``f`` once for each constant a call site hands it, and
    once more for the Python step, which calls it with plain ``int64`` and ``bool``: the same
    machine code up to folded branches, compiled two to four times (``pyliggghts compile`` on an
    empty cache: 128 s of CPU with them, 114 s without).  A kernel that folds branches on a
    constant says so with ``literal_args``."""
    from numba.core import types
    from numba.core.types import functions

    get_call_type = functions.Dispatcher.get_call_type
    if getattr(get_call_type, "_pyliggghts_unliteral", False):
        return

    def unliteral_call_type(self, context, args, kws):
        py_func = getattr(self.dispatcher, "py_func", None)
        if (getattr(py_func, "__module__", None) or "").startswith(prefix) and not getattr(
                py_func, "_pyliggghts_literal_args", False):
            args = tuple(types.unliteral(a) for a in args)
            kws = {k: types.unliteral(a) for k, a in kws.items()}
        return get_call_type(self, context, args, kws)

    unliteral_call_type._pyliggghts_unliteral = True
    functions.Dispatcher.get_call_type = unliteral_call_type


def literal_args(dispatcher):
    """Keep the constants that calls in compiled code hand ``dispatcher`` literal (one compilation
    per constant, each with the branches on it folded away), against ``unliteral_kernel_calls``."""
    dispatcher.py_func._pyliggghts_literal_args = True
    return dispatcher
