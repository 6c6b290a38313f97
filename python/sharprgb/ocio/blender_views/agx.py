"""AgX base image formation (Blender's ``AgX`` views) as a vectorised numpy function.

Reimplemented from the published algorithm, not copied: Troy Sobotka's AgX
(https://github.com/sobotka/AgX, SB2383-Configuration-Generation: the log2 shaper and Jed
Smith's tunable sigmoid) and Eary Chow's version that Blender ships
(https://github.com/EaryChow/AgX_LUT_Gen ``AgXBaseRec2020.py``, ``AgXBasesRGB.py``,
``AgXBaseP3.py``).  The steps, each with its published parameters:

1. the LUT input: FilmLight E-Gamut, log2-allocated over -10..+15 stops around 0.18 (the
   OCIO ``lg2`` allocation ``[-12.47393, 12.5260688117]`` = log2(0.18) + [-10, +15]);
2. E-Gamut to linear Rec.2020, the lower guard rail (:func:`~.agx_gamut.compensate_low_side`);
3. the inset matrix; the color's HSV hue is recorded;
4. log2 over -10..+6.5 stops around 0.18, then the sigmoid (pivot at 0.18 -> 0.18^(1/2.4),
   slope 2.4, toe and shoulder powers 1.5), then a 2.4 power back to linear;
5. in HSV, the hue keeps 40 % of the shift the per-channel curve gave it (the rest is
   undone toward the recorded hue, the shortest way round);
6. the outset matrix; for Rec.709 and P3 displays the image is converted there and given
   that gamut's guard rail;
7. the result is encoded with a 1/2.4 power and clipped to [0, 1] (NaN -> 0).
"""

from __future__ import annotations

import colour
import numpy as np

from sharprgb.ocio.blender_views.agx_gamut import (
    FORMATION_WHITE,
    compensate_low_side,
    compensate_low_side_display,
    inset_matrix,
    luminance_weights,
    outset_matrix,
)

__all__ = [
    "MIDDLE_GREY",
    "DOMAIN_STOPS",
    "FORMATION_STOPS",
    "SIGMOID_SLOPE",
    "SIGMOID_POWERS",
    "HUE_MIX",
    "OUTPUT_POWER",
    "AGX_DISPLAYS",
    "AGX_ALLOCATION",
    "allocation_encode",
    "allocation_decode",
    "SIGMOID_PIVOT",
    "tunable_sigmoid",
    "agx_sigmoid",
    "agx_form_rec2020",
    "agx_base",
]

#: Scene middle grey of AgX's log encodings.
MIDDLE_GREY = 0.18
#: Stops around middle grey the LUT input (log2-allocated E-Gamut) spans.
DOMAIN_STOPS: tuple[float, float] = (-10.0, 15.0)
#: Stops around middle grey the sigmoid maps to [0, 1] (AgX's 16.5 stops).
FORMATION_STOPS: tuple[float, float] = (-10.0, 6.5)
#: Slope of the sigmoid at its pivot (log2 in, 2.4-power-encoded out).
SIGMOID_SLOPE = 2.4
#: Toe and shoulder powers of the sigmoid.
SIGMOID_POWERS: tuple[float, float] = (1.5, 1.5)
#: Fraction of the per-channel curve's hue shift that is kept (Chow's "40% per-channel shifts").
HUE_MIX = 0.4
#: Power of the formation's output encoding (and of its linearisation).
OUTPUT_POWER = 2.4
#: The displays a base LUT is formed for: (colour-science space, guard rail?).
AGX_DISPLAYS: dict[str, str | None] = {
    "rec.2020": None,
    "rec.709": "ITU-R BT.709",
    "display-p3": "Display P3",
}
#: OCIO ``lg2`` AllocationTransform vars of AgX's LUT input: log2(0.18) + DOMAIN_STOPS.
AGX_ALLOCATION: tuple[float, float] = (
    float(np.log2(MIDDLE_GREY) + DOMAIN_STOPS[0]),
    float(np.log2(MIDDLE_GREY) + DOMAIN_STOPS[1]),
)


