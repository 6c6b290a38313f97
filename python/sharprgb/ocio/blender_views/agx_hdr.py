"""AgX's HDR image formation (Blender 5.0's ``AgX - HDR 1000 nits``, Rec.2100-HLG, P3-limited).

Reimplemented from Eary Chow's published generator (https://github.com/EaryChow/AgX_LUT_Gen
``AgXBaseHLG.py``, July 2025; no licence file, so formulas and parameters only).  It is the
SDR formation of :mod:`~.agx` with:

* the log2 values clipped to [0, 1] before the sigmoid, whose shoulder power is
  ``1.5 * (1000 / 100) ** log10(2)`` (= 3: a longer shoulder for the 10x headroom);
* after linearising, middle grey darkened from 0.18 to 0.18 / 10 (so that HDR diffuse white
  sits at 100 of 1000 nits) by a second sigmoid on a -20..log2(1/0.18) stop log2 scale
  (fulcrum slope 1.000001, powers 3 and 1), keeping half of the hue and saturation change;
* the usual 40 % hue mix and outset, then the P3 guard rail back in Rec.2020 (P3 limited);
* clipped to [0, 1] (1 = 1000 nits) and encoded with the BT.2100 HLG inverse EOTF for a
  1000 nit display (colour-science's).
"""

from __future__ import annotations

import colour
import numpy as np

from sharprgb.ocio.blender_views.agx import (
    AGX_ALLOCATION,
    FORMATION_STOPS,
    HUE_MIX,
    MIDDLE_GREY,
    OUTPUT_POWER,
    SIGMOID_PIVOT,
    SIGMOID_POWERS,
    SIGMOID_SLOPE,
    _mix_hue,
    allocation_decode,
    tunable_sigmoid,
)
from sharprgb.ocio.blender_views.agx_gamut import (
    compensate_low_side,
    compensate_low_side_display,
    inset_matrix,
    luminance_weights,
    outset_matrix,
)

__all__ = [
    "HDR_PEAK_NITS",
    "SDR_PEAK_NITS",
    "HDR_PURITY",
    "HDR_SHOULDER_POWER",
    "HDR_WHITE",
    "agx_form_hdr_rec2020",
    "agx_hdr_hlg",
]

#: Peak of the HDR display the LUT is formed for.
HDR_PEAK_NITS = 1000.0
#: Reference (SDR) white.
SDR_PEAK_NITS = 100.0
#: Share of the middle-grey darkening's hue and saturation change that is kept.
HDR_PURITY = 0.5
#: The shoulder power: SDR's times (HDR / SDR) ** log10(2).
HDR_SHOULDER_POWER = SIGMOID_POWERS[1] * (HDR_PEAK_NITS / SDR_PEAK_NITS) ** np.log10(2.0)
#: Luminance weights of the HDR LUT's guard rails (generated after June 2025).
HDR_WHITE = "D65"

#: Stops around 0.18 of the darkening's log2 scale (linear 1.0 at its top).
_DARKEN_STOPS = (-20.0, float(np.log2(1.0 / MIDDLE_GREY)))


def _log2(linear: np.ndarray, stops: tuple[float, float]) -> np.ndarray:
    with np.errstate(divide="ignore", invalid="ignore"):
        return (np.log2(linear / MIDDLE_GREY) - stops[0]) / (stops[1] - stops[0])


def _darken_middle_grey(rgb: np.ndarray) -> np.ndarray:
    """Move middle grey from 0.18 to 0.18 / (HDR / SDR), keeping :data:`HDR_PURITY` of hue
    and saturation shifts."""
    before = colour.RGB_to_HSV(rgb)
    ratio = HDR_PEAK_NITS / SDR_PEAK_NITS
    pivot = (float(_log2(np.float64(MIDDLE_GREY), _DARKEN_STOPS)),
             float(_log2(np.float64(MIDDLE_GREY / ratio), _DARKEN_STOPS)))
    darkened = tunable_sigmoid(_log2(rgb, _DARKEN_STOPS), pivot, 1.000001, (3.0, 1.0))
    linear = MIDDLE_GREY * np.exp2(
        darkened * (_DARKEN_STOPS[1] - _DARKEN_STOPS[0]) + _DARKEN_STOPS[0])
    after = colour.RGB_to_HSV(linear)
    after[..., 0] = _mix_hue(before[..., 0], after[..., 0], HDR_PURITY)
    after[..., 1] = (1.0 - HDR_PURITY) * before[..., 1] + HDR_PURITY * after[..., 1]
    return colour.HSV_to_RGB(after)


