"""Writing prefiltered textures: OpenEXR (half or float) tagged with the space's chromaticities.

Scanline files are streamed chunk by chunk, so the output never sits whole in memory either;
tiled, mip-mapped files (``tiled=True``) go through OpenImageIO's ``make_texture``, which needs
the full RGB image (3 channels: a small fraction of a spectral cube).  Both are written to a
temporary file renamed into place at the end (:func:`sharprgb.io_utils.atomic_path`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, without_write_time
from sharprgb.spaces import ColorSpace, exr_chromaticities

__all__ = ["PIXEL_TYPES", "rgb_exr_spec", "open_rgb_exr"]

#: ``--pixel-type`` values.
PIXEL_TYPES = ("half", "float")

RowWriter = Callable[[int, int, np.ndarray], None]


def rgb_exr_spec(
    width: int, height: int, space: ColorSpace, pixel_type: str = "half", attributes=None
):
    """The ``oiio.ImageSpec`` of a prefiltered RGB texture in ``space``."""
    import OpenImageIO as oiio

    if pixel_type not in PIXEL_TYPES:
        raise SharpRGBError(f'pixel type must be half or float, not "{pixel_type}"')
    spec = oiio.ImageSpec(width, height, 3, pixel_type)
    spec.attribute("chromaticities", oiio.TypeDesc("float[8]"), exr_chromaticities(space))
    spec.attribute("oiio:ColorSpace", space.ocio_name)
    spec.attribute("compression", "zip")
    for key, value in (attributes or {}).items():
        spec.attribute(key, str(value))
    without_write_time(spec)  # two runs give byte-identical files
    return spec


@contextlib.contextmanager
def open_rgb_exr(
    path: str | Path,
    width: int,
    height: int,
    space: ColorSpace,
    pixel_type: str = "half",
    tiled: bool = False,
    attributes: dict | None = None,
) -> Iterator[RowWriter]:
    """Yield ``write(start, stop, rgb)`` for row chunks; the file appears only on success.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from sharprgb.spaces import get_space
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "t.exr"
    >>> with open_rgb_exr(target, 4, 2, get_space("srgb")) as write:
    ...     write(0, 2, np.full((2, 4, 3), 0.5, np.float32))
    >>> target.exists()
    True
    """
    import OpenImageIO as oiio

    spec = rgb_exr_spec(width, height, space, pixel_type, attributes)
    with atomic_path(path, suffix=".exr") as temp:
        if tiled:
            image = np.zeros((height, width, 3), dtype=np.float32)

            def fill(start: int, stop: int, rgb: np.ndarray) -> None:
                image[start:stop] = rgb

            yield fill
            _make_texture(image, spec, temp, path)
            return
        output = oiio.ImageOutput.create(str(temp))
        if output is None or not output.open(str(temp), spec):
            raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")

        def write(start: int, stop: int, rgb: np.ndarray) -> None:
            pixels = np.ascontiguousarray(rgb, dtype=np.float32)
            if not output.write_scanlines(start, stop, 0, pixels):
                raise SharpRGBError(f"cannot write {path}: {output.geterror()}")

        try:
            yield write
        finally:
            output.close()


def _make_texture(image: np.ndarray, spec, temp: Path, path: Path) -> None:
    import OpenImageIO as oiio

    buffer = oiio.ImageBuf(oiio.ImageSpec(spec.width, spec.height, 3, oiio.FLOAT))
    buffer.set_pixels(oiio.ROI(), image)
    config = oiio.ImageSpec(spec)
    config.attribute("maketx:filtername", "lanczos3")
    config.attribute("tile_width", 64)
    config.attribute("tile_height", 64)
    if not oiio.ImageBufAlgo.make_texture(oiio.MakeTxTexture, buffer, str(temp), config):
        raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")
