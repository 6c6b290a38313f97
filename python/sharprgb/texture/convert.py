"""One texture file → prefiltered RGB textures, one per (illuminant, space), read once in chunks.

Every target's matrix is stacked into one (channels × 3·targets) matrix, so each chunk of
texels is read once and multiplied once, then split among the open outputs.  Targets whose
output and sidecar already match the input hash and settings are skipped (resumable runs).
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError
from sharprgb.illuminants import Illuminant
from sharprgb.memory import require
from sharprgb.spaces import ColorSpace
from sharprgb.texture.cube import TextureSource, rows_per_chunk
from sharprgb.texture.matrix import TexelMatrix, texel_matrix
from sharprgb.texture.provenance import (
    input_bytes,
    input_hash,
    sidecar_matches,
    sidecar_path,
    target_settings,
    write_sidecar,
)
from sharprgb.texture.write import open_rgb_exr

__all__ = [
    "Target",
    "Options",
    "open_texture",
    "convert_texture",
    "stream_texture",
    "texture_bytes",
    "SPECTRAL_SUFFIXES",
]

#: File endings read as spectral cubes (``.exr`` may also be an RGB texture).
SPECTRAL_SUFFIXES = (".exr", ".hdr")
#: Bytes a conversion holds whatever the chunk: the hash's 8 MiB mapped window, OpenEXR's
#: decoder and encoder buffers (measured 45 MiB, rounded up).
TEXTURE_FIXED_BYTES = 64 * 2**20
#: Inputs up to this size are hashed before the texels stream rather than in a thread beside
#: them: hashing one block takes about a millisecond, starting and joining a thread several
#: (measured on 64² files, where it was most of the per-file overhead).
INLINE_HASH_BYTES = 8 * 2**20
#: File endings read as RGB textures.
RGB_SUFFIXES = (".png", ".jpg", ".jpeg", ".tif", ".tiff", ".tx")


@dataclass(frozen=True)
class Target:
    """One output: the texture prefiltered for ``illuminant`` in ``space``, written to ``path``."""

    illuminant: Illuminant
    space: ColorSpace
    path: Path


@dataclass(frozen=True)
class Options:
    """How texels are read, prefiltered and written (shared by every file of a batch)."""

    display_white: str = "D65"
    cat: str = "sharp"
    observer: str = "1931"
    pixel_type: str = "half"
    tiled: bool = False
    layer: str = "auto"
    rgb_space: str | None = None
    chunk_rows: int | None = None
    force: bool = False


def _has_spectral_channels(path: Path) -> bool:
    import OpenImageIO as oiio

    from sharprgb.texture.openexr import parse_channel

    image = oiio.ImageInput.open(str(path))
    if image is None:
        raise InputError(path, f"cannot open: {oiio.geterror() or 'not an image'}")
    names = image.spec().channelnames
    image.close()
    return any(parse_channel(n) for n in names) or not {"R", "G", "B"} <= set(names)


def _is_radiance(path: Path) -> bool:
    with open(path, "rb") as handle:
        return handle.read(2) == b"#?"  # "#?RADIANCE" / "#?RGBE": an RGB image, not ENVI


def open_texture(
    path: str | Path, layer: str = "auto", rgb_space: str | None = None
) -> TextureSource:
    """The :class:`TextureSource` of ``path``: spectral EXR, ENVI ``.hdr`` or an RGB image.

    An EXR with ``R, G, B`` channels and no spectral ones is an RGB texture, and so is a
    Radiance ``.hdr`` picture.
    """
    from sharprgb.texture.envi import read_envi
    from sharprgb.texture.openexr import read_spectral_exr
    from sharprgb.texture.rgb import read_rgb_texture

    path = Path(path)
    if not path.is_file():
        raise InputError(path, "no such file")
    suffix = path.suffix.lower()
    if suffix == ".hdr" and not _is_radiance(path):
        return read_envi(path, "emissive" if layer == "emissive" else "reflective")
    if suffix == ".exr" and _has_spectral_channels(path):
        return read_spectral_exr(path, layer)
    if suffix in (".exr", ".hdr", *RGB_SUFFIXES):
        return read_rgb_texture(path, rgb_space)
    raise InputError(
        path, f'"{path.suffix}" is not a texture sharprgb reads (.exr, .hdr, .png, .tif)'
    )


def convert_texture(
    source: TextureSource, targets: Sequence[Target], options: Options = Options()
) -> list[dict]:
    """Write every target of ``source``; return one summary row per target.

    Rows: ``file, output, illuminant, space, status (written | skipped), seconds``.
    """
    started = time.perf_counter()
    require(texture_bytes(source, len(targets), options),
            f"prefiltering {source.width}×{source.height} texels of {source.channels} bands into "
            f"{len(targets)} output(s)", source.path,
            "leave out --tiled (scanline outputs are streamed)" if options.tiled
            else "use a smaller texture")
    settings_of = (options.display_white, options.cat, options.observer)
    encoding = (options.pixel_type, options.tiled)
    matrices = [texel_matrix(source, t.illuminant, t.space, *settings_of) for t in targets]
    resuming = not options.force and any(sidecar_path(t.path).is_file() for t in targets)
    pending, rows = list(zip(targets, matrices, strict=True)), []
    hashing = None
    # resuming: the hash decides what to skip, needed first; a small file: no thread is cheaper
    inline = resuming or input_bytes(source) <= INLINE_HASH_BYTES
    if inline:
        content_hash = input_hash(source)
    if resuming:
        pending = []
        for target, matrix in zip(targets, matrices, strict=True):
            settings = target_settings(source, content_hash, matrix, *settings_of, *encoding)
            if sidecar_matches(target.path, settings):
                rows.append(_row(source, target, "skipped", 0.0))
            else:
                pending.append((target, matrix))
        if not pending:
            return rows
    elif not inline:  # nothing to compare with: hash in a thread while the texels stream
        hashing = ThreadPoolExecutor(max_workers=1)
        stop = threading.Event()
        hash_future = hashing.submit(input_hash, source, stop)
    try:
        stream_texture(source, pending, options)
    except BaseException:
        if hashing is not None:
            stop.set()
        raise
    finally:
        if hashing is not None:
            hashing.shutdown(wait=True)
    if hashing is not None:
        content_hash = hash_future.result()
    seconds = time.perf_counter() - started
    for target, matrix in pending:
        settings = target_settings(source, content_hash, matrix, *settings_of, *encoding)
        write_sidecar(target.path, source, matrix, settings)
        rows.append(_row(source, target, "written", seconds))
    order = {str(t.path): i for i, t in enumerate(targets)}
    return sorted(rows, key=lambda row: order[row["output"]])


def texture_bytes(source: TextureSource, targets: int, options: Options = Options()) -> int:
    """Peak bytes :func:`stream_texture` allocates to write ``targets`` outputs of ``source``.

    Per chunk of rows: four float32 copies of every stored channel (OpenImageIO's buffer, the
    array it returns, a reordered or converted copy, the decoder's), the stacked product
    (3 channels per target) and one output's contiguous copy; tiled outputs add every target's
    whole RGB image (filled chunk by chunk, then mip-mapped) and OpenImageIO's copy of one; plus
    :data:`TEXTURE_FIXED_BYTES`.  Measured (rise of ``ru_maxrss`` over a 16×8 conversion, a
    2048×1024×31-band EXR to 2 targets): chunks of 33 / 132 / 264 rows 72 / 170 / 262 MiB
    against 98 / 201 / 338 MiB estimated (0.73 / 0.85 / 0.78); tiled, 132 rows, 210 MiB
    against 273 (0.77).

    Examples
    --------
    >>> cube = TextureSource("t.exr", "openexr", "reflective", 1024, 2048, np.arange(31.0))
    >>> [round(texture_bytes(cube, 2, Options(tiled=t)) / 2**20) for t in (False, True)]
    [201, 273]
    """
    stored = source.channels
    channels = source.details.get("channels") if isinstance(source.details, dict) else None
    if channels:  # an EXR reads the stored range first..last, holes included
        stored = max(channels) - min(channels) + 1
    rows = min(source.height, options.chunk_rows or rows_per_chunk(source.width, stored))
    texel = rows * source.width * 4
    total = TEXTURE_FIXED_BYTES + texel * (4 * stored + 3 * targets + 3)
    if options.tiled:
        total += source.height * source.width * 3 * 4 * (targets + 1)
    return total


def stream_texture(
    source: TextureSource, pending: Sequence[tuple[Target, TexelMatrix]], options: Options
) -> None:
    """Read each chunk once, multiply once by the stacked matrices, write every output.

    The data path alone: no hash, no sidecar, no skipping (see :func:`convert_texture`).
    """
    stacked = np.concatenate([m.matrix for _, m in pending], axis=1).astype(np.float32)
    description = f"prefiltered from {Path(source.path).name} by sharprgb"
    with contextlib.ExitStack() as stack:
        writers = [
            stack.enter_context(
                open_rgb_exr(
                    target.path,
                    source.width,
                    source.height,
                    target.space,
                    options.pixel_type,
                    options.tiled,
                    {
                        "sharprgb:illuminant": target.illuminant.name,
                        "ImageDescription": f"{description} for {target.illuminant.name}",
                    },
                )
            )
            for target, _ in pending
        ]
        for start, stop, texels in source.chunks(options.chunk_rows):
            rgb = texels @ stacked
            for i, write in enumerate(writers):
                write(start, stop, rgb[..., 3 * i : 3 * i + 3])


def _row(source: TextureSource, target: Target, status: str, seconds: float) -> dict:
    return {
        "file": str(source.path),
        "output": str(target.path),
        "illuminant": target.illuminant.name,
        "space": target.space.key,
        "status": status,
        "seconds": round(seconds, 3),
        "message": "",
    }
