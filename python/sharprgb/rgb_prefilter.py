"""RGB colors prefiltered as if upsampled: Mallett & Yuksel 2019 folded into one 3×3 matrix.

Mallett & Yuksel (2019) upsample a linear sRGB color to the spectrum ``B @ rgb`` (three fixed
basis spectra ``B``, colour-science's ``MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019``), which is
linear in RGB.  The palettes' path for an RGB-only material — upsample, then integrate under
the illuminant — is therefore ``rgb @ (B.T @ P)`` with ``P`` the spectral
:class:`~sharprgb.prefilter.Prefilter` matrix: a texture or an OCIO input color space costs
one 3×3 product, with no spectrum per texel.  The equality holds where Mallett 2019 is
defined (linear sRGB in [0, 1]); outside, the matrix is its linear extension.

References
----------
I. Mallett, C. Yuksel, "Spectral Primary Decomposition for Rendering with sRGB Reflectance",
Eurographics Symposium on Rendering 2019.
"""

from __future__ import annotations

import colour
import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant
from sharprgb.prefilter import Prefilter
from sharprgb.spaces import ColorSpace, get_space

__all__ = ["rgb_prefilter_matrix"]


def rgb_prefilter_matrix(
    rgb_space: str | ColorSpace,
    illuminant: str | Illuminant,
    space: str | ColorSpace = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """3×3 ``M`` with ``prefiltered = linear_rgb @ M`` for Mallett 2019-upsampled colors.

    Parameters
    ----------
    rgb_space
        The linear space the colors are in (``srgb``, ``acescg``...); converted to linear
        sRGB, the space Mallett 2019 upsamples, inside ``M``.
    illuminant, space, display_white, cat, observer
        As for :meth:`sharprgb.prefilter.Prefilter.build`.

    Examples
    --------
    >>> M = rgb_prefilter_matrix("srgb", "FL2", "sharp")
    >>> (np.ones(3) @ M).round(6)
    array([ 1.,  1.,  1.])
    """
    source = rgb_space if isinstance(rgb_space, ColorSpace) else get_space(rgb_space)
    if source.key == "xyz":
        raise SharpRGBError("RGB colors cannot be in XYZ for upsampling; give their RGB space")
    basis = colour.recovery.MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019
    prefilter = Prefilter.build(basis.wavelengths, illuminant, space, display_white, cat, observer)
    to_srgb = get_space("srgb").matrix_from_XYZ_D65 @ source.matrix_to_XYZ_D65
    return to_srgb.T @ np.asarray(basis.values).T @ prefilter.matrix
