"""The pyliggghts command line: liggghts' flags, exit status, error lines, packaging."""

import os
import platform
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from pyliggghts import cli

REPO = Path(__file__).resolve().parents[1]


def main(capsys, *argv):
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.fixture
def deck(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)

    def write(text, name="in.deck"):
        (tmp_path / name).write_text(text)
        return name

    return write


def test_help(capsys):
    status, out, _ = main(capsys, "-h")
    assert status == 0 and "-in FILE" in out and "-var NAME VALUE" in out


def test_list_styles_comes_from_the_registry(capsys):
    from pyliggghts import registry

    status, out, _ = main(capsys, "--list-styles")
    assert status == 0
    assert out.splitlines()[:-1] == registry.listing()
    assert out.splitlines()[-1] == "tools (pyliggghts TOOL -h): crosscheck, chart, vtk, compile, check"
    assert "  variable" in out.splitlines() and "  jump" in out.splitlines()


def test_help_and_the_readme_list_the_same_flags_and_tools(capsys):
    """-h and the README's tables are made from cli.FLAGS and cli.TOOLS; the README holds them as
    ``readme_tables()`` renders them, between its two markers."""
    from pathlib import Path

    from pyliggghts import cli

    status, out, _ = main(capsys, "-h")
    lines = out.splitlines()
    for spellings, meaning in cli.FLAGS + cli.TOOLS:
        row = [ln for ln in lines if ln.startswith(f"  {', '.join(spellings)} ")]
        assert len(row) == 1 and row[0].endswith(" " + meaning), spellings
    readme = (Path(__file__).parent.parent / "README.md").read_text()
    begin, end = "<!-- flags: made by pyliggghts.cli.readme_tables() -->\n", "<!-- end of flags -->"
    assert readme[readme.index(begin) + len(begin):readme.index(end)] == cli.readme_tables()
    for flag in ("-package", "--version", "crosscheck", "chart", "vtk"):
        assert flag in out


def test_var_with_several_values_and_default_log(capsys, deck, tmp_path):
    name = deck("print ${a}\nnext a\nprint ${a}-${b}\n")
    status, out, err = main(capsys, "-in", name, "-var", "a", "x", "y", "-var", "b", "-5")
    assert status == 0, err
    assert out.splitlines()[1:] == ["x", "y--5"]
    log = (tmp_path / "log.liggghts").read_text().splitlines()
    assert log[0].startswith("LIGGGHTS (Version") and log[1:3] == ["print ${a}", "print x"]


def test_log_none_screen_file_and_echo(capsys, deck, tmp_path):
    name = deck("print hi\n")
    status, out, _ = main(capsys, "-in", name, "-log", "none", "-screen", "scr.txt", "-echo", "screen")
    assert status == 0 and out == ""
    assert not (tmp_path / "log.liggghts").exists()
    assert (tmp_path / "scr.txt").read_text().splitlines()[1:] == ["print hi", "hi"]
    status, out, _ = main(capsys, "-in", name, "-log", "custom.log", "-screen", "none")
    assert status == 0 and out == ""
    assert (tmp_path / "custom.log").read_text().splitlines()[1:] == ["print hi", "hi"]


def test_short_flags(capsys, deck):
    name = deck("print $v\n")
    status, out, _ = main(capsys, "-i", name, "-v", "v", "short", "-l", "none", "-e", "none", "-sc", "none")
    assert status == 0 and out == ""


def test_ignored_flags_warn(capsys, deck):
    name = deck("print ok\n")
    status, out, _ = main(capsys, "-in", name, "-log", "none", "-sf", "omp", "-nocite", "-partition", "2x1")
    lines = out.splitlines()
    assert status == 0 and lines[-1] == "ok"
    assert sum(line.startswith("WARNING: -") for line in lines) == 3


@pytest.mark.parametrize("argv", [["-bogus"], ["-in"], ["-var", "a"], ["-log"]])
def test_bad_arguments(capsys, argv):
    status, _, err = main(capsys, *argv)
    assert status == 1 and err.strip() == "ERROR: Invalid command-line argument"


def test_missing_input_file(capsys, deck):
    status, _, err = main(capsys, "-in", "no_such.in", "-log", "none")
    assert status == 1 and err.strip() == "ERROR: Cannot open input script no_such.in"


