"""Jakob & Hanika 2019 upsampling of RGB texels, solved for whole arrays, and prefiltered.

Jakob & Hanika (2019) give every reflectance color the sigmoid spectrum
``R(λ) = ½ + U / (2√(1 + U²))``, ``U = c₀λ² + c₁λ + c₂``, whose CIELAB under D65 (CIE 1931 2°,
colour-science's ``SPECTRAL_SHAPE_JAKOB2019`` grid) is the color's.  colour-science's
``find_coefficients_Jakob2019`` finds ``c`` for one color in about 0.66 s here, so a 33³ LUT
would take 6.6 hours; :func:`jakob2019_coefficients` minimises the *same* objective (colour's
model, CMFs, D65 and ``XYZ_to_Lab``; checked against colour's own ``error_function``) for all
texels at once by damped Gauss-Newton, walking from the 50 % grey as colour does, to ΔE76 below
1e-6 (colour stops at 0.023).  The spectrum is then evaluated analytically on the illuminant's
own integration grid — the reflectance brought *up* to it, never the illuminant down — and
prefiltered like a measured one (:class:`sharprgb.prefilter.Prefilter`).

References
----------
W. Jakob, J. Hanika, "A Low-Dimensional Function Space for Efficient Spectral Upsampling",
Computer Graphics Forum 38(2), 2019.
"""

from __future__ import annotations

from functools import lru_cache

import colour
import numpy as np
from colour.recovery.jakob2019 import (
    SPECTRAL_SHAPE_JAKOB2019,
    dimensionalise_coefficients,
    handle_spectral_arguments,
)

from sharprgb.colorimetry import integration_wavelengths
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.prefilter import Prefilter
from sharprgb.spaces import ColorSpace, get_space

__all__ = [
    "jakob2019_coefficients",
    "jakob2019_reflectances",
    "jakob2019_prefilter",
    "jakob2019_prefilter_coefficients",
]

#: ΔE76 at which a texel's coefficients count as solved (colour-science stops at 0.023).
SOLVE_TOLERANCE = 1e-6


@lru_cache(maxsize=1)
def _objective() -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """colour's D65 / CIE 1931 weights on the Jakob grid, white Y = 1; white; its xy; x."""
    cmfs, illuminant = handle_spectral_arguments(None, None, shape_default=SPECTRAL_SHAPE_JAKOB2019)
    weights = np.asarray(cmfs.values) * np.asarray(illuminant.values)[:, None]
    weights = weights / weights[:, 1].sum()
    white = weights.sum(axis=0)
    x = np.linspace(0.0, 1.0, len(cmfs.shape))  # colour's non-dimensional wavelength
    return weights, white, colour.XYZ_to_xy(white), x


def _model_lab(c: np.ndarray) -> np.ndarray:
    weights, _, white_xy, x = _objective()
    U = c[:, 0:1] * x**2 + c[:, 1:2] * x + c[:, 2:3]
    return colour.XYZ_to_Lab((0.5 + U / (2 * np.sqrt(1 + U * U))) @ weights, white_xy)


def _newton(c: np.ndarray, target: np.ndarray, iterations: int) -> np.ndarray:
    """Damped Gauss-Newton on the Lab residual for the texels not yet within tolerance."""
    for _ in range(iterations):
        lab = _model_lab(c)
        error = np.linalg.norm(lab - target, axis=-1)
        active = np.flatnonzero(error > SOLVE_TOLERANCE)
        if active.size == 0:
            break
        ca, la, ta, ea = c[active], lab[active], target[active], error[active]
        jacobian = np.empty((active.size, 3, 3))
        for k in range(3):
            h = 1e-6 * np.maximum(1.0, np.abs(ca[:, k]))
            shifted = ca.copy()
            shifted[:, k] += h
            jacobian[:, :, k] = (_model_lab(shifted) - la) / h[:, None]
        normal = np.einsum("nik,nil->nkl", jacobian, jacobian)
        trace = np.trace(normal, axis1=1, axis2=2)
        # a color outside the reflectance gamut drives the sigmoid to a step, whose Jacobian
        # underflows to 0: damp it by 1 so that texel simply stays (its best fit so far)
        damping = 1e-9 * np.where(trace > 0, trace, 1e9)[:, None, None] * np.eye(3)
        gradient = np.einsum("nik,ni->nk", jacobian, la - ta)
        step = -np.linalg.solve(normal + damping, gradient[..., None])[..., 0]
        scale = np.ones(active.size)
        for _ in range(12):  # halve the step where it does not lower the error
            trial = ca + step * scale[:, None]
            trial_error = np.linalg.norm(_model_lab(trial) - ta, axis=-1)
            worse = ~(trial_error <= ea)  # NaN (an overflowing trial) counts as worse
            if not worse.any():
                break
            scale[worse] *= 0.5
        c[active] = np.where((trial_error <= ea)[:, None], trial, ca)
    return c


