"""What every spectral file reader shares: the parsed table, number and label parsing, checks."""

from __future__ import annotations

import re
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from sharprgb.errors import InputError, SharpRGBWarning
from sharprgb.spectra import MAX_REFLECTANCE, REQUIRED_RANGE_NM, SpectralSet, check_reflectances

__all__ = ["NumberReader", "Parsed", "finish", "wavelength_of_label", "split_quoted"]

# A decimal number with '.' or ',' as the decimal mark (German-locale exports write "0,18").
_NUMBER = re.compile(r"[+-]?(?:\d+(?:[.,]\d*)?|[.,]\d+)(?:[eE][+-]?\d+)?", re.ASCII)
_NOT_FINITE = {"nan", "inf", "infinity"}
# Spectral field names: SPECTRAL_NM380, SPECTRAL_NM_380, SPECTRAL_380, SPEC_380, nm380, 380nm.
_WAVELENGTH_LABEL = re.compile(
    r"(?P<prefix>SPECTRAL_NM_?|SPECTRAL_?|SPEC_?|NM_?)?\s*(?P<nm>\d{1,6}(?:[.,]\d{1,6})?)"
    r"\s*(?P<suffix>_?NM)?",
    re.IGNORECASE | re.ASCII,
)
_TOKEN = re.compile(r'"([^"]*)"|(\S+)')
#: Bare numbers below this are not taken for wavelengths in a header (they are sample numbers).
MIN_BARE_WAVELENGTH_NM = 100.0


def split_quoted(text: str) -> list[str]:
    """Split ``text`` on whitespace, keeping ``"quoted strings"`` (quotes removed) whole."""
    return [bare or quoted for quoted, bare in _TOKEN.findall(text)]


def wavelength_of_label(label: str, *, bare: bool) -> float | None:
    """Return the wavelength a column label names (``nm380`` → 380), or ``None``.

    With ``bare=True`` a plain number of at least 100 (``"380"``) also counts.
    """
    match = _WAVELENGTH_LABEL.fullmatch(label.strip())
    if match is None:
        return None
    nm = float(match["nm"].replace(",", "."))
    if match["prefix"] or match["suffix"]:
        return nm
    return nm if bare and nm >= MIN_BARE_WAVELENGTH_NM else None


@dataclass
class NumberReader:
    """Parse numeric cells strictly (no ``1_000``, no hex); note any a decimal comma was seen."""

    path: str
    comma_seen: bool = False

    def is_number(self, token: str) -> bool:
        """Whether ``token`` parses as a finite or non-finite number."""
        t = token.strip()
        return bool(_NUMBER.fullmatch(t)) or t.lower().lstrip("+-") in _NOT_FINITE

    def __call__(self, token: str, line: int, field: str) -> float:
        """Return ``token`` as a float or raise :class:`InputError` at ``line``, ``field``."""
        t = token.strip()
        if _NUMBER.fullmatch(t):
            if "," in t:
                self.comma_seen = True
                t = t.replace(",", ".")
            return float(t)
        if t.lower().lstrip("+-") in _NOT_FINITE:
            return float(t)
        message = f"not a number: {token.strip()!r}" if t else "empty value where a number belongs"
        raise InputError(self.path, message, line=line, field=field)


@dataclass
class Parsed:
    """A spectral table as read from a file, before scaling and checks.

    ``locate(i, j)`` gives the (line, field) holding the value of spectrum ``i`` at band ``j``.
    """

    path: str
    dialect: str
    names: list[str]
    name_lines: list[int]
    wavelengths: np.ndarray
    wavelength_labels: list[str]
    wavelength_lines: list[int]
    values: np.ndarray
    locate: Callable[[int, int], tuple[int, str]]
    notes: list[str] = field(default_factory=list)
    metadata: dict = field(default_factory=dict)
    percent: bool = False


def _check_wavelengths(p: Parsed) -> None:
    wl = p.wavelengths
    if wl.size < 2:
        raise InputError(p.path, f"need at least two wavelengths, found {wl.size}",
                         line=p.wavelength_lines[0] if wl.size else None)
    for j, nm in enumerate(wl):
        if not np.isfinite(nm) or nm <= 0:
            raise InputError(p.path, f"wavelength {nm:g} is not a positive number",
                             line=p.wavelength_lines[j], field=p.wavelength_labels[j])
    for j in range(1, wl.size):
        if wl[j] == wl[j - 1]:
            raise InputError(p.path, f"duplicate wavelength {wl[j]:g} nm",
                             line=p.wavelength_lines[j], field=p.wavelength_labels[j])
        if wl[j] < wl[j - 1]:
            raise InputError(
                p.path, f"wavelengths not sorted: {wl[j]:g} nm follows {wl[j - 1]:g} nm",
                line=p.wavelength_lines[j], field=p.wavelength_labels[j],
            )
    low, high = REQUIRED_RANGE_NM
    if wl[0] > low or wl[-1] < high:
        raise InputError(
            p.path, f"wavelengths {wl[0]:g}-{wl[-1]:g} nm do not cover {low:g}-{high:g} nm",
            line=p.wavelength_lines[0], field=p.wavelength_labels[0],
        )


def _check_names(p: Parsed) -> None:
    seen: set[str] = set()
    for name, line in zip(p.names, p.name_lines, strict=True):
        if name in seen:
            raise InputError(p.path, f'duplicate sample name "{name}"', line=line, field=name)
        seen.add(name)


