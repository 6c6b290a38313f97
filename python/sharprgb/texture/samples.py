"""Spectral test textures made from measured spectra, and writers for both spectral formats.

Used by the tests, the benchmark and the docs pictures, so that no large cube is shipped:

* :func:`colorchecker_mosaic`: the 24 ColorChecker N Ohta patches (colour-science) in a 6 × 4
  grid, each texel with its own small multiplicative noise;
* :func:`paint_gradient`: a horizontal blend between two measured patches (default
  ``orange`` → ``purplish blue``): naive rendering errs by ΔE2000 8.8 at one end under
  FL2 and 1.8 at the other;
* :func:`metal_map`: stripes of gold, silver and copper (normal-incidence Fresnel reflectance
  from their measured n, k);
* :func:`write_spectral_exr` (Fichet et al. 2021 channel names) and :func:`write_envi`
  (``.hdr`` + raw, any interleave, data type and byte order).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb.colorimetry import resampling_matrix
from sharprgb.datasets import load_materials
from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, atomic_write

__all__ = [
    "measured_on",
    "colorchecker_mosaic",
    "paint_gradient",
    "metal_map",
    "exr_channel_name",
    "write_spectral_exr",
    "write_envi",
]

_ENVI_CODES = {"uint8": 1, "int16": 2, "int32": 3, "float32": 4, "float64": 5, "uint16": 12}


def measured_on(wavelengths: np.ndarray, names: list[str] | None = None) -> np.ndarray:
    """ColorChecker reflectances at ``wavelengths`` (exact where the 5 nm data has them)."""
    cc = load_materials("colorchecker")
    values = cc.values if names is None else np.array([cc.get(n) for n in names])
    return values @ resampling_matrix(cc.wavelengths, np.asarray(wavelengths)).T


def colorchecker_mosaic(
    wavelengths: np.ndarray, patch: int = 8, noise: float = 0.02, seed: int = 0
) -> np.ndarray:
    """(4·patch, 6·patch, bands) reflectances; per-texel noise ×(1 + N(0, noise)), clipped ≥ 0.

    Examples
    --------
    >>> colorchecker_mosaic(np.arange(400.0, 701.0, 10.0), patch=2).shape
    (8, 12, 31)
    """
    spectra = measured_on(wavelengths)
    grid = spectra.reshape(4, 6, -1).repeat(patch, axis=0).repeat(patch, axis=1)
    rng = np.random.default_rng(seed)
    jitter = 1.0 + noise * rng.standard_normal(grid.shape[:2] + (1,))
    return np.clip(grid * jitter, 0.0, None)


def paint_gradient(
    wavelengths: np.ndarray,
    width: int = 64,
    height: int = 8,
    first: str = "orange",
    second: str = "purplish blue",
) -> np.ndarray:
    """(height, width, bands): ``first`` on the left blending linearly into ``second``."""
    a, b = measured_on(wavelengths, [first, second])
    t = np.linspace(0.0, 1.0, width)[None, :, None]
    return np.broadcast_to((1 - t) * a + t * b, (height, width, a.size)).copy()


def metal_map(
    wavelengths: np.ndarray,
    width: int = 48,
    height: int = 8,
    metals: tuple[str, ...] = ("gold", "silver", "copper"),
) -> np.ndarray:
    """(height, width, bands): vertical stripes of metals' normal-incidence Fresnel reflectance.

    Examples
    --------
    >>> metal_map(np.arange(400.0, 701.0, 10.0), width=6, height=1)[0, :, 20].round(3)
    array([ 0.912,  0.912,  0.987,  0.987,  0.825,  0.825])
    """
    from sharprgb.metals import get_metal

    spectra = np.array([get_metal(m).reflectance(np.asarray(wavelengths)) for m in metals])
    columns = np.minimum(np.arange(width) * len(metals) // width, len(metals) - 1)
    return np.broadcast_to(spectra[columns], (height, width, spectra.shape[-1])).copy()


def exr_channel_name(layer: str, wavelength_nm: float) -> str:
    """``T``, 560 → ``T.560,00nm`` (the spectral layout's decimal comma)."""
    return f"{layer}." + f"{wavelength_nm:.2f}".replace(".", ",") + "nm"


def write_spectral_exr(
    path: str | Path,
    cube: np.ndarray,
    wavelengths: np.ndarray,
    layer: str = "T",
    pixel_type: str = "float",
    attributes: dict | None = None,
    channel_names: list[str] | None = None,
) -> Path:
    """Write ``cube`` (height, width, bands) as a spectral OpenEXR; return the path."""
    import OpenImageIO as oiio

    height, width, bands = cube.shape
    names = channel_names or [exr_channel_name(layer, w) for w in wavelengths]
    spec = oiio.ImageSpec(width, height, bands, pixel_type)
    spec.channelnames = names
    spec.attribute("spectralLayoutVersion", "1.0")
    spec.attribute("compression", "zip")
    if layer.startswith("S"):
        spec.attribute("emissiveUnits", "W.m^-2.sr^-1")
    for key, value in (attributes or {}).items():
        spec.attribute(key, value)
    with atomic_path(path) as temp:
        output = oiio.ImageOutput.create(str(temp))
        if output is None or not output.open(str(temp), spec):
            raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")
        ok = output.write_image(np.ascontiguousarray(cube, dtype=np.float32))
        output.close()
        if not ok:
            raise SharpRGBError(f"cannot write {path}: {output.geterror()}")
    return Path(path)


def write_envi(
    path: str | Path,
    cube: np.ndarray,
    wavelengths: np.ndarray,
    interleave: str = "bsq",
    dtype: str = "float32",
    byte_order: int = 0,
    scale: float | None = None,
    units: str = "Nanometers",
    extra_header: str = "",
) -> Path:
    """Write ``cube`` (lines, samples, bands) as ENVI ``path`` (``.hdr``) + ``.raw``."""
    header = Path(path)
    if dtype not in _ENVI_CODES:
        raise SharpRGBError(f"ENVI writer: data type {dtype} not one of {', '.join(_ENVI_CODES)}")
    lines, samples, bands = cube.shape
    values = np.asarray(cube, dtype=np.float64) * (scale or 1.0)
    if np.dtype(dtype).kind in "iu":
        values = np.round(values)
    order = {"bsq": (2, 0, 1), "bil": (0, 2, 1), "bip": (0, 1, 2)}[interleave]
    data = np.ascontiguousarray(np.transpose(values, order)).astype(
        np.dtype(dtype).newbyteorder("<" if byte_order == 0 else ">")
    )
    with atomic_path(header.with_suffix(".raw")) as temp:
        data.tofile(temp)
    text = [
        "ENVI",
        "description = {sharprgb test cube}",
        f"samples = {samples}",
        f"lines = {lines}",
        f"bands = {bands}",
        "header offset = 0",
        "file type = ENVI Standard",
        f"data type = {_ENVI_CODES[dtype]}",
        f"interleave = {interleave}",
        f"byte order = {byte_order}",
    ]
    if units:
        text.append(f"wavelength units = {units}")
    if scale:
        text.append(f"reflectance scale factor = {scale:g}")
    text.append("wavelength = {" + ",\n ".join(f"{w:g}" for w in wavelengths) + "}")
    with atomic_write(header) as handle:
        handle.write("\n".join(text) + "\n" + extra_header)
    return header
