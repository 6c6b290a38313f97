"""A CxF3 swatch book as palette materials: spectra as measured, Lab / sRGB-only objects as RGB.

Objects with a reflectance spectrum under the chosen measurement condition become measured
materials.  Objects with only colorimetric values become RGB-only materials, brought in by the
palette's ``--rgb-method`` (:mod:`~sharprgb.palette.rgb_inputs`): CIELab is taken relative to
its specification's illuminant and observer (D50, 2° when the file does not say, as in
graphic arts), adapted to D65 by Bradford (the ICC's choice for D50 data) and expressed in
linear sRGB; ``ColorSRGB`` values are decoded from 0-``MaxRange``.  The provenance says which
objects were brought in that way.
"""

from __future__ import annotations

import re
from pathlib import Path

import colour
import numpy as np

from sharprgb.errors import InputError
from sharprgb.palette.rgb_inputs import RGBEntry, srgb_decode
from sharprgb.readers.cxf import (
    CxFCondition,
    CxFSelection,
    read_cxf,
    select_condition,
)
from sharprgb.spaces import get_space
from sharprgb.spectra import SpectralSet, check_reflectances

__all__ = ["read_cxf_swatches", "lab_to_linear_srgb"]

_KIND_NAMES = {"lab": "CIELab", "srgb": "sRGB"}
_OBSERVERS = {"2_degree": "CIE 1931 2 Degree Standard Observer",
              "10_degree": "CIE 1964 10 Degree Standard Observer"}


def lab_to_linear_srgb(lab: np.ndarray, illuminant: str = "D50", observer: str = "2_Degree"
                       ) -> np.ndarray:
    """Linear sRGB (D65) of CIELab ``lab`` taken relative to ``illuminant``, ``observer``.

    Bradford adaptation from the Lab white to D65, via colour-science.

    Examples
    --------
    >>> lab_to_linear_srgb(np.array([100.0, 0.0, 0.0])).round(4)
    array([ 1.,  1.,  1.])
    """
    table = colour.CCS_ILLUMINANTS[_OBSERVERS.get(str(observer).lower(), _OBSERVERS["2_degree"])]
    # CxF writes fluorescent lamps F2, F11...; colour-science calls them FL2, FL11.
    key = f"FL{illuminant[1:]}" if re.fullmatch(r"F\d+", illuminant) else illuminant
    if key not in table:
        raise KeyError(illuminant)
    white = table[key]
    XYZ = colour.Lab_to_XYZ(np.asarray(lab, dtype=np.float64), white)
    d65 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
    adapted = colour.chromatic_adaptation(
        XYZ, colour.xy_to_XYZ(white), colour.xy_to_XYZ(d65), method="Von Kries",
        transform="Bradford",
    )
    return get_space("srgb").from_XYZ(adapted)


def _entry(path: str, obj, kind: str, values: np.ndarray, spec: CxFCondition | None) -> RGBEntry:
    where = f'object "{obj.name}"'
    if kind == "srgb":
        if np.any(values < 0) or np.any(values > 1):
            raise InputError(path, "ColorSRGB values must lie in 0-MaxRange", line=obj.line,
                             field=where)
        return RGBEntry(obj.name, srgb_decode(values), "srgb", obj.line)
    illuminant = (spec.illuminant if spec and spec.illuminant else "D50")
    observer = (spec.observer if spec and spec.observer else "2_Degree")
    try:
        linear = lab_to_linear_srgb(values, illuminant, observer)
    except KeyError:
        raise InputError(path, f'CIELab relative to illuminant "{illuminant}", which sharprgb '
                         "does not know", line=obj.line, field=where) from None
    return RGBEntry(obj.name, linear, "srgb", obj.line)


def read_cxf_swatches(
    path: str | Path, condition: str | None = None
) -> tuple[list[tuple[SpectralSet, str | None]], list[tuple[RGBEntry, str | None]], list[str]]:
    """Read a CxF3 file for a palette.

    Returns
    -------
    spectral, colorimetric, notes
        The objects with a reflectance spectrum, each as a one-spectrum checked
        :class:`SpectralSet` (objects may be sampled on different grids) with its ``Id``; the
        colorimetric-only objects as ``(RGBEntry, Id)``; notes for the provenance.
    """
    path = str(path)
    selection: CxFSelection = select_condition(read_cxf(path), condition)
    notes = list(selection.notes)
    spectra = [
        (
            check_reflectances(
                SpectralSet((obj.name,), wavelengths, values, path, lines=(obj.line or 0,))
            ),
            obj.object_id,
        )
        for obj, wavelengths, values in selection.spectral
    ]
    entries = [
        (_entry(path, obj, kind, values, spec), obj.object_id)
        for obj, kind, values, spec in selection.colorimetric
    ]
    if entries:
        kinds = sorted({_KIND_NAMES[kind] for _, kind, _, _ in selection.colorimetric})
        names = [entry.name for entry, _ in entries]
        notes.append(
            f"{len(entries)} objects had only {' / '.join(kinds)} values "
            f"({', '.join(names[:5])}{'…' if len(names) > 5 else ''}): brought in as "
            "RGB-only materials (CIELab adapted to D65 by Bradford, then linear sRGB)"
        )
    return spectra, entries, notes
