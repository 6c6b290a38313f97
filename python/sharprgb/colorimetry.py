"""Eq. 1 of the paper as linear algebra: spectra on any grid → CIE XYZ under an illuminant.

Spectral grid policy
--------------------
* Integration runs on the finest grid the inputs need: 1 nm over 360-830 nm (the CIE 1931 and
  1964 observers' own tabulation), finer if an input is sampled finer.
* Everything is brought *up* to that grid, exactly as colour-science's ``sd_to_XYZ`` does:
  reflectances by Sprague (1880) interpolation when uniformly sampled, a cubic spline otherwise;
  illuminants linearly (CIE 15:2004 §7.2.1.1), which cannot ring around the emission lines of a
  fluorescent lamp.  A spiky illuminant is therefore never resampled down to a coarse
  reflectance grid (on FL2 that costs up to ΔE2000 8).
* Outside their measured range spectra are extended with their end values (constant
  extrapolation, as CIE 15:2004 §7.2.2 recommends).
* Interpolation and extrapolation are linear in the data, so they are folded into one
  (bands × 3) weight matrix: prefiltering a million spectra is a single matrix product.
"""

from __future__ import annotations

from functools import lru_cache

import colour
import numpy as np
from colour.algebra import CubicSplineInterpolator, SpragueInterpolator
from scipy import sparse

from sharprgb.errors import SharpRGBError, UnknownNameError, closest_names
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.resampling import sparse_resampling_matrix
from sharprgb.spaces import xy_to_XYZ

__all__ = [
    "illuminant_on_grid",
    "INTEGRATION_WAVELENGTHS",
    "OBSERVERS",
    "observer_name",
    "get_cmfs",
    "spectral_locus_xy",
    "integration_wavelengths",
    "resampling_matrix",
    "tristimulus_weights",
    "white_XYZ",
    "display_white_XYZ",
    "grid_report",
]

#: The default integration grid: 1 nm over the observers' range.
INTEGRATION_WAVELENGTHS = np.arange(360.0, 831.0, 1.0)

#: Source bands above which resampling operators are sparse (a 10⁶-row file stays small).
SPARSE_FROM_BANDS = 600

#: Observer short names → colour-science names.
OBSERVERS = {
    "1931": "CIE 1931 2 Degree Standard Observer",
    "1964": "CIE 1964 10 Degree Standard Observer",
}


def observer_name(observer: str) -> str:
    """Return colour-science's name of ``observer``: ``"1931"``, ``"2"``, ``"1964"``, ``"10"``."""
    text = str(observer).strip().lower()
    if text in ("1931", "2", "2deg", "cie1931") or "1931" in text:
        return OBSERVERS["1931"]
    if text in ("1964", "10", "10deg", "cie1964") or "1964" in text:
        return OBSERVERS["1964"]
    raise UnknownNameError("observer", observer, closest_names(observer, list(OBSERVERS)))


@lru_cache(maxsize=8)
def _cmfs_cached(observer: str, wavelengths_key: tuple[float, ...]) -> np.ndarray:
    cmfs = colour.MSDS_CMFS[observer]
    wavelengths = np.array(wavelengths_key)
    if np.array_equal(wavelengths, cmfs.wavelengths):
        return np.array(cmfs.values)
    matrix = resampling_matrix(np.array(cmfs.wavelengths), wavelengths)
    return matrix @ np.array(cmfs.values)


def get_cmfs(observer: str = "1931", wavelengths: np.ndarray | None = None) -> np.ndarray:
    """Colour-matching functions of ``observer`` at ``wavelengths`` (default 1 nm, 360-830).

    Returns
    -------
    ndarray
        Shape (bands, 3): x̄, ȳ, z̄.
    """
    wavelengths = INTEGRATION_WAVELENGTHS if wavelengths is None else np.asarray(wavelengths)
    return _cmfs_cached(observer_name(observer), tuple(float(w) for w in wavelengths))


def spectral_locus_xy(observer: str = "1931") -> np.ndarray:
    """The spectral locus: xy chromaticity of each 1 nm monochromatic stimulus, 360-830 nm.

    Wavelengths where the observer sees (almost) nothing are left out.

    Examples
    --------
    >>> spectral_locus_xy()[[0, -1]].round(4)
    array([[ 0.1756,  0.0053],
           [ 0.7347,  0.2653]])
    """
    cmfs = get_cmfs(observer)
    cmfs = cmfs[cmfs.sum(axis=1) > 1e-6]
    return cmfs[:, :2] / cmfs.sum(axis=1, keepdims=True)


