"""Blender's AgX looks as data: OCIO grading operators applied in ``AgX Log``.

Blender 4.2 and 5.0 define nine looks, each twice (``AgX - <name>`` for the AgX view and
``False Color - <name>`` for False Color), as OCIO operators, not LUTs; the parameters
below are the ones Blender's config publishes (and Eary Chow's AgX README describes: the
contrast looks pivot at middle grey, -0.2 in AgX Log's centred log2 terms).
:func:`look_transform` turns one into an OCIO transform on AgX Log values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import PyOpenColorIO as ocio

from sharprgb.ocio.blender_views.agx import AGX_ALLOCATION
from sharprgb.ocio.blender_views.agx_gamut import luminance_weights

__all__ = [
    "LOOK_PREFIXES",
    "GREYSCALE_WHITE",
    "ShadowTone",
    "AgxLook",
    "AGX_LOOKS",
    "look_transform",
]

#: Blender names every look ``<prefix> - <name>``, once per prefix.
LOOK_PREFIXES: tuple[str, ...] = ("AgX", "False Color")
#: The white of the Greyscale look's luminance weights per Blender version.
GREYSCALE_WHITE: dict[str, str] = {"4.2": "blackbody", "5.0": "D65"}


@dataclass(frozen=True)
class ShadowTone:
    """A GradingToneTransform's shadows control (log style): per-channel, master, start, pivot."""

    rgb: tuple[float, float, float]
    master: float
    start: float
    pivot: float


@dataclass(frozen=True)
class AgxLook:
    """One AgX look: the operators it applies in AgX Log, in this order.

    Attributes
    ----------
    name
        The name after ``"<prefix> - "`` (``"Punchy"``).
    description
        Blender's one-line description.
    shadows, power
        A GradingToneTransform shadows control, then an ASC CDL power (Punchy).
    contrast, saturation, pivot
        A log-style GradingPrimaryTransform (the contrast looks); ``pivot`` is its contrast
        pivot.
    greyscale
        Replace the color by its Rec.2020 luminance, taken on AgX Log decoded to linear.
    """

    name: str
    description: str
    shadows: ShadowTone | None = None
    power: float | None = None
    contrast: float | None = None
    saturation: float = 1.0
    pivot: float = -0.2
    greyscale: bool = False


def _contrast(name: str, description: str, contrast: float, saturation: float) -> AgxLook:
    return AgxLook(name, description, contrast=contrast, saturation=saturation)


#: Blender's AgX looks in its order.
AGX_LOOKS: tuple[AgxLook, ...] = (
    AgxLook("Punchy", "A darkening punchy look",
            shadows=ShadowTone((0.2, 0.2, 0.2), master=0.35, start=0.4, pivot=0.1),
            power=1.0912),
    AgxLook("Greyscale", "A Black and White Look", greyscale=True),
    _contrast("Very High Contrast", "A Very High Contrast Look", 1.57, 0.9),
    _contrast("High Contrast", "A High Contrast Look", 1.4, 0.95),
    _contrast("Medium High Contrast", "A Medium High Contrast Look", 1.2, 1.0),
    _contrast("Base Contrast", "A Base Contrast Look", 1.0, 1.0),
    _contrast("Medium Low Contrast", "A Medium Low Contrast Look", 0.9, 1.05),
    _contrast("Low Contrast", "A Low Contrast Look", 0.8, 1.1),
    _contrast("Very Low Contrast", "A Very Low Contrast Look", 0.7, 1.15),
)


def _matrix44(matrix: np.ndarray) -> list[float]:
    full = np.eye(4)
    full[:3, :3] = matrix
    return full.reshape(-1).tolist()


def look_transform(look: AgxLook, blender: str = "5.0") -> ocio.GroupTransform:
    """The OCIO transform of ``look`` on AgX Log values (a Look's ``transform``).

    Parameters
    ----------
    look
        One of :data:`AGX_LOOKS`.
    blender
        ``"5.0"`` or ``"4.2"``: which luminance weights Greyscale uses.

    Returns
    -------
    PyOpenColorIO.GroupTransform

    Examples
    --------
    >>> [type(t).__name__ for t in look_transform(AGX_LOOKS[0])]
    ['GradingToneTransform', 'CDLTransform']
    """
    transforms: list[ocio.Transform] = []
    if look.shadows is not None:
        tone = ocio.GradingTone(ocio.GRADING_LOG)
        tone.shadows = ocio.GradingRGBMSW(*look.shadows.rgb, look.shadows.master,
                                          look.shadows.start, look.shadows.pivot)
        transforms.append(ocio.GradingToneTransform(tone, ocio.GRADING_LOG))
    if look.power is not None:
        cdl = ocio.CDLTransform()
        cdl.setPower([look.power] * 3)
        transforms.append(cdl)
    if look.contrast is not None:
        primary = ocio.GradingPrimary(ocio.GRADING_LOG)
        primary.contrast = ocio.GradingRGBM(look.contrast, look.contrast, look.contrast, 1.0)
        primary.saturation = look.saturation
        primary.pivot = look.pivot
        transforms.append(ocio.GradingPrimaryTransform(primary, ocio.GRADING_LOG))
    if look.greyscale:
        allocation = ocio.AllocationTransform(ocio.ALLOCATION_LG2, list(AGX_ALLOCATION))
        weights = luminance_weights(GREYSCALE_WHITE[blender])
        inverse = ocio.AllocationTransform(ocio.ALLOCATION_LG2, list(AGX_ALLOCATION),
                                           ocio.TRANSFORM_DIR_INVERSE)
        transforms += [inverse, ocio.MatrixTransform(_matrix44(np.tile(weights, (3, 1)))),
                       allocation]
    return ocio.GroupTransform(transforms)
