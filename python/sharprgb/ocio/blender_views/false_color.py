"""Blender's ``False Color`` view: bands of the AgX-formed image's luminance, as data.

The bands are Eary Chow's published table (https://github.com/EaryChow/AgX README, "False
Color ranges"; Blender manual, Color Management > False Color): the AgX Base Rec.2020 image
is linearised (2.4 power), its Rec.2020 luminance (CIE 2015 weights,
:func:`~.agx_gamut.luminance_weights`) is encoded with a 1/2.5 power, and a 1D table maps
that to one flat color per band, written as BT.1886 (2.4 power) Rec.709 code values.
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "FALSE_COLOR_EXPONENT",
    "FALSE_COLOR_SIZE",
    "FALSE_COLOR_BANDS",
    "false_color",
]

#: The power whose inverse encodes luminance before the band table.
FALSE_COLOR_EXPONENT = 2.5
#: Entries of Blender's band table (``AgX_False_Color.spi1d``).
FALSE_COLOR_SIZE = 4096

#: (lowest display-linear luminance of the band, name, BT.1886 Rec.709 code values), in
#: order; below the first bound is "Low Clip" (black).
FALSE_COLOR_BANDS: tuple[tuple[float, str, tuple[float, float, float]], ...] = (
    (0.0, "Low Clip", (0.0, 0.0, 0.0)),
    (0.000001, "Blue", (0.0, 0.0, 1.0)),
    (0.0005, "Blue-Cyan", (0.0, 0.5, 1.0)),
    (0.005, "Cyan", (0.0, 1.0, 1.0)),
    (0.05, "Green-Cyan", (0.0, 1.0, 0.5)),
    (0.16, "Grey", (0.5, 0.5, 0.5)),
    (0.22, "Green-Yellow", (0.5, 1.0, 0.0)),
    (0.35, "Yellow", (1.0, 1.0, 0.0)),
    (0.55, "Orange", (1.0, 0.5, 0.0)),
    (0.80, "Red", (1.0, 0.0, 0.0)),
    (0.97, "High Clip", (1.0, 1.0, 1.0)),
)


def false_color(encoded_luminance: np.ndarray) -> np.ndarray:
    """The band color of ``Y ** (1 / 2.5)`` values: the False Color table as a function.

    A value belongs to the last band whose lower bound ``b`` has ``b ** (1 / 2.5)`` at or
    below it (Blender's table is sampled from the same rule at ``i / 4095``).

    Parameters
    ----------
    encoded_luminance
        Display-linear luminance encoded with a 1/:data:`FALSE_COLOR_EXPONENT` power, any
        shape.

    Returns
    -------
    numpy.ndarray
        BT.1886-encoded Rec.709 code values, shape ``(..., 3)``.

    Examples
    --------
    >>> false_color(np.array([0.0, 0.18 ** 0.4, 1.0]))
    array([[ 0. ,  0. ,  0. ],
           [ 0.5,  0.5,  0.5],
           [ 1. ,  1. ,  1. ]])
    """
    bounds = np.array([band[0] for band in FALSE_COLOR_BANDS[1:]]) ** (1.0 / FALSE_COLOR_EXPONENT)
    colors = np.array([band[2] for band in FALSE_COLOR_BANDS])
    index = np.searchsorted(bounds, np.asarray(encoded_luminance, dtype=np.float64), side="right")
    return colors[index]