def run_cli(tmp_path, text, *args, stdin=None):
    (tmp_path / "in.deck").write_text(text)
    argv = [sys.executable, "-m", "pyliggghts", "-log", "none", *args]
    if stdin is None:
        argv += ["-in", "in.deck"]
    return subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, input=stdin or "")


def test_deck_on_stdin(tmp_path):
    proc = run_cli(tmp_path, "", stdin="variable a loop 2\nprint $a\n")
    assert proc.returncode == 0 and proc.stdout.splitlines()[1:] == ["1"]


@pytest.mark.parametrize(
    "text, message, line",
    [
        ('print "ok"\nprint "unterminated\n', "Unbalanced quotes in input line", 2),
        ("print ${undefined}\n", "Substitution for illegal variable undefined", 1),
        ("print ${}\n", "Substitution for illegal variable", 1),
        ("jump SELF missing\nprint a\n", "Label wasn't found in input script", 1),
        ("print a\nprint b &\n", "Unexpected end of input script after '&' continuation", 2),
        ("include in.deck\n", "Too many nested input files", 1),
        ("variable a equal 1/0\nprint $a\n", "Divide by 0 in variable formula", 2),
        ("print $(1/(2-2))\n", "Divide by 0 in variable formula", 1),
        ("not_a_command 1\n", "Unknown command: not_a_command 1", 1),
    ],
)
def test_hostile_input_is_one_error_line_and_exit_1(tmp_path, text, message, line):
    proc = run_cli(tmp_path, text)
    assert proc.returncode == 1
    assert "Traceback" not in proc.stderr + proc.stdout
    (error,) = [x for x in proc.stderr.splitlines() if x.startswith("ERROR")]
    assert error.startswith(f"ERROR: {message}") and error.endswith(f"(in.deck:{line})")


def test_error_is_also_written_to_the_log(tmp_path):
    (tmp_path / "in.deck").write_text("print a\nbogus_cmd\n")
    proc = subprocess.run(
        [sys.executable, "-m", "pyliggghts", "-in", "in.deck"], cwd=tmp_path, capture_output=True, text=True
    )
    assert proc.returncode == 1
    assert (tmp_path / "log.liggghts").read_text().splitlines()[
        -1
    ] == "ERROR: Unknown command: bogus_cmd (in.deck:2)"


def test_console_script_is_declared():
    text = (REPO / "pyproject.toml").read_text()
    assert 'pyliggghts = "pyliggghts.cli:console_main"' in text


