"""AgX's gamut pieces: the inset/outset primaries, the luminance weights and the guard rails.

Reimplemented from the published AgX algorithm (not copied): Troy Sobotka's SB2383
configuration generator (https://github.com/sobotka/SB2383-Configuration-Generation,
``working_space.create_workingspace``) and Eary Chow's Blender version
(https://github.com/EaryChow/AgX_LUT_Gen: ``AgXBaseRec2020.py``,
``luminance_compenstation_*.py`` after Sakari Kapanen's script).  Those repositories carry
no permissive licence, so only their formulas and published parameters are used here.

* The *inset* working space rotates each primary of a gamut about its white and pulls it
  toward the white (chroma attenuation before the tone curve); the *outset* pushes the
  formed image's primaries back out.  Both are matrices in Rec.2020.
* The *guard rails* ("luminance compensation") remove negative channels by adding the same
  offset to all three, then scale the result down so that its luminance (with an opponent
  term) does not rise above the original's.
"""

from __future__ import annotations

from functools import cache

import colour
import numpy as np

__all__ = [
    "INSET_ROTATE_DEGREES",
    "INSET_SCALE",
    "OUTSET_SCALE",
    "rotated_inset_primaries",
    "inset_matrix",
    "outset_matrix",
    "FORMATION_WHITE",
    "luminance_weights",
    "compensate_low_side",
    "compensate_low_side_display",
]

#: Rotation of the Rec.2020 red, green and blue primaries about D65 (degrees, counter-
#: clockwise in CIE xy) for AgX's inset; Eary Chow's Rec.2020 parameters (AgXBaseRec2020.py,
#: 2025), which give the same matrix as Blender's original ``rotate = [3.0, -1, -2.0]``.
INSET_ROTATE_DEGREES: tuple[float, float, float] = (2.13976149, -1.22827335, -3.05174246)
#: Fraction by which each rotated primary is pulled from the gamut hull toward the white.
INSET_SCALE: tuple[float, float, float] = (0.32965205, 0.28051336, 0.12475368)
#: The outset's fractions (no rotation): the formed image's primaries are pushed back out.
OUTSET_SCALE: tuple[float, float, float] = (0.32317438, 0.28325605, 0.0374326)

#: How far past the hull the construction rays start (SB2383's ``arbitrary_scale``).
_RAY_SCALE = 4.0


def _ray_exit(origin: np.ndarray, target: np.ndarray, polygon: np.ndarray) -> np.ndarray:
    """Where the segment from ``origin`` (inside ``polygon``) toward ``target`` leaves it."""
    direction = target - origin
    best = 1.0
    for start, end in zip(polygon, np.roll(polygon, -1, axis=0), strict=True):
        edge = end - start
        denominator = direction[0] * -edge[1] + edge[0] * direction[1]
        if abs(denominator) < 1e-15:
            continue
        delta = start - origin
        t = (delta[0] * -edge[1] + edge[0] * delta[1]) / denominator
        s = (direction[0] * delta[1] - direction[1] * delta[0]) / denominator
        if 0.0 < t < best and -1e-12 <= s <= 1.0 + 1e-12:
            best = t
    return origin + best * direction


def rotated_inset_primaries(
    primaries: np.ndarray, white: np.ndarray, rotate_degrees: tuple[float, float, float],
    scale: tuple[float, float, float],
) -> np.ndarray:
    """The xy primaries of an AgX inset working space.

    Each primary's direction from ``white`` is rotated by ``rotate_degrees`` (counter-
    clockwise), the ray is cut where it leaves the triangle ``primaries``, and that hull
    point is moved toward ``white`` by the fraction ``scale``.

    Parameters
    ----------
    primaries
        The gamut's (3, 2) xy primaries.
    white
        Its (2,) xy white.
    rotate_degrees, scale
        Per-primary rotation (degrees) and inset fraction.

    Returns
    -------
    numpy.ndarray
        (3, 2) xy primaries.

    Examples
    --------
    >>> bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    >>> rotated_inset_primaries(bt2020.primaries, bt2020.whitepoint, (0, 0, 0), (0, 0, 0))
    array([[ 0.708,  0.292],
           [ 0.17 ,  0.797],
           [ 0.131,  0.046]])
    """
    primaries = np.asarray(primaries, dtype=np.float64)
    white = np.asarray(white, dtype=np.float64)
    inset = np.empty((3, 2))
    for index in range(3):
        angle = np.radians(rotate_degrees[index])
        rotation = np.array([[np.cos(angle), -np.sin(angle)], [np.sin(angle), np.cos(angle)]])
        far = white + rotation @ (_RAY_SCALE * (primaries[index] - white))
        hull = _ray_exit(white, far, primaries)
        inset[index] = white + (1.0 - scale[index]) * (hull - white)
    return inset


