"""The engine empties its numba cache folders when the engine's sources change (a kernel compiled
into a caller in another file would otherwise stay stale in the caller's cache)."""

import os

from pyliggghts.engine import kernel_cache


def test_a_changed_source_empties_the_cache_and_an_unchanged_one_keeps_it(tmp_path, monkeypatch):
    src = tmp_path / "engine"
    src.mkdir()
    (src / "kernel.py").write_text("x = 1\n")
    cache = src / "__pycache__"
    cache.mkdir()
    monkeypatch.setattr(kernel_cache, "ENGINE", str(src))
    monkeypatch.setattr(kernel_cache.config, "CACHE_DIR", "")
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

    monkeypatch.setattr(kernel_cache.config, "CACHE_DIR", str(tmp_path))
    expected = {str(tmp_path / UserProvidedCacheLocator.get_suitable_cache_subpath(d + "/f.py"))
                for d in kernel_cache._kernel_dirs()}
    assert expected <= set(kernel_cache.cache_dirs())


def test_a_fresh_numba_cache_dir_is_kept_by_the_second_run(tmp_path, monkeypatch):
    # first run: the folders numba will fill do not exist yet; the second run must keep what
    # the first one compiled into them
    monkeypatch.setattr(kernel_cache.config, "CACHE_DIR", str(tmp_path / "cache"))
    kernel_cache.refresh()
    folder = next(d for d in kernel_cache.cache_dirs() if d.startswith(str(tmp_path)))
    compiled = os.path.join(folder, "fastloop.advance-1.py311.nbi")
    with open(compiled, "wb") as f:
        f.write(b"compiled by the first run")
    kernel_cache.refresh()
    with open(compiled, "rb") as f:
        assert f.read() == b"compiled by the first run"
