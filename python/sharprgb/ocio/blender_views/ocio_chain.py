"""OCIO transforms of the Blender views, looks' process space and looks, from their data.

:func:`view_transform` is a ViewTransform's ``from_scene_reference`` for a config whose
scene and display references are both CIE XYZ-D65; :func:`agx_log_from_xyz_d65` /
:func:`agx_log_to_xyz_d65` are the ``AgX Log`` color space the looks are graded in.  LUTs
are FileTransforms on the names in :data:`~.bake.LUTS` (write them with
:func:`~.bake.write_luts` into the config's search path), or, given ``luts``, in-memory
transforms (the tests use baked arrays this way).
"""

from __future__ import annotations

from collections.abc import Mapping

import colour
import numpy as np
import PyOpenColorIO as ocio

from sharprgb.ocio.blender_views.agx import AGX_ALLOCATION
from sharprgb.ocio.blender_views.agx_gamut import inset_matrix
from sharprgb.ocio.blender_views.bake import LUTS, LutSpec, bake_1d, bake_3d
from sharprgb.ocio.blender_views.views import BlenderView, Matrix, Power
from sharprgb.spaces import get_space

__all__ = [
    "HLG_1000_NITS",
    "matrix_transform",
    "lut_transform",
    "in_memory_luts",
    "output_decoding",
    "view_transform",
    "agx_log_from_xyz_d65",
    "agx_log_to_xyz_d65",
]

_INTERPOLATION = {"tetrahedral": ocio.INTERP_TETRAHEDRAL, "linear": ocio.INTERP_LINEAR}


def matrix_transform(matrix: np.ndarray, inverse: bool = False) -> ocio.MatrixTransform:
    """An OCIO MatrixTransform of a 3x3 matrix.

    Examples
    --------
    >>> matrix_transform(np.eye(3) * 2).getMatrix()[:3]
    [2.0, 0.0, 0.0]
    """
    full = np.eye(4)
    full[:3, :3] = np.asarray(matrix, dtype=np.float64)
    direction = ocio.TRANSFORM_DIR_INVERSE if inverse else ocio.TRANSFORM_DIR_FORWARD
    return ocio.MatrixTransform(full.reshape(-1).tolist(), direction=direction)


def lut_transform(spec: LutSpec, luts: Mapping[str, ocio.Transform] | None = None
                  ) -> ocio.Transform:
    """``spec`` as a FileTransform (by file name), or ``luts[spec.file]`` where given."""
    if luts is not None and spec.file in luts:
        return luts[spec.file]
    return ocio.FileTransform(spec.file, interpolation=_INTERPOLATION[spec.interpolation])


def in_memory_luts(files: tuple[str, ...] | None = None,
                   tables: Mapping[str, np.ndarray] | None = None) -> dict[str, ocio.Transform]:
    """Baked Lut3DTransform / Lut1DTransform objects for ``files`` (all of LUTS if None).

    Parameters
    ----------
    files
        Names from :data:`~.bake.LUTS`.
    tables
        Already baked tables by file name (``bake_3d`` / ``bake_1d`` output) to use instead
        of baking at the spec's size.

    Returns
    -------
    dict
        File name -> OCIO transform holding the table.
    """
    transforms: dict[str, ocio.Transform] = {}
    for name in files or tuple(LUTS):
        spec = LUTS[name]
        table = (tables or {}).get(name)
        if spec.dimensions == 3:
            table = bake_3d(spec.function, spec.size) if table is None else table
            lut = ocio.Lut3DTransform(table.shape[0])
            lut.setData(np.ascontiguousarray(table.reshape(-1), dtype=np.float32))
        else:
            table = bake_1d(spec.function, spec.size) if table is None else table
            size = len(table)
            values = np.broadcast_to(table, (size, 3))
            lut = ocio.Lut1DTransform(size)
            lut.setData(np.ascontiguousarray(values.reshape(-1), dtype=np.float32))
        lut.setInterpolation(_INTERPOLATION[spec.interpolation])
        transforms[name] = lut
    return transforms


