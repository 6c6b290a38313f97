"""Blender's ``AgX Log`` space (where the AgX looks are graded): guard rail, inset, log2.

From scene XYZ: FilmLight E-Gamut, ``lg2`` allocation :data:`~.agx.AGX_ALLOCATION`, the
luminance compensation 3D LUT (:func:`luminance_compensation_lut`, the Rec.2020 lower guard
rail in E-Gamut log2 terms, Kapanen / Chow: https://github.com/EaryChow/AgX_LUT_Gen
``luminance_compenstation_bt2020.py``), back to linear, to Rec.2020, the AgX inset matrix
and the same ``lg2`` allocation.  Back to the scene the guard rail is not undone: inverse
``lg2``, inverse inset, Rec.2020 to XYZ.
"""

from __future__ import annotations

import colour
import numpy as np

from sharprgb.ocio.blender_views.agx import AGX_ALLOCATION, allocation_decode, allocation_encode
from sharprgb.ocio.blender_views.agx_gamut import (
    FORMATION_WHITE,
    compensate_low_side,
    luminance_weights,
)

__all__ = ["LUMINANCE_COMPENSATION_SIZE", "luminance_compensation_lut"]

#: Edge length of Blender's ``luminance_compensation_bt2020.cube``.
LUMINANCE_COMPENSATION_SIZE = 37


def luminance_compensation_lut(domain: np.ndarray) -> np.ndarray:
    """The Rec.2020 guard rail as a function from and to ``lg2``-allocated E-Gamut.

    Parameters
    ----------
    domain
        Values of shape (..., 3), clipped to [0, 1]: linear FilmLight E-Gamut through
        OCIO's ``lg2`` allocation :data:`~.agx.AGX_ALLOCATION`.

    Returns
    -------
    numpy.ndarray
        The compensated color, same encoding; a channel the rail brings to 0 is written 0
        (the bottom of the allocation, as Blender's table holds it).

    Examples
    --------
    >>> luminance_compensation_lut(np.array([0.4, 0.4, 0.4])).round(6)
    array([ 0.4,  0.4,  0.4])
    """
    e_gamut = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    to_rec2020 = bt2020.matrix_XYZ_to_RGB @ e_gamut.matrix_RGB_to_XYZ
    linear = allocation_decode(np.clip(domain, 0.0, 1.0), AGX_ALLOCATION) @ to_rec2020.T
    compensated = compensate_low_side(linear, luminance_weights(FORMATION_WHITE))
    encoded = allocation_encode(compensated @ np.linalg.inv(to_rec2020).T, AGX_ALLOCATION)
    return np.nan_to_num(np.maximum(encoded, 0.0), nan=0.0)
