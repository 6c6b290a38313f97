"""The bases a fit is compared with: the standard spaces and FDF spectral sharpening.

Every candidate is a row-normalised XYZ-D65 → RGB matrix (D65 at (1, 1, 1)), rendered with
von Kries in its own primaries (``--cat space``); for ``sharp`` that is the paper's method.
"""

from __future__ import annotations

import numpy as np

from sharprgb.basis.constraints import normalise_rows
from sharprgb.basis.sharpening import fdf_sharpening
from sharprgb.spaces import get_space

__all__ = ["STANDARD_BASES", "LABELS", "standard_bases"]

#: Candidates in the order tables list them.
STANDARD_BASES: tuple[str, ...] = ("xyz", "srgb", "sharp", "acescg", "rec2020", "fdf")

#: How tables name them.
LABELS: dict[str, str] = {
    "xyz": "XYZ",
    "srgb": "sRGB",
    "sharp": "Sharp",
    "acescg": "ACEScg",
    "rec2020": "Rec.2020",
    "fdf": "FDF",
    "fit": "fitted basis",
}


def standard_bases(observer: str = "1931") -> dict[str, np.ndarray]:
    """Name → row-normalised matrix of every standard candidate.

    Examples
    --------
    >>> bases = standard_bases()
    >>> list(bases) == list(STANDARD_BASES), bases["xyz"].shape
    (True, (3, 3))
    """
    out = {}
    for key in STANDARD_BASES:
        if key == "fdf":
            out[key] = fdf_sharpening(observer)[0]
        else:
            out[key] = normalise_rows(get_space(key).matrix_from_XYZ_D65)
    return out
