"""Read Ocean Optics SpectraSuite / OceanView text exports (one spectrum, ``key: value`` header)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.readers.common import NumberReader, Parsed

__all__ = ["BEGIN_MARK", "parse_oceanoptics"]

BEGIN_MARK = ">>>>>Begin"
_END_MARK = ">>>>>End"


def parse_oceanoptics(lines: list[str], path: str) -> Parsed:
    """Parse the wavelength/value pairs between the ``>>>>>Begin`` and ``>>>>>End`` markers.

    Raises
    ------
    InputError
        For a missing end marker (truncated file), a line without two numbers, or a non-number.
    """
    begin = next(k for k, line in enumerate(lines) if line.startswith(BEGIN_MARK))
    end = next((k for k in range(begin + 1, len(lines)) if lines[k].startswith(_END_MARK)), None)
    if end is None:
        raise InputError(path, f"truncated file: {lines[begin].strip()} (line {begin + 1}) has "
                         f"no {_END_MARK} line", line=len(lines), field=_END_MARK)
    header = dict(line.split(":", 1) for line in lines[:begin] if ":" in line)
    number = NumberReader(path)
    wavelengths, values, where = [], [], []
    for k in range(begin + 1, end):
        cells = lines[k].split()
        if not cells:
            continue
        if len(cells) != 2:
            raise InputError(path, f"expected wavelength and value, found {len(cells)} cells",
                             line=k + 1, field="wavelength" if not cells else "value")
        wavelengths.append(number(cells[0], k + 1, "wavelength"))
        values.append(number(cells[1], k + 1, "value"))
        where.append(k + 1)
    if not values:
        raise InputError(path, "no data between the markers", line=begin + 1)
    name = Path(path).stem or "spectrum"
    return Parsed(
        path, "Ocean Optics SpectraSuite text", [name], [begin + 1], np.array(wavelengths),
        ["wavelength"] * len(where), where, np.array([values]), lambda i, j: (where[j], "value"),
        metadata={"header": {k.strip(): v.strip() for k, v in header.items()}},
    )
