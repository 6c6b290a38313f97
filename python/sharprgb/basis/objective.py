"""How wrong a basis renders the paths: ΔE2000 of the RGB product against the spectral one.

In basis ``B`` (rows normalised, D65 → (1, 1, 1)) with dominant white ``w``:

* a material's prefiltered color is ``c_m = B·XYZ_m / B·XYZ_w`` (von Kries in ``B`` itself:
  the white reflector is (1, 1, 1));
* a light's color is ``l_L = B·XYZ_L / B·XYZ_w`` (the dominant one is (1, 1, 1));
* a path renders as ``l_L · c_m1 ⋯ c_mk`` per channel, which is brought back to XYZ by
  undoing the same von Kries: ``B⁻¹ · (B·XYZ_w ∘ rgb)``.

Reference and estimate are then taken to the viewer's state by *one* fixed transform, the
paper's von Kries in Sharp primaries from ``w`` to D65, scaled by one exposure (see
:data:`PATH_Y`), and compared in CIELAB (D65) with ΔE2000.  The comparison is thereby the same
for every basis: only the rendering differs.  Direct light from the dominant lamp is exact in
every basis (a one-bounce path gives back ``XYZ_m``).
"""

from __future__ import annotations

from dataclasses import dataclass

import colour
import numpy as np

from sharprgb.basis.constraints import normalise_rows
from sharprgb.basis.paths import PathSet
from sharprgb.spaces import CAT_SHARP, WHITE_D65_XY, XYZ_D65, matrix_adaptation

__all__ = [
    "PATH_Y",
    "ErrorSummary",
    "summarise",
    "render_paths",
    "display_XYZ",
    "path_errors",
    "evaluate",
]

#: Luminance each path is shown at (reference Y after the exposure; 0.18 = mid grey).  Raw,
#: a four-bounce path has Y ≈ 10⁻³ and its error would count for nothing, although in a
#: closed room the sum over bounces is what lights the walls.  ``None`` keeps raw luminance.
PATH_Y: float | None = 0.18


@dataclass(frozen=True)
class ErrorSummary:
    """ΔE2000 over a set of paths: mean, 98th percentile, maximum and the count."""

    mean: float
    p98: float
    max: float
    count: int

    def as_dict(self) -> dict:
        """JSON-ready, rounded to 1e-9 (far below any meaningful ΔE)."""
        return {
            "mean": round(self.mean, 9),
            "p98": round(self.p98, 9),
            "max": round(self.max, 9),
            "count": self.count,
        }


def summarise(errors: np.ndarray) -> ErrorSummary:
    """:class:`ErrorSummary` of an array of ΔE values."""
    errors = np.asarray(errors, dtype=np.float64)
    return ErrorSummary(
        float(np.mean(errors)), float(np.percentile(errors, 98)), float(np.max(errors)),
        int(errors.size),
    )


def render_paths(matrix: np.ndarray, paths: PathSet) -> np.ndarray:
    """XYZ (relative to the dominant white, Y = 1) an RGB renderer in ``matrix`` computes."""
    basis = normalise_rows(matrix)
    white = basis @ paths.light_XYZ[0]
    colors = (paths.material_XYZ @ basis.T) / white
    lights = (paths.light_XYZ @ basis.T) / white
    padded = np.vstack([colors, np.ones((1, 3))])
    index = np.where(paths.indices < 0, len(colors), paths.indices)
    rgb = lights[paths.light_index] * np.prod(padded[index], axis=1)
    return (rgb * white) @ np.linalg.inv(basis).T


def display_XYZ(XYZ: np.ndarray, paths: PathSet, exposure: np.ndarray | None = None) -> np.ndarray:
    """``XYZ`` seen by the viewer: Sharp von Kries from the dominant white to D65, exposed."""
    adaptation = matrix_adaptation(paths.light_XYZ[0], XYZ_D65, CAT_SHARP)
    shown = XYZ @ adaptation.T
    return shown if exposure is None else shown * exposure[:, None]


def _exposure(paths: PathSet, path_y: float | None) -> np.ndarray | None:
    if path_y is None:
        return None
    return path_y / np.maximum(display_XYZ(paths.reference_XYZ, paths)[:, 1], 1e-12)


def path_errors(matrix: np.ndarray, paths: PathSet, path_y: float | None = PATH_Y) -> np.ndarray:
    """ΔE2000 of every path rendered in ``matrix``, shape (paths,).

    Examples
    --------
    >>> from sharprgb.basis.paths import materials_on_grid, sample_paths
    >>> from sharprgb.illuminants import get_illuminant
    >>> wl = np.arange(380.0, 781.0, 10.0)
    >>> m = materials_on_grid(["grey"], [(wl, np.full(wl.size, 0.4))])
    >>> paths = sample_paths(m, [get_illuminant("A")], count=4)
    >>> bool(path_errors(np.eye(3), paths).max() < 1e-9)  # neutrals are exact in any basis
    True
    """
    exposure = _exposure(paths, path_y)
    reference = display_XYZ(paths.reference_XYZ, paths, exposure)
    estimate = display_XYZ(render_paths(matrix, paths), paths, exposure)
    with colour.utilities.suppress_warnings(colour_usage_warnings=True):
        lab_reference = colour.XYZ_to_Lab(reference, WHITE_D65_XY)
        lab_estimate = colour.XYZ_to_Lab(estimate, WHITE_D65_XY)
        return np.asarray(colour.delta_E(lab_reference, lab_estimate, method="CIE 2000"))


def evaluate(matrix: np.ndarray, paths: PathSet, path_y: float | None = PATH_Y) -> ErrorSummary:
    """Mean, 98th percentile and maximum ΔE2000 of ``paths`` rendered in ``matrix``."""
    return summarise(path_errors(matrix, paths, path_y))
