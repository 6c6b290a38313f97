"""Rendering and interchange color spaces, defined once: primaries, white and XYZ-D65 matrices.

Every other part of sharprgb (prefilter, OCIO config, LUTs, palettes, renderer) reads its
matrices from here.  All matrices take CIE XYZ relative to D65 (Y of the white = 1), the
reference space of the OCIO config, to the space's linear RGB.

Conventions
-----------
* ``sharp`` is the paper's rendering space: Sharp primaries normalised so that D65 white is
  (1, 1, 1): ``diag(1 / (M_sharp @ XYZ_D65)) @ M_sharp``.  Its native white *is* D65.
* ``sharp-e`` is colour-science's ``RGB_COLOURSPACE_SHARP_RGB`` applied to XYZ-D65 with no
  adaptation (``M_sharp`` alone, whose rows sum to 1, so equal-energy white is (1, 1, 1) and
  D65 white is about (0.922, 1.044, 1.088)).
* Spaces whose native white is not D65 (ACEScg, ACES2065-1) are reached by a Bradford
  adaptation from D65, as OCIO's ACES configs do, so D65 white is (1, 1, 1) there too.
* ``xyz`` is the paper's XYZ rendering space: identity here; the per-channel division by the
  scene white happens in the prefilter, and the von Kries step after rendering.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import colour
import numpy as np
from colour.adaptation import CAT_SHARP

from sharprgb.errors import UnknownNameError, closest_names

__all__ = [
    "CAT_SHARP",
    "WHITE_D65_XY",
    "XYZ_D65",
    "ColorSpace",
    "COLOR_SPACES",
    "RENDERING_SPACES",
    "get_space",
    "exr_chromaticities",
    "xy_to_XYZ",
    "matrix_adaptation",
    "SHARP_D65_WHITE",
    "MATRIX_XYZ_D65_TO_SHARP",
]

#: D65 chromaticity as sRGB, Rec.709, Rec.2020, P3-D65 and OCIO define it.
WHITE_D65_XY = np.array([0.3127, 0.3290])
#: ACES white (the "D60" of SMPTE ST 2065-1).
WHITE_ACES_XY = np.array([0.32168, 0.33767])
#: Equal-energy white.
WHITE_E_XY = np.array([1 / 3, 1 / 3])


def xy_to_XYZ(xy: np.ndarray) -> np.ndarray:
    """Return XYZ with Y = 1 for chromaticity ``xy`` (any leading shape).

    Examples
    --------
    >>> xy_to_XYZ(np.array([0.3127, 0.3290])).round(5)
    array([ 0.95046,  1.     ,  1.08906])
    """
    xy = np.asarray(xy, dtype=np.float64)
    x, y = xy[..., 0], xy[..., 1]
    return np.stack([x / y, np.ones_like(x), (1 - x - y) / y], axis=-1)


#: D65 white, Y = 1.
XYZ_D65 = xy_to_XYZ(WHITE_D65_XY)

#: D65 white in (E-white) Sharp RGB: about (0.922, 1.044, 1.088).
SHARP_D65_WHITE = CAT_SHARP @ XYZ_D65

#: XYZ-D65 to the paper's white-balanced Sharp RGB: D65 white maps to (1, 1, 1).
MATRIX_XYZ_D65_TO_SHARP = np.diag(1 / SHARP_D65_WHITE) @ CAT_SHARP


def matrix_adaptation(
    XYZ_source: np.ndarray, XYZ_target: np.ndarray, cone: np.ndarray
) -> np.ndarray:
    """Von Kries adaptation matrix from ``XYZ_source`` white to ``XYZ_target`` white.

    ``M^-1 @ diag(M @ target / M @ source) @ M`` for the cone (sharpened) matrix ``cone``.
    Whites may carry leading dimensions; the result is then ``(..., 3, 3)``.

    Examples
    --------
    >>> A = xy_to_XYZ(np.array([0.44757, 0.40745]))
    >>> np.allclose(matrix_adaptation(A, XYZ_D65, CAT_SHARP) @ A, XYZ_D65)
    True
    """
    source = np.asarray(XYZ_source, dtype=np.float64) @ cone.T
    target = np.asarray(XYZ_target, dtype=np.float64) @ cone.T
    gain = target / source
    return np.linalg.inv(cone) @ (gain[..., :, None] * cone)


def _primaries_from_matrix(matrix_xyz_to_rgb: np.ndarray) -> np.ndarray:
    """Chromaticities of the RGB primaries of a XYZ-to-RGB matrix (columns of its inverse)."""
    columns = np.linalg.inv(matrix_xyz_to_rgb).T
    return columns[:, :2] / columns.sum(axis=1, keepdims=True)


@dataclass(frozen=True)
class ColorSpace:
    """A linear color space as every part of sharprgb sees it.

    Attributes
    ----------
    key
        Short identifier used on the command line (``sharp``, ``srgb``...).
    ocio_name
        The name of the scene-linear color space in the OCIO config.
    description
        One sentence on what it is for.
    primaries
        Chromaticities of R, G, B, shape (3, 2); ``None`` for XYZ.
    white_xy
        Chromaticity of the native white.
    matrix_from_XYZ_D65
        XYZ relative to D65 (Y = 1) to linear RGB, including any adaptation to the native white.
    adaptation
        How XYZ-D65 reaches the native white: ``None`` (none needed or none applied),
        ``"Bradford"``.
    aliases
        Other names users and hosts type.
    materialx_name
        MaterialX's standard colorspace name, where there is one.
    """

    key: str
    ocio_name: str
    description: str
    primaries: np.ndarray | None
    white_xy: np.ndarray
    matrix_from_XYZ_D65: np.ndarray
    adaptation: str | None = None
    aliases: tuple[str, ...] = ()
    materialx_name: str | None = None
    white_balanced: bool = True
    extra: dict = field(default_factory=dict)

    @property
    def matrix_to_XYZ_D65(self) -> np.ndarray:
        """Linear RGB to XYZ relative to D65."""
        return np.linalg.inv(self.matrix_from_XYZ_D65)

    def from_XYZ(self, XYZ: np.ndarray) -> np.ndarray:
        """Convert XYZ-D65 values of any leading shape to this space."""
        return np.asarray(XYZ, dtype=np.float64) @ self.matrix_from_XYZ_D65.T

    def to_XYZ(self, rgb: np.ndarray) -> np.ndarray:
        """Convert values of any leading shape in this space to XYZ-D65."""
        return np.asarray(rgb, dtype=np.float64) @ self.matrix_to_XYZ_D65.T


def _rgb_space(
    key: str,
    ocio_name: str,
    description: str,
    colour_space: colour.RGB_Colourspace,
    aliases: tuple[str, ...],
    materialx_name: str | None,
) -> ColorSpace:
    white_xy = np.asarray(colour_space.whitepoint, dtype=np.float64)
    native = colour.models.normalised_primary_matrix(colour_space.primaries, white_xy)
    matrix_xyz_to_rgb = np.linalg.inv(native)
    adaptation = None
    if not np.allclose(white_xy, WHITE_D65_XY, atol=1e-5):
        bradford = matrix_adaptation(XYZ_D65, xy_to_XYZ(white_xy), colour.adaptation.CAT_BRADFORD)
        matrix_xyz_to_rgb = matrix_xyz_to_rgb @ bradford
        adaptation = "Bradford"
    return ColorSpace(
        key=key,
        ocio_name=ocio_name,
        description=description,
        primaries=np.asarray(colour_space.primaries, dtype=np.float64),
        white_xy=white_xy,
        matrix_from_XYZ_D65=matrix_xyz_to_rgb,
        adaptation=adaptation,
        aliases=aliases,
        materialx_name=materialx_name,
    )


def _build_spaces() -> dict[str, ColorSpace]:
    spaces = [
        ColorSpace(
            key="sharp",
            ocio_name="Linear Sharp RGB",
            description=(
                "Sharp primaries (Ward & Eydelberg-Vileshin 2002) normalised so D65 white is "
                "(1, 1, 1): the white-balanced rendering space of prefiltered materials."
            ),
            primaries=_primaries_from_matrix(MATRIX_XYZ_D65_TO_SHARP),
            white_xy=WHITE_D65_XY,
            matrix_from_XYZ_D65=MATRIX_XYZ_D65_TO_SHARP,
            aliases=("lin_sharp_scene", "sharp", "Linear Sharp RGB (D65)"),
        ),
        ColorSpace(
            key="sharp-e",
            ocio_name="Linear Sharp RGB (E)",
            description=(
                "Sharp primaries with equal-energy white (colour-science's Sharp RGB, the "
                "CAT_SHARP matrix on XYZ-D65 without adaptation): D65 white reads "
                "(0.922, 1.044, 1.088)."
            ),
            primaries=_primaries_from_matrix(CAT_SHARP),
            white_xy=WHITE_E_XY,
            matrix_from_XYZ_D65=np.array(CAT_SHARP, dtype=np.float64),
            aliases=("lin_sharp_e_scene", "sharp-e"),
            white_balanced=False,
        ),
        _rgb_space(
            "srgb",
            "Linear Rec.709 (sRGB)",
            "Linear Rec.709 primaries, D65 white: the usual linear working space.",
            colour.models.RGB_COLOURSPACE_sRGB,
            ("lin_rec709_scene", "Utility - Linear - sRGB", "Linear Rec.709", "lin_srgb"),
            "lin_rec709",
        ),
        _rgb_space(
            "acescg",
            "ACEScg",
            "ACES AP1 primaries, ACES white (Bradford from D65): the ACES CG working space.",
            colour.models.RGB_COLOURSPACE_ACESCG,
            ("ACES - ACEScg", "lin_ap1", "lin_ap1_scene"),
            "acescg",
        ),
        _rgb_space(
            "rec2020",
            "Linear Rec.2020",
            "Linear ITU-R BT.2020 primaries, D65 white: a wide-gamut linear working space.",
            colour.models.RGB_COLOURSPACE_BT2020,
            ("lin_rec2020_scene", "Utility - Linear - Rec.2020"),
            None,  # MaterialX 1.39 has no Rec.2020 colorspace
        ),
        _rgb_space(
            "p3-d65",
            "Linear P3-D65",
            "Linear P3 primaries, D65 white: the gamut of Display P3 and DCI-P3 D65 screens.",
            colour.models.RGB_COLOURSPACE_DISPLAY_P3,
            ("lin_p3d65_scene", "Utility - Linear - P3-D65"),
            "lin_displayp3",
        ),
        _rgb_space(
            "aces2065-1",
            "ACES2065-1",
            "ACES AP0 primaries, ACES white (Bradford from D65): the ACES interchange space.",
            colour.models.RGB_COLOURSPACE_ACES2065_1,
            ("aces2065_1", "ACES - ACES2065-1", "lin_ap0"),
            None,  # nor an AP0 one
        ),
        ColorSpace(
            key="xyz",
            ocio_name="CIE XYZ-D65",
            description=(
                "CIE XYZ relative to D65. As a rendering space (the paper's XYZ method) the "
                "materials are XYZ divided by the scene white per channel."
            ),
            primaries=None,
            white_xy=WHITE_D65_XY,
            matrix_from_XYZ_D65=np.eye(3),
            aliases=("cie_xyz_d65", "XYZ", "CIE-XYZ-D65"),
        ),
    ]
    return {s.key: s for s in spaces}


#: Every linear space sharprgb knows, by key.
COLOR_SPACES: dict[str, ColorSpace] = _build_spaces()

#: The spaces a renderer can render in (prefilter targets), in the order reports list them.
RENDERING_SPACES: tuple[str, ...] = ("sharp", "sharp-e", "srgb", "acescg", "rec2020", "xyz")


def get_space(name: str) -> ColorSpace:
    """Return the color space called ``name`` (key, OCIO name or alias; case-insensitive).

    Examples
    --------
    >>> get_space("Linear Rec.709 (sRGB)").key
    'srgb'

    ``fit:FIT.json`` reads the basis that ``sharprgb basis fit`` wrote (see
    :func:`sharprgb.basis.space.fitted_space`).
    """
    wanted = name.strip().lower()
    if wanted.startswith("fit:"):
        return _fitted_space(name.strip())
    for space in COLOR_SPACES.values():
        names = (space.key, space.ocio_name, *space.aliases)
        if wanted in (n.lower() for n in names):
            return space
    for space in FITTED_SPACES.values():
        if wanted in (n.lower() for n in (space.key, space.ocio_name, *space.aliases)):
            return space
    raise UnknownNameError("color space", name, closest_names(name, list(COLOR_SPACES)))


#: Fitted bases read so far (``fit:FIT.json``), by key; kept apart from :data:`COLOR_SPACES`
#: so the OCIO config and the reports' standard lists never change with what a session read.
FITTED_SPACES: dict[str, ColorSpace] = {}


def _fitted_space(name: str) -> ColorSpace:
    """``fit:PATH`` (a fit file, read each time) or ``fit:NAME`` (a fit already read)."""
    from pathlib import Path

    from sharprgb.basis.space import fitted_space

    target = name[len("fit:"):].strip()
    known = [s for s in FITTED_SPACES.values() if name.lower() in (a.lower() for a in s.aliases)]
    if not Path(target).is_file() and known:
        return known[-1]
    space = fitted_space(target, key=f"fit:{target}")
    FITTED_SPACES[space.key] = space
    return space


#: OpenEXR's convention for CIE XYZ data: red (1, 0), green (0, 1), blue (0, 0), white 1/3.
XYZ_CHROMATICITIES = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1 / 3, 1 / 3)


def exr_chromaticities(space: str | ColorSpace) -> tuple[float, ...]:
    """OpenEXR ``chromaticities`` (rx, ry, gx, gy, bx, by, wx, wy) of a color space.

    Examples
    --------
    >>> exr_chromaticities("srgb")
    (0.64, 0.33, 0.3, 0.6, 0.15, 0.06, 0.3127, 0.329)
    """
    space = space if isinstance(space, ColorSpace) else get_space(space)
    if space.primaries is None:
        return XYZ_CHROMATICITIES
    return tuple(float(v) for v in (*np.asarray(space.primaries).reshape(-1), *space.white_xy))
