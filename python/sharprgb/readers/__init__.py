"""Read measured spectra from the files people bring: CSV, CGATS, X-Rite, Argyll, Ocean Optics, CxF.

:func:`read_spectra` reads reflectances, :func:`read_illuminant_spectrum` one emission spectrum.
Both detect the dialect from the content, never the file name, and raise
:class:`sharprgb.errors.InputError` naming file, line and field for anything malformed.
"""

from __future__ import annotations

import os
from pathlib import Path

from sharprgb.errors import InputError
from sharprgb.memory import format_bytes, require
from sharprgb.readers.bulk import SAMPLE_BYTES, estimate_read_bytes
from sharprgb.readers.cgats import IDENTIFIERS, parse_cgats
from sharprgb.readers.common import Parsed, finish
from sharprgb.readers.delimited import parse_delimited
from sharprgb.readers.oceanoptics import BEGIN_MARK, parse_oceanoptics
from sharprgb.spectra import SpectralSet, check_reflectances

__all__ = ["read_illuminant_spectrum", "read_spectra"]

_CGATS_MARKERS = {"BEGIN_DATA_FORMAT", "BEGIN_DATA", "END_DATA", "NUMBER_OF_FIELDS",
                  "NUMBER_OF_SETS"}


def _decode(data: bytes) -> tuple[str, str | None]:
    """Text of ``data``: UTF-8 (with or without BOM), UTF-16 with a BOM, else Latin-1."""
    if data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data.decode("utf-16"), "decoded as UTF-16"
        except UnicodeDecodeError:
            pass
    try:
        return data.decode("utf-8-sig"), None
    except UnicodeDecodeError:
        return data.decode("latin-1"), "not UTF-8: decoded as Latin-1"


def _split_lines(text: str) -> list[str]:
    """``text`` split at CRLF, CR or LF (``str.split``: ten times faster than a regex)."""
    if "\r" in text:
        text = text.replace("\r\n", "\n")
        if "\r" in text:
            text = text.replace("\r", "\n")
    return text.split("\n")


def _parse(path: str | Path) -> Parsed:
    source = str(path)
    try:
        _require_memory(path)
        data = Path(path).read_bytes()
    except OSError as error:
        raise InputError(source, f"cannot read the file: {error.strerror or error}") from None
    text, decoding = _decode(data)
    del data  # a large file: hold one copy at a time
    # Substring searches run in C: only a file that holds a marker is scanned line by line.
    marked = "_DATA" in text or "NUMBER_OF_" in text
    ocean = BEGIN_MARK in text
    lines = _split_lines(text)
    del text
    first = next((line.split(None, 1)[0] for line in lines if line.strip()), None)
    if first is None:
        raise InputError(source, "the file is empty")
    if first.rstrip() in IDENTIFIERS or marked and any(
            line.split(None, 1)[0] in _CGATS_MARKERS for line in lines if line.strip()):
        parsed = parse_cgats(lines, source)
    elif ocean and any(line.startswith(BEGIN_MARK) for line in lines):
        parsed = parse_oceanoptics(lines, source)
    else:
        parsed = parse_delimited(lines, source)
    if decoding:
        parsed.notes.append(decoding)
    return parsed


def _require_memory(path: str | Path) -> None:
    """Refuse up front a table too large to read within the memory budget (OSError: _parse's)."""
    size = os.stat(path).st_size
    if size < SAMPLE_BYTES:
        return
    nbytes, cells = estimate_read_bytes(path, size)
    require(nbytes, f"reading about {cells:,} values ({format_bytes(size)} of text)", path,
            "split the file into smaller ones")


