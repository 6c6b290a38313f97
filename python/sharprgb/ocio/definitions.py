"""The OCIO config as data: color spaces, curves, displays, views, roles and rules, in menu order.

Nothing here builds an OCIO object; :mod:`sharprgb.ocio.config` reads these tables top to
bottom.  Matrices are never written here: every linear space names its entry in
:data:`sharprgb.spaces.COLOR_SPACES`, whose XYZ-D65 matrix is the one the prefilter uses.

Names, families, categories, encodings and aliases follow OCIO's built-in ACES CG config
(``ocio://cg-config-latest``) so hosts and users find what they expect.
"""

from __future__ import annotations

from dataclasses import dataclass

from sharprgb.spaces import COLOR_SPACES

__all__ = [
    "Curve",
    "CURVES",
    "SceneSpace",
    "SCENE_SPACES",
    "DisplayDevice",
    "DISPLAYS",
    "DISPLAY_REFERENCE",
    "ViewTransformDefinition",
    "VIEW_TRANSFORMS",
    "VIEWING_RULES",
    "ROLES",
    "FileRule",
    "FILE_RULES",
    "ADAPTATION_ILLUMINANTS",
    "GAMUT_COMPRESSION_LOOK",
    "SCENE_LINEAR",
    "SRGB_TEXTURE",
    "SHARP_LOG",
    "RAW",
]


@dataclass(frozen=True)
class Curve:
    """A per-channel transfer curve, written as one OCIO transform.

    Attributes
    ----------
    kind
        ``exponent`` (pure power, :class:`ExponentTransform`), ``exponent_with_linear``
        (power with a linear toe, :class:`ExponentWithLinearTransform`) or ``log_camera``
        (log with a linear toe, :class:`LogCameraTransform`).
    params
        The transform's parameters, by OCIO's keyword names.
    description
        What the curve is.

    The config always applies a curve in the *encoding* direction (linear → encoded).
    """

    kind: str
    params: dict
    description: str


#: Transfer curves by key.
CURVES: dict[str, Curve] = {
    "srgb": Curve(
        "exponent_with_linear",
        {"gamma": 2.4, "offset": 0.055},
        "the IEC 61966-2-1 piecewise sRGB curve",
    ),
    "gamma2.2": Curve("exponent", {"value": 2.2}, "a pure 2.2 power"),
    "gamma2.4": Curve("exponent", {"value": 2.4}, "a pure 2.4 power (BT.1886 with black at 0)"),
    "acescct": Curve(
        "log_camera",
        # ACEScct (S-2016-001): (log2(x) + 9.72) / 17.52 above 2^-7, a tangent line below.
        {"base": 2.0, "logSideSlope": 1 / 17.52, "logSideOffset": 9.72 / 17.52,
         "linSideBreak": 0.0078125},
        "the ACEScct log curve",
    ),
    "sharp-log": Curve(
        "log_camera",
        # (log2(x) + 9) / 15 above 2^-7, a tangent line below: 0 ... 1 holds -0.0026 ... 60.7
        # (ACES 1.0 SDR Video is white by 16), linear 0 encodes to 0.037 and 0.18 to 0.435.
        # Per channel, so a 1D LUT can carry it as the shaper of the 3D LUTs.
        {"base": 2.0, "logSideSlope": 1 / 15, "logSideOffset": 9 / 15,
         "linSideBreak": 0.0078125},
        "the Sharp Log curve: (log2(x) + 9) / 15 with a linear toe below 2^-7",
    ),
}


