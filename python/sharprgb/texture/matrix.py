"""The one (channels × 3) matrix that turns a texture's texels into prefiltered rendering-space RGB.

* Reflective spectra: the palettes' :class:`~sharprgb.prefilter.Prefilter` for the texture's
  band wavelengths (same grid policy, same white balance), so a texel equals the palette
  color of the same spectrum.
* Emissive spectra: colored like :func:`~sharprgb.prefilter.light_colors` — XYZ of the
  radiance (∫ S x̄ dλ, in the file's units × nm) through the same white balance, divided per
  channel by the dominant illuminant's at Y = 1; an emitter with the dominant's spectrum and
  Y = 1 is (1, 1, 1).  In the ``xyz`` space emitters keep their XYZ.
* RGB textures: the 3×3 of :func:`~sharprgb.rgb_prefilter.rgb_prefilter_matrix`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sharprgb.colorimetry import (
    get_cmfs,
    grid_report,
    integration_wavelengths,
    tristimulus_weights,
    white_XYZ,
)
from sharprgb.illuminants import Illuminant
from sharprgb.prefilter import Prefilter, adaptation_matrix
from sharprgb.rgb_prefilter import rgb_prefilter_matrix
from sharprgb.spaces import ColorSpace
from sharprgb.texture.cube import TextureSource

__all__ = ["TexelMatrix", "texel_matrix", "emission_matrix"]

METHODS = {
    "reflective": (
        "spectral prefiltering (Ward & Eydelberg-Vileshin 2002, Eq. 1-2): XYZ under the "
        "dominant illuminant, von Kries to the display white, then the rendering space"
    ),
    "emissive": (
        "emission XYZ (integral of S x-bar dlambda) through the dominant illuminant's white "
        "balance, per channel relative to the dominant at Y = 1"
    ),
    "rgb": (
        "Mallett & Yuksel 2019 upsampling then spectral prefiltering, folded into one 3x3 matrix"
    ),
}


@dataclass(frozen=True, eq=False)
class TexelMatrix:
    """``rgb = texels @ matrix`` for one texture kind, illuminant and rendering space."""

    matrix: np.ndarray
    kind: str
    illuminant: Illuminant
    space: ColorSpace
    method: str
    grid: str

    def apply(self, texels: np.ndarray) -> np.ndarray:
        """Prefiltered float32 RGB of ``texels`` (..., channels) → (..., 3)."""
        return np.asarray(texels, dtype=np.float32) @ self.matrix.astype(np.float32)

    def apply_lazy(self, source: TextureSource, rows: int | None = None):
        """The prefiltered texture as a lazy ``dask.array`` (height, width, 3), row chunks.

        Nothing is read until it is computed or stored, chunk by chunk, on whatever
        scheduler is active (threads, or a ``dask.distributed`` client).
        """
        lazy = source.to_dask(rows)
        return lazy.map_blocks(self.apply, chunks=(*lazy.chunks[:2], (3,)), dtype=np.float32)


def emission_matrix(
    wavelengths: np.ndarray,
    illuminant: Illuminant,
    space: ColorSpace,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """(bands, 3): radiance samples → rendering-space color relative to the dominant light."""
    grid = integration_wavelengths(np.asarray(wavelengths))
    # tristimulus_weights under E are normalised to Y(ρ=1) = 1; undo that to get ∫ S x̄ dλ.
    luminance_of_flat = float(get_cmfs(observer, grid)[:, 1].sum() * (grid[1] - grid[0]))
    weights = tristimulus_weights("E", wavelengths, observer) * luminance_of_flat
    if space.key == "xyz":
        return weights
    to_space = space.matrix_from_XYZ_D65 @ adaptation_matrix(
        illuminant, display_white, cat, observer, space
    )
    dominant = to_space @ white_XYZ(illuminant, observer)
    return (weights @ to_space.T) / dominant


def texel_matrix(
    source: TextureSource,
    illuminant: Illuminant,
    space: ColorSpace,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> TexelMatrix:
    """The matrix for ``source`` under ``illuminant`` in ``space`` (objects, resolved upstream).

    Examples
    --------
    >>> from sharprgb.illuminants import get_illuminant
    >>> from sharprgb.spaces import get_space
    >>> flat = TextureSource("t.exr", "openexr", "reflective", 1, 1, np.arange(400.0, 701.0, 10.0))
    >>> m = texel_matrix(flat, get_illuminant("A"), get_space("sharp"))
    >>> m.apply(np.ones(31)).round(5)
    array([ 1.,  1.,  1.], dtype=float32)
    """
    settings = (display_white, cat, observer)
    if source.kind == "rgb":
        matrix = rgb_prefilter_matrix(source.rgb_space, illuminant, space, *settings)
        grid = grid_report(illuminant, np.arange(380.0, 781.0, 5.0))
    elif source.kind == "emissive":
        matrix = emission_matrix(source.wavelengths, illuminant, space, *settings)
        grid = grid_report(illuminant, source.wavelengths)
    else:
        matrix = Prefilter.build(source.wavelengths, illuminant, space, *settings).matrix
        grid = grid_report(illuminant, source.wavelengths)
    return TexelMatrix(
        np.ascontiguousarray(matrix), source.kind, illuminant, space, METHODS[source.kind], grid
    )