def allocation_encode(linear: np.ndarray, allocation: tuple[float, float]) -> np.ndarray:
    """OCIO's ``lg2`` allocation: ``(log2(x) - low) / (high - low)`` (x <= 0 -> -inf).

    Examples
    --------
    >>> float(allocation_encode(0.18, AGX_ALLOCATION))
    0.4
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        log = np.log2(np.asarray(linear, dtype=np.float64))
    log = np.where(np.asarray(linear) > 0, log, -np.inf)
    return (log - allocation[0]) / (allocation[1] - allocation[0])


def allocation_decode(encoded: np.ndarray, allocation: tuple[float, float]) -> np.ndarray:
    """The inverse of :func:`allocation_encode`.

    Examples
    --------
    >>> round(float(allocation_decode(0.4, AGX_ALLOCATION)), 12)
    0.18
    """
    encoded = np.asarray(encoded, dtype=np.float64)
    return np.exp2(encoded * (allocation[1] - allocation[0]) + allocation[0])


def _sigmoid_scale(x_distance: float, y_distance: float, slope: float, power: float) -> float:
    """Jed Smith's scale: the hyperbola of ``power`` through the limit ``x_distance`` away."""
    run = slope * x_distance
    return float((run**-power * ((run / y_distance) ** power - 1.0)) ** (-1.0 / power))


def tunable_sigmoid(x: np.ndarray, pivot: tuple[float, float], slope: float,
                    powers: tuple[float, float]) -> np.ndarray:
    """Jed Smith's tunable sigmoid through (0, 0), ``pivot`` and (1, 1) (no linear section).

    Toe (x below the pivot) and shoulder are ``s * h(slope * (x - x_p) / s) + y_p`` with
    ``h(u) = u / (1 + u ** p) ** (1 / p)`` and ``p`` the toe's or the shoulder's power, the
    scales ``s`` chosen so the curve meets (0, 0) and (1, 1) (SB2383 ``sigmoid.py`` with zero
    transition lengths and the unit limits).

    Parameters
    ----------
    x
        Input values, any shape.
    pivot
        (x, y) of the fulcrum.
    slope
        Slope at the fulcrum.
    powers
        Toe and shoulder powers.

    Returns
    -------
    numpy.ndarray

    Examples
    --------
    >>> tunable_sigmoid(np.array([0.0, 0.5, 1.0]), (0.5, 0.5), 2.0, (1.0, 1.0))
    array([ 0. ,  0.5,  1. ])
    """
    x = np.asarray(x, dtype=np.float64)
    x_pivot, y_pivot = pivot
    toe_scale = -_sigmoid_scale(x_pivot, y_pivot, slope, powers[0])
    shoulder_scale = _sigmoid_scale(1.0 - x_pivot, 1.0 - y_pivot, slope, powers[1])
    scale = np.where(x < x_pivot, toe_scale, shoulder_scale)
    power = np.where(x < x_pivot, powers[0], powers[1])
    u = slope * (x - x_pivot) / scale
    with np.errstate(invalid="ignore", over="ignore"):
        curve = scale * (u / (1.0 + u**power) ** (1.0 / power)) + y_pivot
    return np.where(x == x_pivot, y_pivot, curve)


#: The sigmoid's fulcrum: middle grey on the -10..+6.5 stop log2 scale to middle grey in
#: 2.4-power encoding.
SIGMOID_PIVOT: tuple[float, float] = (
    -FORMATION_STOPS[0] / (FORMATION_STOPS[1] - FORMATION_STOPS[0]),
    MIDDLE_GREY ** (1.0 / OUTPUT_POWER),
)


def agx_sigmoid(x: np.ndarray) -> np.ndarray:
    """AgX's tone curve on log2-normalised values: :func:`tunable_sigmoid` at AgX's settings.

    Fulcrum :data:`SIGMOID_PIVOT`, slope :data:`SIGMOID_SLOPE`, toe and shoulder powers
    :data:`SIGMOID_POWERS`.

    Parameters
    ----------
    x
        Normalised log2 values, any shape.

    Returns
    -------
    numpy.ndarray
        The curve, 2.4-power encoded (0 at x = 0, 1 at x = 1).

    Examples
    --------
    >>> agx_sigmoid(np.array([0.0, 10 / 16.5, 1.0])).round(6)
    array([ 0.      ,  0.489437,  1.      ])
    """
    return tunable_sigmoid(x, SIGMOID_PIVOT, SIGMOID_SLOPE, SIGMOID_POWERS)


