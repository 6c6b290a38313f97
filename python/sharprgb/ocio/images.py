"""The images ``sharprgb convert`` works on: read every subimage, write atomically, no stamps.

OpenImageIO reads and writes; this module keeps every channel beyond R, G, B where the format
can hold them, writes through :func:`sharprgb.io_utils.atomic_path`, and keeps the write time
out of the file so two runs give the same bytes.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
import warnings
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from sharprgb.errors import InputError, SharpRGBError, SharpRGBWarning, one_line
from sharprgb.io_utils import atomic_path, without_write_time

__all__ = ["read_image", "rgb_indices", "write_image"]


def rgb_indices(spec: oiio.ImageSpec) -> list[int] | None:
    """Indices of the R, G and B channels (any case), or ``None`` when one is missing."""
    names = [n.upper() for n in spec.channelnames]
    if all(c in names for c in "RGB"):
        return [names.index(c) for c in "RGB"]
    return None


def _read_format(spec: oiio.ImageSpec, unpremultiply: bool) -> tuple[oiio.TypeDesc, type]:
    """Half images stay half (OCIO takes them directly; no conversion pass); else float."""
    formats = spec.channelformats or (spec.format,)
    if not unpremultiply and all(f == oiio.TypeHalf for f in formats):
        return oiio.TypeDesc(oiio.UNKNOWN), np.float16  # native: OIIO's fastest read
    return oiio.TypeDesc(oiio.FLOAT), np.float32


def read_image(
    path: Path, unpremultiply: bool = False
) -> tuple[list[oiio.ImageSpec], list[np.ndarray]]:
    """Every subimage of ``path``: its spec and pixels (half stays half, else float32)."""
    if not path.is_file():
        raise InputError(path, "image not found")
    with _native_stderr(path):
        return _read_subimages(path, unpremultiply)


@contextlib.contextmanager
def _native_stderr(path: Path) -> Iterator[None]:
    """Keep what C libraries print on file descriptor 2 (``libpng error: ...``) off the screen.

    OpenImageIO's own message says the same in the error raised; when the read succeeds, any
    such text comes back as one :class:`~sharprgb.errors.SharpRGBWarning` line.
    """
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError):  # no usable descriptor 2 (embedded): leave it alone
        yield
        return
    failed = True
    with tempfile.TemporaryFile() as capture:
        os.dup2(capture.fileno(), 2)
        try:
            yield
            failed = False
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            capture.seek(0)
            text = capture.read().decode("utf-8", "replace").strip()
    if text and not failed:
        warnings.warn(f"{path}: {one_line(text)}", SharpRGBWarning, stacklevel=3)


def _read_subimages(path: Path, unpremultiply: bool):
    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise InputError(path, f"cannot read the image: {oiio.geterror() or 'unknown format'}")
    specs, pixels = [], []
    try:
        subimage = 0
        while image.seek_subimage(subimage, 0):
            spec = oiio.ImageSpec(image.spec())
            if spec.deep:
                raise InputError(path, "deep images cannot be color-converted")
            form, dtype = _read_format(spec, unpremultiply)
            data = image.read_image(subimage, 0, 0, spec.nchannels, form)
            if data is None:
                raise InputError(path, f"cannot read the pixels: {image.geterror()}")
            specs.append(spec)
            pixels.append(np.ascontiguousarray(data, dtype=dtype))
            subimage += 1
    finally:
        image.close()
    return specs, pixels


def _color_channels_only(spec: oiio.ImageSpec, data: np.ndarray, alpha: bool):
    """R, G, B (and alpha) of a subimage, for formats that take no other channels."""
    keep = list(rgb_indices(spec) or range(min(3, spec.nchannels)))
    if alpha and 0 <= spec.alpha_channel < spec.nchannels and spec.alpha_channel not in keep:
        keep.append(spec.alpha_channel)
    reduced = oiio.ImageSpec(spec)
    names = [spec.channelnames[i] for i in keep]
    reduced.nchannels = len(keep)
    reduced.channelnames = tuple(names)
    reduced.alpha_channel = len(keep) - 1 if len(keep) == 4 else -1
    reduced.channelformats = ()
    reduced.z_channel = -1
    dropped = tuple(n for n in spec.channelnames if n not in names)
    return reduced, np.ascontiguousarray(data[..., keep]), dropped


def write_image(
    path: Path, specs: list[oiio.ImageSpec], pixels: list[np.ndarray]
) -> tuple[str, ...]:
    """Write the subimages to ``path`` atomically; return channels the format could not take."""
    from sharprgb.ocio.files import publish_mode

    dropped: tuple[str, ...] = ()
    for spec in specs:
        without_write_time(spec)
    with atomic_path(path) as temp:
        out = oiio.ImageOutput.create(str(temp))
        if out is None:
            raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")
        if len(specs) > 1 and not out.supports("multiimage"):
            specs, pixels = specs[:1], pixels[:1]
        alpha = bool(out.supports("alpha"))
        if not out.supports("nchannels") and specs[0].nchannels > 3 + alpha:
            reduced = [
                _color_channels_only(s, p, alpha) for s, p in zip(specs, pixels, strict=True)
            ]
            specs = [r[0] for r in reduced]
            pixels = [r[1] for r in reduced]
            dropped = reduced[0][2]
        opened = out.open(str(temp), specs) if len(specs) > 1 else out.open(str(temp), specs[0])
        if not opened:
            raise SharpRGBError(f"cannot write {path}: {out.geterror()}")
        try:
            for index, (spec, data) in enumerate(zip(specs, pixels, strict=True)):
                if index and not out.open(str(temp), spec, "AppendSubimage"):
                    raise SharpRGBError(f"cannot write {path}: {out.geterror()}")
                if not out.write_image(data):
                    raise SharpRGBError(f"cannot write {path}: {out.geterror()}")
        finally:
            out.close()
    publish_mode(path)
    return dropped