@dataclass(frozen=True)
class SceneSpace:
    """A scene-referred color space: a linear space of :mod:`sharprgb.spaces`, maybe encoded.

    Attributes
    ----------
    space
        Key in :data:`sharprgb.spaces.COLOR_SPACES` (its matrix from XYZ-D65), or ``None`` for
        data (Raw).
    name
        The color space's name; ``None`` takes the linear space's ``ocio_name``.
    curve
        Key in :data:`CURVES` applied after the matrix, or ``None`` for a linear space.
    family, categories, encoding
        As in OCIO's built-in configs.
    aliases
        Extra aliases.  A linear space also carries every alias :mod:`sharprgb.spaces` gives it.
    description
        One sentence; ``None`` takes the linear space's.
    """

    space: str | None
    name: str | None = None
    curve: str | None = None
    family: str = "Utility"
    categories: tuple[str, ...] = ("file-io",)
    encoding: str = "scene-linear"
    aliases: tuple[str, ...] = ()
    description: str | None = None

    @property
    def ocio_name(self) -> str:
        """The name in the config."""
        if self.name is not None:
            return self.name
        return COLOR_SPACES[self.space].ocio_name


#: Names the roles and rules refer to.
SCENE_LINEAR = COLOR_SPACES["sharp"].ocio_name
SRGB_TEXTURE = "sRGB Encoded Rec.709 (sRGB)"
SHARP_LOG = "Sharp Log"
RAW = "Raw"
ACESCCT = "ACEScct"
DISPLAY_XYZ = "CIE XYZ-D65 - Display-referred"

#: Scene-referred color spaces, in the order hosts list them.  The reference space is
#: CIE XYZ-D65 (the ``xyz`` entry, identity); every other one is reached from it.
SCENE_SPACES: tuple[SceneSpace, ...] = (
    SceneSpace("sharp", family="Sharp RGB", categories=("file-io", "working-space", "texture"),
               aliases=("lin_sharp",)),
    SceneSpace("sharp-e", family="Sharp RGB", categories=("file-io", "working-space"),
               aliases=("lin_sharp_e",)),
    SceneSpace(
        "sharp", name=SHARP_LOG, curve="sharp-log", family="Sharp RGB",
        categories=("file-io",), encoding="log", aliases=("log_sharp", "sharp_log"),
        description=(
            "Linear Sharp RGB through a per-channel log2 curve ((log2(x) + 9) / 15, linear "
            "toe below 2^-7; 0 to 1 holds -0.0026 to 60.7): the shaper of the baked 3D LUTs."
        ),
    ),
    SceneSpace("aces2065-1", family="ACES", categories=("file-io", "texture"),
               aliases=("aces", "lin_ap0_scene")),
    SceneSpace("acescg", family="ACES", categories=("file-io", "working-space", "texture")),
    SceneSpace(
        "acescg", name=ACESCCT, curve="acescct", family="ACES",
        categories=("file-io", "working-space"), encoding="log",
        aliases=("ACES - ACEScct", "acescct_ap1"),
        description="ACES AP1 primaries through the ACEScct log curve: the grading space.",
    ),
    SceneSpace("srgb", categories=("file-io", "working-space", "texture"),
               aliases=("lin_rec709_srgb", "lin_rec709", "Utility - Linear - Rec.709")),
    SceneSpace("rec2020", categories=("file-io", "working-space"), aliases=("lin_rec2020",)),
    SceneSpace("p3-d65", categories=("file-io", "working-space"),
               aliases=("lin_p3d65", "lin_displayp3", "Linear Display P3")),
    SceneSpace(
        "srgb", name=SRGB_TEXTURE, curve="srgb", categories=("file-io", "texture"),
        encoding="sdr-video",
        aliases=("srgb_encoded_rec709_srgb", "srgb_texture", "srgb_rec709_scene",
                 "Utility - sRGB - Texture", "Input - Generic - sRGB - Texture",
                 "sRGB - Texture", "srgb_tx"),
        description="Rec.709 primaries, D65 white, sRGB curve: 8-bit textures and pictures.",
    ),
    SceneSpace(
        "srgb", name="Gamma 2.2 Encoded Rec.709", curve="gamma2.2",
        categories=("file-io", "texture"), encoding="sdr-video",
        aliases=("Gamma 2.2 Rec.709", "g22_encoded_rec709", "g22_rec709",
                 "Utility - Gamma 2.2 - Rec.709 - Texture", "Gamma 2.2 Rec.709 - Texture",
                 "g22_rec709_tx", "g22_rec709_scene"),
        description="Rec.709 primaries, D65 white, pure 2.2 power: older textures.",
    ),
    SceneSpace("xyz", categories=("file-io",),
               aliases=("CIE XYZ-D65 - Scene-referred", "cie_xyz_d65_scene",
                        "lin_ciexyzd65_scene")),
    SceneSpace(
        None, name=RAW, categories=("file-io",), encoding="data",
        aliases=("Non-Color", "Utility - Raw", "raw", "none"),
        description="Data, not color (normals, masks, depth): never converted.",
    ),
)


