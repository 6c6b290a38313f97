"""Read spectra from CSV and other delimited text (comma, semicolon, tab or whitespace).

Two layouts: a wavelength column with one column per spectrum (the header names them), or the
transposed table with one row per sample and wavelength headers (``380``, ``380nm``, ``nm380``).
Lines starting with ``#`` are comments. With semicolon, tab or whitespace separators a decimal
comma (``0,18``) is read as a decimal point.
"""

from __future__ import annotations

import csv
import re
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.readers.bulk import PlainRows
from sharprgb.readers.common import NumberReader, Parsed, split_quoted, wavelength_of_label
from sharprgb.spectra import REQUIRED_RANGE_NM

__all__ = ["parse_delimited"]

_WAVELENGTH_HEADER = re.compile(
    r"(wavelengths?|wl|nm|lambda|λ)(\s*[_ ]?\s*[(\[]?\s*nm\s*[)\]]?)?", re.IGNORECASE
)
_NAME_HEADERS = ("sample_name", "samplename", "name", "sample", "sample_id", "sampleid", "id")
_DELIMITERS = {"\t": "tab", ";": "semicolon", ",": "comma"}


def _cells(line: str, delimiter: str | None) -> list[str]:
    if delimiter is None:
        cells = split_quoted(line)
    else:
        try:
            cells = next(csv.reader([line], delimiter=delimiter), [])
        except csv.Error:
            cells = line.split(delimiter)
    return [c.strip() for c in cells]


def _fit(cells: list[str], width: int) -> list[str]:
    """``cells`` less any empty cells past ``width`` (a trailing delimiter)."""
    while len(cells) > width and not cells[-1]:
        cells.pop()
    return cells


def _delimiter(rows: list[tuple[int, str]]) -> str | None:
    """The delimiter that splits the header and the next line into the same number (>1) of cells."""
    header, following = rows[0][1], rows[1][1] if len(rows) > 1 else rows[0][1]
    for delimiter in _DELIMITERS:
        width = len(_cells(header, delimiter))
        if width > 1 and width == len(_cells(following, delimiter)):
            return delimiter
    return next((d for d in _DELIMITERS if d in header), None)


_BLANK_OR_COMMENT = ("", " ", "\t", "#", "\f", "\v")


def _is_data(line: str) -> bool:
    """Whether ``line`` is neither blank nor a ``#`` comment (the slow test, for lines that
    start with a blank or ``#``)."""
    stripped = line.strip()
    return bool(stripped) and not stripped.startswith("#")


def parse_delimited(lines: list[str], path: str) -> Parsed:
    """Parse delimited text into a :class:`Parsed` table.

    Raises
    ------
    InputError
        For no data, a row with the wrong number of cells, a non-number, or no spectra.
    """
    rows = [(k + 1, line) for k, line in enumerate(lines)
            if line[:1] not in _BLANK_OR_COMMENT or _is_data(line)]
    if not rows:
        raise InputError(path, "no data: the file is empty or holds only comments",
                         line=len(lines) or None)
    delimiter = _delimiter(rows)
    number = NumberReader(path)
    dialect = f"delimited text ({_DELIMITERS.get(delimiter or '', 'whitespace')}-separated"
    header_line = rows[0][0]
    header = _fit(_cells(rows[0][1], delimiter), 1)
    if all(number.is_number(c) for c in header):
        stem = Path(path).stem or "spectrum"
        names = [stem] if len(header) == 2 else [f"{stem} {k}" for k in range(1, len(header))]
        labels = [f"column {k}" for k in range(1, len(header) + 1)]
        body = _Body(rows, delimiter, len(header))
        parsed = _by_column(path, names, header_line, labels, 0, body, number)
        parsed.notes.insert(0, "no header row: first column is wavelength, names from the file")
    else:
        body = _Body(rows[1:], delimiter, len(header))
        spectral = [k for k, c in enumerate(header)
                    if wavelength_of_label(c, bare=True) is not None]
        first_column = body.first_cells()
        wavelength_rows = bool(first_column) and all(
            number.is_number(c) and float(c.replace(",", ".")) >= 100 for c in first_column)
        if wavelength_rows and len(spectral) >= 2:
            # Both readings possible (sample IDs >= 100 under wavelength labels): the one whose
            # wavelengths cover the visible range wins; the first column if both do.
            by_row = [float(c.replace(",", ".")) for c in first_column]
            by_header = [wavelength_of_label(header[k], bare=True) for k in spectral]
            wavelength_rows = _covers_visible(by_row) or not _covers_visible(by_header)
        if len(spectral) >= 2 and not wavelength_rows:
            parsed = _by_row(path, header_line, header, spectral, body, number)
            dialect += ", one row per sample"
        else:
            wl_col = next((k for k, c in enumerate(header) if _WAVELENGTH_HEADER.fullmatch(c)), 0)
            names = [c or f"column {k + 1}" for k, c in enumerate(header) if k != wl_col]
            parsed = _by_column(path, names, header_line, header, wl_col, body, number)
            parsed.notes.insert(0, f'wavelengths from column "{header[wl_col]}"')
            dialect += ", one column per spectrum"
    parsed.dialect = dialect + ")"
    if number.comma_seen:
        parsed.notes.append("decimal comma read as decimal point")
    return parsed


