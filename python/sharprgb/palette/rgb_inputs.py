"""RGB-only materials (the paper's "data mixing problem"): read them, and upsample them to spectra.

An RGB-only material has no spectrum, so there are two honest ways to put it beside measured
ones in a prefiltered palette:

``passthrough``
    Use the color as it is, converted into the rendering space (its white stays white).  Under
    any illuminant it renders as if von Kries adaptation were exact for it.
``mallett2019``, ``jakob2019``
    Guess a smooth reflectance that has this color under D65 (Mallett & Yuksel 2019's
    three-basis sRGB upsampling, or Jakob & Hanika 2019's sigmoid spectra, both from
    colour-science), then prefilter it like a measured spectrum.  Mallett 2019 covers only the
    sRGB gamut [0, 1]; Jakob 2019 covers any reflectance color but costs about 0.2 s each.

Input files
-----------
JSON: ``{"encoding": "srgb", "space": "srgb", "materials": [{"name": ..., "rgb": [r, g, b]},
...]}``, a bare list of such entries, or a mapping ``{"name": [r, g, b] | "#rrggbb"}``.  Each
entry may override ``encoding`` and ``space``.  CSV: a header with ``name,r,g,b`` (or
``red,green,blue``) and optional ``encoding`` and ``space`` columns.

``encoding`` is ``srgb`` (the default: display-encoded sRGB, values 0-1, or 0-255 when any
value exceeds 1, or ``#rrggbb``) or ``linear`` (scene-linear values in ``space``, any key
:func:`sharprgb.spaces.get_space` accepts; default ``srgb``, i.e. linear Rec.709).
"""

from __future__ import annotations

import csv
import io
import json
import re
from dataclasses import dataclass
from pathlib import Path

import colour
import numpy as np

from sharprgb.errors import InputError, SharpRGBError
from sharprgb.spaces import get_space

__all__ = ["RGB_METHODS", "RGBEntry", "read_rgb_materials", "upsample", "srgb_decode"]

#: How RGB-only materials become palette colors, with a one-line description each.
RGB_METHODS: dict[str, str] = {
    "passthrough": "RGB converted into the rendering space only (no spectrum, not prefiltered)",
    "mallett2019": "upsampled with Mallett & Yuksel 2019's sRGB basis (colour.recovery), "
    "then prefiltered",
    "jakob2019": "upsampled to a Jakob & Hanika 2019 sigmoid spectrum under D65 "
    "(colour.recovery), then prefiltered",
}

_HEX = re.compile(r"^#?([0-9a-fA-F]{6})$")


@dataclass(frozen=True)
class RGBEntry:
    """One RGB-only material: its name, linear value, the space key of that value, its line."""

    name: str
    linear: np.ndarray
    space: str
    line: int | None = None


def srgb_decode(encoded: np.ndarray) -> np.ndarray:
    """IEC 61966-2-1 sRGB decoding (display-encoded 0-1 → linear), via colour-science.

    Examples
    --------
    >>> srgb_decode(np.array([0.0, 0.5, 1.0])).round(4)
    array([ 0.   ,  0.214,  1.   ])
    """
    return np.asarray(colour.cctf_decoding(np.asarray(encoded, dtype=np.float64), "sRGB"))


