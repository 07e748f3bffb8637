"""numba's internals are used in pyliggghts/numba_support.py alone, which says when the installed
numba is not one the tests ran on; pyproject.toml pins the same releases."""

import io
import os
import re
from pathlib import Path

import numba

from pyliggghts import numba_support

PACKAGE = Path(numba_support.__file__).parent
REPO = PACKAGE.parent
INTERNALS = ("numba.core", "from numba import config", "numba.config", "sys.modules[", ".nbi", ".nbc",
             "NUMBA_CACHE_DIR", "THREADING_LAYER", "_reset_overloads", "load_overload")


def test_no_other_module_reaches_into_numba():
    found = []
    for path in sorted(PACKAGE.rglob("*.py")):
        if path.name == "numba_support.py":
            continue
        text = path.read_text()
        found += [f"{path.relative_to(REPO)}: {word}" for word in INTERNALS if word in text]
    assert found == []


def test_the_installed_numba_is_a_tested_one_and_says_nothing():
    assert numba_support.version_problem() is None
    assert numba_support.numba_version() == numba.__version__
    stream = io.StringIO()
    assert numba_support.check_version(stream) is None and stream.getvalue() == ""


def test_another_numba_is_named_with_the_tested_range():
    for other in ("0.67.1", "0.69.0", "1.0.0rc1"):
        text = numba_support.version_problem(other)
        assert text.startswith(f"pyliggghts: numba {other} is not a version pyliggghts was tested with (0.68.x)")
        assert "pip install 'numba>=0.68,<0.69'" in text
    assert numba_support.version_problem("0.68.0") is None and numba_support.version_problem("0.68.5") is None


def test_pyproject_pins_the_tested_releases():
    pin = re.search(r'"numba>=([\d.]+),<([\d.]+)"', (REPO / "pyproject.toml").read_text())
    low, high = numba_support._major_minor(pin.group(1)), numba_support._major_minor(pin.group(2))
    assert low == numba_support.TESTED[0]
    assert high == (numba_support.TESTED[1][0], numba_support.TESTED[1][1] + 1)


def test_is_cached_reads_numbas_index_file_names(tmp_path, monkeypatch):
    monkeypatch.setattr(numba.config, "CACHE_DIR", "")
    module = tmp_path / "loop.py"
    module.write_text("")
    assert not numba_support.is_cached(str(module), "advance")
    (tmp_path / "__pycache__").mkdir()
    (tmp_path / "__pycache__" / "loop.advance-12.py311.nbi").write_bytes(b"")
    assert numba_support.is_cached(str(module), "advance")
    assert not numba_support.is_cached(str(module), "adv")


def test_is_cached_looks_only_where_numba_reads_with_a_cache_dir(tmp_path, monkeypatch):
    # a first run with NUMBA_CACHE_DIR set must compile everything, whatever lies beside the sources
    base = tmp_path / "cache"
    monkeypatch.setattr(numba.config, "CACHE_DIR", str(base))
    module = tmp_path / "src" / "loop.py"
    module.parent.mkdir()
    module.write_text("")
    (module.parent / "__pycache__").mkdir()
    (module.parent / "__pycache__" / "loop.advance-12.py311.nbi").write_bytes(b"")
    assert not numba_support.is_cached(str(module), "advance")
    folder = numba_support.cache_folders(str(module.parent))[-1]
    os.makedirs(folder)
    open(os.path.join(folder, "loop.advance-12.py311.nbi"), "wb").close()
    assert numba_support.is_cached(str(module), "advance")


def test_experimental_feature_warnings_are_silenced(recwarn):
    import warnings

    from numba.core.errors import NumbaExperimentalFeatureWarning

    with warnings.catch_warnings():
        numba_support.quiet_experimental_feature_warnings()
        warnings.warn("first-class function types are experimental", NumbaExperimentalFeatureWarning, stacklevel=1)
    assert not [w for w in recwarn if issubclass(w.category, NumbaExperimentalFeatureWarning)]
