"""The one-pass numpy reader of plain delimited rows gives what the careful reader gives."""

from __future__ import annotations

from pathlib import Path

import pytest
from numpy.testing import assert_array_equal

from sharprgb.errors import InputError
from sharprgb.readers import read_spectra
from sharprgb.readers.bulk import PlainRows

DATA = Path(__file__).parent / "data"


@pytest.mark.parametrize("name", ["colour_colorchecker_n_ohta.csv",
                                  "colour_colorchecker_n_ohta_transposed.csv"])
def test_plain_and_careful_paths_agree_on_shipped_files(tmp_path, name):
    lines = (DATA / name).read_text().splitlines()
    delimiter = "\t" if "\t" in lines[0] else ","
    header = lines[0].split(delimiter)
    # A quoted header cell is the same name, but rows with a quote go the careful way.
    quoted = [lines[0], *lines[1:]]
    cells = lines[1].split(delimiter)
    cells[0] = f'"{cells[0]}"'
    quoted[1] = delimiter.join(cells)
    careful_file = tmp_path / f"quoted_{name}"
    careful_file.write_text("\n".join(quoted) + "\n")
    plain, careful = read_spectra(DATA / name), read_spectra(careful_file)
    assert plain.names == careful.names and len(header) > 2
    assert_array_equal(plain.wavelengths, careful.wavelengths)
    assert_array_equal(plain.values, careful.values)
    assert plain.lines == careful.lines


def test_rows_are_plain_only_with_the_header_width_and_no_quotes_or_decimal_commas():
    assert PlainRows([(2, "a,1,2"), (3, "b,3,4")], ",", 3).plain
    assert not PlainRows([(2, "a,1,2"), (3, "b,3,4,5")], ",", 3).plain
    assert not PlainRows([(2, '"a",1,2')], ",", 3).plain
    assert not PlainRows([(2, "a;1,5;2")], ";", 3).plain
    assert PlainRows([(2, "a  1 2"), (3, "b 3\t4")], None, 3).plain
    assert PlainRows([(2, "a,x,2")], ",", 3).numbers([1, 2]) is None  # numpy refuses: careful


def test_a_bad_number_in_a_large_plain_file_is_named_by_the_careful_path(tmp_path):
    wavelengths = list(range(380, 781, 10))
    rows = [f"s{k}," + ",".join("0.5" for _ in wavelengths) for k in range(2000)]
    rows[1500] = rows[1500].replace(",0.5", ",0x5", 1)  # hex: numpy and the reader refuse
    path = tmp_path / "big.csv"
    path.write_text("name," + ",".join(map(str, wavelengths)) + "\n" + "\n".join(rows) + "\n")
    with pytest.raises(InputError) as error:
        read_spectra(path)
    assert (error.value.line, error.value.field) == (1502, "380")
    assert "0x5" in error.value.message
