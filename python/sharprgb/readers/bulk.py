"""Plain delimited rows read in one pass by numpy: what makes a 200 MB spectral CSV take seconds.

Cell-by-cell parsing in Python (the checks that name file, line and field) costs about a
microsecond per cell, a minute for a 200 MB file.  Most large files are *plain*: every row has
the header's number of cells, no quotes, no decimal commas.  Their numbers go straight to
:func:`numpy.loadtxt`; anything else (and any value numpy refuses) goes back to the careful
path, which then raises the precise :class:`~sharprgb.errors.InputError`.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PlainRows"]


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
