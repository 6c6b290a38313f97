"""Material reflectances by name (colour-science datasets, MGF measurements) or from files."""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

import colour
import numpy as np

from sharprgb.errors import UnknownNameError, closest_names
from sharprgb.spectra import SpectralSet, check_reflectances

__all__ = ["DATASETS", "dataset_names", "load_materials"]

#: Short dataset names → colour-science ``SDS_COLOURCHECKERS`` keys.
DATASETS: dict[str, str] = {
    "colorchecker": "ColorChecker N Ohta",
    "babelcolor": "BabelColor Average",
    "iso17321": "ISO 17321-1",
}
_ALIASES = {
    "macbeth": "colorchecker",
    "ohta": "colorchecker",
    "colorchecker-ohta": "colorchecker",
    "babelcolor-average": "babelcolor",
    "babel": "babelcolor",
    "iso-17321-1": "iso17321",
    "iso17321-1": "iso17321",
    "mgf-measured": "mgf",
}


def dataset_names() -> list[str]:
    """Names :func:`load_materials` accepts besides file paths."""
    return [*DATASETS, "mgf"]


@lru_cache(maxsize=8)
def _colour_dataset(key: str) -> SpectralSet:
    name = DATASETS[key]
    sds = colour.SDS_COLOURCHECKERS[name]
    wavelengths = np.array(next(iter(sds.values())).wavelengths)
    values = np.array([sd.values for sd in sds.values()])
    return SpectralSet(
        tuple(sds.keys()), wavelengths, values, f"colour-science SDS_COLOURCHECKERS['{name}']"
    )


@lru_cache(maxsize=1)
def _mgf() -> SpectralSet:
    path = resources.files("sharprgb") / "data" / "mgf_measured_materials.csv"
    lines = path.read_text(encoding="utf-8").splitlines()
    source = lines[0].lstrip("# ")
    names = lines[1].split(",")[1:]
    table = np.array([[float(v) for v in line.split(",")] for line in lines[2:] if line.strip()])
    return SpectralSet(
        tuple(names),
        table[:, 0],
        table[:, 1:].T / 100.0,
        f"MGF 1.0 measured materials ({source})",
        notes=("MGF cspec values are percent; divided by 100",),
    )


def load_materials(name: str | Path, condition: str | None = None) -> SpectralSet:
    """Reflectances of a shipped dataset or a measurement file.

    Parameters
    ----------
    name
        ``colorchecker`` (ColorChecker N Ohta, the default), ``babelcolor`` (BabelColor
        Average), ``iso17321`` (ISO 17321-1), ``mgf`` (the five measured materials of the MGF
        specification), or the path of a CSV, CGATS.17, X-Rite ColorPort, ArgyllCMS or CxF3
        file.
    condition
        CxF3 files only: the measurement condition (``M0``-``M3`` or a ``ColorSpecification``
        Id) to read when the file holds several.  Objects with only CIELab / sRGB values are
        left out (with a note); ``sharprgb palette`` upsamples them.

    Examples
    --------
    >>> cc = load_materials("colorchecker")
    >>> len(cc), cc.names[0], cc.wavelengths[0]
    (24, 'dark skin', 380.0)
    """
    text = str(name).strip()
    key = text.lower()
    key = _ALIASES.get(key, key)
    if key in DATASETS:
        return _colour_dataset(key)
    if key == "mgf":
        return _mgf()
    path = Path(text)
    if path.suffix or path.exists():
        from sharprgb.readers import read_spectra

        return check_reflectances(read_spectra(path, condition))
    raise UnknownNameError("material set", text, closest_names(text, dataset_names()))
