"""The compiled dump line (%d and %g) against Python's %, which prints what C's printf prints."""

import io

import numpy as np
import pytest

from pyliggghts.io.cformat_compiled import DOUBLE, INT, _put_g, format_block, row_bytes, wrapped_text, write_rows


def _exact_g(values, prec=6):
    return ["%.*g " % (prec, v) for v in values]  # noqa: UP031 (Python's % is C's printf, the reference)


def _compiled_g(values, prec=6):
    """Each value's text from the compiled path, or None where it leaves the value to Python."""
    if prec != 6:
        out = np.empty(64, np.uint8)
        texts = []
        for v in values:
            end = _put_g(out, 0, v, prec)
            texts.append(None if end < 0 else out[:end].tobytes().decode() + " ")
        return texts
    n = len(values)
    out = np.empty(row_bytes(1) * n, np.uint8)
    ends = np.empty(n, np.int64)
    format_block(np.zeros((n, 0), np.int64), np.asarray(values, np.float64).reshape(n, 1),
                 np.array([DOUBLE]), np.array([0]), 0, n, out, ends)
    texts, start = [], 0
    for e in ends:
        if e < 0:
            texts.append(None)
            start = -1 - e
        else:
            texts.append(out[start:e - 1].tobytes().decode())  # (without the newline)
            start = e
    return texts


def _special_values():
    powers = [10.0**k for k in range(-62, 63)]
    values = [0.0, -0.0, 1.0, -1.0, 0.5, 1.5, 2.5, 0.1, 0.3, 1 / 3, 2 / 3, 99999.95, 9.999995, 999999.5,
              1e-4 * 0.99999, 123456.5, 1234565.0, np.inf, -np.inf, np.nan, 5e-324, 1e-310, 1.7976931348623157e308]
    values += powers + [np.nextafter(p, 0.0) for p in powers] + [np.nextafter(p, np.inf) for p in powers]
    values += [k * 0.5 for k in range(-3000, 3000)] + [k / 8.0 for k in range(-20000, 20000, 7)]
    return np.array(values)


@pytest.mark.parametrize("decade", range(-66, 67, 3))
@pytest.mark.parametrize("prec", [6, 11])
def test_g_prints_what_printf_prints_across_the_range(decade, prec):
    rng = np.random.default_rng(decade + 100)
    values = rng.random(20_000 if prec == 6 else 4_000) * 10.0**decade
    values[::2] *= -1.0
    got = _compiled_g(values, prec)
    for v, text, want in zip(values, got, _exact_g(values, prec), strict=True):
        assert text is None or text == want, repr(v)
    if -55 <= decade <= 55:  # inside the compiled range almost every value is compiled
        assert sum(t is None for t in got) <= (2 if prec == 6 else 40)


@pytest.mark.parametrize("prec", [6, 11])
def test_g_of_ties_powers_of_ten_and_non_finite_numbers(prec):
    values = _special_values()
    got = _compiled_g(values, prec)
    for v, text, want in zip(values, got, _exact_g(values, prec), strict=True):
        assert text is None or text == want, repr(v)
    if prec != 6:
        return
    left = {float(v) for v, t in zip(values, got, strict=True) if t is None}
    # the exact halves (1.5 has 2 digits: no tie; 1234565 and 999999.5 are ties at six digits),
    # the values beyond 1e+/-60 and the ones that are not finite go to Python's exact conversion
    assert {1234565.0, 999999.5, 123456.5}.issubset(left) and 1.5 not in left and 0.1 not in left
    assert {1e-62, 1e62}.issubset(left) and np.isinf(list(left)).any()
    assert got[list(values).index(1.0)] == "1 " and got[1] == "-0 "


def test_a_dump_block_with_rows_left_to_python_is_the_whole_text():
    rng = np.random.default_rng(5)
    n = 10_000
    ids = np.arange(1, n + 1, dtype=np.int64)
    big = rng.integers(-2**63, 2**63 - 1, n, dtype=np.int64)
    big[:2] = (-2**63, 2**63 - 1)
    x = rng.normal(size=n) * 10.0 ** rng.integers(-8, 8, n)
    x[[17, 4095, 4096, 9999]] = (1234565.0, np.nan, 999999.5, 2.5e70)  # rows that go to Python
    y = rng.random(n) * 0.2
    columns, is_int = [ids, x, big, y], [True, False, True, False]
    line = "%d %g %d %g \n"
    fp = io.BytesIO()
    write_rows(fp, columns, is_int, line)
    want = "".join(line % (int(a), float(b), int(c), float(d)) for a, b, c, d in zip(ids, x, big, y, strict=True))
    assert fp.getvalue().decode() == want


def test_integers_print_as_d():
    values = np.array([0, 7, -7, 10, -10, 123456789, -2**63, 2**63 - 1], dtype=np.int64)
    n = len(values)
    out = np.empty(row_bytes(1) * n, np.uint8)
    ends = np.empty(n, np.int64)
    assert format_block(values.reshape(n, 1), np.zeros((n, 0)), np.array([INT]), np.array([0]), 0, n, out,
                        ends) == 0
    assert out[:ends[-1]].tobytes().decode() == "".join("%d \n" % v for v in values)  # noqa: UP031


def _vtk_layout(value_format, values, per_line=9):
    """VTK's ASCII array: each value with its format, a newline after every ``per_line`` values
    and one more at the end."""
    lines = [values[k:k + per_line] for k in range(0, len(values), per_line)]
    text = "\n".join("".join(value_format % v for v in line) for line in lines)
    return (text + ("\n" if len(values) % per_line == 0 and len(values) else "") + "\n").encode()


@pytest.mark.parametrize("n", [0, 1, 9, 10, 1000])
@pytest.mark.parametrize("vtype", ["int", "float", "double"])
def test_vtk_arrays_print_as_their_formats_with_values_left_to_python(n, vtype):
    rng = np.random.default_rng(n)
    if vtype == "int":
        values, fmt, prec = rng.integers(-10**12, 10**12, n), "%d ", 0
    else:
        values = rng.normal(size=n) * 10.0 ** rng.integers(-9, 9, n)
        if n >= 10:
            # left to Python (at a line's end too)
            values[[3, 8, n - 1]] = (1234565.0, np.nan, 2.5e70 if vtype == "double" else -np.inf)
        if vtype == "float":
            values = values.astype(np.float32).astype(np.float64)
        fmt, prec = ("%g ", 6) if vtype == "float" else ("%.11g ", 11)
    assert wrapped_text(values, fmt, prec) == _vtk_layout(fmt, values.tolist())
