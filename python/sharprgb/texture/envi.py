"""ENVI hyperspectral cubes: a ``.hdr`` text header beside a raw binary file, read by memory map.

The header gives the size (``samples`` × ``lines`` × ``bands``), ``data type``, ``interleave``
(BSQ, BIL, BIP), ``byte order``, ``header offset``, ``wavelength`` and ``wavelength units``,
and optionally ``reflectance scale factor`` (stored value / factor = reflectance) and ``bbl``
(bad-band list: bands marked 0 are dropped).  Only the rows asked for are paged in.

References
----------
L3Harris Geospatial, "ENVI Header Files" (ENVI documentation).
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.texture.cube import TextureSource, check_wavelengths

__all__ = ["ENVICube", "read_envi", "parse_envi_header", "ENVI_DATA_TYPES", "data_file_for"]

#: ENVI ``data type`` codes → numpy types (complex types are not reflectances).
ENVI_DATA_TYPES: dict[int, type] = {
    1: np.uint8,
    2: np.int16,
    3: np.int32,
    4: np.float32,
    5: np.float64,
    12: np.uint16,
    13: np.uint32,
    14: np.int64,
    15: np.uint64,
}
_UNITS_NM = {
    "nanometers": 1.0, "nanometer": 1.0, "nm": 1.0,
    "micrometers": 1e3, "micrometer": 1e3, "microns": 1e3, "micron": 1e3, "um": 1e3,
    "millimeters": 1e6, "mm": 1e6,
}  # fmt: skip
_RAW_SUFFIXES = ("", ".raw", ".img", ".dat", ".bsq", ".bil", ".bip", ".RAW", ".IMG")


def parse_envi_header(path: str | Path) -> dict[str, str]:
    """The header's ``key = value`` fields (keys lower-case; ``{...}`` values unwrapped).

    Examples
    --------
    >>> import tempfile, pathlib
    >>> hdr = pathlib.Path(tempfile.mkdtemp()) / "c.hdr"
    >>> _ = hdr.write_text("ENVI\\nsamples = 4\\nwavelength = {400,\\n 500}\\n")
    >>> parse_envi_header(hdr)["wavelength"]
    '400, 500'
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as error:
        raise InputError(path, f"cannot read the header: {error.strerror or error}") from None
    if not text.lstrip().startswith("ENVI"):
        raise InputError(path, 'not an ENVI header (the first line must be "ENVI")', line=1)
    fields: dict[str, str] = {}
    lines = text.splitlines()
    i = 1
    while i < len(lines):
        line = lines[i]
        i += 1
        if "=" not in line:
            continue
        key, value = (part.strip() for part in line.split("=", 1))
        if value.startswith("{"):
            while "}" not in value and i < len(lines):
                value += "\n" + lines[i]
                i += 1
            if "}" not in value:
                raise InputError(path, f'"{key}" opens {{ but never closes it', line=i, field=key)
            value = re.sub(r"\s*\n\s*", " ", value.strip()[1:].rsplit("}", 1)[0]).strip()
            value = re.sub(r"\s*,\s*", ", ", value)
        fields[key.lower()] = value
    return fields


def data_file_for(header: Path) -> Path:
    """The raw file beside ``header``: same name without ``.hdr`` or with a raw suffix."""
    stem = header.with_suffix("")
    for suffix in _RAW_SUFFIXES:
        candidate = stem.with_name(stem.name + suffix)
        if candidate.is_file() and candidate != header:
            return candidate
    candidate = header.with_name(header.name + ".raw")
    if candidate.is_file():
        return candidate
    raise InputError(
        header, f"no raw data file beside the header (looked for {stem.name}[.raw|.img|...])"
    )


def _integer(path: Path, fields: dict, key: str, default: int | None = None) -> int:
    if key not in fields:
        if default is not None:
            return default
        raise InputError(path, f'the header has no "{key}"', field=key)
    try:
        value = int(fields[key])
    except ValueError:
        raise InputError(path, f"not an integer: {fields[key]!r}", field=key) from None
    if value < 0:
        raise InputError(path, f"must not be negative: {value}", field=key)
    return value


def _numbers(path: Path, fields: dict, key: str) -> np.ndarray:
    try:
        return np.array([float(v) for v in fields[key].split(",") if v.strip()])
    except ValueError:
        raise InputError(path, f"not a list of numbers: {fields[key][:60]!r}", field=key) from None


