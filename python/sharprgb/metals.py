"""Metals from their complex refractive index n + ik: Fresnel reflectance per wavelength.

Shipped tables (``data/metals/``, each file's first line is its source): gold, silver and copper
from Johnson & Christy, Phys. Rev. B 6, 4370 (1972) (the default), and McPeak et al., ACS
Photonics 2, 326 (2015) (``gold-mcpeak`` ...), both via the refractiveindex.info database (CC0).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import numpy as np
from scipy.interpolate import CubicSpline

from sharprgb.errors import InputError, UnknownNameError, closest_names

__all__ = [
    "Metal",
    "METAL_FILES",
    "metal_names",
    "get_metal",
    "normal_incidence_reflectance",
    "fresnel_conductor",
    "read_nk_csv",
]

#: Metal name → data file; aliases by element symbol.
METAL_FILES: dict[str, str] = {
    "gold": "gold_johnson_christy_1972.csv",
    "silver": "silver_johnson_christy_1972.csv",
    "copper": "copper_johnson_christy_1972.csv",
    "gold-mcpeak": "gold_mcpeak_2015.csv",
    "silver-mcpeak": "silver_mcpeak_2015.csv",
    "copper-mcpeak": "copper_mcpeak_2015.csv",
}
_SYMBOLS = {"au": "gold", "ag": "silver", "cu": "copper"}


@dataclass(frozen=True, eq=False)
class Metal:
    """A conductor's optical constants.

    Attributes
    ----------
    name
        ``gold``, ``silver``, ...
    wavelengths
        Sample wavelengths in nm.
    n, k
        Real and imaginary parts of the refractive index at ``wavelengths``.
    source
        The provenance line of the table.
    path
        The file it was read from (what error messages name).
    """

    name: str
    wavelengths: np.ndarray
    n: np.ndarray
    k: np.ndarray
    source: str
    path: str = ""

    def nk_at(self, wavelengths: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """n and k at ``wavelengths`` (cubic spline through the table; must lie inside it)."""
        wavelengths = np.asarray(wavelengths, dtype=np.float64)
        if wavelengths.min() < self.wavelengths[0] or wavelengths.max() > self.wavelengths[-1]:
            raise InputError(
                self.path or self.name,
                f"{self.name} n,k table covers {self.wavelengths[0]:g}-{self.wavelengths[-1]:g}"
                f" nm, not {wavelengths.min():g}-{wavelengths.max():g} nm",
            )
        return (
            CubicSpline(self.wavelengths, self.n)(wavelengths),
            CubicSpline(self.wavelengths, self.k)(wavelengths),
        )

    def reflectance(
        self, wavelengths: np.ndarray, cos_theta: np.ndarray | float = 1.0
    ) -> np.ndarray:
        """Unpolarised Fresnel reflectance at ``wavelengths`` for incidence ``cos_theta``.

        ``cos_theta`` of shape (...) gives a result of shape (..., bands).
        """
        n, k = self.nk_at(wavelengths)
        cos_theta = np.asarray(cos_theta, dtype=np.float64)[..., None]
        return fresnel_conductor(n, k, cos_theta)


#: Largest |n| or |k| accepted: metals and dielectrics stay far below it from UV to near IR.
MAX_INDEX = 1000.0


def _nk_text(path) -> str:
    """The text of an n,k table: UTF-8 (a BOM is dropped), else Latin-1 (old exports)."""
    try:
        data = path.read_bytes() if hasattr(path, "read_bytes") else open(path, "rb").read()
    except OSError as error:
        raise InputError(path, f"cannot read the file: {error.strerror or error}") from None
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError:
        return data.decode("latin-1")


def read_nk_csv(path, name: str) -> Metal:
    """Read a ``wavelength_nm,n,k`` table whose optional first ``#`` line is its source.

    The text may be UTF-8 (with or without a byte-order mark) or Latin-1.  Every value must be
    finite; wavelengths positive and strictly increasing, ``n`` and ``k`` at most
    :data:`MAX_INDEX` in magnitude, ``k`` not negative.

    Raises
    ------
    InputError
        Naming the file, line and column of the first bad value.
    """
    lines = _nk_text(path).splitlines()
    source = lines[0].lstrip("# ").strip() if lines and lines[0].startswith("#") else str(path)
    rows, numbers = [], []
    header_seen = False
    for number, line in enumerate(lines, start=1):
        if not line.strip() or line.startswith("#"):
            continue
        fields = [f.strip() for f in line.split(",")]
        if not header_seen and not rows and not _is_number(fields[0]):
            header_seen = True
            continue
        if len(fields) != 3:
            raise InputError(
                path, f"expected 3 fields (wavelength_nm,n,k), got {len(fields)}", line=number
            )
        row = []
        for column, text in zip(("wavelength_nm", "n", "k"), fields, strict=True):
            value = float(text) if _is_number(text) else None
            if value is None:
                raise InputError(path, f"not a number: {text!r}", line=number, field=column)
            if not math.isfinite(value):
                raise InputError(path, f"{text} is not a finite number", line=number,
                                 field=column)
            if column != "wavelength_nm" and abs(value) > MAX_INDEX:
                raise InputError(path, f"{column} = {text} is not a refractive index "
                                 f"(|{column}| <= {MAX_INDEX:g})", line=number, field=column)
            row.append(value)
        if not 0 < row[0] < 1e6:
            raise InputError(path, f"wavelength {fields[0]} nm is not in (0, 1e6)", line=number,
                             field="wavelength_nm")
        if row[2] < 0:
            raise InputError(path, f"k = {fields[2]} is negative (an absorbing medium has k >= 0)",
                             line=number, field="k")
        rows.append(row)
        numbers.append(number)
    if len(rows) < 4:
        raise InputError(path, "an n,k table needs at least 4 rows")
    table = np.array(rows)
    steps = np.diff(table[:, 0])
    if np.any(steps <= 0):
        bad = int(np.flatnonzero(steps <= 0)[0]) + 1
        raise InputError(path, "wavelengths must be strictly increasing", line=numbers[bad],
                         field="wavelength_nm")
    return Metal(name, table[:, 0], table[:, 1], table[:, 2], source, str(path))


def _is_number(text: str) -> bool:
    try:
        float(text)
    except ValueError:
        return False
    return True


def metal_names() -> list[str]:
    """Names of the shipped metals."""
    return list(METAL_FILES)


@lru_cache(maxsize=16)
def get_metal(name: str) -> Metal:
    """Return the shipped metal ``name``: gold, silver, copper, Au, gold-mcpeak, ...

    Examples
    --------
    >>> gold = get_metal("gold")
    >>> float(gold.reflectance(np.array([450.0, 650.0]))[1]) > 0.9
    True
    """
    key = name.strip().lower()
    key = _SYMBOLS.get(key, key)
    if key not in METAL_FILES:
        raise UnknownNameError("metal", name, closest_names(name, metal_names()))
    path = resources.files("sharprgb") / "data" / "metals" / METAL_FILES[key]
    return read_nk_csv(path, key)


def normal_incidence_reflectance(n: np.ndarray, k: np.ndarray) -> np.ndarray:
    """Fresnel reflectance at normal incidence from air: ((n-1)² + k²) / ((n+1)² + k²)."""
    n = np.asarray(n, dtype=np.float64)
    k = np.asarray(k, dtype=np.float64)
    return ((n - 1) ** 2 + k**2) / ((n + 1) ** 2 + k**2)


def fresnel_conductor(n: np.ndarray, k: np.ndarray, cos_theta: np.ndarray) -> np.ndarray:
    """Unpolarised Fresnel reflectance of a conductor n + ik seen from air at ``cos_theta``.

    Exact complex-index form (average of s and p), broadcasting over all arguments.

    Examples
    --------
    >>> bool(np.isclose(fresnel_conductor(0.2, 3.0, 1.0), normal_incidence_reflectance(0.2, 3.0)))
    True
    """
    eta = np.asarray(n, dtype=np.float64) + 1j * np.asarray(k, dtype=np.float64)
    cos_i = np.clip(np.asarray(cos_theta, dtype=np.float64), 0.0, 1.0)
    sin2_i = 1.0 - cos_i**2
    cos_t = np.sqrt(1.0 - sin2_i / eta**2)
    r_parallel = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    r_perpendicular = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    return 0.5 * (np.abs(r_parallel) ** 2 + np.abs(r_perpendicular) ** 2)
