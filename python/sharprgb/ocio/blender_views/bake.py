"""Baking the Blender-view functions into LUT arrays and LUT files (our own, not Blender's).

Tables are sampled on the same domains Blender's files use, so a FileTransform of ours
drops in where Blender's sits.  3D tables are ``(N, N, N, 3)`` indexed ``[red, green,
blue]`` (``reshape(-1, 3)`` gives OCIO's Lut3DTransform order, blue fastest); the writers
follow :mod:`sharprgb.ocio.luts` (7 decimals, ``.spi3d`` / ``.spi1d`` headers) and also
write Resolve ``.cube`` (red fastest).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.io_utils import atomic_write, ensure_writable_dir
from sharprgb.ocio.blender_views.agx import agx_base
from sharprgb.ocio.blender_views.agx_hdr import agx_hdr_hlg
from sharprgb.ocio.blender_views.agx_log import (
    LUMINANCE_COMPENSATION_SIZE,
    luminance_compensation_lut,
)
from sharprgb.ocio.blender_views.false_color import FALSE_COLOR_SIZE, false_color
from sharprgb.ocio.blender_views.pbr_neutral import pbr_neutral_lut

__all__ = [
    "AGX_SIZE",
    "PBR_NEUTRAL_SIZE",
    "LutSpec",
    "LUTS",
    "lattice",
    "bake_3d",
    "bake_1d",
    "spi3d_text",
    "cube_text",
    "spi1d_text",
    "lut_text",
    "write_luts",
]

#: Edge length of Blender's AgX base LUTs.
AGX_SIZE = 57
#: Edge length of Khronos' (and Blender's) PBR Neutral LUT.
PBR_NEUTRAL_SIZE = 57


@dataclass(frozen=True)
class LutSpec:
    """One LUT file of the Blender views: what it samples and how large it is.

    Attributes
    ----------
    file
        Our file name (``.spi3d`` or ``.spi1d``).
    function
        Vectorised function from the [0, 1] input domain to the table's values.
    size
        Edge length (3D) or entries (1D).
    dimensions
        3 or 1 (a 1D table applies one function to all three channels).
    interpolation
        The FileTransform interpolation Blender uses with it.
    blender_file
        The Blender file it stands in for (a numerical reference only).
    """

    file: str
    function: Callable[[np.ndarray], np.ndarray]
    size: int
    dimensions: int
    interpolation: str
    blender_file: str


def _agx(display: str) -> Callable[[np.ndarray], np.ndarray]:
    def function(domain: np.ndarray) -> np.ndarray:
        return agx_base(domain, display)
    function.__name__ = f"agx_base_{display}"
    return function


#: Every LUT the Blender views use, by our file name.
LUTS: dict[str, LutSpec] = {spec.file: spec for spec in (
    LutSpec("agx_base_rec709.cube", _agx("rec.709"), AGX_SIZE, 3, "tetrahedral",
            "AgX_Base_sRGB.cube"),
    LutSpec("agx_base_p3.cube", _agx("display-p3"), AGX_SIZE, 3, "tetrahedral",
            "AgX_Base_P3.cube"),
    LutSpec("agx_base_rec2020.cube", _agx("rec.2020"), AGX_SIZE, 3, "tetrahedral",
            "AgX_Base_Rec2020.cube"),
    LutSpec("agx_hdr_hlg_p3.cube", agx_hdr_hlg, AGX_SIZE, 3, "tetrahedral",
            "AgX_Rec2100-HLG_p3_lim.cube"),
    LutSpec("agx_luminance_compensation_rec2020.cube", luminance_compensation_lut,
            LUMINANCE_COMPENSATION_SIZE, 3, "tetrahedral", "luminance_compensation_bt2020.cube"),
    LutSpec("pbr_neutral.cube", pbr_neutral_lut, PBR_NEUTRAL_SIZE, 3, "tetrahedral",
            "pbrNeutral.cube"),
    LutSpec("agx_false_color.spi1d", false_color, FALSE_COLOR_SIZE, 1, "linear",
            "AgX_False_Color.spi1d"),
)}


def lattice(size: int) -> np.ndarray:
    """The (size, size, size, 3) grid of a 3D LUT's input nodes over [0, 1], ``[r, g, b]``.

    Examples
    --------
    >>> lattice(2)[1, 0, 1]
    array([ 1.,  0.,  1.])
    """
    axis = np.linspace(0.0, 1.0, size)
    return np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), axis=-1)


def bake_3d(function: Callable[[np.ndarray], np.ndarray], size: int) -> np.ndarray:
    """``function`` sampled on :func:`lattice` ``(size)``: a (size, size, size, 3) table.

    Examples
    --------
    >>> bake_3d(lambda rgb: rgb[..., ::-1], 3)[2, 1, 0]
    array([ 0. ,  0.5,  1. ])
    """
    return np.asarray(function(lattice(size)), dtype=np.float64)


def bake_1d(function: Callable[[np.ndarray], np.ndarray], size: int) -> np.ndarray:
    """``function`` of one variable sampled on ``size`` points over [0, 1]: (size, k).

    Examples
    --------
    >>> bake_1d(lambda x: x, 3)[:, 0]
    array([ 0. ,  0.5,  1. ])
    """
    values = np.asarray(function(np.linspace(0.0, 1.0, size)), dtype=np.float64)
    return values.reshape(size, -1)


def spi3d_text(table: np.ndarray) -> str:
    """A .spi3d of a (N, N, N, 3) table (rows ``i j k r g b``, blue fastest).

    Examples
    --------
    >>> spi3d_text(lattice(2)).splitlines()[:4]
    ['SPILUT 1.0', '3 3', '2 2 2', '0 0 0 0.0000000 0.0000000 0.0000000']
    """
    size = table.shape[0]
    index = np.stack(np.meshgrid(*[np.arange(size)] * 3, indexing="ij"), -1).reshape(-1, 3)
    rows = [f"{i} {j} {k} {r:.7f} {g:.7f} {b:.7f}"
            for (i, j, k), (r, g, b) in zip(index.tolist(), table.reshape(-1, 3).tolist(),
                                            strict=True)]
    return "\n".join(["SPILUT 1.0", "3 3", f"{size} {size} {size}", *rows, ""])


def cube_text(table: np.ndarray, title: str) -> str:
    """A Resolve/Adobe .cube of a (N, N, N, 3) table (red fastest), domain [0, 1].

    Examples
    --------
    >>> cube_text(lattice(2), "identity").splitlines()[3:6]
    ['DOMAIN_MAX 1 1 1', '0.0000000 0.0000000 0.0000000', '1.0000000 0.0000000 0.0000000']
    """
    size = table.shape[0]
    rows = [f"{r:.7f} {g:.7f} {b:.7f}"
            for r, g, b in np.transpose(table, (2, 1, 0, 3)).reshape(-1, 3).tolist()]
    return "\n".join([f'TITLE "{title}"', f"LUT_3D_SIZE {size}", "DOMAIN_MIN 0 0 0",
                      "DOMAIN_MAX 1 1 1", *rows, ""])


def spi1d_text(values: np.ndarray) -> str:
    """A .spi1d over [0, 1] of (n,) or (n, k) values (one component if all columns agree).

    Examples
    --------
    >>> spi1d_text(np.array([0.0, 1.0])).splitlines()[:4]
    ['Version 1', 'From 0 1', 'Length 2', 'Components 1']
    """
    values = np.asarray(values, dtype=np.float64).reshape(len(values), -1)
    if np.all(values == values[:, :1]):
        values = values[:, :1]
    rows = [" ".join(f"{v:.7f}" for v in row) for row in values.tolist()]
    return "\n".join(["Version 1", "From 0 1", f"Length {len(rows)}",
                      f"Components {values.shape[1]}", "{", *(f"    {row}" for row in rows),
                      "}", ""])


def lut_text(spec: LutSpec, size: int | None = None) -> str:
    """The file text of ``spec`` (at ``size``, default its own), in its file's format.

    Examples
    --------
    >>> lut_text(LUTS["agx_false_color.spi1d"], 4).splitlines()[5:9]
    ['    0.0000000 0.0000000 0.0000000', '    0.0000000 1.0000000 0.5000000', \
'    1.0000000 1.0000000 0.0000000', '    1.0000000 1.0000000 1.0000000']
    """
    size = spec.size if size is None else size
    if spec.dimensions == 1:
        return spi1d_text(bake_1d(spec.function, size))
    table = bake_3d(spec.function, size)
    return cube_text(table, spec.file) if spec.file.endswith(".cube") else spi3d_text(table)


def write_luts(folder: str | Path, files: tuple[str, ...] | None = None) -> list[Path]:
    """Bake and write the Blender views' LUTs (all of :data:`LUTS`, or ``files``) atomically.

    Parameters
    ----------
    folder
        Where to write (made if missing; the config's ``search_path``).
    files
        File names from :data:`LUTS`; all if None.

    Returns
    -------
    list of pathlib.Path
        The files written.
    """
    folder = ensure_writable_dir(folder)
    written = []
    for name in files or tuple(LUTS):
        path = folder / name
        with atomic_write(path) as handle:
            handle.write(lut_text(LUTS[name]))
        written.append(path)
    return written
