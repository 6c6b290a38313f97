"""Light sources by name: colour-science's illuminants, blackbodies, CIE daylight, files."""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import colour
import numpy as np

from sharprgb.errors import InputError, UnknownNameError, closest_names

__all__ = [
    "Illuminant",
    "ALIASES",
    "get_illuminant",
    "shipped_illuminant_names",
    "blackbody",
    "cie_daylight",
]

#: Forgiving names people type, mapped to colour-science's illuminant names.
ALIASES: dict[str, str] = {
    **{f"F{i}": f"FL{i}" for i in range(1, 13)},
    **{f"F3.{i}": f"FL3.{i}" for i in range(1, 16)},
    "tungsten": "A",
    "incandescent": "A",
    "halogen": "A",
    "illuminant-a": "A",
    "cool-white": "FL2",
    "cool-white-fluorescent": "FL2",
    "cwf": "FL2",
    "tl84": "FL11",
    "daylight": "D65",
    "noon-daylight": "D65",
    "horizon": "D50",
    "equal-energy": "E",
}

#: Families whose spectra have narrow emission lines: never resampled down.
SPIKY_PREFIXES = ("FL", "HP")

_BLACKBODY = re.compile(r"^(?:blackbody|planck|bb)[-_ ]?(\d+(?:\.\d+)?)\s*k?$", re.IGNORECASE)
_DAYLIGHT = re.compile(
    r"^(?:daylight|cie[-_ ]?daylight|d)[-_ ]?(\d{4,5}(?:\.\d+)?)\s*k?$", re.IGNORECASE
)
_KELVIN = re.compile(r"^(\d{3,5}(?:\.\d+)?)\s*k$", re.IGNORECASE)


@dataclass(frozen=True, eq=False)
class Illuminant:
    """A light source's relative spectral power.

    Attributes
    ----------
    name
        Canonical name (``"FL2"``, ``"blackbody-3200K"``, or the file's sample name).
    wavelengths
        Sample wavelengths in nm, strictly increasing.
    power
        Relative spectral power at ``wavelengths`` (any scale; sharprgb normalises to Y = 1).
    description
        Where it comes from.
    spiky
        True for line spectra (fluorescent, discharge lamps): they set the integration grid.
    """

    name: str
    wavelengths: np.ndarray
    power: np.ndarray
    description: str
    spiky: bool = False

    @property
    def interval(self) -> float:
        """Smallest sampling step in nm."""
        return float(np.min(np.diff(self.wavelengths)))


def _key(name: str) -> str:
    return re.sub(r"[\s_]+", "-", name.strip()).lower()


def shipped_illuminant_names() -> list[str]:
    """Return every illuminant colour-science ships, in its order.

    Examples
    --------
    >>> names = shipped_illuminant_names()
    >>> "FL2" in names and "LED-B1" in names and "HP5" in names
    True
    """
    return list(colour.SDS_ILLUMINANTS.keys())


def blackbody(temperature: float) -> Illuminant:
    """A Planckian radiator at ``temperature`` kelvin, sampled at 1 nm over 360-830 nm."""
    if not 500 <= temperature <= 100_000:
        raise UnknownNameError("illuminant", f"blackbody-{temperature:g}K", ["blackbody-2856K"])
    sd = colour.sd_blackbody(temperature, colour.SpectralShape(360, 830, 1))
    return Illuminant(
        f"blackbody-{temperature:g}K",
        sd.wavelengths,
        sd.values,
        f"Planckian radiator at {temperature:g} K (colour.sd_blackbody)",
    )


def cie_daylight(cct: float) -> Illuminant:
    """CIE daylight (D series) at correlated colour temperature ``cct`` kelvin (4000-25000 K)."""
    if not 4000 <= cct <= 25_000:
        raise UnknownNameError("illuminant", f"daylight-{cct:g}K", ["daylight-6504K"])
    xy = colour.temperature.CCT_to_xy_CIE_D(cct)
    sd = colour.sd_CIE_illuminant_D_series(xy)
    return Illuminant(
        f"daylight-{cct:g}K",
        sd.wavelengths,
        sd.values,
        f"CIE daylight at {cct:g} K (colour.sd_CIE_illuminant_D_series)",
    )


@lru_cache(maxsize=256)
def _shipped(name: str) -> Illuminant:
    sd = colour.SDS_ILLUMINANTS[name]
    return Illuminant(
        name,
        np.array(sd.wavelengths),
        np.array(sd.values),
        f"colour-science SDS_ILLUMINANTS['{name}']",
        spiky=name.startswith(SPIKY_PREFIXES),
    )


@lru_cache(maxsize=1)
def _name_tables() -> tuple[dict[str, str], dict[str, str]]:
    shipped = {_key(n): n for n in shipped_illuminant_names()}
    return shipped, {_key(a): target for a, target in ALIASES.items()}


def _from_file(path: Path) -> Illuminant:
    from sharprgb.readers import read_illuminant_spectrum

    spectra = read_illuminant_spectrum(path)
    power = spectra.values[0]  # checked finite, non-negative, not all zero by the reader
    steps = np.diff(spectra.wavelengths)
    spiky = bool(np.max(np.abs(np.diff(power))) > 0.25 * np.max(power)) and steps.min() <= 5
    return Illuminant(
        spectra.names[0] if spectra.names else path.stem,
        spectra.wavelengths,
        power,
        f"measured: {path}",
        spiky=spiky,
    )


def get_illuminant(name: str | Path | Illuminant) -> Illuminant:
    """Return the illuminant ``name``: a colour-science name, an alias, a CCT, or a file path.

    Parameters
    ----------
    name
        ``"A"``, ``"FL2"``, ``"F2"``, ``"tungsten"``, ``"cool-white"``, ``"LED-B3"``,
        ``"blackbody-3200K"`` (or ``"3200K"``), ``"daylight-5000K"`` (CIE D series at a CCT), or
        the path of a CSV / CGATS / Argyll ``.sp`` spectrum.

    Raises
    ------
    UnknownNameError
        With the closest names, when ``name`` is none of these.

    Examples
    --------
    >>> get_illuminant("cool-white").name
    'FL2'
    >>> get_illuminant("F11").spiky
    True
    >>> get_illuminant("blackbody 2856K").name
    'blackbody-2856K'
    """
    if isinstance(name, Illuminant):
        return name
    text = str(name).strip()
    path = Path(text)
    if path.suffix.lower() in {".csv", ".txt", ".sp", ".cgats", ".ti3", ".cie", ".tsv"} or (
        len(text) > 4 and path.is_file()
    ):
        if not path.is_file():
            raise InputError(path, "illuminant file not found")
        return _from_file(path)
    shipped, aliases = _name_tables()
    key = _key(text)
    if key in shipped:
        return _shipped(shipped[key])
    if key in aliases:
        return _shipped(aliases[key])
    for pattern, make in ((_BLACKBODY, blackbody), (_KELVIN, blackbody), (_DAYLIGHT, cie_daylight)):
        match = pattern.match(text)
        if match:
            return make(float(match.group(1)))
    candidates = shipped_illuminant_names() + list(ALIASES) + ["blackbody-2856K", "daylight-6500K"]
    raise UnknownNameError("illuminant", text, closest_names(text, candidates))
