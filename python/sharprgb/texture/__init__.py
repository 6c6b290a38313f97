"""Textures are palettes with pixels: spectral and RGB textures prefiltered per illuminant.

The flow reads in one direction:

* readers yield a :class:`~sharprgb.texture.cube.TextureSource` — what the channels mean plus
  rows read on demand, never the whole cube: :mod:`~sharprgb.texture.openexr` (the spectral
  OpenEXR layout of Fichet et al. 2021), :mod:`~sharprgb.texture.envi` (``.hdr`` + raw, by
  memory map) and :mod:`~sharprgb.texture.rgb` (RGB textures);
* :mod:`~sharprgb.texture.matrix` folds the palettes' prefilter into one (channels × 3)
  matrix per illuminant and space;
* :mod:`~sharprgb.texture.convert` streams a file's chunks through the stacked matrices into
  OpenEXR outputs (:mod:`~sharprgb.texture.write`) with JSON sidecars
  (:mod:`~sharprgb.texture.provenance`);
* :mod:`~sharprgb.texture.batch` runs many files, in this process or on Dask, and writes
  the summary CSV.

Examples
--------
>>> import tempfile, pathlib
>>> from sharprgb.illuminants import get_illuminant
>>> from sharprgb.spaces import get_space
>>> from sharprgb.texture import Target, colorchecker_mosaic, convert_texture, open_texture
>>> from sharprgb.texture import write_spectral_exr
>>> folder = pathlib.Path(tempfile.mkdtemp())
>>> wl = np.arange(400.0, 701.0, 10.0)
>>> path = write_spectral_exr(folder / "cc.exr", colorchecker_mosaic(wl, patch=2), wl)
>>> target = Target(get_illuminant("FL2"), get_space("sharp"), folder / "cc_FL2_sharp.exr")
>>> [row["status"] for row in convert_texture(open_texture(path), [target])]
['written']
"""

from __future__ import annotations

import numpy as np  # noqa: F401  (the doctest above uses it)

from sharprgb.texture.convert import Options, Target, convert_texture, open_texture
from sharprgb.texture.cube import TextureSource
from sharprgb.texture.matrix import TexelMatrix, texel_matrix
from sharprgb.texture.samples import (
    colorchecker_mosaic,
    paint_gradient,
    write_envi,
    write_spectral_exr,
)

__all__ = [
    "Options",
    "Target",
    "TexelMatrix",
    "TextureSource",
    "colorchecker_mosaic",
    "convert_texture",
    "open_texture",
    "paint_gradient",
    "texel_matrix",
    "write_envi",
    "write_spectral_exr",
]
