"""The JSON sidecar beside every prefiltered texture: where it came from and how it was made.

A sidecar's ``settings`` (input hash, illuminant spectrum, space, white, CAT, observer, output
encoding, version) decide whether a later run may skip the texture: same settings, same file.
"""

from __future__ import annotations

import hashlib
import json
import threading
from pathlib import Path

import numpy as np

from sharprgb import __version__
from sharprgb.colorimetry import white_XYZ
from sharprgb.io_utils import atomic_write
from sharprgb.texture.cube import TextureSource
from sharprgb.texture.matrix import TexelMatrix

__all__ = ["sidecar_path", "input_sha256", "target_settings", "sidecar_matches", "write_sidecar"]

_BLOCK = 8 * 2**20


def sidecar_path(output: str | Path) -> Path:
    """``texture.exr`` → ``texture.json``."""
    return Path(output).with_suffix(".json")


def _input_files(source: TextureSource) -> list[Path]:
    data = source.details.get("data_file")
    return [Path(source.path)] + ([Path(data)] if data else [])


def input_sha256(source: TextureSource, stop: threading.Event | None = None) -> str | None:
    """SHA-256 of the texture's file(s) (for ENVI, the header then the raw data).

    ``stop`` set from another thread abandons the hash (then ``None`` is returned): a failed
    conversion does not wait for the hash of a file it will not write.
    """
    digest = hashlib.sha256()
    for path in _input_files(source):
        with open(path, "rb") as handle:
            while block := handle.read(_BLOCK):
                if stop is not None and stop.is_set():
                    return None
                digest.update(block)
    return digest.hexdigest()


def target_settings(
    source: TextureSource,
    sha256: str,
    matrix: TexelMatrix,
    display_white: str,
    cat: str,
    observer: str,
    pixel_type: str,
    tiled: bool,
) -> dict:
    """Everything that changes the output's texels or encoding, JSON-ready."""
    illuminant = matrix.illuminant
    spectrum = np.ascontiguousarray(np.c_[illuminant.wavelengths, illuminant.power], np.float64)
    return {
        "input_sha256": sha256,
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
            "sha256": settings["input_sha256"],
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
