"""The Blender build of the config as data: Blender's own names, displays and views.

Blender looks color spaces up by *name* (its Python API and FBX importer never resolve an
alias, ``.blend`` files store names), so every name Blender 3.x-5.x or its bundled add-ons
use is a real color space here, converting to and from Linear Sharp RGB (still
``scene_linear``) as Blender's own config converts it to and from Linear Rec.709.  The
display names double as display color spaces, as in Blender's config, and the view names
are Blender's.  Transforms are reimplemented from their definitions; Blender's config (GPL)
is never copied, only read by the tests as a numerical reference.
"""

from __future__ import annotations

import colour
import numpy as np

from sharprgb.ocio import definitions as d
from sharprgb.spaces import COLOR_SPACES, WHITE_D65_XY, XYZ_D65, ColorSpace, xy_to_XYZ

__all__ = [
    "XYZ_E",
    "E_GAMUT",
    "SCENE_SPACES",
    "DISPLAYS",
    "VIEW_TRANSFORMS",
    "ROLES",
    "FILE_RULES",
    "SRGB",
    "NON_COLOR",
    "TEXTURE_INPUTS",
    "VIEW_OUTPUTS",
]

SRGB = "sRGB"
NON_COLOR = "Non-Color"
DISPLAY_XYZ = "Linear CIE-XYZ D65 - Display-referred"


def _xyz_e() -> ColorSpace:
    # Blender's XYZ-E reaches XYZ-D65 by Bradford (its xyz_E_to_D65 matrix equals colour's
    # Bradford E -> D65 within 5e-5, the rounding of the D65 chromaticity it used).
    to_d65 = colour.adaptation.matrix_chromatic_adaptation_VonKries(
        xy_to_XYZ(np.array([1 / 3, 1 / 3])), XYZ_D65, "Bradford")
    return ColorSpace(
        key="xyz-e", ocio_name="Linear CIE-XYZ E",
        description="CIE 1931 XYZ with an equal-energy white (Bradford from D65), as Blender's.",
        primaries=None, white_xy=np.array([1 / 3, 1 / 3]),
        matrix_from_XYZ_D65=np.linalg.inv(to_d65), adaptation="Bradford",
        aliases=("FilmLight: Linear - XYZ", "Linear CIE-XYZ I-E"), white_balanced=False,
    )


def _e_gamut() -> ColorSpace:
    space = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    assert np.allclose(space.whitepoint, WHITE_D65_XY, atol=1e-4)
    return ColorSpace(
        key="e-gamut", ocio_name="Linear FilmLight E-Gamut",
        description="FilmLight E-Gamut primaries, D65 white (colour-science's definition).",
        primaries=np.asarray(space.primaries), white_xy=WHITE_D65_XY,
        matrix_from_XYZ_D65=np.asarray(space.matrix_XYZ_to_RGB, dtype=np.float64),
        aliases=("Linear E-Gamut I-D65", "FilmLight: Linear - E-Gamut"),
    )


XYZ_E = _xyz_e()
E_GAMUT = _e_gamut()

_LINEAR = ("file-io", "working-space", "texture")