@cache
def _rec2020_matrix(rotate_degrees: tuple[float, float, float],
                    scale: tuple[float, float, float]) -> np.ndarray:
    bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    primaries = rotated_inset_primaries(bt2020.primaries, bt2020.whitepoint, rotate_degrees,
                                        scale)
    to_xyz = colour.normalised_primary_matrix(primaries, bt2020.whitepoint)
    return bt2020.matrix_XYZ_to_RGB @ to_xyz


def inset_matrix() -> np.ndarray:
    """AgX's inset matrix on linear Rec.2020 values (rows sum to 1: white is kept).

    Examples
    --------
    >>> inset_matrix().round(4)
    array([[ 0.8566,  0.0951,  0.0483],
           [ 0.1373,  0.7612,  0.1014],
           [ 0.1119,  0.0768,  0.8113]])
    """
    return _rec2020_matrix(INSET_ROTATE_DEGREES, INSET_SCALE).copy()


def outset_matrix() -> np.ndarray:
    """AgX's outset matrix on linear Rec.2020 values: the inverse of an unrotated inset.

    Examples
    --------
    >>> outset_matrix().sum(axis=1).round(12)
    array([ 1.,  1.,  1.])
    """
    return np.linalg.inv(_rec2020_matrix((0.0, 0.0, 0.0), OUTSET_SCALE))


#: The white of :func:`luminance_weights` for AgX's guard rails: every AgX LUT Blender 4.2
#: and 5.0 ship (the same files) was formed with the 6504 K black-body weights.
FORMATION_WHITE = "blackbody"


def luminance_weights(white: str = "D65") -> np.ndarray:
    """AgX's Rec.2020 luminance weights: the Y row of Rec.2020 under the CIE 2015 10° observer.

    Eary Chow's ``BT2020_2015.py``: Rec.2020's primaries as monochromatic 630, 532 and 467 nm
    light under the CIE 2015 10° observer, and a white of either D65's spectrum (xy rounded
    to 4 places; since June 2025: Blender 5.0's Greyscale look and False Color view) or a
    6504 K black body (before: Blender 4.2's, and the guard rails of the AgX LUTs both
    versions ship).  Computed here with colour-science.

    Parameters
    ----------
    white
        ``"D65"`` or ``"blackbody"``.

    Returns
    -------
    numpy.ndarray
        (3,) weights summing to 1.

    Examples
    --------
    >>> luminance_weights("D65").round(6)
    array([ 0.258924,  0.610499,  0.130578])
    >>> luminance_weights("blackbody").round(6)
    array([ 0.265818,  0.59847 ,  0.135712])
    """
    return np.array(_luminance_weights(white))


@cache
def _luminance_weights(white: str) -> tuple[float, float, float]:
    # colour aligns the spectra to the observer's shape and says so; that is intended here
    with colour.utilities.suppress_warnings(colour_runtime_warnings=True):
        return _weights_of(white)


