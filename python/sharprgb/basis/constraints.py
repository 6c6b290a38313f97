"""What makes a 3×3 matrix a usable rendering basis, and the parameters the fit moves.

A basis ``B`` takes XYZ-D65 to RGB.  Rendering with von Kries in the basis itself is blind to
the length of each row (a per-channel scale cancels between a material and the white), so
every basis is kept with its rows scaled to put D65 at (1, 1, 1) — as the ``sharp`` space of
:mod:`sharprgb.spaces` is — and the fit moves only each row's direction: row ``k`` is the
Sharp row plus a vector in the plane orthogonal to D65 (two parameters per row, six in all).
The regulariser is then exactly ``‖B − B_sharp‖²`` (Frobenius), the distance to the paper's
space.

Constraints (checked by :func:`violations`, imposed by the fit):

* white: the dominant light's white is (1, 1, 1) after von Kries in ``B`` — by construction,
  given that its channels are positive;
* lights non-negative: every light keeps at least :data:`LIGHT_CHANNEL_FLOOR` of its largest
  channel in each channel (a near-zero channel divides material colors by almost nothing);
* condition number ``κ₂(B) ≤`` :data:`CONDITION_MAX` (Sharp 2.3, sRGB 4.3): no near-
  degenerate primaries that magnify noise and rounding.
"""

from __future__ import annotations

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.spaces import MATRIX_XYZ_D65_TO_SHARP, XYZ_D65

__all__ = [
    "CONDITION_MAX",
    "LIGHT_CHANNEL_FLOOR",
    "REGULARISATION",
    "normalise_rows",
    "condition_number",
    "light_channel_fractions",
    "plane_vectors",
    "basis_from_parameters",
    "parameters_from_basis",
    "violations",
]

#: Largest 2-norm condition number a fitted basis may have (≈ 2.3 × sRGB's 4.29).
CONDITION_MAX = 10.0
#: Smallest fraction of its largest channel a light keeps in every channel of a fitted basis.
LIGHT_CHANNEL_FLOOR = 0.05
#: Weight of ``‖B − B_sharp‖²`` in the objective, in ΔE2000 per unit² (see docs/spaces.md).
REGULARISATION = 0.05


def normalise_rows(matrix: np.ndarray) -> np.ndarray:
    """Scale each row of ``matrix`` so D65 maps to (1, 1, 1).

    Examples
    --------
    >>> normalise_rows(np.eye(3)) @ XYZ_D65
    array([ 1.,  1.,  1.])
    """
    matrix = np.asarray(matrix, dtype=np.float64)
    white = matrix @ XYZ_D65
    if np.any(np.abs(white) < 1e-9):
        raise SharpRGBError("a basis channel sees nothing of D65 white: not a rendering basis")
    return matrix / white[:, None]


def condition_number(matrix: np.ndarray) -> float:
    """2-norm condition number of ``matrix``."""
    return float(np.linalg.cond(matrix))


def light_channel_fractions(matrix: np.ndarray, light_XYZ: np.ndarray) -> np.ndarray:
    """Each light's channels in the basis divided by its largest channel, (..., 3).

    Examples
    --------
    >>> light_channel_fractions(normalise_rows(np.eye(3)), XYZ_D65)
    array([ 1.,  1.,  1.])
    """
    rgb = np.asarray(light_XYZ, dtype=np.float64) @ normalise_rows(matrix).T
    return rgb / np.max(rgb, axis=-1, keepdims=True)


def plane_vectors() -> np.ndarray:
    """Two orthonormal vectors spanning the plane orthogonal to D65, shape (2, 3)."""
    white = XYZ_D65 / np.linalg.norm(XYZ_D65)
    first = np.cross(white, [0.0, 1.0, 0.0])
    first /= np.linalg.norm(first)
    return np.array([first, np.cross(white, first)])


def basis_from_parameters(
    parameters: np.ndarray, anchor: np.ndarray = MATRIX_XYZ_D65_TO_SHARP
) -> np.ndarray:
    """The basis of six ``parameters``: ``anchor`` rows moved within the plane ⟂ D65."""
    offsets = np.asarray(parameters, dtype=np.float64).reshape(3, 2) @ plane_vectors()
    return normalise_rows(anchor) + offsets


def parameters_from_basis(
    matrix: np.ndarray, anchor: np.ndarray = MATRIX_XYZ_D65_TO_SHARP
) -> np.ndarray:
    """Inverse of :func:`basis_from_parameters` for a row-normalised ``matrix``."""
    difference = normalise_rows(matrix) - normalise_rows(anchor)
    return (difference @ plane_vectors().T).reshape(6)


def violations(
    matrix: np.ndarray,
    light_XYZ: np.ndarray,
    condition_max: float = CONDITION_MAX,
    light_floor: float = LIGHT_CHANNEL_FLOOR,
) -> list[str]:
    """The constraints ``matrix`` breaks (empty when it is a usable basis for these lights)."""
    broken = []
    kappa = condition_number(normalise_rows(matrix))
    if kappa > condition_max * (1 + 1e-6):
        broken.append(f"condition number {kappa:.2f} > {condition_max:g}")
    fractions = light_channel_fractions(matrix, np.atleast_2d(light_XYZ))
    if np.any(fractions < light_floor - 1e-6):
        broken.append(f"a light keeps only {fractions.min():.3f} of its largest channel "
                      f"(< {light_floor:g})")
    return broken
