"""Blender's views (AgX and its looks, Khronos PBR Neutral, False Color) for Sharp input.

Each transform is reimplemented from its published definition (no Blender file is copied;
Blender's config is only the numerical reference of ``tests/test_blender_views.py``):

* :mod:`~.agx_gamut` - AgX's inset/outset matrices, luminance weights and guard rails;
* :mod:`~.agx` - AgX base image formation, the function behind Blender's AgX 3D LUTs;
* :mod:`~.agx_hdr` - its HDR (Rec.2100-HLG 1000 nit, P3-limited) variant;
* :mod:`~.agx_log` - the AgX Log space the looks are graded in (its guard-rail LUT);
* :mod:`~.looks` - the AgX looks as data, and their OCIO transforms;
* :mod:`~.pbr_neutral` - Khronos PBR Neutral;
* :mod:`~.false_color` - the False Color bands;
* :mod:`~.bake` - LUT arrays and ``.spi3d`` / ``.spi1d`` / ``.cube`` files;
* :mod:`~.views` - each view on each Blender display as a chain (:class:`BlenderView`);
* :mod:`~.ocio_chain` - the chains, AgX Log and looks as OCIO transforms.
"""

from sharprgb.ocio.blender_views.bake import LUTS, LutSpec, write_luts
from sharprgb.ocio.blender_views.looks import AGX_LOOKS, AgxLook, look_transform
from sharprgb.ocio.blender_views.ocio_chain import (
    agx_log_from_xyz_d65,
    agx_log_to_xyz_d65,
    in_memory_luts,
    view_transform,
)
from sharprgb.ocio.blender_views.views import BlenderView, blender_view, blender_views

__all__ = [
    "LUTS",
    "LutSpec",
    "write_luts",
    "AGX_LOOKS",
    "AgxLook",
    "look_transform",
    "agx_log_from_xyz_d65",
    "agx_log_to_xyz_d65",
    "in_memory_luts",
    "view_transform",
    "BlenderView",
    "blender_view",
    "blender_views",
]