#: OCIO's display for the HDR AgX view's HLG output (display XYZ 1.0 = 100 cd/m²).
HLG_1000_NITS = "DISPLAY - CIE-XYZ-D65_to_REC.2100-HLG-1000nit"


def output_decoding(curve: str) -> list[ocio.Transform]:
    """Transforms from a view's ``output_curve`` encoding to display-linear (for
    ``"rec2100-hlg"``: straight to display XYZ-D65)."""
    if curve == "bt1886":
        return [ocio.ExponentTransform([2.4, 2.4, 2.4, 1.0])]
    if curve == "srgb":
        return [ocio.ExponentWithLinearTransform([2.4, 2.4, 2.4, 1.0], [0.055] * 3 + [0.0])]
    if curve == "linear":
        return []
    if curve == "rec2100-hlg":
        return [ocio.BuiltinTransform(HLG_1000_NITS, ocio.TRANSFORM_DIR_INVERSE)]
    raise ValueError(f"unknown output curve {curve!r}")


def _allocation(vars_: tuple[float, float], inverse: bool = False) -> ocio.AllocationTransform:
    direction = ocio.TRANSFORM_DIR_INVERSE if inverse else ocio.TRANSFORM_DIR_FORWARD
    return ocio.AllocationTransform(ocio.ALLOCATION_LG2, list(vars_), direction)


def view_transform(view: BlenderView, luts: Mapping[str, ocio.Transform] | None = None
                   ) -> ocio.GroupTransform:
    """``view`` from scene XYZ-D65 to display-linear XYZ-D65 (a ViewTransform's body).

    Parameters
    ----------
    view
        From :func:`~.views.blender_views`.
    luts
        In-memory LUTs by file name (:func:`in_memory_luts`); FileTransforms otherwise.

    Returns
    -------
    PyOpenColorIO.GroupTransform
    """
    steps: list[ocio.Transform] = [
        matrix_transform(view.matrix_from_xyz_d65),
        _allocation(view.allocation),
        lut_transform(view.lut, luts),
    ]
    for step in view.after_lut:
        if isinstance(step, Power):
            direction = ocio.TRANSFORM_DIR_INVERSE if step.inverse else ocio.TRANSFORM_DIR_FORWARD
            steps.append(ocio.ExponentTransform([step.exponent] * 3 + [1.0], direction=direction))
        elif isinstance(step, Matrix):
            steps.append(matrix_transform(step.matrix))
        else:
            steps.append(lut_transform(step, luts))
    steps += output_decoding(view.output_curve)
    if view.output_curve != "rec2100-hlg":  # the HLG display transform ends at XYZ itself
        steps.append(matrix_transform(get_space(view.output_space).matrix_to_XYZ_D65))
    return ocio.GroupTransform(steps)


def _e_gamut_to_rec2020() -> np.ndarray:
    e_gamut = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    return get_space("rec2020").matrix_from_XYZ_D65 @ e_gamut.matrix_RGB_to_XYZ


def agx_log_from_xyz_d65(luts: Mapping[str, ocio.Transform] | None = None
                         ) -> ocio.GroupTransform:
    """Scene XYZ-D65 to AgX Log (guard rail LUT, Rec.2020, inset, ``lg2``)."""
    e_gamut = colour.RGB_COLOURSPACES["FilmLight E-Gamut"]
    return ocio.GroupTransform([
        matrix_transform(e_gamut.matrix_XYZ_to_RGB),
        _allocation(AGX_ALLOCATION),
        lut_transform(LUTS["agx_luminance_compensation_rec2020.cube"], luts),
        _allocation(AGX_ALLOCATION, inverse=True),
        matrix_transform(inset_matrix() @ _e_gamut_to_rec2020()),
        _allocation(AGX_ALLOCATION),
    ])


def agx_log_to_xyz_d65() -> ocio.GroupTransform:
    """AgX Log back to scene XYZ-D65 (the guard rail is not undone, as in Blender)."""
    return ocio.GroupTransform([
        _allocation(AGX_ALLOCATION, inverse=True),
        matrix_transform(get_space("rec2020").matrix_to_XYZ_D65 @ np.linalg.inv(inset_matrix())),
    ])
