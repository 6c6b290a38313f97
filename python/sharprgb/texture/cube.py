"""What every texture reader yields: the bands' meaning plus rows read on demand, never the whole.

A :class:`TextureSource` is picklable and holds no open file: each :meth:`~TextureSource.read_rows`
call opens the file, reads the rows asked for and closes it, so a Dask worker, a thread or a
plain loop can pull chunks of a cube far larger than memory.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.spectra import REQUIRED_RANGE_NM

__all__ = ["TextureSource", "check_wavelengths", "rows_per_chunk", "CHUNK_BYTES"]

#: Target size of one chunk of input texels (float32), in bytes.
CHUNK_BYTES = 32 * 2**20


@dataclass(frozen=True, eq=False)
class TextureSource:
    """A texture to prefilter, read in row chunks.

    Attributes
    ----------
    path
        The file holding the texels (for ENVI, the header).
    format
        ``openexr``, ``envi`` or ``rgb`` (an RGB image OpenImageIO reads).
    kind
        ``reflective`` (reflectance, fractions of 1), ``emissive`` (radiance) or ``rgb``.
    height, width
        Texels.
    wavelengths
        (bands,) nm, increasing; ``None`` for RGB textures.
    rgb_space
        RGB textures: key of the linear space the decoded texels are in.
    units
        What one texel value means (as the file says).
    notes
        What was assumed while reading, for the provenance.
    """

    path: Path
    format: str
    kind: str
    height: int
    width: int
    wavelengths: np.ndarray | None = None
    rgb_space: str | None = None
    units: str = ""
    notes: tuple[str, ...] = ()
    details: dict = field(default_factory=dict)

    @property
    def channels(self) -> int:
        """Values per texel (bands, or 3 for RGB)."""
        return 3 if self.wavelengths is None else int(self.wavelengths.size)

    @property
    def shape(self) -> tuple[int, int, int]:
        """(height, width, channels)."""
        return (self.height, self.width, self.channels)

    def read_rows(self, start: int, stop: int) -> np.ndarray:
        """Texels of rows ``start:stop`` as float32 (rows, width, channels), in band order."""
        raise NotImplementedError

    def chunks(self, rows: int | None = None) -> Iterator[tuple[int, int, np.ndarray]]:
        """Yield ``(start, stop, texels)`` row chunks from top to bottom."""
        rows = rows or rows_per_chunk(self.width, self.channels)
        for start in range(0, self.height, rows):
            stop = min(start + rows, self.height)
            yield start, stop, self.read_rows(start, stop)

    def to_dask(self, rows: int | None = None):
        """The texels as a lazy ``dask.array`` (height, width, channels), chunked by rows."""
        import dask.array as da

        rows = rows or rows_per_chunk(self.width, self.channels)
        return da.from_array(
            _RowView(self), chunks=(rows, self.width, self.channels), asarray=True, lock=False
        )


class _RowView:
    """The array protocol ``dask.array.from_array`` needs, over :meth:`TextureSource.read_rows`."""

    def __init__(self, source: TextureSource) -> None:
        self.source = source
        self.shape = source.shape
        self.dtype = np.dtype(np.float32)
        self.ndim = 3

    def __getitem__(self, key) -> np.ndarray:
        key = key if isinstance(key, tuple) else (key,)
        rows = key[0] if key else slice(None)
        start, stop, _ = rows.indices(self.source.height)
        block = self.source.read_rows(start, stop)
        return block[(slice(None), *key[1:])]


def rows_per_chunk(width: int, channels: int, target: int = CHUNK_BYTES) -> int:
    """Rows per chunk so that one chunk of float32 texels is about ``target`` bytes.

    Examples
    --------
    >>> rows_per_chunk(4096, 81)
    25
    """
    return max(1, int(target // max(1, width * channels * 4)))


def check_wavelengths(path: str | Path, wavelengths: np.ndarray, what: str = "band") -> np.ndarray:
    """Check a texture's band wavelengths; return them as float64.

    The same coverage rule as measured reflectances (400-700 nm); bands must be unique and
    increasing, and a uniform grid with a hole (one step a whole multiple of the others) is
    reported as missing bands rather than silently interpolated across.

    Examples
    --------
    >>> check_wavelengths("t.exr", np.arange(400.0, 701.0, 10.0)).size
    31
    >>> check_wavelengths("t.exr", np.r_[400.0:551.0:10.0, 570.0:701.0:10.0])
    Traceback (most recent call last):
    ...
    sharprgb.errors.InputError: t.exr: band(s) missing at 560 nm (the others are 10 nm apart)
    """
    wl = np.asarray(wavelengths, dtype=np.float64)
    if wl.size < 3:
        raise InputError(path, f"needs at least 3 spectral {what}s, found {wl.size}")
    if not np.all(np.isfinite(wl)) or np.any(wl <= 0):
        raise InputError(path, f"{what} wavelengths must be positive numbers")
    steps = np.diff(wl)
    if np.any(steps == 0):
        i = int(np.flatnonzero(steps == 0)[0]) + 1
        raise InputError(path, f"duplicate {what} at {wl[i]:g} nm", field=f"{wl[i]:g}")
    if np.any(steps < 0):
        i = int(np.flatnonzero(steps < 0)[0]) + 1
        raise InputError(
            path, f"{what} wavelengths not increasing: {wl[i]:g} nm after {wl[i - 1]:g}"
        )
    common = float(np.median(steps))
    ratio = steps / common
    gaps = (np.abs(ratio - np.round(ratio)) < 1e-6) & (np.round(ratio) >= 2)
    if np.any(gaps):
        missing = [
            w
            for i in np.flatnonzero(gaps)
            for w in wl[i] + common * np.arange(1, int(round(ratio[i])))
        ]
        listed = ", ".join(f"{w:g}" for w in missing[:6]) + (" ..." if len(missing) > 6 else "")
        raise InputError(
            path, f"{what}(s) missing at {listed} nm (the others are {common:g} nm apart)"
        )
    low, high = REQUIRED_RANGE_NM
    if wl[0] > low or wl[-1] < high:
        raise InputError(path, f"{what}s {wl[0]:g}-{wl[-1]:g} nm do not cover {low:g}-{high:g} nm")
    return wl