def _entry(path: Path, name, value, encoding: str, space: str, line: int | None) -> RGBEntry:
    if not isinstance(name, str) or not name.strip():
        raise InputError(path, "every RGB material needs a non-empty name", line=line)
    name = name.strip()
    encoding = str(encoding).strip().lower()
    if encoding not in ("srgb", "linear"):
        raise InputError(
            path, f'encoding must be "srgb" or "linear", not "{encoding}"', line=line, field=name
        )
    if isinstance(value, str):
        match = _HEX.match(value.strip())
        if not match:
            raise InputError(path, f'"{value}" is not a #rrggbb color', line=line, field=name)
        digits = match.group(1)
        value = [int(digits[i : i + 2], 16) for i in (0, 2, 4)]
        encoding = "srgb"
    if isinstance(value, list | tuple) and any(
            isinstance(v, bool) or not isinstance(v, int | float) for v in value):
        raise InputError(path, "rgb must be three numbers (true/false, strings and lists are "
                         "not RGB values)", line=line, field=name)
    try:
        rgb = np.array(value, dtype=np.float64).reshape(-1)
    except (TypeError, ValueError, OverflowError):
        raise InputError(path, "rgb must be three numbers", line=line, field=name) from None
    if rgb.size != 3 or not np.all(np.isfinite(rgb)):
        raise InputError(path, "rgb must be three finite numbers", line=line, field=name)
    if encoding == "linear":
        try:
            key = get_space(str(space)).key
        except SharpRGBError as error:
            raise InputError(path, str(error), line=line, field=name) from None
        return RGBEntry(name, rgb, key, line)
    if str(space).strip().lower() not in ("srgb", "lin_rec709", "rec709", "srgb_texture"):
        raise InputError(
            path,
            f'encoded values are read as sRGB; for "{space}" give linear values '
            '(encoding "linear")',
            line=line,
            field=name,
        )
    if np.any(rgb < 0):
        raise InputError(path, "sRGB-encoded values cannot be negative", line=line, field=name)
    if np.any(rgb > 1):
        if np.any(rgb > 255):
            raise InputError(
                path, "sRGB-encoded values must be 0-1 or 0-255", line=line, field=name
            )
        rgb = rgb / 255.0
    return RGBEntry(name, srgb_decode(rgb), "srgb", line)


def _read_json(path: Path, text: str) -> list[RGBEntry]:
    try:  # integers of any length become floats (inf past 1e308): no int-digits limit
        data = json.loads(text, parse_int=float)
    except json.JSONDecodeError as error:
        raise InputError(path, f"not valid JSON: {error.msg}", line=error.lineno) from None
    except RecursionError:
        raise InputError(path, "JSON nested too deeply to be a material list") from None
    encoding, space = "srgb", "srgb"
    if isinstance(data, dict) and "materials" in data:
        encoding = data.get("encoding", encoding)
        space = data.get("space", space)
        data = data["materials"]
    entries = []
    if isinstance(data, dict):
        for name, value in data.items():
            entries.append(_entry(path, name, value, encoding, space, None))
    elif isinstance(data, list):
        for i, item in enumerate(data):
            if not isinstance(item, dict) or "name" not in item:
                raise InputError(path, f"material #{i + 1} must be an object with a name")
            value = item.get("rgb", item.get("hex"))
            if value is None:
                raise InputError(
                    path, 'needs "rgb": [r, g, b] or "hex": "#rrggbb"', field=str(item["name"])
                )
            entries.append(
                _entry(
                    path,
                    item["name"],
                    value,
                    item.get("encoding", encoding),
                    item.get("space", space),
                    None,
                )
            )
    else:
        raise InputError(path, 'expected {"materials": [...]}, a list, or {name: rgb}')
    return entries


def _csv_records(path: Path, text: str) -> list[tuple[int, list[str]]]:
    """(line, cells) of each non-blank, non-comment record; quoted cells may span lines.

    The delimiter is the header's: tab, comma or semicolon, else runs of whitespace.
    """
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")),
                 "")
    delimiter = next((d for d in ("\t", ",", ";") if d in first), None)
    if delimiter is None:
        return [(number, line.split()) for number, line in enumerate(text.splitlines(), start=1)
                if line.strip() and not line.lstrip().startswith("#")]
    reader = csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)
    records, start = [], 1
    try:
        for row in reader:
            if row and any(c.strip() for c in row) and not row[0].lstrip().startswith("#"):
                records.append((start, row))
            start = reader.line_num + 1
    except csv.Error as error:
        raise InputError(path, f"not valid CSV: {error}", line=reader.line_num) from None
    return records