def _weights_of(white: str) -> tuple[float, float, float]:
    cmfs = colour.MSDS_CMFS["CIE 2015 10 Degree Standard Observer"]
    primaries = colour.wavelength_to_XYZ(np.array([630.0, 532.0, 467.0]), cmfs)
    primaries = (primaries / primaries.sum(axis=1, keepdims=True))[:, :2]
    if white == "blackbody":
        xyz = colour.sd_to_XYZ(colour.sd_blackbody(6504, colour.SpectralShape(300, 900, 1)),
                               cmfs)
        white_xy = xyz[:2] / xyz.sum()
    elif white == "D65":
        xyz = colour.sd_to_XYZ(colour.SDS_ILLUMINANTS["D65"], cmfs)
        white_xy = np.round(xyz[:2] / xyz.sum(), 4)
    else:
        raise ValueError(f"white must be 'D65' or 'blackbody', not {white!r}")
    return tuple(colour.normalised_primary_matrix(primaries, white_xy)[1].tolist())


def _opponent_luminance(rgb: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """AgX's opponent-compensated luminance: ``max(peak - rgb) - Y(peak - rgb) + Y(rgb)``."""
    peak = rgb.max(axis=-1, keepdims=True)
    inverse = peak - rgb
    return inverse.max(axis=-1) - inverse @ weights + rgb @ weights


def compensate_low_side(rgb: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """AgX's lower guard rail on linear Rec.2020 (Kapanen / Chow): no negative channels.

    Adds ``max(-min(rgb), 0)`` to every channel, then scales the color down where that
    raised its opponent-compensated luminance above the original's.

    Parameters
    ----------
    rgb
        Linear Rec.2020 values of shape (..., 3).
    weights
        Luminance weights, e.g. :func:`luminance_weights`.

    Returns
    -------
    numpy.ndarray
        Non-negative values of the same shape; unchanged where ``rgb`` had none negative.

    Examples
    --------
    >>> compensate_low_side(np.array([0.5, 0.2, -0.1]), luminance_weights()).round(4)
    array([ 0.5114,  0.2557,  0.    ])
    """
    rgb = np.asarray(rgb, dtype=np.float64)
    target = _opponent_luminance(rgb, weights)
    offset = rgb + np.maximum(-rgb.min(axis=-1, keepdims=True), 0.0)
    raised = _opponent_luminance(offset, weights)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(raised > target, target / raised, 1.0)
    return ratio[..., None] * offset


def compensate_low_side_display(rgb: np.ndarray, to_rec2020: np.ndarray,
                                weights: np.ndarray) -> np.ndarray:
    """AgX's lower guard rail for a display gamut (Rec.709 or P3) after the Rec.2020 image.

    As :func:`compensate_low_side`, with luminance taken on the Rec.2020 equivalent of the
    color and the opponent term faded out with brightness: the target is
    ``lerp(opponent, Y, clip(Y ** 0.08, 0, 1))``.  A color whose luminance is negative is
    only offset (``Y ** 0.08`` is undefined there, which the reference treats as "no
    scaling").

    Parameters
    ----------
    rgb
        Linear display values of shape (..., 3).
    to_rec2020
        (3, 3) matrix from the display's linear RGB to linear Rec.2020.
    weights
        Rec.2020 luminance weights.

    Returns
    -------
    numpy.ndarray
        Non-negative values of the same shape.

    Examples
    --------
    >>> bt709 = colour.RGB_COLOURSPACES["ITU-R BT.709"]
    >>> bt2020 = colour.RGB_COLOURSPACES["ITU-R BT.2020"]
    >>> m = bt2020.matrix_XYZ_to_RGB @ bt709.matrix_RGB_to_XYZ
    >>> compensate_low_side_display(np.array([0.2, 0.5, 0.1]), m, luminance_weights())
    array([ 0.2,  0.5,  0.1])
    """
    rgb = np.asarray(rgb, dtype=np.float64)
    weighted = np.asarray(to_rec2020).T @ np.asarray(weights)

    def target(values: np.ndarray) -> np.ndarray:
        luminance = values @ weighted
        with np.errstate(invalid="ignore"):
            fade = np.clip(np.power(luminance, 0.08), 0.0, 1.0)
        opponent = _opponent_luminance(values, weighted)
        return (1.0 - fade) * opponent + fade * luminance

    original = target(rgb)
    offset = rgb + np.maximum(-rgb.min(axis=-1, keepdims=True), 0.0)
    raised = target(offset)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(raised > original, original / np.maximum(raised, 1e-100), 1.0)
    return ratio[..., None] * offset

