"""The OCIO config as data: color spaces, curves, displays, views, roles and rules, in menu order.

Nothing here builds an OCIO object; :mod:`sharprgb.ocio.config` reads these tables top to
bottom.  Matrices are never written here: every linear space names its entry in
:data:`sharprgb.spaces.COLOR_SPACES`, whose XYZ-D65 matrix is the one the prefilter uses.

Names, families, categories, encodings and aliases follow OCIO's built-in ACES CG config
(``ocio://cg-config-latest``) so hosts and users find what they expect.
"""

from __future__ import annotations

from dataclasses import dataclass

from sharprgb.spaces import COLOR_SPACES, ColorSpace

__all__ = [
    "Curve",
    "CURVES",
    "SceneSpace",
    "SCENE_SPACES",
    "DisplayDevice",
    "DISPLAYS",
    "HDR_DISPLAYS",
    "display_views",
    "DISPLAY_REFERENCE",
    "ViewTransformDefinition",
    "VIEW_TRANSFORMS",
    "VIEWING_RULES",
    "ROLES",
    "FileRule",
    "FILE_RULES",
    "ADAPTATION_ILLUMINANTS",
    "TextureInput",
    "TEXTURE_INPUTS",
    "RoundTrip",
    "ROUND_TRIP_GOAL",
    "ROUND_TRIP_ABOVE_BLACK",
    "FAST_POW_ROUND_TRIP",
    "GAMUT_COMPRESSION_LOOK",
    "SCENE_LINEAR",
    "SRGB_TEXTURE",
    "SHARP_LOG",
    "RAW",
]


#: Largest float32 round-trip error (space → scene_linear → space, two processors) every
#: invertible space meets with OCIO's lossless optimisation, unless its :class:`RoundTrip`
#: states more (measured by ``tests/test_ocio_round_trips.py`` on every OCIO release).
ROUND_TRIP_GOAL = 1e-5
#: Code value from which :attr:`RoundTrip.above_black` counts: channels all at least this.
ROUND_TRIP_ABOVE_BLACK = 0.03
#: Round-trip error of the power and log curves with OCIO's *default* CPU optimisation, whose
#: ``OPTIMIZATION_FAST_LOG_EXP_POW`` evaluates pow, log and exp approximately (measured:
#: 1.74e-5 for the sRGB curve at code 1.0, identical on OCIO 2.2.1 ... 2.6.0).
FAST_POW_ROUND_TRIP = 1.8e-5


@dataclass(frozen=True)
class RoundTrip:
    """A space whose float32 round trips miss :data:`ROUND_TRIP_GOAL`: what was measured.

    The numbers are the max absolute error in the space's code values over a 65-level and a
    25-level grid of [0, 1] (plus steps near black and a grey ramp), rounded up to two
    digits; the config states them in the space's description.

    Attributes
    ----------
    lossless
        With ``OPTIMIZATION_LOSSLESS`` (or the default without fast pow).
    default
        With OCIO's default CPU optimisation.
    above_black
        With lossless optimisation, over the samples whose code values are all at least
        :data:`ROUND_TRIP_ABOVE_BLACK`; ``None`` when the error is not a near-black one.
    cause
        Where the error arises and why float32 cannot do better, in a few words.
    """

    lossless: float
    default: float
    above_black: float | None
    cause: str