def _read_csv(path: Path, text: str) -> list[RGBEntry]:
    records = _csv_records(path, text)
    header = [c.strip().lower() for c in records[0][1]]
    columns = {}
    for wanted, spellings in (
        ("name", ("name",)),
        ("r", ("r", "red")),
        ("g", ("g", "green")),
        ("b", ("b", "blue")),
        ("encoding", ("encoding",)),
        ("space", ("space",)),
    ):
        for spelling in spellings:
            if spelling in header:
                columns[wanted] = header.index(spelling)
                break
    missing = [c for c in ("name", "r", "g", "b") if c not in columns]
    if missing:
        raise InputError(path, f"the header needs name,r,g,b columns; no {', '.join(missing)}",
                         line=records[0][0])
    entries = []
    for number, row in records[1:]:
        while len(row) > len(header) and not row[-1].strip():
            row.pop()  # a trailing delimiter
        if len(row) != len(header):
            raise InputError(path, f"expected {len(header)} fields, got {len(row)}", line=number)
        if any(c in row[columns["name"]] for c in "\r\n"):
            raise InputError(path, "a material name holds a line break; names must be one line",
                             line=number, field="name")
        name = row[columns["name"]]
        values = []
        for channel in "rgb":
            cell = row[columns[channel]].strip()
            try:
                values.append(float(cell))
            except ValueError:
                raise InputError(
                    path, f"not a number: {cell!r}", line=number, field=header[columns[channel]]
                ) from None
        encoding = row[columns["encoding"]] if "encoding" in columns else "srgb"
        space = row[columns["space"]] if "space" in columns else "srgb"
        entries.append(_entry(path, name, values, encoding or "srgb", space or "srgb", number))
    return entries


def read_rgb_materials(path: str | Path) -> tuple[list[RGBEntry], list[str]]:
    """Read an RGB-only material list (JSON or CSV); raise :class:`InputError` on bad data.

    Returns
    -------
    entries, notes
        One :class:`RGBEntry` per material, and what was assumed while reading.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
    except OSError as error:
        raise InputError(path, f"cannot read the file: {error.strerror or error}") from None
    except UnicodeDecodeError:
        raise InputError(path, "not UTF-8 text") from None
    if not text.strip():
        raise InputError(path, "the file is empty")
    entries = _read_json(path, text) if path.suffix.lower() == ".json" else _read_csv(path, text)
    if not entries:
        raise InputError(path, "no materials in the file")
    seen: dict[str, RGBEntry] = {}
    for entry in entries:
        if entry.name in seen:
            raise InputError(
                path, f'duplicate material name "{entry.name}"', line=entry.line, field=entry.name
            )
        seen[entry.name] = entry
    spaces = sorted({e.space for e in entries})
    notes = [f"RGB values read as linear {', '.join(spaces)} (sRGB-encoded ones decoded)"]
    return entries, notes


def upsample(
    entry: RGBEntry, method: str, path: str | Path | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """A reflectance spectrum with ``entry``'s color under D65: ``(wavelengths, values)``.

    Examples
    --------
    >>> wl, values = upsample(RGBEntry("white", np.ones(3), "srgb"), "mallett2019")
    >>> wl[0], wl[-1], bool(np.allclose(values, 1))
    (380.0, 780.0, True)
    """
    XYZ = get_space(entry.space).to_XYZ(entry.linear)
    if method == "mallett2019":
        srgb = get_space("srgb").from_XYZ(XYZ)
        if np.any(srgb < -1e-6) or np.any(srgb > 1 + 1e-6):
            raise InputError(
                path,
                f"linear sRGB {np.round(srgb, 4).tolist()} is outside [0, 1], the gamut "
                "Mallett 2019 upsampling covers; use --rgb-method jakob2019 or passthrough",
                line=entry.line,
                field=entry.name,
            )
        sd = colour.recovery.RGB_to_sd_Mallett2019(np.clip(srgb, 0, 1))
        return np.array(sd.wavelengths), np.clip(np.array(sd.values), 0.0, 1.0)
    if method == "jakob2019":
        try:
            sd = colour.recovery.XYZ_to_sd_Jakob2019(XYZ)
        except Exception as error:  # the optimiser's own failures: say which material
            raise InputError(
                path, f"Jakob 2019 upsampling failed: {error}", line=entry.line, field=entry.name
            ) from None
        return np.array(sd.wavelengths), np.array(sd.values)
    raise SharpRGBError(f'unknown RGB upsampling method "{method}"')
