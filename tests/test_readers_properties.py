"""Property tests: any byte string gives a SpectralSet or an InputError; round trips are exact."""

from __future__ import annotations

import atexit
import csv
import io
import itertools
import os
import re
import shutil
import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from sharprgb.errors import InputError
from sharprgb.readers import read_illuminant_spectrum, read_spectra
from sharprgb.spectra import SpectralSet, check_reflectances

DATA = Path(__file__).parent / "data"
SHARED_CORPUS = Path(__file__).resolve().parents[2] / "shared" / "data" / "corpus" / "spectral"
REAL = sorted(p for p in DATA.iterdir() if p.suffix in (".txt", ".csv", ".ti3", ".sp"))
REAL += sorted(SHARED_CORPUS.glob("*")) if SHARED_CORPUS.is_dir() else []
REAL_BYTES = [p.read_bytes() for p in REAL]

# More examples for a deeper search: SHARPRGB_HYPOTHESIS_EXAMPLES=5000 pytest tests/test_readers_*
EXAMPLES = int(os.environ.get("SHARPRGB_HYPOTHESIS_EXAMPLES", "60"))
FAST = settings(max_examples=EXAMPLES, deadline=None, suppress_health_check=[HealthCheck.too_slow])
_TMP = Path(tempfile.mkdtemp(prefix="sharprgb-readers-"))
atexit.register(shutil.rmtree, _TMP, ignore_errors=True)
_COUNTER = itertools.count()


def _file(data: bytes, suffix: str = ".txt") -> Path:
    path = _TMP / f"case{next(_COUNTER)}{suffix}"
    path.write_bytes(data)
    return path


def _read_or_refuse(data: bytes) -> None:
    """Both readers either succeed with checked spectra or raise InputError with a sane line."""
    path = _file(data)
    lines = len(re.split(rb"\r\n|\r|\n", data))
    for reader in (read_spectra, read_illuminant_spectrum):
        try:
            spectra = reader(path)
        except InputError as error:
            assert error.path == str(path)
            assert error.line is None or 1 <= error.line <= lines
            assert str(error).startswith(str(path))
        else:
            assert isinstance(spectra, SpectralSet)
            assert np.all(np.isfinite(spectra.values)) and np.all(spectra.values >= 0)
            if reader is read_spectra:
                check_reflectances(spectra)
            else:
                assert len(spectra) == 1


# --- anything in, only InputError out ----------------------------------------------------------

@FAST
@given(st.binary(max_size=400))
def test_random_bytes(data):
    _read_or_refuse(data)


TOKENS = ["CGATS.17", "CTI3", "SPECT", "BEGIN_DATA_FORMAT", "END_DATA_FORMAT", "BEGIN_DATA",
          "END_DATA", "NUMBER_OF_FIELDS", "NUMBER_OF_SETS", "SPECTRAL_BANDS", "SPECTRAL_START_NM",
          "SPECTRAL_END_NM", "SAMPLE_NAME", "SAMPLE_ID", "nm400", "SPEC_550", "SPECTRAL_NM_700",
          "SPECTRAL_NM", "SPECTRAL_DEC", "wavelength", "400", "700", "0,5", "0.5", "150", "-1",
          "nan", "1e999", "2", '"', '"a b"', "#", ",", ";", "\t", " ", "\n", "\r\n",
          ">>>>>Begin Processed Spectral Data<<<<<", ">>>>>End Processed Spectral Data<<<<<"]


@FAST
@given(st.lists(st.sampled_from(TOKENS), max_size=80))
def test_random_token_soup(tokens):
    _read_or_refuse("".join(tokens).encode())


@FAST
@given(st.sampled_from(REAL_BYTES), st.floats(0, 1))
def test_truncated_real_files(data, where):
    _read_or_refuse(data[: int(where * len(data))])


@FAST
@given(st.sampled_from(REAL_BYTES), st.data())
def test_lines_deleted_duplicated_or_swapped(data, draw):
    lines = data.splitlines(keepends=True)
    i = draw.draw(st.integers(0, len(lines) - 1))
    j = draw.draw(st.integers(0, len(lines) - 1))
    action = draw.draw(st.sampled_from(["delete", "duplicate", "swap"]))
    if action == "delete":
        del lines[i]
    elif action == "duplicate":
        lines.insert(j, lines[i])
    else:
        lines[i], lines[j] = lines[j], lines[i]
    _read_or_refuse(b"".join(lines))


MANGLED = ["", "nan", "-NaN", "inf", "-1", "-0.0001", "1e999", "1e-999", "abc", "1,2,3", "1.2.3",
           "0x10", "1_0", "\u0663", "1e5", "999999999999999999999", '"', '""', "\t", "  ", "#"]


