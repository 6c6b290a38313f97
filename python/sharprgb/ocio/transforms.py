"""The OCIO transforms the config is made of: matrices, curves, scene and display spaces.

Every matrix comes from :mod:`sharprgb.spaces`; every curve from
:data:`sharprgb.ocio.definitions.CURVES`.  :mod:`sharprgb.ocio.config` and
:mod:`sharprgb.ocio.config_displays` assemble them.
"""

from __future__ import annotations

import numpy as np
import PyOpenColorIO as ocio

from sharprgb.ocio import definitions as d
from sharprgb.spaces import COLOR_SPACES

__all__ = [
    "matrix_transform",
    "curve_transform",
    "group",
    "scene_transform",
    "display_transform",
    "view_transform_from_scene",
    "set_interop_id",
]


def matrix_transform(
    matrix: np.ndarray, direction: ocio.TransformDirection = ocio.TRANSFORM_DIR_FORWARD
) -> ocio.MatrixTransform:
    """An OCIO MatrixTransform of the 3×3 ``matrix`` (no offset).

    Examples
    --------
    >>> matrix_transform(np.eye(3) * 2).getMatrix()[:4]
    [2.0, 0.0, 0.0, 0.0]
    """
    m44 = np.eye(4)
    m44[:3, :3] = np.asarray(matrix, dtype=np.float64)
    return ocio.MatrixTransform(matrix=[float(v) for v in m44.ravel()], direction=direction)


def curve_transform(key: str, display: bool = False) -> ocio.Transform:
    """The transform that encodes linear values with curve ``key`` of :data:`CURVES`.

    On displays negative values are mirrored (as in OCIO's built-in ACES configs since
    2.4, so out-of-gamut colors stay invertible and the two configs' curves cancel exactly);
    on textures pure powers pass negatives through and the sRGB curve continues its toe.
    """
    curve = d.CURVES[key]
    p = curve.params
    if curve.kind == "exponent":
        style = ocio.NEGATIVE_MIRROR if display else ocio.NEGATIVE_PASS_THRU
        value = float(p["value"])
        return ocio.ExponentTransform(
            value=[value, value, value, 1.0], negativeStyle=style,
            direction=ocio.TRANSFORM_DIR_INVERSE,
        )
    if curve.kind == "exponent_with_linear":
        gamma, offset = float(p["gamma"]), float(p["offset"])
        return ocio.ExponentWithLinearTransform(
            gamma=[gamma, gamma, gamma, 1.0], offset=[offset, offset, offset, 0.0],
            negativeStyle=ocio.NEGATIVE_MIRROR if display else ocio.NEGATIVE_LINEAR,
            direction=ocio.TRANSFORM_DIR_INVERSE,
        )
    if curve.kind == "log_camera":
        return ocio.LogCameraTransform(
            linSideBreak=[p["linSideBreak"]] * 3, base=p["base"],
            logSideSlope=[p["logSideSlope"]] * 3, logSideOffset=[p["logSideOffset"]] * 3,
        )
    raise ValueError(f"unknown curve kind {curve.kind!r}")


def group(*transforms: ocio.Transform, name: str = "") -> ocio.Transform:
    """``transforms`` as one GroupTransform named ``name`` (a single one stays itself)."""
    if len(transforms) == 1:
        return transforms[0]
    group = ocio.GroupTransform(list(transforms))
    if name:
        group.getFormatMetadata().setName(name)
    return group


def scene_transform(definition: d.SceneSpace) -> ocio.Transform | None:
    """``from_scene_reference`` of a scene color space: XYZ-D65 → its matrix → its curve."""
    linear = definition.linear
    if linear is None or (linear.key == "xyz" and definition.curve is None):
        return None
    parts = [matrix_transform(linear.matrix_from_XYZ_D65)]
    if definition.curve:
        parts.append(curve_transform(definition.curve))
    return group(*parts, name=f"CIE XYZ-D65 to {definition.ocio_name}")


def display_transform(display: d.DisplayDevice) -> ocio.Transform:
    """``from_display_reference`` of a display: display XYZ-D65 → its RGB → its curve.

    An HDR display is OCIO's display BuiltinTransform instead.
    """
    if display.builtin:
        return ocio.BuiltinTransform(display.builtin)
    return group(
        matrix_transform(COLOR_SPACES[display.space].matrix_from_XYZ_D65),
        curve_transform(display.curve, display=True),
        name=f"CIE XYZ-D65 to {display.name}",
    )


def view_transform_from_scene(view: d.ViewTransformDefinition) -> ocio.Transform:
    """A data view transform: the colorimetric identity (times its gain) or an ACES output."""
    if view.aces_output is None:  # both references are CIE XYZ-D65
        return matrix_transform(np.eye(3) * view.gain)
    return group(
        matrix_transform(COLOR_SPACES["aces2065-1"].matrix_from_XYZ_D65),
        ocio.BuiltinTransform(view.aces_output),
        name=view.name,
    )


def set_interop_id(space: ocio.ColorSpace, interop: str) -> None:
    """Set the ID; OCIO 2.5 wants a namespaced one among the space's names, so it is an alias."""
    if ":" in interop and interop not in space.getAliases():
        space.addAlias(interop)
    space.setInteropID(interop)