#: Scene-referred spaces under Blender's names (Blender's family names), Sharp RGB first.
SCENE_SPACES: tuple[d.SceneSpace, ...] = (
    d.SceneSpace("sharp", family="Sharp RGB", categories=_LINEAR, aliases=("lin_sharp",)),
    d.SceneSpace("sharp-e", family="Sharp RGB", categories=("file-io", "working-space"),
                 aliases=("lin_sharp_e",)),
    d.SceneSpace(
        "sharp", name=d.SHARP_LOG, curve="sharp-log", family="Sharp RGB",
        categories=("file-io",), encoding="log", aliases=("log_sharp", "sharp_log"),
        description="Linear Sharp RGB through a per-channel log2 curve ((log2(x) + 9) / 15, "
                    "linear toe below 2^-7).",
    ),
    d.SceneSpace("srgb", name="Linear Rec.709", family="Linear", categories=_LINEAR,
                 aliases=("Linear", "lin_rec709", "Linear BT.709", "Linear BT.709 I-D65",
                          "Linear Tristimulus", "linrec709", "Utility - Linear - Rec.709",
                          "Linear Rec.709 (sRGB)", "lin_rec709_srgb", "CGI: Linear - Rec.709")),
    d.SceneSpace("p3-d65", name="Linear DCI-P3 D65", family="Linear", categories=_LINEAR,
                 aliases=("lin_p3d65", "Linear P3-D65", "Linear DCI-P3 I-D65",
                          "Apple DCI-P3 D65", "Linear Display P3")),
    d.SceneSpace("rec2020", family="Linear", categories=_LINEAR,
                 aliases=("lin_rec2020", "Linear BT.2020", "Linear BT.2020 I-D65")),
    d.SceneSpace("aces2065-1", family="Linear", categories=("file-io", "texture"),
                 aliases=("lin_ap0_scene", "Linear ACES", "ACES: Linear - AP0")),
    d.SceneSpace("acescg", family="Linear", categories=_LINEAR,
                 aliases=("Linear ACEScg", "ACEScg: Linear - AP1")),
    d.SceneSpace(E_GAMUT, family="Linear", categories=("file-io",)),
    d.SceneSpace("xyz", name="Linear CIE-XYZ D65", family="Chromaticity", categories=("file-io",),
                 aliases=("lin_ciexyzd65_scene", "CIE XYZ-D65", "Linear CIE-XYZ I-D65",
                          "CIE XYZ-D65 - Scene-referred")),
    d.SceneSpace(XYZ_E, family="Chromaticity", categories=("file-io",)),
    d.SceneSpace(
        "acescg", name="ACEScct", curve="acescct", family="Log", categories=("file-io",),
        encoding="log", aliases=("ACES - ACEScct", "acescct_ap1", "acescct_ap1_scene"),
        description="ACES AP1 primaries through the ACEScct log curve: the grading space.",
        round_trip=next(s.round_trip for s in d.SCENE_SPACES if s.ocio_name == "ACEScct"),
    ),
    d.SceneSpace(
        "acescg", name="ACEScc", family="Log", categories=("file-io",), encoding="log",
        aliases=("acescc_ap1", "acescc_ap1_scene"), to_aces_builtin="ACEScc_to_ACES2065-1",
        description="ACES AP1 primaries through the pure-log ACEScc curve (S-2014-003).",
    ),
    d.SceneSpace(
        None, name=NON_COLOR, family="Data", categories=("file-io",), encoding="data",
        aliases=("Generic Data", "Non-Colour Data", "Raw", "Utility - Raw", "raw", "none"),
        description="Data, not color (normals, roughness, masks): never converted.",
    ),
)