def agx_form_hdr_rec2020(rgb: np.ndarray) -> np.ndarray:
    """AgX's HDR formation on linear Rec.2020: display-linear out, 1.0 = 1000 nits, P3 limited.

    Parameters
    ----------
    rgb
        Scene-linear Rec.2020 values of shape (..., 3).

    Returns
    -------
    numpy.ndarray
        Display-linear Rec.2020 in [0, 1] (1 = :data:`HDR_PEAK_NITS`).

    Examples
    --------
    >>> (agx_form_hdr_rec2020(np.full(3, 0.18)) * HDR_PEAK_NITS).round(2)  # nits
    array([ 18.,  18.,  18.])
    """
    weights = luminance_weights(HDR_WHITE)
    rgb = compensate_low_side(np.asarray(rgb, dtype=np.float64), weights) @ inset_matrix().T
    hue_before = colour.RGB_to_HSV(rgb)[..., 0]
    log = np.clip(np.nan_to_num(_log2(rgb, FORMATION_STOPS), nan=0.0), 0.0, 1.0)
    encoded = tunable_sigmoid(log, SIGMOID_PIVOT, SIGMOID_SLOPE,
                              (SIGMOID_POWERS[0], HDR_SHOULDER_POWER))
    linear = _darken_middle_grey(np.where(encoded >= 0, np.abs(encoded) ** OUTPUT_POWER, 0.0))
    hsv = colour.RGB_to_HSV(linear)
    hsv[..., 0] = _mix_hue(hue_before, hsv[..., 0], HUE_MIX)
    formed = colour.HSV_to_RGB(hsv) @ outset_matrix().T
    bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    p3 = colour.RGB_COLOURSPACES["Display P3"]
    to_p3 = p3.matrix_XYZ_to_RGB @ bt2020.matrix_RGB_to_XYZ
    limited = compensate_low_side_display(formed @ to_p3.T, np.linalg.inv(to_p3), weights)
    return np.clip(np.nan_to_num(limited @ np.linalg.inv(to_p3).T, nan=0.0), 0.0, 1.0)


def agx_hdr_hlg(domain: np.ndarray) -> np.ndarray:
    """Blender's ``AgX_Rec2100-HLG_p3_lim.cube`` as a function: lg2 E-Gamut in, HLG out.

    Parameters
    ----------
    domain
        Values of shape (..., 3) in [0, 1] (clipped): linear FilmLight E-Gamut through OCIO's
        ``lg2`` allocation :data:`~.agx.AGX_ALLOCATION`.

    Returns
    -------
    numpy.ndarray
        BT.2100 HLG signal (1000 nit display, Rec.2020 primaries).

    Examples
    --------
    >>> agx_hdr_hlg(np.full(3, 0.4)).round(4)
    array([ 0.3248,  0.3248,  0.3248])
    """
    e_gamut = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    linear = allocation_decode(np.clip(domain, 0.0, 1.0), AGX_ALLOCATION)
    formed = agx_form_hdr_rec2020(
        linear @ (bt2020.matrix_XYZ_to_RGB @ e_gamut.matrix_RGB_to_XYZ).T)
    with np.errstate(invalid="ignore"):  # its log branch is evaluated for dark values too
        signal = colour.models.eotf_inverse_BT2100_HLG(formed * HDR_PEAK_NITS)
    # A saturated color's inverse OOTF can exceed 1; Blender's table is clipped there too.
    return np.clip(signal, 0.0, 1.0)
