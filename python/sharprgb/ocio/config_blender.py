"""Blender's LUT-based views in the Blender build: AgX (and its looks), Khronos PBR Neutral,
False Color, from :mod:`sharprgb.ocio.blender_views`.

The profile-2.1 build (Blender 3.4-4.x) reproduces Blender 4.2's views, the profile-2.4
build Blender 5.0's (they differ in the Greyscale / False Color luminance weights and in how
4.2's False Color meets sRGB-encoded displays); the HDR displays, which 4.2 lacks, take
5.0's.  The LUTs are files beside the config (``luts/``, the config's search path), baked
from the reimplemented transforms by :func:`lut_texts`.
"""

from __future__ import annotations

from collections.abc import Sequence

import PyOpenColorIO as ocio

from sharprgb.ocio.blender_views import (
    AGX_LOOKS,
    LUTS,
    BlenderView,
    agx_log_from_xyz_d65,
    agx_log_to_xyz_d65,
    blender_views,
    look_transform,
    view_transform,
)
from sharprgb.ocio.blender_views.bake import lut_text
from sharprgb.ocio.blender_views.views import SDR_DISPLAYS

__all__ = [
    "LUT_FOLDER",
    "AGX_LOG",
    "blender_version",
    "lut_views",
    "lut_view_transform_name",
    "add_lut_view_transforms",
    "add_agx_log_and_looks",
    "lut_texts",
]

#: Where the LUT files go, relative to the config (its ``search_path``).
LUT_FOLDER = "luts"
#: The log space Blender's AgX looks are graded in.
AGX_LOG = "AgX Log"


def blender_version(profile: tuple[int, int]) -> str:
    """Which Blender's views a build of ``profile`` reproduces: ``"4.2"`` or ``"5.0"``."""
    return "5.0" if profile >= (2, 4) else "4.2"


def lut_views(profile: tuple[int, int], displays: Sequence[str]) -> list[BlenderView]:
    """The LUT views of ``displays`` at ``profile``, in Blender's menu order per display."""
    version = blender_version(profile)
    views = [v for v in blender_views(version) if v.display in SDR_DISPLAYS]
    views += [v for v in blender_views("5.0") if v.display not in SDR_DISPLAYS]
    return [view for display in displays for view in views if view.display == display]


def lut_view_transform_name(view: BlenderView) -> str:
    """The view transform's name: Blender's, marked where 4.2's False Color ends sRGB-encoded.

    Examples
    --------
    >>> from sharprgb.ocio.blender_views import blender_view
    >>> lut_view_transform_name(blender_view("sRGB", "False Color", "4.2"))
    'AgX False Color Rec.709 (sRGB-encoded bands)'
    """
    if view.name == "False Color" and view.output_curve == "srgb":
        return f"{view.view_transform} (sRGB-encoded bands)"
    return view.view_transform


def add_lut_view_transforms(config: ocio.Config, views: Sequence[BlenderView]) -> None:
    """One ViewTransform per distinct :func:`lut_view_transform_name` (FileTransform LUTs)."""
    added: set[str] = set()
    for view in views:
        name = lut_view_transform_name(view)
        if name in added:
            continue
        added.add(name)
        family = "Khronos PBR Neutral" if "Khronos" in name else "AgX"
        config.addViewTransform(
            ocio.ViewTransform(
                ocio.REFERENCE_SPACE_SCENE, name=name, family=family,
                description=(f"{view.description} Reimplemented from its published "
                             "definition for Sharp input; equals Blender's on the same color."),
                fromReference=view_transform(view),
            )
        )


def add_agx_log_and_looks(config: ocio.Config, profile: tuple[int, int]) -> None:
    """The AgX Log space and Blender's looks, each as ``AgX - <look>`` and ``False Color -
    <look>`` (Blender lists a view's looks by that prefix)."""
    config.addColorSpace(
        ocio.ColorSpace(
            ocio.REFERENCE_SPACE_SCENE, name=AGX_LOG, family="Log Encodings", encoding="log",
            description=("AgX's log encoding (guard rail, Rec.2020, inset, log2 over -12.47 to "
                         "+12.53 stops): the space its looks are graded in."),
            bitDepth=ocio.BIT_DEPTH_F32, categories=["file-io"],
            fromReference=agx_log_from_xyz_d65(), toReference=agx_log_to_xyz_d65(),
        )
    )
    version = blender_version(profile)
    for prefix in ("AgX", "False Color"):
        for look in AGX_LOOKS:
            config.addLook(ocio.Look(name=f"{prefix} - {look.name}", processSpace=AGX_LOG,
                                     transform=look_transform(look, version),
                                     description=look.description))


def lut_texts() -> dict[str, str]:
    """Every LUT file the views use, baked (about 10 s): file name -> text."""
    return {name: lut_text(spec) for name, spec in LUTS.items()}