#: Displays by Blender's names; each view is (view name, view transform).  A view whose
#: transform the config lacks at its profile (ACES 2.0 below 2.4) is left out.
DISPLAYS: tuple[d.DisplayDevice, ...] = (
    d.DisplayDevice(
        SRGB, "srgb", "srgb",
        ("srgb_display", "srgb_rec709_display", "sRGB - Display", "sRGB Encoded Rec.709 (sRGB)",
         "srgb_rec709_scene", "srgb_texture", "Utility - sRGB - Texture", "sRGB - Texture",
         "srgb_tx", "Input - Generic - sRGB - Texture"),
        "sRGB IEC 61966-2-1: Rec.709 primaries, D65 white, piecewise sRGB curve (also the "
        "space of 8-bit textures).",
        (("Standard", "Standard"), ("ACES 1.3", "ACES 1.3 Rec.1886"),
         ("ACES 2.0", "ACES 2.0 Rec.1886")),
    ),
    d.DisplayDevice(
        "Display P3", "p3-d65", "srgb",
        ("srgb_p3d65_display", "Display P3 - Display", "P3-D65 - Display", "p3d65_display",
         "displayp3_display"),
        "Apple Display P3: P3 primaries, D65 white, piecewise sRGB curve.",
        (("Standard", "Standard"), ("ACES 1.3", "ACES 1.3 Display P3"),
         ("ACES 2.0", "ACES 2.0 Display P3")),
    ),
    d.DisplayDevice(
        "Rec.1886", "srgb", "gamma2.4",
        ("g24_rec709_display", "rec1886_rec709_display", "Rec.1886 Rec.709 - Display",
         "BT.1886"),
        "BT.1886 2.4 power on Rec.709 primaries, D65 white: HD video monitors.",
        (("Standard", "Standard"), ("ACES 1.3", "ACES 1.3 Rec.1886"),
         ("ACES 2.0", "ACES 2.0 Rec.1886")),
        round_trip=next(x.round_trip for x in d.DISPLAYS if x.curve == "gamma2.4"),
    ),
    d.DisplayDevice(
        "Rec.2020", "rec2020", "gamma2.4",
        ("g24_rec2020_display", "rec1886_rec2020_display", "Rec.1886 Rec.2020 - Display",
         "BT.2020"),
        "BT.1886 2.4 power on Rec.2020 primaries, D65 white.",
        (("Standard", "Standard"), ("ACES 1.3", "ACES 1.3 Display P3"),
         ("ACES 2.0", "ACES 2.0 Display P3")),
        round_trip=next(x.round_trip for x in d.DISPLAYS if x.curve == "gamma2.4"),
    ),
    d.DisplayDevice(
        "Rec.2100-PQ", "rec2020", "",
        ("pq_rec2020_display", "rec2100_pq_display", "Rec.2100-PQ - Display"),
        "HDR: Rec.2020 primaries, D65 white, SMPTE ST 2084 (PQ); display XYZ 1.0 = 100 cd/m².",
        (("Standard", "Standard"), ("Standard - 203 nits", "Standard - 203 nits"),
         *((f"ACES 1.3 - HDR {n} nits", f"ACES 1.1 Rec.2100-PQ - HDR {n} nits")
           for n in (1000, 2000, 4000)),
         ("ACES 1.3 - SDR", "ACES 1.3 Rec.1886"),
         *((f"ACES 2.0 - HDR {n} nits", f"ACES 2.0 Rec.2100-PQ - HDR {n} nits")
           for n in (500, 1000, 2000, 4000)),
         ("ACES 2.0 - SDR", "ACES 2.0 Rec.1886")),
        builtin="DISPLAY - CIE-XYZ-D65_to_REC.2100-PQ", encoding="hdr-video",
    ),
    d.DisplayDevice(
        "Rec.2100-HLG", "rec2020", "",
        ("hlg_rec2020_display", "rec2100_hlg_display", "Rec.2100-HLG - Display"),
        "HDR broadcast: Rec.2020 primaries, D65 white, ARIB STD-B67 (HLG), 1000 cd/m² display.",
        (("Standard", "Standard"), ("Standard - 203 nits", "Standard - 203 nits"),
         ("ACES 1.3 - HDR 1000 nits", "ACES 1.1 Rec.2100-PQ - HDR 1000 nits"),
         ("ACES 1.3 - SDR", "ACES 1.3 Rec.1886"),
         ("ACES 2.0 - HDR 1000 nits", "ACES 2.0 Rec.2100-PQ - HDR 1000 nits"),
         ("ACES 2.0 - SDR", "ACES 2.0 Rec.1886")),
        builtin="DISPLAY - CIE-XYZ-D65_to_REC.2100-HLG-1000nit", encoding="hdr-video",
        min_profile=(2, 1),
    ),
)

_OUTPUT = "ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - "

