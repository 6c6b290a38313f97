"""Light-group colors: a palette's materials for its lamps' pass when another lamp dominates.

Per-illuminant light groups (issue 15) render each lamp spectrum ``L`` as its own pass with
the materials prefiltered for ``L``, lit by ``L``'s lamps colored for the scene's dominant
illuminant ``D`` (:func:`sharprgb.prefilter.light_colors`), and sum the passes.  For the sum
to be the spectral image balanced for ``D``, every pass must render ``T_D · XYZ_m`` — the
material's XYZ under ``L`` through ``D``'s white balance — and a renderer multiplies the
material by the lamp per channel.  So the group color is

    ``rgb_group = (T_D · T_L⁻¹ · rgb_L) / lamp_L``   (per channel)

with ``rgb_L = T_L · XYZ_m`` the palette's own color (balanced for ``L``).  When the white
balance is diagonal in the rendering space (von Kries in Linear Sharp RGB with ``--cat
sharp``, or in any space with its own primaries) ``T_D · T_L⁻¹`` is diagonal and equal to
``diag(lamp_L)``, so the group color is the palette color itself; in ACEScg, Rec.2020 or
sRGB balanced in Sharp it is not, and the plain palette color under the colored lamp is off.
Metals get their F82 tint and their conductor n, k from the group-balanced Fresnel values the
same way.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sharprgb.colorimetry import white_XYZ
from sharprgb.illuminants import Illuminant
from sharprgb.prefilter import light_colors, light_group_transform
from sharprgb.spaces import ColorSpace

__all__ = ["GroupColors", "group_transform", "to_group"]


@dataclass(frozen=True, eq=False)
class GroupColors:
    """A palette's materials for their illuminant's light group under another dominant.

    Attributes
    ----------
    dominant
        The scene's dominant illuminant the group is balanced for.
    lamp
        (3,) the color of the palette's illuminant's lamps for that dominant (what the
        renderer multiplies the group colors by).
    rgb
        (n, 3) group colors (``base_color``).
    f82_tint
        (n, 3) metals' F82 tints of the group-balanced F0 and F82; NaN for others.
    conductor_ior, conductor_extinction, conductor_rms
        (n, 3) metals' per-channel n, k fitted to the group-balanced Fresnel curve; NaN for
        others; ``None`` when the palette has no conductor fits.
    """

    dominant: Illuminant
    lamp: np.ndarray
    rgb: np.ndarray
    f82_tint: np.ndarray
    conductor_ior: np.ndarray | None = None
    conductor_extinction: np.ndarray | None = None
    conductor_rms: np.ndarray | None = None


def group_transform(
    illuminant: Illuminant,
    dominant: Illuminant,
    space: ColorSpace,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> tuple[np.ndarray, np.ndarray]:
    """``(G, lamp)``: ``G = T_D · T_L⁻¹`` (3, 3) and ``illuminant``'s lamp color for ``dominant``.

    ``T_X`` is the palette's XYZ → rendering space matrix balanced for ``X`` (von Kries from
    ``X``'s white to ``display_white`` with ``cat``).  A color ``c`` of the palette for
    ``illuminant`` becomes :func:`to_group` ``(c, G, lamp)``.

    Examples
    --------
    In Linear Sharp RGB with the Sharp CAT the step is diagonal and equals the lamp color:

    >>> from sharprgb.illuminants import get_illuminant
    >>> from sharprgb.spaces import get_space
    >>> G, lamp = group_transform(get_illuminant("FL2"), get_illuminant("A"), get_space("sharp"))
    >>> bool(np.allclose(G, np.diag(lamp), atol=1e-12))
    True
    >>> G, lamp = group_transform(get_illuminant("FL2"), get_illuminant("A"), get_space("acescg"))
    >>> bool(np.allclose(G, np.diag(lamp), atol=1e-3))
    False
    """
    if space.key == "xyz":
        raise ValueError("light groups need a white-balanced rendering space, not CIE XYZ")
    balanced_for_illuminant, _ = light_group_transform(
        illuminant, white_XYZ(illuminant, observer), space, display_white, cat, observer)
    balanced_for_dominant, _ = light_group_transform(
        illuminant, white_XYZ(dominant, observer), space, display_white, cat, observer)
    G = balanced_for_dominant @ np.linalg.inv(balanced_for_illuminant)
    lamp = light_colors([illuminant], dominant, space.key, display_white, cat, observer)[0]
    return G, lamp


def to_group(colors: np.ndarray, G: np.ndarray, lamp: np.ndarray) -> np.ndarray:
    """Palette colors (..., 3) → group colors: ``(G · c) / lamp`` per channel.

    Examples
    --------
    >>> to_group(np.array([0.5, 0.5, 0.5]), np.diag([2.0, 1.0, 0.5]), np.array([2.0, 1.0, 0.5]))
    array([ 0.5,  0.5,  0.5])
    """
    colors = np.asarray(colors, dtype=np.float64)
    return (colors @ G.T) / lamp