def integration_wavelengths(*input_wavelengths: np.ndarray) -> np.ndarray:
    """The grid that integration uses for these inputs: 1 nm, or finer if an input is finer."""
    finest = min([1.0] + [float(np.min(np.diff(w))) for w in input_wavelengths if len(w) > 1])
    if finest >= 1.0:
        return INTEGRATION_WAVELENGTHS
    step = max(finest, 0.1)
    count = int(round((830.0 - 360.0) / step)) + 1
    return np.linspace(360.0, 830.0, count)


def _is_uniform(wavelengths: np.ndarray) -> bool:
    steps = np.diff(wavelengths)
    return bool(np.allclose(steps, steps[0], rtol=0, atol=1e-9))


@lru_cache(maxsize=64)
def _resampling_cached(
    source: tuple[float, ...], target: tuple[float, ...], method: str
) -> np.ndarray:
    src = np.array(source)
    dst = np.array(target)
    if src.shape == dst.shape and np.array_equal(src, dst):
        return sparse.eye_array(src.size, format="csr") if src.size > SPARSE_FROM_BANDS \
            else np.eye(src.size)
    if src.size > SPARSE_FROM_BANDS:  # the dense build costs O(bands²): probe instead
        kind = "linear" if method == "linear" else (
            "sprague" if src.size >= 6 and _is_uniform(src) else "cubic")
        return sparse_resampling_matrix(src, dst, kind)
    inside = (dst >= src[0]) & (dst <= src[-1])
    matrix = np.zeros((dst.size, src.size))
    if method == "linear":
        interpolator_type = None
    elif src.size >= 6 and _is_uniform(src):
        interpolator_type = SpragueInterpolator
    elif src.size >= 2:
        interpolator_type = CubicSplineInterpolator
    else:
        interpolator_type = None
    if interpolator_type is not None and src.size >= 3:
        identity = np.eye(src.size)
        for j in range(src.size):
            matrix[inside, j] = interpolator_type(src, identity[:, j])(dst[inside])
    else:
        for j in range(src.size):
            matrix[inside, j] = np.interp(dst[inside], src, np.eye(src.size)[:, j])
    # CIE 15 constant extrapolation: repeat the end values.
    matrix[dst < src[0], 0] = 1.0
    matrix[dst > src[-1], -1] = 1.0
    exact = np.isin(dst, src)
    if np.any(exact):
        matrix[exact] = np.eye(src.size)[np.searchsorted(src, dst[exact])]
    matrix.setflags(write=False)
    return matrix


def resampling_matrix(source: np.ndarray, target: np.ndarray, method: str = "smooth") -> np.ndarray:
    """Linear operator taking samples at ``source`` wavelengths to ``target`` wavelengths.

    ``method="smooth"`` (reflectances, observers): Sprague interpolation for uniform data
    (colour-science's default), a cubic spline otherwise.  ``method="linear"`` (illuminants):
    linear interpolation.  Constant extrapolation outside the measured range (CIE 15:2004).

    Returns
    -------
    ndarray or scipy.sparse.csr_array
        Shape (len(target), len(source)); ``values_target = matrix @ values_source``.  Above
        :data:`SPARSE_FROM_BANDS` source bands the same operator comes as a sparse array, built
        in linear time (:func:`sharprgb.resampling.sparse_resampling_matrix`).

    Examples
    --------
    >>> M = resampling_matrix(np.arange(380.0, 781.0, 10.0), INTEGRATION_WAVELENGTHS)
    >>> M.shape, bool(np.allclose(M.sum(axis=1), 1))
    ((471, 41), True)
    """
    if method not in ("smooth", "linear"):
        raise ValueError(f"method must be 'smooth' or 'linear', not {method!r}")
    return _resampling_cached(
        tuple(float(w) for w in np.asarray(source)),
        tuple(float(w) for w in np.asarray(target)),
        method,
    )


def illuminant_on_grid(illuminant: Illuminant, wavelengths: np.ndarray) -> np.ndarray:
    """Illuminant power brought up to ``wavelengths`` by linear interpolation."""
    return resampling_matrix(illuminant.wavelengths, wavelengths, "linear") @ illuminant.power