#: View transforms by Blender's names.
VIEW_TRANSFORMS: tuple[d.ViewTransformDefinition, ...] = (
    d.ViewTransformDefinition(
        "Standard", None,
        "Colorimetric: scene colors shown as they are, white 1.0 = display white (no tone "
        "map), what prefiltered colors are computed for.", family="Standard",
    ),
    d.ViewTransformDefinition(
        "Standard - 203 nits", None,
        "Colorimetric on HDR displays with scene white 1.0 at 203 cd/m² (ITU-R BT.2408).",
        gain=2.03, family="Standard",
    ),
    d.ViewTransformDefinition(
        "ACES 1.3 Rec.1886", _OUTPUT + "SDR-VIDEO_1.0",
        "ACES 1.0 output transform for SDR D65 video, limited to the Rec.709 gamut.",
        rule="Any Scene-linear or Log", family="ACES",
    ),
    d.ViewTransformDefinition(
        "ACES 1.3 Display P3", _OUTPUT + "SDR-VIDEO-P3lim_1.1",
        "ACES 1.1 output transform for SDR D65 video, limited to the P3 gamut.",
        rule="Any Scene-linear or Log", family="ACES",
    ),
    *(d.ViewTransformDefinition(
        f"ACES 1.1 Rec.2100-PQ - HDR {n} nits",
        _OUTPUT + f"HDR-VIDEO-{n}nit-15nit-REC2020lim_1.1",
        f"ACES 1.1 output transform for {n} cd/m² HDR D65 video, limited to Rec.2020.",
        rule="Any Scene-linear or Log", family="ACES",
    ) for n in (1000, 2000, 4000)),
    d.ViewTransformDefinition(
        "ACES 2.0 Rec.1886", _OUTPUT + "SDR-100nit-REC709_2.0",
        "ACES 2.0 output transform for 100 cd/m² SDR Rec.709 (OCIO 2.4+).",
        rule="Any Scene-linear or Log", min_profile=(2, 4), family="ACES",
    ),
    d.ViewTransformDefinition(
        "ACES 2.0 Display P3", _OUTPUT + "SDR-100nit-P3-D65_2.0",
        "ACES 2.0 output transform for 100 cd/m² SDR P3-D65 (OCIO 2.4+).",
        rule="Any Scene-linear or Log", min_profile=(2, 4), family="ACES",
    ),
    *(d.ViewTransformDefinition(
        f"ACES 2.0 Rec.2100-PQ - HDR {n} nits", _OUTPUT + f"HDR-{n}nit-REC2020_2.0",
        f"ACES 2.0 output transform for {n} cd/m² HDR Rec.2020 (OCIO 2.4+).",
        rule="Any Scene-linear or Log", min_profile=(2, 4), family="ACES",
    ) for n in (500, 1000, 2000, 4000)),
)

#: Roles, as Blender's config sets them, with Linear Sharp RGB as scene_linear.
ROLES: dict[str, str] = {
    "aces_interchange": COLOR_SPACES["aces2065-1"].ocio_name,
    "cie_xyz_d65_interchange": DISPLAY_XYZ,
    "color_picking": SRGB,
    "color_timing": "ACEScct",
    "compositing_log": "ACEScct",
    "data": NON_COLOR,
    "default_byte": SRGB,
    "default_float": d.SCENE_LINEAR,
    "default_sequencer": SRGB,
    "matte_paint": d.SCENE_LINEAR,
    "rendering": d.SCENE_LINEAR,
    "scene_linear": d.SCENE_LINEAR,
    "texture_paint": d.SCENE_LINEAR,
}

#: File rules: EXR and HDR are scene-linear, 8-bit formats sRGB.
FILE_RULES: tuple[d.FileRule, ...] = tuple(
    d.FileRule(rule.name, SRGB if rule.colorspace == d.SRGB_TEXTURE else rule.colorspace,
               rule.extension)
    for rule in d.FILE_RULES
)

#: The RGB textures a host can prefilter at load time, under Blender's names.
TEXTURE_INPUTS: tuple[d.TextureInput, ...] = (
    d.TextureInput("srgb", SRGB, "srgb_texture", curve="srgb", encoding="sdr-video"),
    d.TextureInput("srgb", "Linear Rec.709", "lin_rec709"),
    d.TextureInput("acescg", "ACEScg", "acescg"),
)

#: Views baked into a file, as Blender's config names them: (color space, display, view
#: transform).  A view the profile lacks drops its output space too.
VIEW_OUTPUTS: tuple[tuple[str, str, str], ...] = (
    ("AgX Base sRGB", SRGB, "AgX Base Rec.1886"),
    ("ACES 1.3 sRGB", SRGB, "ACES 1.3 Rec.1886"),
    ("ACES 2.0 sRGB", SRGB, "ACES 2.0 Rec.1886"),
    ("Khronos PBR Neutral sRGB", SRGB, "Khronos PBR Neutral sRGB"),
)