@FAST
@given(st.sampled_from(REAL_BYTES), st.data())
def test_fields_deleted_duplicated_or_numbers_mangled(data, draw):
    text = data.decode("utf-8", errors="replace")
    cells = re.split(r"([\t ;,]+|\r?\n)", text)  # keeps the separators at odd indices
    k = 2 * draw.draw(st.integers(0, len(cells) // 2))
    k = min(k, len(cells) - 1)
    action = draw.draw(st.sampled_from(["delete", "duplicate", "mangle"]))
    if action == "delete":
        del cells[k: k + 2]
    elif action == "duplicate":
        cells[k:k] = cells[k: k + 2]
    else:
        cells[k] = draw.draw(st.sampled_from(MANGLED))
    _read_or_refuse("".join(cells).encode())


# --- round trips -------------------------------------------------------------------------------

NAME = st.text(st.sampled_from("abcXYZ019 -()./é"), min_size=1, max_size=12).map(str.strip).filter(
    lambda s: s != "" and not re.fullmatch(r"[0-9., ]+", s) and "  " not in s)


@st.composite
def spectral_sets(draw):
    start = draw(st.integers(300, 400))
    step = draw(st.sampled_from([1, 2.5, 5, 10, 20]))
    bands = int(np.ceil((700 - start) / step)) + 1 + draw(st.integers(0, 3))
    wavelengths = start + step * np.arange(bands)
    names = draw(st.lists(NAME, min_size=1, max_size=4, unique=True))
    values = draw(st.lists(st.lists(st.floats(0, 1), min_size=bands, max_size=bands),
                           min_size=len(names), max_size=len(names)))
    return names, wavelengths, np.array(values)


def _csv_by_column(names, wavelengths, values, delimiter):
    out = io.StringIO()
    writer = csv.writer(out, delimiter=delimiter, lineterminator="\n")
    writer.writerow(["wavelength", *names])
    for j, nm in enumerate(wavelengths):
        writer.writerow([repr(float(nm)), *(repr(float(v)) for v in values[:, j])])
    return out.getvalue()


def _csv_by_row(names, wavelengths, values, delimiter):
    out = io.StringIO()
    writer = csv.writer(out, delimiter=delimiter, lineterminator="\r\n")
    writer.writerow(["name", *(f"{nm:g}nm" for nm in wavelengths)])
    for name, row in zip(names, values, strict=True):
        writer.writerow([name, *(repr(float(v)) for v in row)])
    return out.getvalue()


def _cgats(names, wavelengths, values, spelling, separator):
    quote = '"{}"' if separator == " " else "{}"
    fields = ["SAMPLE_ID", "SAMPLE_NAME", *(spelling.format(f"{nm:g}") for nm in wavelengths)]
    rows = [separator.join([str(i + 1), quote.format(name), *map(repr, map(float, row))])
            for i, (name, row) in enumerate(zip(names, values, strict=True))]
    return "\n".join(["CGATS.17", f'ORIGINATOR "{names[0]}"  # comment',
                      f"NUMBER_OF_FIELDS\t{len(fields)}", "BEGIN_DATA_FORMAT",
                      separator.join(fields), "END_DATA_FORMAT", f"NUMBER_OF_SETS {len(rows)}",
                      "BEGIN_DATA", *rows, "END_DATA", ""])


@settings(max_examples=EXAMPLES + 20, deadline=None)
@given(spectral_sets(), st.sampled_from(["column", "row", "cgats"]),
       st.sampled_from([",", ";", "\t"]), st.sampled_from(["SPECTRAL_NM_{}", "nm{}", "SPEC_{}"]),
       st.booleans())
def test_round_trip(spectral, layout, delimiter, spelling, percent):
    names, wavelengths, values = spectral
    written = values * 100 if percent else values
    if layout == "column":
        text = _csv_by_column(names, wavelengths, written, delimiter)
    elif layout == "row":
        text = _csv_by_row(names, wavelengths, written, delimiter)
    else:
        text = _cgats(names, wavelengths, written, spelling, " " if delimiter == "," else "\t")
    spectra = read_spectra(_file(text.encode("utf-8")))
    assert spectra.names == tuple(names)
    np.testing.assert_array_equal(spectra.wavelengths, wavelengths)
    scaled = percent and written.max() > 1.5
    if scaled:
        np.testing.assert_allclose(spectra.values, written / 100, rtol=1e-15, atol=0)
    else:
        np.testing.assert_array_equal(spectra.values, written)
    assert any("percent" in note for note in spectra.notes) == bool(written.max() > 1.5)


@pytest.mark.parametrize("path", REAL, ids=[p.name for p in REAL])
def test_real_files_read_or_refuse(path):
    _read_or_refuse(path.read_bytes())