def jakob2019_coefficients(
    linear_rgb: np.ndarray, rgb_space: str | ColorSpace = "srgb", stages: int = 6
) -> tuple[np.ndarray, np.ndarray]:
    """Jakob 2019 coefficients (per nm², per nm, 1) of linear RGB texels, and their ΔE76.

    Parameters
    ----------
    linear_rgb
        Shape (..., 3), scene-linear in ``rgb_space`` (reflectance colors: 0-1 in sRGB).
    rgb_space
        The space of ``linear_rgb`` (any key :func:`sharprgb.spaces.get_space` accepts).
    stages
        Steps of the walk from the 50 % grey to each color (colour's continuation).

    Returns
    -------
    coefficients, delta_E
        Shape (..., 3) dimensional coefficients for ``sd_Jakob2019``, and (...) the CIE 1976
        ΔE between each color and its spectrum's under D65 (≤ 1e-6 where the color is
        reachable; the pure white and black corners, reached only at infinite ``c₂``, stay
        near 1e-3).

    Examples
    --------
    >>> c, dE = jakob2019_coefficients(np.array([0.5, 0.2, 0.1]))
    >>> bool(dE < 1e-6), c.shape
    (True, (3,))
    """
    space = rgb_space if isinstance(rgb_space, ColorSpace) else get_space(rgb_space)
    linear_rgb = np.asarray(linear_rgb, dtype=np.float64)
    XYZ = space.to_XYZ(linear_rgb.reshape(-1, 3))
    _, white, white_xy, _ = _objective()
    c = np.zeros_like(XYZ)
    grey = 0.5 * white
    for stage in range(1, stages + 1):
        partial = grey + (XYZ - grey) * (stage / stages)
        c = _newton(c, colour.XYZ_to_Lab(partial, white_xy), 40 if stage == stages else 6)
    delta_E = np.linalg.norm(_model_lab(c) - colour.XYZ_to_Lab(XYZ, white_xy), axis=-1)
    dimensional = dimensionalise_coefficients(c, SPECTRAL_SHAPE_JAKOB2019).T
    return dimensional.reshape(linear_rgb.shape), delta_E.reshape(linear_rgb.shape[:-1])


def jakob2019_reflectances(coefficients: np.ndarray, wavelengths: np.ndarray) -> np.ndarray:
    """The sigmoid spectra of ``coefficients`` (..., 3) at ``wavelengths`` (nm): (..., bands).

    The same formula as colour-science's ``sd_Jakob2019``, for arrays of texels at once.
    """
    c = np.asarray(coefficients, dtype=np.float64)[..., None, :]
    wl = np.asarray(wavelengths, dtype=np.float64)
    U = c[..., 0] * wl**2 + c[..., 1] * wl + c[..., 2]
    return 0.5 + U / (2 * np.sqrt(1 + U * U))


def jakob2019_prefilter_coefficients(
    coefficients: np.ndarray,
    illuminant: str | Illuminant,
    space: str | ColorSpace = "sharp",
    chunk: int = 8192,
) -> np.ndarray:
    """Prefiltered colors (..., 3) of Jakob 2019 spectra under ``illuminant``.

    The spectra are evaluated on the illuminant's integration grid (1 nm over 360-830 nm, or
    the lamp's finer grid), then integrated and white-balanced by von Kries in Sharp to D65
    exactly as the palettes do (:class:`sharprgb.prefilter.Prefilter`).
    """
    illuminant = get_illuminant(illuminant)
    grid = integration_wavelengths(illuminant.wavelengths)
    prefilter = Prefilter.build(grid, illuminant, space)
    flat = np.asarray(coefficients, dtype=np.float64).reshape(-1, 3)
    out = np.empty_like(flat)
    for start in range(0, len(flat), chunk):
        out[start : start + chunk] = prefilter.apply(
            jakob2019_reflectances(flat[start : start + chunk], grid)
        )
    return out.reshape(np.shape(coefficients))


def jakob2019_prefilter(
    linear_rgb: np.ndarray,
    illuminant: str | Illuminant,
    rgb_space: str | ColorSpace = "srgb",
    space: str | ColorSpace = "sharp",
) -> np.ndarray:
    """The direct (un-baked) path: linear RGB texels → Jakob 2019 spectra → prefiltered colors.

    Examples
    --------
    >>> jakob2019_prefilter(np.full(3, 0.5), "FL2").round(4)
    array([ 0.5,  0.5,  0.5])
    """
    coefficients, _ = jakob2019_coefficients(linear_rgb, rgb_space)
    return jakob2019_prefilter_coefficients(coefficients, illuminant, space)