def _mix_hue(before: np.ndarray, after: np.ndarray, amount: float) -> np.ndarray:
    """``before + amount * (after - before)`` on the hue circle, the shortest way round."""
    after = np.where(after - before > 0.5, after - 1.0, after)
    after = np.where(after - before < -0.5, after + 1.0, after)
    return np.mod(before + amount * (after - before), 1.0)


def agx_form_rec2020(rgb: np.ndarray) -> np.ndarray:
    """AgX's image formation on linear Rec.2020: scene values in, display-linear out.

    Guard rail, inset, log2 + sigmoid + 2.4 power, 60 % hue restoration, outset (steps 2-6
    of the module docstring, before any display conversion).

    Parameters
    ----------
    rgb
        Scene-linear Rec.2020 values of shape (..., 3).

    Returns
    -------
    numpy.ndarray
        Display-linear Rec.2020 values (mostly in [0, 1]; not yet clipped).

    Examples
    --------
    >>> agx_form_rec2020(np.array([0.18, 0.18, 0.18])).round(4)
    array([ 0.18,  0.18,  0.18])
    """
    weights = luminance_weights(FORMATION_WHITE)
    rgb = compensate_low_side(np.asarray(rgb, dtype=np.float64), weights)
    rgb = rgb @ inset_matrix().T
    hue_before = colour.RGB_to_HSV(rgb)[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        log = (np.log2(rgb / MIDDLE_GREY) - FORMATION_STOPS[0]) / (
            FORMATION_STOPS[1] - FORMATION_STOPS[0])
    encoded = agx_sigmoid(log)
    linear = np.where(encoded >= 0, np.abs(encoded) ** OUTPUT_POWER, 0.0)
    hsv = colour.RGB_to_HSV(linear)
    hsv[..., 0] = _mix_hue(hue_before, hsv[..., 0], HUE_MIX)
    return colour.HSV_to_RGB(hsv) @ outset_matrix().T


def agx_base(domain: np.ndarray, display: str = "rec.709") -> np.ndarray:
    """Blender's AgX base LUT as a function: log2-allocated E-Gamut in, 2.4-encoded out.

    Parameters
    ----------
    domain
        Values of shape (..., 3) in [0, 1] (clipped there, as a LUT does): linear FilmLight
        E-Gamut through OCIO's ``lg2`` allocation :data:`AGX_ALLOCATION`.
    display
        ``"rec.709"`` (Blender's ``AgX_Base_sRGB.cube``: the sRGB and Rec.1886 views),
        ``"display-p3"`` (``AgX_Base_P3.cube``) or ``"rec.2020"`` (``AgX_Base_Rec2020.cube``,
        also the False Color view's start).

    Returns
    -------
    numpy.ndarray
        The display's linear RGB encoded with a 1/2.4 power, clipped to [0, 1].

    Examples
    --------
    >>> agx_base(np.array([0.4, 0.4, 0.4])).round(4)
    array([ 0.4894,  0.4894,  0.4894])
    """
    if display not in AGX_DISPLAYS:
        raise ValueError(f"display must be one of {sorted(AGX_DISPLAYS)}, not {display!r}")
    domain = np.clip(np.asarray(domain, dtype=np.float64), 0.0, 1.0)
    e_gamut = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    linear = allocation_decode(domain, AGX_ALLOCATION)
    rgb = linear @ (bt2020.matrix_XYZ_to_RGB @ e_gamut.matrix_RGB_to_XYZ).T
    formed = agx_form_rec2020(rgb)
    target = AGX_DISPLAYS[display]
    if target is not None:
        space = colour.RGB_COLOURSPACES[target]
        formed = formed @ (space.matrix_XYZ_to_RGB @ bt2020.matrix_RGB_to_XYZ).T
        to_rec2020 = bt2020.matrix_XYZ_to_RGB @ space.matrix_RGB_to_XYZ
        formed = compensate_low_side_display(formed, to_rec2020, luminance_weights(FORMATION_WHITE))
    encoded = np.where(formed >= 0, np.abs(formed) ** (1.0 / OUTPUT_POWER), 0.0)
    return np.clip(np.nan_to_num(encoded, nan=0.0), 0.0, 1.0)