def read_spectra(path: str | Path, condition: str | None = None) -> SpectralSet:
    """Read reflectance spectra from a CSV, CGATS.17, X-Rite/ColorPort, ArgyllCMS or CxF3 file.

    Parameters
    ----------
    path
        The file. Its dialect is detected from the content: CxF3 XML (see
        :mod:`sharprgb.readers.cxf`), CGATS-family files (``CGATS.17``,
        ``CTI3``, ``SPECT`` or X-Rite exports with ``BEGIN_DATA_FORMAT``), Ocean Optics
        SpectraSuite text, else delimited text (see :mod:`sharprgb.readers.delimited`).
    condition
        CxF3 only: the measurement condition (``M0``-``M3`` or a ``ColorSpecification`` Id)
        when the file holds several.

    Returns
    -------
    SpectralSet
        Reflectances as fractions. A file declared percent, or with at least 10 % of its values
        above 1.5, is taken to be in percent and divided by 100; ``notes`` says so, and names
        the dialect and fields used. ``lines`` holds each sample's line (the header line for
        one-column-per-spectrum CSV).

    Raises
    ------
    InputError
        Naming file, line and field, for anything malformed: a truncated file, a wrong
        ``NUMBER_OF_FIELDS`` or ``NUMBER_OF_SETS``, a row with the wrong number of fields, a
        non-number, unsorted or duplicate wavelengths, NaN, a value outside [0, 1.5] (after
        percent scaling), a range that misses 400-700 nm, duplicate sample names.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "tiles.csv"
    >>> _ = path.write_text("wavelength,white tile,grey tile\\n400,90,50\\n700,92,51\\n")
    >>> spectra = read_spectra(path)
    >>> spectra.names, spectra.values[0].tolist()
    (('white tile', 'grey tile'), [0.9, 0.92])
    >>> spectra.notes[-1]
    'values read as percent (100% of values > 1.5, largest 92): divided by 100'
    """
    if _is_cxf_file(path):
        from sharprgb.readers.cxf import cxf_spectral_set, read_cxf, select_condition

        selection = select_condition(read_cxf(path), condition)
        return check_reflectances(cxf_spectral_set(selection, str(path)))
    return finish(_parse(path), "reflectance")


def _is_cxf_file(path: str | Path) -> bool:
    from sharprgb.readers.cxf import is_cxf

    try:
        with open(path, "rb") as handle:
            return is_cxf(handle.read(4096))
    except OSError:
        return False  # _parse reports it


def read_illuminant_spectrum(path: str | Path) -> SpectralSet:
    """Read one emission spectrum (relative spectral power) from a CSV, CGATS or Argyll .sp file.

    Parameters
    ----------
    path
        The file, in any dialect :func:`read_spectra` reads; it must hold exactly one spectrum
        (one value column in a CSV, one set in CGATS).

    Returns
    -------
    SpectralSet
        One spectrum, values as written (no percent scaling, no cap) on wavelengths that cover
        400-700 nm, as a spectroradiometer exports it: samples outside 360-830 nm are dropped
        (one beyond each end kept for interpolation) and negative dark noise down to
        :data:`~sharprgb.readers.common.DARK_NOISE_FRACTION` (5 %) of the peak is set to zero,
        with one :class:`~sharprgb.errors.SharpRGBWarning` saying how many values.

    Raises
    ------
    InputError
        As :func:`read_spectra`; when the file holds more than one spectrum, a value more
        negative than dark noise, or no power at all in 360-830 nm.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "lamp.csv"
    >>> _ = path.write_text("nm;power\\n380;10,5\\n550;100\\n780;180,25\\n")
    >>> lamp = read_illuminant_spectrum(path)
    >>> lamp.names, lamp.values[0].tolist()
    (('power',), [10.5, 100.0, 180.25])
    """
    parsed = _parse(path)
    if len(parsed.names) != 1:
        raise InputError(parsed.path, f"expected one spectrum, found {len(parsed.names)} "
                         f"({', '.join(parsed.names[:4])}{'…' if len(parsed.names) > 4 else ''})",
                         line=parsed.name_lines[1] if len(parsed.names) > 1 else None)
    return finish(parsed, "power")
