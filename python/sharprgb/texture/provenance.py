"""The JSON sidecar beside every prefiltered texture: where it came from and how it was made.

A sidecar's ``settings`` (input hash, illuminant spectrum, space, white, CAT, observer, output
encoding, version) decide whether a later run may skip the texture: same settings, same file.
The input hash is XXH3-128 (:data:`INPUT_HASH`), a non-cryptographic hash that runs at memory
speed, because it only has to notice a changed file: SHA-256 in software (0.17-0.28 GB/s on a
CPU without SHA extensions) was slower than reading and prefiltering the texels.  A sidecar of
an older version (``input_sha256``) simply does not match, so its output is written again.
"""

from __future__ import annotations

import hashlib
import json
import mmap
import os
import threading
from pathlib import Path

import numpy as np
import xxhash

from sharprgb import __version__
from sharprgb.colorimetry import white_XYZ
from sharprgb.io_utils import atomic_write
from sharprgb.texture.cube import TextureSource
from sharprgb.texture.matrix import TexelMatrix

__all__ = [
    "INPUT_HASH",
    "sidecar_path",
    "input_bytes",
    "input_hash",
    "target_settings",
    "sidecar_matches",
    "write_sidecar",
]

#: The content hash of a texture's input file(s), recorded with its name in the sidecar.
INPUT_HASH = "xxh3_128"
_BLOCK = 8 * 2**20  # a multiple of mmap.ALLOCATIONGRANULARITY


def sidecar_path(output: str | Path) -> Path:
    """``texture.exr`` → ``texture.json``."""
    return Path(output).with_suffix(".json")


def _input_files(source: TextureSource) -> list[Path]:
    data = source.details.get("data_file")
    return [Path(source.path)] + ([Path(data)] if data else [])


def input_bytes(source: TextureSource) -> int:
    """Bytes :func:`input_hash` reads: the texture's file(s)."""
    return sum(path.stat().st_size for path in _input_files(source))


def input_hash(source: TextureSource, stop: threading.Event | None = None) -> dict | None:
    """The :data:`INPUT_HASH` of the texture's file(s) (for ENVI, the header then the raw data).

    Returns ``{"algorithm": "xxh3_128", "hexdigest": ...}``, the sidecar's ``input_hash``.
    ``stop`` set from another thread abandons the hash (then ``None`` is returned): a failed
    conversion does not wait for the hash of a file it will not write.

    Examples
    --------
    >>> import tempfile
    >>> path = Path(tempfile.mkdtemp()) / "t.exr"
    >>> _ = path.write_bytes(b"")
    >>> input_hash(TextureSource(path, "openexr", "reflective", 1, 1, np.arange(31.0)))
    {'algorithm': 'xxh3_128', 'hexdigest': '99aa06d3014798d86001c324468d497f'}
    """
    digest = xxhash.xxh3_128()
    for path in _input_files(source):
        with open(path, "rb") as handle:
            size = os.fstat(handle.fileno()).st_size
            # mapped, not read: hashing the page cache in place is twice as fast as copying
            # it out (4.7 against 2.3 GB/s measured; the ENVI reader maps its data too), one
            # window at a time, so that the mapped pages never count as more than a window
            # of this process's memory
            for offset in range(0, size, _BLOCK):
                if stop is not None and stop.is_set():
                    return None
                length = min(_BLOCK, size - offset)
                with mmap.mmap(handle.fileno(), length, access=mmap.ACCESS_READ,
                               offset=offset) as window:
                    digest.update(window)
    return {"algorithm": INPUT_HASH, "hexdigest": digest.hexdigest()}


def target_settings(
    source: TextureSource,
    content_hash: dict,
    matrix: TexelMatrix,
    display_white: str,
    cat: str,
    observer: str,
    pixel_type: str,
    tiled: bool,
) -> dict:
    """Everything that changes the output's texels or encoding, JSON-ready.

    ``content_hash`` is :func:`input_hash`'s record of the input.
    """
    illuminant = matrix.illuminant
    spectrum = np.ascontiguousarray(np.c_[illuminant.wavelengths, illuminant.power], np.float64)
    return {
        "input_hash": dict(content_hash),
        "layer": source.kind,
        "rgb_space": source.rgb_space,
        "illuminant": illuminant.name,
        "illuminant_sha256": hashlib.sha256(spectrum.tobytes()).hexdigest(),
        "space": matrix.space.key,
        "display_white": display_white,
        "cat": cat,
        "observer": observer,
        "pixel_type": pixel_type,
        "tiled": bool(tiled),
        "version": __version__,
    }


def sidecar_matches(output: str | Path, settings: dict) -> bool:
    """True when ``output`` and its sidecar exist and the sidecar has exactly these settings."""
    output = Path(output)
    side = sidecar_path(output)
    if not (output.is_file() and side.is_file()):
        return False
    try:
        document = json.loads(side.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(document, dict) and document.get("settings") == settings


def write_sidecar(
    output: str | Path, source: TextureSource, matrix: TexelMatrix, settings: dict
) -> Path:
    """Write ``output``'s sidecar atomically; return its path."""
    illuminant, space = matrix.illuminant, matrix.space
    document = {
        "generator": {"name": "sharprgb", "version": __version__},
        "output": Path(output).name,
        "settings": settings,
        "input": {
            "path": str(source.path),
            "hash": settings["input_hash"],
            "format": source.format,
            "kind": source.kind,
            "size": [source.width, source.height],
            "units": source.units,
            "wavelengths_nm": None if source.wavelengths is None else source.wavelengths.tolist(),
            "rgb_space": source.rgb_space,
            "notes": list(source.notes),
        },
        "method": matrix.method,
        "illuminant": {
            "name": illuminant.name,
            "description": illuminant.description,
            "white_XYZ": white_XYZ(illuminant, settings["observer"]).tolist(),
        },
        "space": {"key": space.key, "ocio_name": space.ocio_name},
        "grid": matrix.grid,
        "matrix": matrix.matrix.tolist(),
        "matrix_use": "rgb = texels @ matrix (channels x 3; RGB textures: linear, decoded)",
        # No timing here: a sidecar is provenance, and two identical runs give identical
        # bytes; times go in texture-summary.csv.
    }
    path = sidecar_path(output)
    with atomic_write(path) as handle:
        json.dump(document, handle, indent=2, ensure_ascii=False, allow_nan=False)
        handle.write("\n")
    return path