def _covers_visible(wavelengths: list[float]) -> bool:
    """Whether ``wavelengths`` increase strictly and span :data:`REQUIRED_RANGE_NM`."""
    low, high = REQUIRED_RANGE_NM
    steps = np.diff(wavelengths)
    return bool(len(wavelengths) >= 2 and np.all(steps > 0) and wavelengths[0] <= low
                and wavelengths[-1] >= high)


class _Body(PlainRows):
    """The data rows: read by numpy when plain, else split into cells (once, on demand)."""

    _table: list[tuple[int, list[str]]] | None = None

    @property
    def table(self) -> list[tuple[int, list[str]]]:
        if self._table is None:
            self._table = [(lineno, _cells(text, self.delimiter)) for lineno, text in self.rows]
        return self._table

    def first_cells(self) -> list[str]:
        if self.plain:
            return self.cells(0)
        return [cells[0] if cells else "" for _, cells in self.table]


def _by_column(path, names, header_line, header, wl_col, body: _Body, number) -> Parsed:
    if not names:
        raise InputError(path, "only one column: no spectra next to the wavelengths",
                         line=header_line)
    if not body.rows:
        raise InputError(path, "no data rows after the header", line=header_line)
    columns = [k for k in range(len(header)) if k != wl_col]
    lines = body.lines
    block = body.numbers([wl_col, *columns])
    if block is not None:
        wavelengths, values = block[:, 0], block[:, 1:]
    else:
        wavelengths, values = [], []
        for lineno, cells in body.table:
            cells = _row_cells(path, cells, header, lineno)
            wavelengths.append(number(cells[wl_col], lineno, header[wl_col]))
            values.append([number(cells[k], lineno, names[i]) for i, k in enumerate(columns)])
    return Parsed(path, "", names, [header_line] * len(names), np.asarray(wavelengths),
                  [header[wl_col]] * len(lines), lines, np.asarray(values).T,
                  lambda i, j: (lines[j], names[i]))


def _row_cells(path, cells: list[str], header: list[str], lineno: int) -> list[str]:
    """``cells`` fitted to the header; a row of another length is an :class:`InputError`."""
    cells = _fit(cells, len(header))
    if len(cells) != len(header):
        column = header[len(cells)] if len(cells) < len(header) else header[-1]
        raise InputError(path, f"row has {len(cells)} cells, the header has {len(header)}",
                         line=lineno, field=column or f"column {len(cells) + 1}")
    return cells


def _by_row(path, header_line, header, spectral, body: _Body, number) -> Parsed:
    if not body.rows:
        raise InputError(path, "no data rows after the header", line=header_line)
    others = [k for k in range(len(header)) if k not in spectral]
    lowered = [header[k].lower().replace(" ", "_") for k in others]
    name_col = next((others[lowered.index(n)] for n in _NAME_HEADERS if n in lowered),
                    others[0] if others else None)
    values = body.numbers(spectral)
    if values is not None:
        lines = body.lines
        cells = body.cells(name_col) if name_col is not None else [""] * len(lines)
        names = [name or f"line {lineno}" for name, lineno in zip(cells, lines, strict=True)]
    else:
        names, lines, values = [], [], []
        for lineno, cells in body.table:
            cells = _row_cells(path, cells, header, lineno)
            names.append((cells[name_col] if name_col is not None else "") or f"line {lineno}")
            lines.append(lineno)
            values.append([number(cells[k], lineno, header[k]) for k in spectral])
    notes = []
    if name_col is not None:
        notes.append(f'names from column "{header[name_col]}"')
    ignored = [header[k] for k in others if k != name_col]
    if ignored:
        notes.append(f"ignored non-spectral columns: {', '.join(ignored)}")
    wavelengths = np.array([wavelength_of_label(header[k], bare=True) for k in spectral])
    return Parsed(path, "", names, lines, wavelengths, [header[k] for k in spectral],
                  [header_line] * len(spectral), np.asarray(values),
                  lambda i, j: (lines[i], header[spectral[j]]), notes)