@dataclass(frozen=True)
class DisplayDevice:
    """A display: its color space (matrix from XYZ-D65, then a curve) and its views.

    ``views`` are view-transform names, in the order the display lists them (``Raw`` is
    added last); the tone-mapped one also gets an output color space.
    """

    name: str
    space: str
    curve: str
    aliases: tuple[str, ...]
    description: str
    views: tuple[str, ...] = ("Un-tone-mapped", "ACES 1.0 - SDR Video")


#: The display-referred reference space (role ``cie_xyz_d65_interchange``).
DISPLAY_REFERENCE = DisplayDevice(
    DISPLAY_XYZ, "xyz", "", ("cie_xyz_d65_display", "lin_ciexyzd65_display"),
    "CIE XYZ of the display light, D65 white at Y = 1: the display connection space.", (),
)


@dataclass(frozen=True)
class ViewTransformDefinition:
    """A view transform from the scene reference (XYZ-D65) to the display reference.

    ``aces_output`` names the ACES 1.x output BuiltinTransform (which takes ACES2065-1; the
    config reaches it by the ``aces2065-1`` matrix); ``None`` is the colorimetric identity.
    ``rule`` is the viewing rule of its view; ``output_spaces`` asks for a color space per
    display that bakes the view into a file.
    """

    name: str
    aces_output: str | None
    description: str
    rule: str | None = None
    output_spaces: bool = False


#: View transforms, in ``active_views`` order: a display's default view is the first it has.
VIEW_TRANSFORMS: tuple[ViewTransformDefinition, ...] = (
    ViewTransformDefinition(
        "Un-tone-mapped", None,
        "Colorimetric: scene XYZ shown as display XYZ (white 1.0 = display white), "
        "what prefiltered colors are computed for.",
    ),
    ViewTransformDefinition(
        "ACES 1.0 - SDR Video", "ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - SDR-VIDEO_1.0",
        "ACES 1.0 RRT + SDR video ODT (100 nits, dim surround, Rec.709 gamut): a film-like "
        "tone map for high-dynamic-range renders.",
        rule="Any Scene-linear or Log", output_spaces=True,
    ),
    ViewTransformDefinition(
        "ACES 1.1 - SDR Video (P3 lim)",
        "ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - SDR-VIDEO-P3lim_1.1",
        "ACES 1.1 RRT + SDR video ODT (100 nits, dim surround) limited to the P3 gamut: the "
        "tone map for P3 screens.",
        rule="Any Scene-linear or Log", output_spaces=True,
    ),
)

#: Displays, in ``active_displays`` order: hosts default to the first.
DISPLAYS: tuple[DisplayDevice, ...] = (
    DisplayDevice("sRGB - Display", "srgb", "srgb", ("srgb_display", "srgb_rec709_display"),
                  "An sRGB monitor: Rec.709 primaries, D65 white, piecewise sRGB curve."),
    DisplayDevice("Display P3 - Display", "p3-d65", "srgb",
                  ("displayp3_display", "srgb_p3d65_display"),
                  "An Apple Display P3 screen: P3 primaries, D65 white, sRGB curve.",
                  ("Un-tone-mapped", "ACES 1.1 - SDR Video (P3 lim)")),
    DisplayDevice("Gamma 2.2 Rec.709 - Display", "srgb", "gamma2.2", ("g22_rec709_display",),
                  "A Rec.709 monitor with a pure 2.2 power curve."),
    DisplayDevice("Rec.1886 Rec.709 - Display", "srgb", "gamma2.4",
                  ("rec1886_rec709_display", "g24_rec709_display"),
                  "An HD video monitor: Rec.709 primaries, D65 white, BT.1886 (2.4 power)."),
)

