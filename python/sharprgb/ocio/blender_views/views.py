"""Each Blender view as a chain a config builder can wire: matrix, allocation, LUT, output.

A :class:`BlenderView` reads scene CIE XYZ-D65 (our reference; Blender's is XYZ-E, which
its own E-to-D65 matrix links to the same colors), so for the same color our view gives the
display code values Blender's does.  The chain is

    XYZ-D65 --matrix_from_xyz_d65--> linear domain space --lg2 allocation--> [0, 1]
      --lut (3D, tetrahedral)--> after_lut steps --> values in ``output_curve`` encoding of
      ``output_space`` primaries (display-referred)

and the display then re-encodes display-linear ``output_space`` for itself (Blender's 5.0
view transforms end at display XYZ the same way).  :func:`blender_views` lists the views of
one Blender version per Blender display; :mod:`~.ocio_chain` builds the OCIO transforms.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import colour
import numpy as np

from sharprgb.ocio.blender_views.agx import AGX_ALLOCATION, OUTPUT_POWER
from sharprgb.ocio.blender_views.agx_gamut import luminance_weights
from sharprgb.ocio.blender_views.bake import LUTS, LutSpec
from sharprgb.ocio.blender_views.false_color import FALSE_COLOR_EXPONENT
from sharprgb.ocio.blender_views.looks import GREYSCALE_WHITE
from sharprgb.ocio.blender_views.pbr_neutral import PBR_NEUTRAL_ALLOCATION
from sharprgb.spaces import get_space

__all__ = [
    "BLENDER_VERSIONS",
    "BLENDER_DISPLAYS",
    "SDR_DISPLAYS",
    "Power",
    "Matrix",
    "BlenderView",
    "blender_views",
    "blender_view",
]

#: The Blender versions whose views are described (their AgX LUTs are the same files).
BLENDER_VERSIONS: tuple[str, ...] = ("4.2", "5.0")
#: Blender's displays: name -> (sharprgb space of its primaries, its encoding).  The two
#: HDR ones (Blender 5.0 only) are OCIO's BuiltinTransform displays, display XYZ 1.0 = 100
#: cd/m².
BLENDER_DISPLAYS: dict[str, tuple[str, str]] = {
    "sRGB": ("srgb", "srgb"),
    "Display P3": ("p3-d65", "srgb"),
    "Rec.1886": ("srgb", "bt1886"),
    "Rec.2020": ("rec2020", "bt1886"),
    "Rec.2100-PQ": ("rec2020", "rec2100-pq"),
    "Rec.2100-HLG": ("rec2020", "rec2100-hlg"),
}
#: The displays Blender 4.2 has.
SDR_DISPLAYS: tuple[str, ...] = ("sRGB", "Display P3", "Rec.1886", "Rec.2020")


@dataclass(frozen=True)
class Power:
    """A per-channel power (OCIO ExponentTransform): ``x ** exponent``, or its inverse."""

    exponent: float
    inverse: bool = False


@dataclass(frozen=True)
class Matrix:
    """A 3x3 matrix on RGB (OCIO MatrixTransform)."""

    matrix: np.ndarray = field(compare=False)


@dataclass(frozen=True)
class BlenderView:
    """One Blender view on one Blender display, as a chain from scene XYZ-D65.

    Attributes
    ----------
    display
        Blender's display name (a key of :data:`BLENDER_DISPLAYS`).
    name
        Blender's view name on that display (``"AgX"``).
    view_transform
        Blender's view transform (or, in 4.2, color space) it reproduces.
    description
        One sentence.
    domain_space
        colour-science name of the linear RGB the allocation reads.
    matrix_from_xyz_d65
        (3, 3) XYZ-D65 to ``domain_space``.
    allocation
        OCIO ``lg2`` AllocationTransform vars.
    lut
        The 3D LUT (tetrahedral) on the allocated values.
    after_lut
        Steps after the LUT (:class:`Power`, :class:`Matrix`, 1D :class:`~.bake.LutSpec`).
    output_curve
        Encoding of the chain's output: ``"bt1886"`` (1/2.4 power), ``"srgb"`` (IEC
        61966-2-1 piecewise), ``"linear"``, or ``"rec2100-hlg"`` (BT.2100 HLG for a 1000 nit
        display: OCIO's ``DISPLAY - CIE-XYZ-D65_to_REC.2100-HLG-1000nit`` inverted gives
        display XYZ directly).
    output_space
        :mod:`sharprgb.spaces` key of the output's primaries (``"srgb"`` is Rec.709).
    looks
        Look name prefix (``"AgX"``, ``"False Color"``) whose looks apply to this view.
    """

    display: str
    name: str
    view_transform: str
    description: str
    domain_space: str
    matrix_from_xyz_d65: np.ndarray = field(compare=False)
    allocation: tuple[float, float]
    lut: LutSpec
    after_lut: tuple[Power | Matrix | LutSpec, ...]
    output_curve: str
    output_space: str
    looks: str | None = None


def _domain(space: str) -> np.ndarray:
    if space == "ITU-R BT.709":
        return get_space("srgb").matrix_from_XYZ_D65
    return np.asarray(colour.RGB_COLOURSPACES[space].matrix_XYZ_to_RGB, dtype=np.float64)


#: AgX view transforms: Blender name -> (our LUT, output curve, output primaries).
_AGX = {
    "AgX Base Rec.1886": ("agx_base_rec709.cube", "bt1886", "srgb"),
    "AgX Base Display P3": ("agx_base_p3.cube", "bt1886", "p3-d65"),
    "AgX Base Rec.2020": ("agx_base_rec2020.cube", "bt1886", "rec2020"),
    "AgX Rec.2100-HLG - HDR 1000 nits (P3 D65)": ("agx_hdr_hlg_p3.cube", "rec2100-hlg",
                                                 "rec2020"),
}
#: Blender display -> (view name, AgX view transform) of its AgX views.
_AGX_VIEWS = {
    "sRGB": (("AgX", "AgX Base Rec.1886"),),
    "Display P3": (("AgX", "AgX Base Display P3"),),
    "Rec.1886": (("AgX", "AgX Base Rec.1886"),),
    "Rec.2020": (("AgX", "AgX Base Rec.2020"),),
    "Rec.2100-PQ": (("AgX - HDR 1000 nits", "AgX Rec.2100-HLG - HDR 1000 nits (P3 D65)"),
                    ("AgX - SDR", "AgX Base Display P3")),
    "Rec.2100-HLG": (("AgX - HDR 1000 nits", "AgX Rec.2100-HLG - HDR 1000 nits (P3 D65)"),
                     ("AgX - SDR", "AgX Base Display P3")),
}


def _agx(display: str, name: str, transform: str) -> BlenderView:
    lut, curve, space = _AGX[transform]
    return BlenderView(
        display=display, name=name, view_transform=transform,
        description="AgX base image formation (Sobotka, Chow) for this display's gamut.",
        domain_space="FilmLight E-Gamut", matrix_from_xyz_d65=_domain("FilmLight E-Gamut"),
        allocation=AGX_ALLOCATION, lut=LUTS[lut], after_lut=(), output_curve=curve,
        output_space=space, looks="AgX",
    )


def _false_color(display: str, blender: str) -> BlenderView:
    weights = luminance_weights(GREYSCALE_WHITE[blender])
    # 4.2 hands the band table's values to the display as its own code values where the
    # display is sRGB-encoded (sRGB, Display P3), as Rec.1886 ones elsewhere; 5.0 always
    # treats them as Rec.1886 code values.
    curve = "srgb" if blender == "4.2" and BLENDER_DISPLAYS[display][1] == "srgb" else "bt1886"
    return BlenderView(
        display=display, name="False Color",
        view_transform="AgX False Color Rec.709",
        description="Bands of the AgX-formed image's Rec.2020 luminance (heat map).",
        domain_space="FilmLight E-Gamut", matrix_from_xyz_d65=_domain("FilmLight E-Gamut"),
        allocation=AGX_ALLOCATION, lut=LUTS["agx_base_rec2020.cube"],
        after_lut=(Power(OUTPUT_POWER), Matrix(np.tile(weights, (3, 1))),
                   Power(FALSE_COLOR_EXPONENT, inverse=True), LUTS["agx_false_color.spi1d"]),
        output_curve=curve, output_space="srgb", looks="False Color",
    )


def _pbr_neutral(display: str) -> BlenderView:
    return BlenderView(
        display=display, name="Khronos PBR Neutral", view_transform="Khronos PBR Neutral sRGB",
        description="Khronos PBR Neutral tone mapping of linear Rec.709.",
        domain_space="ITU-R BT.709", matrix_from_xyz_d65=_domain("ITU-R BT.709"),
        allocation=PBR_NEUTRAL_ALLOCATION, lut=LUTS["pbr_neutral.cube"], after_lut=(),
        output_curve="linear", output_space="srgb",
    )


def blender_views(blender: str = "5.0") -> tuple[BlenderView, ...]:
    """Blender's AgX, Khronos PBR Neutral and False Color views on its SDR displays.

    Parameters
    ----------
    blender
        ``"5.0"`` or ``"4.2"`` (they differ in the Greyscale / False Color luminance weights
        and in how 4.2's False Color reaches sRGB-encoded displays).

    Returns
    -------
    tuple of BlenderView
        Khronos PBR Neutral (sRGB display only, as in Blender), then each display's AgX
        view(s) and False Color: the four SDR displays, and for 5.0 also Rec.2100-PQ and
        Rec.2100-HLG (``AgX - HDR 1000 nits``, ``AgX - SDR``).

    Examples
    --------
    >>> [(v.display, v.name) for v in blender_views()][:3]
    [('sRGB', 'Khronos PBR Neutral'), ('sRGB', 'AgX'), ('sRGB', 'False Color')]
    """
    if blender not in BLENDER_VERSIONS:
        raise ValueError(f"blender must be one of {BLENDER_VERSIONS}, not {blender!r}")
    views = [_pbr_neutral("sRGB")]
    for display in SDR_DISPLAYS if blender == "4.2" else BLENDER_DISPLAYS:
        views += [_agx(display, name, transform) for name, transform in _AGX_VIEWS[display]]
        views.append(_false_color(display, blender))
    return tuple(views)


def blender_view(display: str, name: str, blender: str = "5.0") -> BlenderView:
    """The view ``name`` on Blender display ``display`` (see :func:`blender_views`).

    Examples
    --------
    >>> blender_view("Display P3", "AgX").lut.file
    'agx_base_p3.cube'
    """
    for view in blender_views(blender):
        if view.display == display and view.name == name:
            return view
    raise KeyError(f"Blender {blender} has no view {name!r} on display {display!r}")
