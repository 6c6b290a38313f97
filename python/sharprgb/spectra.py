"""Named spectra on one wavelength grid: the form every reader returns and the prefilter takes."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sharprgb.errors import InputError

__all__ = ["SpectralSet", "check_reflectances"]

#: The band every reflectance must cover: the eye's sensitive range.
REQUIRED_RANGE_NM = (400.0, 700.0)
#: Largest reflectance accepted (fluorescent whites exceed 1 a little; more is a unit mistake).
MAX_REFLECTANCE = 1.5


@dataclass(frozen=True)
class SpectralSet:
    """Named spectra sampled on one strictly increasing wavelength grid.

    Attributes
    ----------
    names
        One unique name per spectrum.
    wavelengths
        Sample wavelengths in nm, shape (bands,), strictly increasing.
    values
        Shape (len(names), bands); reflectances as fractions (0-1), or relative spectral power
        for emitters.
    source
        Where the data came from: a file path or a dataset name.
    notes
        What a reader did to the data (scaling from percent, dialect detected...).
    lines
        The 1-based line of each spectrum in ``source``, when it came from a text file.
    """

    names: tuple[str, ...]
    wavelengths: np.ndarray
    values: np.ndarray
    source: str
    notes: tuple[str, ...] = ()
    lines: tuple[int, ...] | None = None
    metadata: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        wavelengths = np.asarray(self.wavelengths, dtype=np.float64)
        values = np.asarray(self.values, dtype=np.float64)
        if values.ndim == 1:
            values = values[None, :]
        object.__setattr__(self, "wavelengths", wavelengths)
        object.__setattr__(self, "values", values)
        object.__setattr__(self, "names", tuple(self.names))
        if values.shape != (len(self.names), wavelengths.size):
            raise InputError(
                self.source,
                f"{len(self.names)} names and {wavelengths.size} wavelengths "
                f"but values of shape {values.shape}",
            )

    def __len__(self) -> int:
        return len(self.names)

    def select(self, names: list[str]) -> SpectralSet:
        """Return the spectra called ``names``, in that order."""
        index = [self.names.index(n) for n in names]
        lines = None if self.lines is None else tuple(self.lines[i] for i in index)
        return SpectralSet(
            tuple(names), self.wavelengths, self.values[index], self.source, self.notes, lines
        )

    def get(self, name: str) -> np.ndarray:
        """Return the values of the spectrum called ``name``."""
        return self.values[self.names.index(name)]


def check_reflectances(spectra: SpectralSet) -> SpectralSet:
    """Check that ``spectra`` are usable reflectances; raise :class:`InputError` if not.

    Checks: strictly increasing, unique wavelengths; coverage of 400-700 nm; every value
    finite and within [0, 1.5]; unique names.
    """
    wl = spectra.wavelengths
    if wl.size < 2:
        raise InputError(spectra.source, "need at least two wavelengths")
    steps = np.diff(wl)
    if np.any(steps == 0):
        i = int(np.flatnonzero(steps == 0)[0]) + 1
        raise InputError(spectra.source, f"duplicate wavelength {wl[i]:g} nm", field=f"{wl[i]:g}")
    if np.any(steps < 0):
        i = int(np.flatnonzero(steps < 0)[0]) + 1
        raise InputError(
            spectra.source,
            f"wavelengths not sorted: {wl[i]:g} nm follows {wl[i - 1]:g} nm",
            field=f"{wl[i]:g}",
        )
    low, high = REQUIRED_RANGE_NM
    if wl[0] > low or wl[-1] < high:
        raise InputError(
            spectra.source,
            f"wavelengths {wl[0]:g}-{wl[-1]:g} nm do not cover {low:g}-{high:g} nm",
        )
    seen: dict[str, int] = {}
    for i, name in enumerate(spectra.names):
        if name in seen:
            line = spectra.lines[i] if spectra.lines else None
            raise InputError(
                spectra.source, f'duplicate sample name "{name}"', line=line, field=name
            )
        seen[name] = i
    bad = ~np.isfinite(spectra.values) | (spectra.values < 0) | (spectra.values > MAX_REFLECTANCE)
    if np.any(bad):
        i, j = (int(v) for v in np.argwhere(bad)[0])
        value = spectra.values[i, j]
        line = spectra.lines[i] if spectra.lines else None
        reason = (
            "is not a number"
            if not np.isfinite(value)
            else f"is {value:g}: a reflectance must lie in [0, {MAX_REFLECTANCE:g}]"
        )
        raise InputError(
            spectra.source,
            f'sample "{spectra.names[i]}" at {wl[j]:g} nm {reason}',
            line=line,
            field=f"{wl[j]:g}",
        )
    return spectra