def _first_bad(p: Parsed, bad: np.ndarray, kind: str, why: Callable[[float], str]) -> None:
    if np.any(bad):
        i, j = (int(v) for v in np.argwhere(bad)[0])
        line, column = p.locate(i, j)
        raise InputError(
            p.path, f'{kind} "{p.names[i]}" at {p.wavelengths[j]:g} nm {why(p.values[i, j])}',
            line=line, field=column,
        )


#: Negative power down to this fraction of the spectrum's peak is a spectroradiometer's dark
#: noise: clipped to zero with a warning.  Anything more negative is an error.
DARK_NOISE_FRACTION = 0.05
#: Where emission counts: the observers' range, over which sharprgb integrates.
EMISSION_RANGE_NM = (360.0, 830.0)


def _measured_power(p: Parsed) -> list[str]:
    """Make a measured emission spectrum usable as it comes; return what was done, as notes.

    Samples outside :data:`EMISSION_RANGE_NM` are dropped, except the nearest one beyond each
    end (interpolation at the ends uses it); negative values within
    :data:`DARK_NOISE_FRACTION` of the peak are set to zero, with one
    :class:`~sharprgb.errors.SharpRGBWarning`; larger negatives, and a spectrum with no power
    in the range, are an :class:`InputError`.
    """
    notes = []
    low, high = EMISSION_RANGE_NM
    wl = p.wavelengths
    first = max(int(np.searchsorted(wl, low, side="left")) - 1, 0)
    last = min(int(np.searchsorted(wl, high, side="right")), wl.size - 1)
    keep = np.arange(first, last + 1)
    if keep.size < wl.size:
        notes.append(f"{wl.size - keep.size} samples outside {low:g}-{high:g} nm ignored "
                     f"(measured {wl[0]:g}-{wl[-1]:g} nm)")
    outside = np.ones(wl.size, dtype=bool)
    outside[keep] = False
    values = p.values
    seen = (wl >= low) & (wl <= high)  # the samples the eye sees (beyond ones only if none)
    seen = seen if np.any(seen) else ~outside
    for i, name in enumerate(p.names):
        row = values[i, keep]
        peak = float(values[i, seen].max())
        if peak <= 0:
            raise InputError(p.path, f'spectrum "{name}" has no power in {low:g}-{high:g} nm, '
                             "the range the eye sees: not a light source",
                             line=p.name_lines[i], field=name)
        floor = -DARK_NOISE_FRACTION * peak
        _first_bad(p, (values < floor) & ~outside & (np.arange(len(p.names))[:, None] == i),
                   "spectrum", lambda v, peak=peak: f"is {v:g}, more negative than dark noise "
                   f"(-{DARK_NOISE_FRACTION:.0%} of the peak {peak:g}): power must not be negative")
        negative = row < 0
        if np.any(negative):
            lowest = float(row.min())
            message = (f"{p.path}: {int(negative.sum())} negative values in \"{name}\" (down to "
                       f"{lowest:g}, {-lowest / peak:.2%} of the peak {peak:g}) read as dark noise"
                       " and set to 0")
            warnings.warn(message, SharpRGBWarning, stacklevel=2)
            notes.append(message.split(": ", 1)[1])
    p.values = np.clip(values[:, keep], 0.0, None)
    p.wavelengths = wl[keep]
    p.wavelength_labels = [p.wavelength_labels[j] for j in keep]
    p.wavelength_lines = [p.wavelength_lines[j] for j in keep]
    return notes


#: Share of values above 1.5 from which a reflectance file is read as percent.
PERCENT_SHARE = 0.1


def finish(p: Parsed, quantity: str) -> SpectralSet:
    """Scale and check ``p`` and return it as a :class:`SpectralSet`.

    Parameters
    ----------
    p
        The parsed table.
    quantity
        ``"reflectance"``: values in 0-1, or percent when declared so or when at least
        :data:`PERCENT_SHARE` of the finite values exceed 1.5 (then divided by 100; a lone
        value above 1.5 in a 0-1 file is an error, not a unit); every value must then lie in
        [0, 1.5]. ``"power"``: relative spectral
        power as measured (see :func:`_measured_power`): finite; samples outside 360-830 nm
        dropped, dark noise (negatives within :data:`DARK_NOISE_FRACTION` of the peak) set to
        zero with a warning; some power in 360-830 nm.
    """
    if not p.names:
        raise InputError(p.path, "no spectra found in the file")
    _check_wavelengths(p)
    _check_names(p)
    notes = [f"dialect: {p.dialect}", *p.notes]
    if quantity == "reflectance":
        finite = p.values[np.isfinite(p.values)]
        share = float(np.mean(finite > MAX_REFLECTANCE)) if finite.size else 0.0
        after = ""
        if p.percent or share >= PERCENT_SHARE:
            why = (
                "declared percent"
                if p.percent
                else f"{share:.0%} of values > 1.5, largest {finite.max():g}"
            )
            notes.append(f"values read as percent ({why}): divided by 100")
            p.values = p.values / 100.0
            after = " (after dividing the percent values by 100)"
        _first_bad(p, ~np.isfinite(p.values), "sample", lambda v: "is not a number")
        _first_bad(
            p, (p.values < 0) | (p.values > MAX_REFLECTANCE), "sample",
            lambda v: f"is {v:g}{after}: a reflectance must lie in [0, {MAX_REFLECTANCE:g}]",
        )
    else:
        _first_bad(p, ~np.isfinite(p.values), "spectrum", lambda v: "is not a number")
        notes += _measured_power(p)
    spectra = SpectralSet(
        tuple(p.names), p.wavelengths, p.values, p.path, tuple(notes), tuple(p.name_lines),
        {"dialect": p.dialect, **p.metadata},
    )
    return check_reflectances(spectra) if quantity == "reflectance" else spectra
