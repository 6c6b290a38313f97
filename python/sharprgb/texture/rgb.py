"""RGB-only textures: sRGB / Linear Rec.709 / ACEScg texels, prefiltered as one 3×3 matrix.

The matrix is :func:`sharprgb.rgb_prefilter.rgb_prefilter_matrix` (Mallett & Yuksel 2019
upsampling, which is linear in RGB, folded into the spectral prefilter); this module reads the
texels and says which space they are in.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError, SharpRGBError
from sharprgb.palette.rgb_inputs import srgb_decode
from sharprgb.spaces import COLOR_SPACES, get_space
from sharprgb.texture.cube import TextureSource

__all__ = ["RGBTexture", "read_rgb_texture", "resolve_rgb_space"]

#: ``--rgb-space`` names of display-encoded sRGB texels (decoded before the matrix).
SRGB_ENCODED = ("srgb-texture", "srgb_texture", "srgb - texture", "srgb-encoded")


def resolve_rgb_space(name: str) -> tuple[str, bool]:
    """``(linear space key, sRGB-encoded?)`` for an ``--rgb-space`` value.

    Examples
    --------
    >>> resolve_rgb_space("sRGB - Texture"), resolve_rgb_space("ACEScg")
    (('srgb', True), ('acescg', False))
    """
    if name.strip().lower() in SRGB_ENCODED:
        return "srgb", True
    return get_space(name).key, False


@dataclass(frozen=True, eq=False)
class RGBTexture(TextureSource):
    """An RGB image OpenImageIO reads; texels come back linear in ``rgb_space``.

    ``details["encoded"]`` says the file holds sRGB-encoded values, decoded on reading.
    """

    def read_rows(self, start: int, stop: int) -> np.ndarray:
        import OpenImageIO as oiio

        image = oiio.ImageInput.open(str(self.path))
        if image is None:
            raise InputError(self.path, f"cannot open: {oiio.geterror()}")
        try:
            y0 = image.spec().y
            pixels = image.read_scanlines(0, 0, y0 + start, y0 + stop, 0, 0, 3, oiio.FLOAT)
            if pixels is None or image.has_error:
                raise InputError(self.path, f"rows {start}-{stop} unreadable: {image.geterror()}")
        finally:
            image.close()
        pixels = np.asarray(pixels, dtype=np.float32).reshape(stop - start, self.width, 3)
        if self.details.get("encoded"):
            return srgb_decode(pixels).astype(np.float32)
        return pixels


def _space_from_chromaticities(values) -> str | None:
    if values is None:
        return None
    values = np.asarray(values, dtype=np.float64)
    for space in COLOR_SPACES.values():
        if space.primaries is not None:
            known = np.r_[space.primaries.reshape(-1), space.white_xy]
            if np.allclose(values, known, atol=2e-3):
                return space.key
    return None


def read_rgb_texture(path: str | Path, rgb_space: str | None = None) -> RGBTexture:
    """Open an RGB texture; its space from ``rgb_space``, else from the file.

    Without ``rgb_space``: 8- and 16-bit integer images are read as sRGB-encoded; float
    images need ``chromaticities`` (or an ``oiio:ColorSpace``) that name a known space.
    """
    import OpenImageIO as oiio

    path = Path(path)
    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise InputError(path, f"cannot open: {oiio.geterror() or 'unknown format'}")
    spec = oiio.ImageSpec(image.spec())
    image.close()
    if spec.nchannels < 3:
        raise InputError(path, f"has {spec.nchannels} channel(s); an RGB texture needs 3")
    notes = []
    if rgb_space is not None:
        key, encoded = resolve_rgb_space(rgb_space)
    elif spec.format.basetype in (oiio.UINT8, oiio.UINT16):
        key, encoded = "srgb", True
        notes.append("integer texels read as sRGB-encoded (sRGB - Texture)")
    else:
        key = _space_from_chromaticities(spec.getattribute("chromaticities"))
        encoded = False
        if key is None:
            named = spec.getattribute("oiio:ColorSpace")
            try:
                key, encoded = resolve_rgb_space(str(named)) if named else (None, False)
            except SharpRGBError:
                key = None
        if key is None:
            raise InputError(
                path,
                "unknown color space (no chromaticities or color space name sharprgb knows): "
                "give --rgb-space srgb-texture, srgb (Linear Rec.709) or acescg",
            )
        notes.append(f"color space {key} from the file's metadata")
    return RGBTexture(
        path=path,
        format="rgb",
        kind="rgb",
        height=spec.height,
        width=spec.width,
        rgb_space=key,
        units="sRGB-encoded" if encoded else f"linear {key}",
        notes=tuple(notes),
        details={"encoded": encoded},
    )