#: Near black a pure power has an infinite slope: the float32 rounding (about 1e-7) that a
#: dark channel picks up from the bright ones in the matrices becomes 1e-7 ** (1 / gamma).
_POWER_NEAR_BLACK = (
    "near black, where the float32 rounding a dark channel picks up from the bright ones in "
    "the matrices meets the curve's infinite slope at 0"
)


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
        # (log2(x) + 9) / 15 above 2^-7, a tangent line below: code 0 ... 1 holds
        # 2^-7 (1 - 2 ln 2) = -0.00302 ... 64 (ACES 1.0 SDR Video is white by 16), linear 0
        # encodes to 0.037 and 0.18 to 0.435.  The config states the range OCIO evaluates.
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
        One sentence; ``None`` takes the linear space's.  The config adds, for a log space,
        the linear range its code values 0 to 1 hold (evaluated by OCIO), and the
        :attr:`round_trip` it measures.
    round_trip
        Where float32 round trips miss :data:`ROUND_TRIP_GOAL`, the measured numbers.
    """

    space: str | ColorSpace | None
    name: str | None = None
    curve: str | None = None
    family: str = "Utility"
    categories: tuple[str, ...] = ("file-io",)
    encoding: str = "scene-linear"
    aliases: tuple[str, ...] = ()
    description: str | None = None
    round_trip: RoundTrip | None = None
    #: An OCIO BuiltinTransform to ACES2065-1 that defines the space instead (``ACEScc``).
    to_aces_builtin: str | None = None

    @property
    def linear(self) -> ColorSpace | None:
        """The linear space: :attr:`space` looked up in COLOR_SPACES, or given as an object."""
        if self.space is None or isinstance(self.space, ColorSpace):
            return self.space
        return COLOR_SPACES[self.space]

    @property
    def ocio_name(self) -> str:
        """The name in the config."""
        if self.name is not None:
            return self.name
        return self.linear.ocio_name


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
            "toe below 2^-7): the shaper of the baked 3D LUTs."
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
        round_trip=RoundTrip(
            6.5e-5, 5.6e-5, None,
            "where a channel near the toe (code 0.16) meets one near code 1 (linear 222): the "
            "float32 rounding of the bright channel in the AP1 and Sharp matrices, times the "
            "toe's slope of 10.5",
        ),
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
        round_trip=RoundTrip(5.1e-4, 6.0e-4, 4.7e-6, _POWER_NEAR_BLACK),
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
    added last); the tone-mapped one also gets an output color space.  A view whose
    :attr:`ViewTransformDefinition.min_profile` is above the config's is left out.
    ``round_trip``, as for :class:`SceneSpace`, holds for the display's color space and its
    Un-tone-mapped view.  ``builtin`` names an OCIO ``DISPLAY - CIE-XYZ-D65_to_...``
    BuiltinTransform used instead of ``space`` and ``curve`` (the HDR displays: PQ and HLG);
    ``min_profile`` is the first config profile that carries the display.
    """

    name: str
    space: str
    curve: str
    aliases: tuple[str, ...]
    description: str
    views: tuple[str, ...] = ("Un-tone-mapped", "ACES 1.0 - SDR Video",
                              "ACES 2.0 - SDR 100 nits (Rec.709)")
    round_trip: RoundTrip | None = None
    builtin: str | None = None
    encoding: str = "sdr-video"
    min_profile: tuple[int, int] = (2, 0)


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
    min_profile: tuple[int, int] = (2, 0)
    #: Display-linear gain after the transform: the diffuse white of an HDR un-tone-mapped
    #: view (OCIO's HDR displays put display XYZ 1.0 at 100 cd/m²).
    gain: float = 1.0
    family: str = ""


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
    ViewTransformDefinition(
        "Un-tone-mapped (203 nits)", None,
        "Colorimetric, for HDR displays: scene white 1.0 shown at 203 cd/m², the diffuse "
        "white of ITU-R BT.2408 (the plain Un-tone-mapped view shows it at 100 cd/m²).",
        gain=2.03,
    ),
    *(ViewTransformDefinition(
        f"ACES 1.1 - HDR Video ({nits} nits & {gamut} lim)",
        f"ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - HDR-VIDEO-{nits}nit-15nit-{key}lim_1.1",
        f"ACES 1.1 RRT + HDR video ODT ({nits} cd/m² peak, 15 cd/m² at scene 0.18, "
        f"{gamut} gamut).",
        rule="Any Scene-linear or Log",
    ) for nits in (1000, 2000, 4000) for gamut, key in (("Rec.2020", "REC2020"), ("P3", "P3"))),
    *(ViewTransformDefinition(
        f"ACES 2.0 - {kind} {nits} nits ({gamut})",
        f"ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - {kind}-{nits}nit-{key}_2.0",
        f"ACES 2.0 output transform, {kind} {nits} cd/m² peak, {gamut} gamut (OCIO 2.4+).",
        rule="Any Scene-linear or Log", min_profile=(2, 4),
    ) for kind, nits, gamut, key in (
        ("SDR", 100, "Rec.709", "REC709"), ("SDR", 100, "P3 D65", "P3-D65"),
        ("HDR", 1000, "Rec.2020", "REC2020"), ("HDR", 1000, "P3 D65", "P3-D65"),
        ("HDR", 2000, "Rec.2020", "REC2020"), ("HDR", 4000, "Rec.2020", "REC2020"),
    )),
)

