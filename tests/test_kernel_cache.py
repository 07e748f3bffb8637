"""The engine empties its numba cache folders when the engine's sources change (a kernel compiled
into a caller in another file would otherwise stay stale in the caller's cache)."""

import os
import subprocess
import sys

import numba

from pyliggghts.engine import kernel_cache


def test_a_changed_source_empties_the_cache_and_an_unchanged_one_keeps_it(tmp_path, monkeypatch):
    src = tmp_path / "engine"
    src.mkdir()
    (src / "kernel.py").write_text("x = 1\n")
    cache = src / "__pycache__"
    cache.mkdir()
    monkeypatch.setattr(kernel_cache, "ENGINE", str(src))
    monkeypatch.setattr(kernel_cache, "STYLES", str(tmp_path / "no styles"))
    monkeypatch.setattr(numba.config, "CACHE_DIR", "")
    (cache / "kernel.f-1.py311.nbi").write_bytes(b"old")
    kernel_cache.refresh()
    assert not (cache / "kernel.f-1.py311.nbi").exists()
    stamp = (cache / kernel_cache.STAMP).read_text().strip()
    assert stamp == kernel_cache.source_hash()

    (cache / "kernel.f-1.py311.nbi").write_bytes(b"current")
    kernel_cache.refresh()
    assert (cache / "kernel.f-1.py311.nbi").read_bytes() == b"current"

    (src / "kernel.py").write_text("x = 2\n")
    kernel_cache.refresh()
    assert not (cache / "kernel.f-1.py311.nbi").exists()


def test_numba_cache_dir_folders_are_named_as_numba_names_them(tmp_path, monkeypatch):
    from numba.core.caching import UserProvidedCacheLocator

    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path))
    expected = {str(tmp_path / UserProvidedCacheLocator.get_suitable_cache_subpath(d + "/f.py"))
                for d in kernel_cache._kernel_dirs()}
    assert expected <= set(kernel_cache.cache_dirs())


def test_a_fresh_numba_cache_dir_is_kept_by_the_second_run(tmp_path, monkeypatch):
    # first run: the folders numba will fill do not exist yet; the second run must keep what
    # the first one compiled into them
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(tmp_path / "cache"))
    kernel_cache.refresh()
    folder = next(d for d in kernel_cache.cache_dirs() if d.startswith(str(tmp_path)))
    compiled = os.path.join(folder, "fastloop.advance-1.py311.nbi")
    with open(compiled, "wb") as f:
        f.write(b"compiled by the first run")
    kernel_cache.refresh()
    with open(compiled, "rb") as f:
        assert f.read() == b"compiled by the first run"


BINNING = """
import sys
import numpy as np
from pyliggghts.engine.neighbor import bin_atoms, bin_atoms_into
rng = np.random.default_rng(1)
n = 300
x = rng.random((n, 3))
nbins = np.array([10, 10, 10])
for step in sys.argv[1:]:
    if step == "into":
        e = lambda k: np.empty(k, np.int64)
        order = e(n)
        bin_atoms_into(x, n, np.zeros(3), 0.1, nbins, 8, np.empty((n, 3), np.int64), e(n), order, e(1001), e(1000))
    else:
        order = bin_atoms(x, n, np.zeros(3), 0.1, nbins, 8)[0]
    print(step, order[:3].tolist(), flush=True)
"""


def test_a_kernel_compiled_after_its_parallel_callee_was_loaded_is_cached_sound(tmp_path):
    """``bin_atoms`` calls ``bin_atoms_into``, which holds parallel loops.  Compiled in a process
    that took ``bin_atoms_into`` from the cache and cached so, it crashed when the next process
    loaded it (numba 0.68).  The guard compiles afresh, once, what that process had loaded."""
    (tmp_path / "binning.py").write_text(BINNING)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}

    def run(*steps):
        return subprocess.run([sys.executable, "binning.py", *steps], cwd=tmp_path, env=env, capture_output=True,
                              text=True, timeout=600)

    first = run("into")  # caches bin_atoms_into alone
    assert first.returncode == 0, first.stderr
    second = run("into", "binned")  # takes it from the cache, then has to compile bin_atoms
    assert second.returncode == 0, second.stderr
    assert "compiling the engine's kernels afresh" in second.stderr
    assert second.stdout.splitlines() == [first.stdout.strip(), first.stdout.strip().replace("into", "binned")]
    third = run("binned")  # loads what the second cached: it crashed here (signal 11) unguarded
    assert third.returncode == 0, third.stderr
    assert third.stdout.strip() == second.stdout.splitlines()[1] and "afresh" not in third.stderr