#: Viewing rules: name → encodings the rule matches.
VIEWING_RULES: dict[str, tuple[str, ...]] = {"Any Scene-linear or Log": ("log", "scene-linear")}


#: Roles → color space names.
ROLES: dict[str, str] = {
    "aces_interchange": COLOR_SPACES["aces2065-1"].ocio_name,
    "cie_xyz_d65_interchange": DISPLAY_XYZ,
    "color_picking": SRGB_TEXTURE,
    "color_timing": ACESCCT,
    "compositing_log": ACESCCT,
    "data": RAW,
    "default_byte": SRGB_TEXTURE,
    "default_float": SCENE_LINEAR,
    "default_sequencer": SRGB_TEXTURE,
    "matte_paint": SRGB_TEXTURE,
    "rendering": SCENE_LINEAR,
    "scene_linear": SCENE_LINEAR,
    "texture_paint": SRGB_TEXTURE,
}


@dataclass(frozen=True)
class FileRule:
    """A file rule: files whose extension matches ``extension`` (a glob) are ``colorspace``."""

    name: str
    colorspace: str
    extension: str


def _any_case(extension: str) -> str:
    return "".join(f"[{c.lower()}{c.upper()}]" if c.isalpha() else c for c in extension)


#: File rules in order; the last, ``Default``, catches everything else.
FILE_RULES: tuple[FileRule, ...] = (
    FileRule("OpenEXR", SCENE_LINEAR, _any_case("exr")),
    FileRule("Radiance HDR", SCENE_LINEAR, _any_case("hdr")),
    *(FileRule(f"8-bit {ext.upper()}", SRGB_TEXTURE, _any_case(ext))
      for ext in ("png", "jpg", "jpeg", "gif", "bmp", "tga", "webp")),
    FileRule("Default", SCENE_LINEAR, ""),
)

#: Illuminants whose white the config adapts to D65 (Look, NamedTransform and color space
#: each), with what each one is.
ADAPTATION_ILLUMINANTS: dict[str, str] = {
    "A": "CIE A, incandescent (tungsten) light, 2856 K",
    "D50": "CIE D50, horizon daylight, 5003 K",
    "D55": "CIE D55, mid-morning daylight, 5503 K",
    "D75": "CIE D75, north-sky daylight, 7504 K",
    "E": "the equal-energy illuminant",
    "FL2": "CIE F2, cool-white fluorescent, 4230 K",
    "FL7": "CIE F7, broadband daylight fluorescent, 6500 K",
    "FL11": "CIE F11, narrow tri-band fluorescent (TL84), 4000 K",
    "LED-B1": "CIE LED-B1, phosphor-converted blue LED, 2733 K",
    "LED-B2": "CIE LED-B2, phosphor-converted blue LED, 2998 K",
    "LED-B3": "CIE LED-B3, phosphor-converted blue LED, 4103 K",
    "LED-B4": "CIE LED-B4, phosphor-converted blue LED, 5109 K",
    "LED-B5": "CIE LED-B5, phosphor-converted blue LED, 6598 K",
}

#: The ACES 1.3 gamut-compression look of the built-in ACES configs (needs profile 2.1, so the
#: 2.0 twin leaves it out).
GAMUT_COMPRESSION_LOOK = (
    "ACES 1.3 Reference Gamut Compression",
    "ACES-LMT - ACES 1.3 Reference Gamut Compression",
    "Compresses out-of-gamut scene values into AP1 (applied in ACES2065-1).",
)