def test_the_command_leaves_without_collecting_numbas_objects(tmp_path):
    """The command's status is main()'s, its log is complete, and the objects alive at its end are
    frozen (out of the interpreter's last collection)."""
    (tmp_path / "in.deck").write_text(
        "atom_style sphere\nunits si\nboundary f f f\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
        "create_atoms 1 single 0.5 0.5 0.5\nfix i all nve/sphere\nrun 3\nbogus_cmd\n")
    code = ("import gc, sys\nfrom pyliggghts.cli import console_main\nsys.argv = ['pyliggghts', '-in', 'in.deck']\n"
            "before = gc.get_freeze_count()\nrc = console_main()\n"
            "print('frozen', before, gc.get_freeze_count() > 10000)\nsys.exit(rc)\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True)
    assert proc.returncode == 1 and "frozen 0 True" in proc.stdout
    assert (tmp_path / "log.liggghts").read_text().splitlines()[-1] == "ERROR: Unknown command: bogus_cmd (in.deck:9)"


def test_wheel_ships_the_grammar_and_works_outside_the_checkout(tmp_path):
    """Build the wheel, unpack it elsewhere, and parse a deck line with its grammar."""
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", str(REPO), "--no-deps", "-q", "-w", str(wheels)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert build.returncode == 0, build.stderr[-2000:]
    (wheel,) = wheels.glob("pyliggghts-*.whl")
    names = zipfile.ZipFile(wheel).namelist()
    assert "pyliggghts/grammar/liggghts.lark" in names and "pyliggghts/grammar/expression.lark" in names
    site = tmp_path / "site"
    zipfile.ZipFile(wheel).extractall(site)
    code = (
        "import pyliggghts, pyliggghts.deck.lines as l, pyliggghts.deck.expression as e;"
        "print(pyliggghts.__file__); print(l.split_words('a \"b c\"')); print(e.parse('1+2').data)"
    )
    env = {**os.environ, "PYTHONPATH": str(site)}
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    where, words, tree = proc.stdout.splitlines()
    assert where.startswith(str(site)) and words == "['a', 'b c']" and tree == "add"


def test_command_line_keeps_scipy_cffi_yaml_and_meshio_out_of_start_up(tmp_path):
    # a stand-in SciPy and cffi that announce their import: numba imports them when present
    for name in ("scipy", "cffi", "yaml"):
        fake = tmp_path / "site" / name
        fake.mkdir(parents=True)
        (fake / "__init__.py").write_text(f"import sys\nsys.stderr.write('{name.upper()}-IMPORTED\\n')\n"
                                          "class FFI:\n    pass\n")
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(tmp_path / "site"), os.environ.get("PYTHONPATH", "")])}
    control = subprocess.run([sys.executable, "-c", "import numba.np.arraymath"], env=env, capture_output=True,
                             text=True, timeout=120)
    assert "SCIPY-IMPORTED" in control.stderr
    control = subprocess.run([sys.executable, "-c", "import sys; sys.modules['scipy'] = None; "
                              "import numba.core.typing.cffi_utils"], env=env, capture_output=True, text=True,
                             timeout=120)
    assert "CFFI-IMPORTED" in control.stderr
    control = subprocess.run([sys.executable, "-c", "import sys; sys.modules['scipy'] = None; "
                              "import numba.core.config"],
                             env=env, capture_output=True, text=True, timeout=120)
    assert "YAML-IMPORTED" in control.stderr
    (tmp_path / "in.deck").write_text(
        "atom_style sphere\nunits si\nboundary f f f\nregion b block 0 1 0 1 0 1\ncreate_box 1 b\n"
        "create_atoms 1 single 0.5 0.5 0.5\nfix i all nve/sphere\nrun 3\n"
        "python_scipy_check\n")
    code = ("import sys\nfrom pyliggghts.cli import main\nrc = main(['-in', 'in.deck', '-log', 'none'])\n"
            "print('meshio loaded:', 'meshio' in sys.modules)\n"
            "print('cffi loaded:', 'cffi' in sys.modules)\n"
            "print('yaml loaded:', 'yaml' in sys.modules)\n"
            "import scipy\nprint('numba loaded:', 'numba.np.arraymath' in sys.modules)\nsys.exit(rc)\n")
    proc = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=env, capture_output=True, text=True)
    # the deck's last line is an unknown command: the run went through the engine and stopped there
    assert proc.returncode == 1 and "Unknown command: python_scipy_check" in proc.stderr
    # SciPy is imported once, by the script afterwards, not by numba during the run
    assert proc.stderr.count("SCIPY-IMPORTED") == 1 and "numba loaded: True" in proc.stdout
    assert proc.stderr.index("ERROR") < proc.stderr.index("SCIPY-IMPORTED")
    # nor are cffi (numba types cffi functions, which no kernel calls) and meshio (0.1 s, for a deck
    # that reads no mesh)
    assert "cffi loaded: False" in proc.stdout and "CFFI-IMPORTED" not in proc.stderr
    # nor PyYAML (numba reads a .numba_config.yaml with it, and the folder has none)
    assert "yaml loaded: False" in proc.stdout and "YAML-IMPORTED" not in proc.stderr
    assert "meshio loaded: False" in proc.stdout


RETAINED = """
import sys
import numpy as np
from pyliggghts.cli import _pin_mmap_threshold

def rss_mb():
    with open("/proc/self/status") as fh:
        return next(int(line.split()[1]) for line in fh if line.startswith("VmRSS")) / 1024

if sys.argv[1] == "pinned":
    _pin_mmap_threshold()
a = np.ones((24 << 20) // 8)  # freeing it raises glibc's threshold to 24 MB (its limit is 32)
del a
before = rss_mb()
b = np.ones((16 << 20) // 8)
del b
print(rss_mb() - before)
"""


@pytest.mark.skipif(platform.libc_ver()[0] != "glibc", reason="glibc's malloc")
def test_command_line_returns_freed_arrays_to_the_system():
    # a 16 MB array freed after a 24 MB one: with glibc's moving threshold it came from the heap
    # and stays resident; with the threshold pinned it is unmapped when freed
    def retained(mode):
        proc = subprocess.run([sys.executable, "-c", RETAINED, mode], capture_output=True, text=True, timeout=120)
        assert proc.returncode == 0, proc.stderr
        return float(proc.stdout)

    assert retained("moving") > 12.0
    assert retained("pinned") < 4.0