#: Displays, in ``active_displays`` order: hosts default to the first.
DISPLAYS: tuple[DisplayDevice, ...] = (
    DisplayDevice("sRGB - Display", "srgb", "srgb", ("srgb_display", "srgb_rec709_display"),
                  "An sRGB monitor: Rec.709 primaries, D65 white, piecewise sRGB curve."),
    DisplayDevice("Display P3 - Display", "p3-d65", "srgb",
                  ("displayp3_display", "srgb_p3d65_display"),
                  "An Apple Display P3 screen: P3 primaries, D65 white, sRGB curve.",
                  ("Un-tone-mapped", "ACES 1.1 - SDR Video (P3 lim)",
                   "ACES 2.0 - SDR 100 nits (P3 D65)")),
    DisplayDevice("Gamma 2.2 Rec.709 - Display", "srgb", "gamma2.2", ("g22_rec709_display",),
                  "A Rec.709 monitor with a pure 2.2 power curve.",
                  round_trip=RoundTrip(1.2e-3, 1.2e-3, 4.7e-6, _POWER_NEAR_BLACK)),
    DisplayDevice("Rec.1886 Rec.709 - Display", "srgb", "gamma2.4",
                  ("rec1886_rec709_display", "g24_rec709_display"),
                  "An HD video monitor: Rec.709 primaries, D65 white, BT.1886 (2.4 power).",
                  round_trip=RoundTrip(2.3e-3, 2.3e-3, 7.6e-6, _POWER_NEAR_BLACK)),
)

_HDR_VIEWS = ("Un-tone-mapped", "Un-tone-mapped (203 nits)")

#: OCIO's PQ and HLG builtins in float32, measured on OCIO 2.2.1 ... 2.6.0 (display and both
#: un-tone-mapped views; tests/test_ocio_round_trips.py).
_PQ_CAUSE = (
    "in OCIO's float32 PQ curve, whose slope near black is ~100x the sRGB curve's and whose "
    "inverse loses the low bits of the normalised 10 000 cd/m² scale"
)
_HLG_CAUSE = (
    "near black, where HLG's square-root segment has an infinite slope at 0 and the 1000 cd/m² "
    "OOTF (system gamma 1.2 on luminance) scales the float32 rounding of the dark channels"
)


def _hdr_aces(gamut: str, aces2: tuple[str, ...]) -> tuple[str, ...]:
    aces1 = tuple(f"ACES 1.1 - HDR Video ({nits} nits & {gamut} lim)" for nits in (1000, 2000,
                                                                                   4000))
    return (*aces1, *aces2)