@dataclass(frozen=True, eq=False)
class ENVICube(TextureSource):
    """An ENVI cube; ``details`` holds the raw file, offset, dtype, interleave, bands kept."""

    def _map(self) -> np.ndarray:
        d = self.details
        shape = {
            "bsq": (d["bands"], self.height, self.width),
            "bil": (self.height, d["bands"], self.width),
            "bip": (self.height, self.width, d["bands"]),
        }[d["interleave"]]
        return np.memmap(d["data_file"], np.dtype(d["dtype"]), "r", d["offset"], shape)

    def read_rows(self, start: int, stop: int) -> np.ndarray:
        d = self.details
        cube = self._map()
        keep = np.asarray(d["keep"])
        if d["interleave"] == "bsq":
            block = np.moveaxis(cube[keep, start:stop, :], 0, -1)
        elif d["interleave"] == "bil":
            block = np.moveaxis(cube[start:stop, keep, :], 1, -1)
        else:
            block = cube[start:stop, :, keep]
        block = np.asarray(block[..., d["order"]], dtype=np.float32)
        if d["scale"] != 1.0:
            block /= np.float32(d["scale"])
        return np.ascontiguousarray(block)


def read_envi(path: str | Path, kind: str = "reflective") -> ENVICube:
    """Open an ENVI cube from its ``.hdr`` (header only); raise :class:`InputError` on bad data."""
    path = Path(path)
    fields = parse_envi_header(path)
    samples = _integer(path, fields, "samples")
    lines = _integer(path, fields, "lines")
    bands = _integer(path, fields, "bands")
    offset = _integer(path, fields, "header offset", 0)
    code = _integer(path, fields, "data type")
    if code not in ENVI_DATA_TYPES:
        raise InputError(
            path,
            f"data type {code} is not a real number type ENVI defines (1-5, 12-15)",
            field="data type",
        )
    order = _integer(path, fields, "byte order", 0)
    if order not in (0, 1):
        raise InputError(
            path, f"byte order must be 0 (little) or 1 (big), not {order}", field="byte order"
        )
    dtype = np.dtype(ENVI_DATA_TYPES[code]).newbyteorder("<" if order == 0 else ">")
    interleave = fields.get("interleave", "bsq").strip().lower()
    if interleave not in ("bsq", "bil", "bip"):
        raise InputError(
            path, f'interleave must be bsq, bil or bip, not "{interleave}"', field="interleave"
        )
    if "wavelength" not in fields:
        raise InputError(
            path,
            "the header has no wavelength list: which band is which color?",
            field="wavelength",
        )
    wavelengths = _numbers(path, fields, "wavelength")
    if wavelengths.size != bands:
        raise InputError(
            path, f"{wavelengths.size} wavelengths for {bands} bands", field="wavelength"
        )
    notes = []
    unit = fields.get("wavelength units", "").strip().lower()
    if unit in _UNITS_NM:
        wavelengths = wavelengths * _UNITS_NM[unit]
    elif unit in ("", "unknown"):
        guess = "micrometers" if wavelengths.max() < 10 else "nanometers"
        wavelengths = wavelengths * _UNITS_NM[guess]
        notes.append(f"no wavelength units in the header: read as {guess}")
    else:
        raise InputError(
            path,
            f'wavelength units "{unit}" are not a length (nanometers, micrometers)',
            field="wavelength units",
        )
    keep = np.arange(bands)
    if "bbl" in fields:
        good = _numbers(path, fields, "bbl")
        if good.size != bands:
            raise InputError(path, f"{good.size} bad-band flags for {bands} bands", field="bbl")
        keep = np.flatnonzero(good != 0)
        if keep.size < bands:
            notes.append(f"{bands - keep.size} band(s) marked bad in bbl dropped")
    order_idx = np.argsort(wavelengths[keep], kind="stable")
    check_wavelengths(path, wavelengths[keep][order_idx])
    scale = 1.0
    if "reflectance scale factor" in fields:
        scale = float(_numbers(path, fields, "reflectance scale factor")[0])
        if not scale > 0:
            raise InputError(path, "must be positive", field="reflectance scale factor")
        notes.append(f"values divided by the reflectance scale factor {scale:g}")
    data_file = data_file_for(path)
    expected = offset + samples * lines * bands * dtype.itemsize
    actual = data_file.stat().st_size
    if actual != expected:
        raise InputError(
            path,
            f"data file {data_file.name} holds {actual} bytes but the header "
            f"({samples}×{lines}×{bands} {dtype.name}, offset {offset}) says {expected}"
            + ("; truncated?" if actual < expected else ""),
        )
    return ENVICube(
        path=path,
        format="envi",
        kind=kind,
        height=lines,
        width=samples,
        wavelengths=wavelengths[keep][order_idx],
        units="reflectance (fraction of 1)" if kind == "reflective" else "radiance (file units)",
        notes=tuple(notes),
        details={
            "data_file": str(data_file),
            "offset": offset,
            "dtype": dtype.str,
            "interleave": interleave,
            "bands": bands,
            "keep": keep.tolist(),
            "order": order_idx.tolist(),
            "scale": scale,
        },
    )