@lru_cache(maxsize=256)
def _weights_cached(
    illuminant: Illuminant, wavelengths_key: tuple[float, ...], observer: str
) -> np.ndarray:
    wavelengths = np.array(wavelengths_key)
    grid = integration_wavelengths(wavelengths, illuminant.wavelengths)
    cmfs = get_cmfs(observer, grid)
    power = illuminant_on_grid(illuminant, grid)
    step = float(grid[1] - grid[0])
    weights_grid = power[:, None] * cmfs * step
    luminance = weights_grid[:, 1].sum()
    if not np.isfinite(luminance) or luminance <= 0:
        raise SharpRGBError(f'illuminant "{illuminant.name}" ({illuminant.description}) has no '
                            "power the eye sees: Y = 0 over 360-830 nm")
    weights_grid /= luminance
    weights = resampling_matrix(wavelengths, grid).T @ weights_grid
    weights.setflags(write=False)
    return weights


def tristimulus_weights(
    illuminant: str | Illuminant, wavelengths: np.ndarray, observer: str = "1931"
) -> np.ndarray:
    """Weights ``W`` with ``XYZ = reflectance @ W`` under ``illuminant`` (the paper's Eq. 1).

    The reflectance, sampled at ``wavelengths``, is brought up to the integration grid inside
    ``W``; the perfect reflector (ρ = 1) has Y = 1.

    Returns
    -------
    ndarray
        Shape (len(wavelengths), 3).

    Examples
    --------
    >>> W = tristimulus_weights("D65", np.arange(380.0, 781.0, 5.0))
    >>> (np.ones(81) @ W).round(5)
    array([ 0.95047,  1.     ,  1.08883])
    """
    illuminant = get_illuminant(illuminant)
    return _weights_cached(
        illuminant, tuple(float(w) for w in np.asarray(wavelengths)), observer_name(observer)
    )


def white_XYZ(illuminant: str | Illuminant, observer: str = "1931") -> np.ndarray:
    """XYZ of the perfect reflector under ``illuminant`` (Y = 1), integrated spectrally."""
    illuminant = get_illuminant(illuminant)
    if illuminant.wavelengths.size > SPARSE_FROM_BANDS:
        # The reflector is 1 everywhere, on any grid: two samples spare resampling 10⁶ bands.
        ends = np.array([INTEGRATION_WAVELENGTHS[0], INTEGRATION_WAVELENGTHS[-1]])
        return np.ones(2) @ tristimulus_weights(illuminant, ends, observer)
    return np.ones(illuminant.wavelengths.size) @ tristimulus_weights(
        illuminant, illuminant.wavelengths, observer
    )


def display_white_XYZ(white: str | Illuminant = "D65", observer: str = "1931") -> np.ndarray:
    """XYZ (Y = 1) of the display white (see :func:`_display_white_XYZ`); a fresh copy."""
    return np.array(_display_white_XYZ(white, observer))


@lru_cache(maxsize=128)
def _display_white_XYZ(white: str | Illuminant, observer: str) -> np.ndarray:
    """XYZ (Y = 1) of the display white.

    A named CIE illuminant uses its tabulated chromaticity (D65 = (0.3127, 0.3290), as sRGB and
    OCIO define it), so the white reflector lands exactly on the space's white; anything else
    (a file, a blackbody) is integrated spectrally.
    """
    if isinstance(white, str):
        table = colour.CCS_ILLUMINANTS[observer_name(observer)]
        illuminant = get_illuminant(white)
        if illuminant.name in table:
            return xy_to_XYZ(np.asarray(table[illuminant.name], dtype=np.float64))
        return white_XYZ(illuminant, observer)
    return white_XYZ(white, observer)


def grid_report(illuminant: str | Illuminant, wavelengths: np.ndarray) -> str:
    """One sentence saying how these inputs were brought onto the integration grid."""
    illuminant = get_illuminant(illuminant)
    grid = integration_wavelengths(wavelengths, illuminant.wavelengths)
    step = grid[1] - grid[0]

    def describe(label: str, wl: np.ndarray, linear: bool = False) -> str:
        how = "Sprague" if len(wl) >= 6 and _is_uniform(wl) else "cubic spline"
        how = "linear" if linear else how
        interval = float(np.min(np.diff(wl))) if len(wl) > 1 else 0.0
        if len(wl) == len(grid) and np.allclose(wl, grid):
            return f"{label} native"
        ends = []
        if wl[0] > grid[0] or wl[-1] < grid[-1]:
            ends.append("ends held constant (CIE 15)")
        return f"{label} {wl[0]:g}-{wl[-1]:g} nm @{interval:g} nm interpolated up ({how})" + (
            f", {ends[0]}" if ends else ""
        )

    return (
        f"integrated on {grid[0]:g}-{grid[-1]:g} nm @{step:g} nm; "
        f"{describe('reflectance', np.asarray(wavelengths))}; "
        f"{describe(f'illuminant {illuminant.name}', illuminant.wavelengths, linear=True)}"
    )