#: HDR displays (OCIO's display BuiltinTransforms, display XYZ 1.0 = 100 cd/m²), after the
#: SDR ones in every menu.  The baked LUTs of ``luts/`` cover the SDR displays only.
HDR_DISPLAYS: tuple[DisplayDevice, ...] = (
    DisplayDevice(
        "Rec.2100-PQ - Display", "rec2020", "", ("rec2100_pq_display", "pq_rec2020_display"),
        "An HDR screen: Rec.2020 primaries, D65 white, SMPTE ST 2084 (PQ) curve, 10 000 "
        "cd/m² at code 1.",
        (*_HDR_VIEWS, *_hdr_aces("Rec.2020", ("ACES 2.0 - HDR 1000 nits (Rec.2020)",
                                              "ACES 2.0 - HDR 2000 nits (Rec.2020)",
                                              "ACES 2.0 - HDR 4000 nits (Rec.2020)"))),
        builtin="DISPLAY - CIE-XYZ-D65_to_REC.2100-PQ", encoding="hdr-video",
        round_trip=RoundTrip(4.6e-3, 4.6e-3, 2.0e-4, _PQ_CAUSE),
    ),
    DisplayDevice(
        "Rec.2100-HLG - Display", "rec2020", "", ("rec2100_hlg_display", "hlg_rec2020_display"),
        "An HDR broadcast screen: Rec.2020 primaries, D65 white, ARIB STD-B67 (HLG) curve "
        "for a 1000 cd/m² display.",
        (*_HDR_VIEWS, "ACES 1.1 - HDR Video (1000 nits & Rec.2020 lim)",
         "ACES 2.0 - HDR 1000 nits (Rec.2020)"),
        builtin="DISPLAY - CIE-XYZ-D65_to_REC.2100-HLG-1000nit", encoding="hdr-video",
        min_profile=(2, 1), round_trip=RoundTrip(5.9e-3, 5.9e-3, 1.5e-6, _HLG_CAUSE),
    ),
    DisplayDevice(
        "ST2084-P3-D65 - Display", "p3-d65", "", ("st2084_p3d65_display", "pq_p3d65_display"),
        "An HDR P3 screen (P3-D65 PQ): P3 primaries, D65 white, SMPTE ST 2084 curve.",
        (*_HDR_VIEWS, *_hdr_aces("P3", ("ACES 2.0 - HDR 1000 nits (P3 D65)",))),
        builtin="DISPLAY - CIE-XYZ-D65_to_ST2084-P3-D65", encoding="hdr-video",
        round_trip=RoundTrip(6.8e-3, 6.2e-3, 3.0e-4, _PQ_CAUSE),
    ),
)

def display_views(display: DisplayDevice, profile: tuple[int, int] = (2, 1),
                  view_transforms: tuple[ViewTransformDefinition, ...] = VIEW_TRANSFORMS,
                  ) -> tuple[str, ...]:
    """The views of ``display`` a config of ``profile`` carries (Raw not included).

    Examples
    --------
    >>> display_views(DISPLAYS[0], (2, 1))
    ('Un-tone-mapped', 'ACES 1.0 - SDR Video')
    >>> display_views(DISPLAYS[0], (2, 4))[-1]
    'ACES 2.0 - SDR 100 nits (Rec.709)'
    """
    minimum = {view.name: view.min_profile for view in view_transforms}
    return tuple(view for view in display.views if minimum[view] <= profile)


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


@dataclass(frozen=True)
class TextureInput:
    """An RGB texture encoding that gets, per adaptation, an input space prefiltered for it.

    Attributes
    ----------
    space
        Key in :data:`sharprgb.spaces.COLOR_SPACES` of the texels once decoded.
    name
        The config's color space the texels are in; the prefiltered one is
        ``"<name> - prefiltered for <light>"``.
    alias
        snake_case stem of the alias (``<alias>_prefiltered_<light>``).
    curve
        Key in :data:`CURVES` the texels are encoded with, or ``None`` for linear texels.
    encoding
        As in OCIO's built-in configs.
    """

    space: str
    name: str
    alias: str
    curve: str | None = None
    encoding: str = "scene-linear"


#: RGB textures a host can prefilter at load time: Mallett & Yuksel 2019 upsampling is linear
#: in RGB, so the upsample-then-integrate path of the palettes is one 3×3 matrix per light.
TEXTURE_INPUTS: tuple[TextureInput, ...] = (
    TextureInput("srgb", SRGB_TEXTURE, "srgb_texture", curve="srgb", encoding="sdr-video"),
    TextureInput("srgb", COLOR_SPACES["srgb"].ocio_name, "lin_rec709"),
    TextureInput("acescg", COLOR_SPACES["acescg"].ocio_name, "acescg"),
)
