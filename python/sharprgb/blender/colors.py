"""Palette values in the file's working space: the palette's matrix and Blender's own conversion.

A palette carries its space's matrix from CIE XYZ (D65); the file's working space
(``scene_linear``) comes from the config Blender loaded: its matrix as the config text writes
it (15 digits) when that agrees with what Blender reports through ``mathutils.Color``, else
Blender's (float32 entries, up to 5e-7 off, which moves a converted white by 2e-6).  When the
two spaces are the same, values pass unchanged.  Metals' F82 tints are ratios per channel, so they
are converted through the F82 color they stand for (OpenPBR / Principled BSDF: F82 = tint ×
Schlick(F0, cos 82°)), never as colors.
"""

from __future__ import annotations

import numpy as np
from mathutils import Color

__all__ = ["COS_82", "working_to_XYZ", "Converter"]

#: cos θ of the F82 tint (θ ≈ 81.8°; OpenPBR, Blender's Principled BSDF).
COS_82 = 1.0 / 7.0


def working_to_XYZ() -> np.ndarray:
    """3×3 matrix of Blender's ``scene_linear`` (the file's working space) to CIE XYZ D65."""
    columns = [Color(axis).from_scene_linear_to_xyz_d65() for axis in np.eye(3)]
    return np.array([list(c) for c in columns], dtype=np.float64).T


def _schlick(F0: np.ndarray) -> np.ndarray:
    return F0 + (1.0 - F0) * (1.0 - COS_82) ** 5


class Converter:
    """From a palette's space into the file's working space.

    Parameters
    ----------
    matrix_from_XYZ_D65
        The palette's matrix (``provenance.space.matrix_from_XYZ_D65``).
    working_from_XYZ_D65
        The config's own matrix of the working space (float64, from the config text), used
        instead of Blender's float32 one when the two agree; ``None``: Blender's.
    tolerance
        Largest difference between two matrices at which they count as one space (Blender's
        float32 matrices differ from the config's by up to 5e-7).
    """

    def __init__(self, matrix_from_XYZ_D65, working_from_XYZ_D65=None, tolerance: float = 1e-5):
        palette_to_XYZ = np.linalg.inv(np.asarray(matrix_from_XYZ_D65, dtype=np.float64))
        blender_to_XYZ = working_to_XYZ()
        if working_from_XYZ_D65 is not None:
            exact = np.linalg.inv(np.asarray(working_from_XYZ_D65, dtype=np.float64))
            if np.allclose(exact, blender_to_XYZ, rtol=0, atol=tolerance):
                blender_to_XYZ = exact
        self.same_space = bool(np.allclose(palette_to_XYZ, blender_to_XYZ, rtol=0,
                                           atol=tolerance))
        self._to_working = np.linalg.inv(blender_to_XYZ) @ palette_to_XYZ

    def color(self, rgb) -> tuple[float, float, float]:
        """A palette color (base color, light color) in the working space."""
        rgb = np.asarray(rgb, dtype=np.float64)
        if self.same_space:
            return tuple(float(v) for v in rgb)
        return tuple(float(v) for v in self._to_working @ rgb)

    def f82_tint(self, F0, tint) -> tuple[float, float, float]:
        """A metal's F82 tint in the working space (``F0`` in the palette's space)."""
        if self.same_space:
            return tuple(float(v) for v in tint)
        F0 = np.asarray(F0, dtype=np.float64)
        F82 = np.asarray(tint, dtype=np.float64) * _schlick(F0)
        F0_working = np.array(self.color(F0))
        F82_working = np.array(self.color(F82))
        return tuple(float(v) for v in F82_working / _schlick(F0_working))
