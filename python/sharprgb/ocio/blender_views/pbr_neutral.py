"""Khronos PBR Neutral tone mapping (Blender's ``Khronos PBR Neutral`` view), vectorised.

A faithful port of the Khronos Group's closed-form specification, Apache-2.0:
https://github.com/KhronosGroup/ToneMapping (``PBR_Neutral/pbrNeutral.glsl`` and
``lut-writer.mjs``, Copyright 2024 The Khronos Group, Inc. / Google Inc.).  Blender applies
it as a 3D LUT on linear Rec.709 allocated by OCIO's ``lg2`` over [-9, 10] (the Khronos
``config.ocio``), with its output linear Rec.709 in [0, 1].
"""

from __future__ import annotations

import numpy as np

from sharprgb.ocio.blender_views.agx import allocation_decode

__all__ = [
    "START_COMPRESSION",
    "DESATURATION",
    "PBR_NEUTRAL_ALLOCATION",
    "pbr_neutral",
    "pbr_neutral_lut",
]

#: Where highlight compression starts (0.8 minus the 0.04 toe offset).
START_COMPRESSION = 0.8 - 0.04
#: How strongly compressed highlights are desaturated toward the new peak.
DESATURATION = 0.15
#: OCIO ``lg2`` AllocationTransform vars of the PBR Neutral LUT input (Khronos lut-writer).
PBR_NEUTRAL_ALLOCATION: tuple[float, float] = (-9.0, 10.0)


def pbr_neutral(rgb: np.ndarray) -> np.ndarray:
    """Khronos PBR Neutral: linear Rec.709 in, linear Rec.709 in [0, 1] out.

    ``x = min(rgb)``; subtract ``x - 6.25 x²`` (x < 0.08) or 0.04; where the peak is at least
    :data:`START_COMPRESSION`, scale to ``1 - d² / (peak + d - start)`` (``d = 1 - start``)
    and mix toward the new peak by ``1 - 1 / (desaturation (peak - new_peak) + 1)``.

    Parameters
    ----------
    rgb
        Non-negative linear Rec.709 values of shape (..., 3).

    Returns
    -------
    numpy.ndarray
        Tone-mapped linear Rec.709 values (not clipped).

    Examples
    --------
    >>> pbr_neutral(np.array([0.18, 0.18, 0.18])).round(6)
    array([ 0.14,  0.14,  0.14])
    >>> pbr_neutral(np.array([4.0, 2.0, 1.0])).round(4)
    array([ 0.9833,  0.64  ,  0.4683])
    """
    rgb = np.asarray(rgb, dtype=np.float64)
    x = rgb.min(axis=-1, keepdims=True)
    offset = np.where(x < 0.08, x - 6.25 * x * x, 0.04)
    rgb = rgb - offset
    peak = rgb.max(axis=-1, keepdims=True)
    d = 1.0 - START_COMPRESSION
    with np.errstate(divide="ignore", invalid="ignore"):
        new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION)
        compressed = rgb * (new_peak / peak)
    g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0)
    compressed = (1.0 - g) * compressed + g * new_peak
    return np.where(peak < START_COMPRESSION, rgb, compressed)


def pbr_neutral_lut(domain: np.ndarray) -> np.ndarray:
    """The PBR Neutral LUT as a function: ``lg2``-allocated linear Rec.709 in, [0, 1] out.

    Parameters
    ----------
    domain
        Values of shape (..., 3), clipped to [0, 1] as a LUT does: linear Rec.709 through
        OCIO's ``lg2`` allocation :data:`PBR_NEUTRAL_ALLOCATION`.

    Returns
    -------
    numpy.ndarray
        Linear Rec.709 clipped to [0, 1] (as the Khronos LUT writer does).

    Examples
    --------
    >>> pbr_neutral_lut(np.full(3, 9 / 19)).round(4)  # linear 1.0
    array([ 0.8691,  0.8691,  0.8691])
    """
    linear = allocation_decode(np.clip(domain, 0.0, 1.0), PBR_NEUTRAL_ALLOCATION)
    return np.clip(pbr_neutral(linear), 0.0, 1.0)
