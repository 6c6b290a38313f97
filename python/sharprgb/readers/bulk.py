"""Plain delimited rows read in one pass by numpy: what makes a 200 MB spectral CSV take seconds.

Cell-by-cell parsing in Python (the checks that name file, line and field) costs about a
microsecond per cell, a minute for a 200 MB file.  Most large files are *plain*: every row has
the header's number of cells, no quotes, no decimal commas.  Their numbers go straight to
:func:`numpy.loadtxt`; anything else (and any value numpy refuses) goes back to the careful
path, which then raises the precise :class:`~sharprgb.errors.InputError`.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

__all__ = ["PlainRows", "estimate_read_bytes"]

#: Peak bytes per cell while reading a table, beyond one byte per byte of the file (tracemalloc,
#: files of 20 000-50 000 rows × 82 cells): plain rows read by numpy 18 (measured 13.3 with
#: 4-decimal values, 18.2 with one-digit cells), rows split in Python (quotes, decimal commas,
#: CGATS) 120 (measured 110 for a decimal-comma CSV, 111 for CGATS).
PLAIN_CELL_BYTES = 18
CAREFUL_CELL_BYTES = 120
#: Bytes read from the start of a file to estimate its cells per byte.
SAMPLE_BYTES = 1 << 16

_CGATS = re.compile(rb"^\s*(BEGIN_DATA|NUMBER_OF_FIELDS|CGATS|CTI\d|SPECT)", re.MULTILINE)


class PlainRows:
    """Data rows ``(line, text)`` with ``width`` cells split by ``delimiter`` (``None``: blanks).

    ``plain`` says whether the fast path can read them: same cell count on every row, no
    ``"`` anywhere and no ``,`` unless it is the delimiter.

    Examples
    --------
    >>> rows = PlainRows([(2, "400,0.5"), (3, "700,0.25")], ",", 2)
    >>> rows.plain, rows.numbers([0, 1]).tolist(), rows.cells(0)
    (True, [[400.0, 0.5], [700.0, 0.25]], ['400', '700'])
    """

    def __init__(self, rows: list[tuple[int, str]], delimiter: str | None, width: int) -> None:
        self.rows = rows
        self.delimiter = delimiter
        self.width = width
        self.plain = bool(rows) and self._is_plain()

    def _is_plain(self) -> bool:
        delimiter, width = self.delimiter, self.width
        commas = delimiter != ","  # decimal commas: the careful path reads and notes them
        for _, text in self.rows:
            if '"' in text or commas and "," in text:
                return False
            cells = len(text.split()) if delimiter is None else text.count(delimiter) + 1
            if cells != width:
                return False
        return True

    def numbers(self, columns: list[int]) -> np.ndarray | None:
        """The values of ``columns``, shape (rows, len(columns)); ``None`` unless all parse."""
        if not self.plain:
            return None
        try:
            return np.loadtxt(
                [text for _, text in self.rows], dtype=np.float64, delimiter=self.delimiter,
                usecols=columns, comments=None, ndmin=2, encoding=None,
            )
        except ValueError:
            return None

    def cells(self, column: int) -> list[str]:
        """The stripped text of cell ``column`` of every row (plain rows only)."""
        cached = getattr(self, "_cells", {})
        if column not in cached:
            split = self.delimiter
            cached[column] = [text.split(split, column + 1)[column].strip()
                              for _, text in self.rows]
            self._cells = cached
        return cached[column]

    @property
    def lines(self) -> list[int]:
        """The 1-based line of each row."""
        return [line for line, _ in self.rows]


def estimate_read_bytes(path: str | Path, size: int) -> tuple[int, int]:
    """Peak bytes and number of cells to read the ``size``-byte text table ``path``, estimated
    from its first :data:`SAMPLE_BYTES` before the file is read.

    Cells per byte come from the sampled data lines (the header and a cut last line left out);
    whether they take numpy's plain path or the careful one follows :class:`PlainRows`' test.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "t.csv"
    >>> _ = path.write_text("nm,a,b\\n400,0.5,0.25\\n700,0.5,0.25\\n")
    >>> estimate_read_bytes(path, path.stat().st_size)
    (159, 7)
    """
    with open(path, "rb") as handle:
        head = handle.read(SAMPLE_BYTES)
    careful = bool(_CGATS.search(head))
    lines = head.decode("latin-1").splitlines()
    whole = lines[:-1] if len(head) == SAMPLE_BYTES else lines  # the last one cut by the sample
    data = [line for line in whole[1:] if line.strip() and not line.lstrip().startswith("#")]
    data = data or lines  # lines longer than the sample: their start stands for the rest
    cells = sampled = 0
    for line in data:
        # A comma beside a tab or semicolon is a decimal comma (as parse_delimited reads it).
        delimiter = next((d for d in "\t;," if d in line), None)
        width = max(line.count(delimiter) + 1 if delimiter else 0, len(line.split()))
        careful = careful or '"' in line or delimiter != "," and "," in line
        cells += width
        sampled += len(line) + 1
    per_byte = cells / sampled if sampled else 0.5  # one-character cells: the worst case
    total = int(size * per_byte)
    per_cell = CAREFUL_CELL_BYTES if careful else PLAIN_CELL_BYTES
    return size + total * per_cell, total
