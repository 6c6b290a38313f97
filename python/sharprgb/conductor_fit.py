"""A per-channel conductor (n, k, and optionally a scale) fitted to a prefiltered Fresnel curve.

RGB renderers whose conductors take a complex index per channel (Mitsuba, pbrt, Cycles'
Metallic BSDF "Physical Conductor") can follow a metal's reflectance over angle far better
than Schlick's curve on a normal-incidence color.  The target is the metal's *spectral*
Fresnel reflectance at each angle put through the same prefilter as every other material
(:attr:`sharprgb.render.shading.RGBTables.fresnel`, or a palette's metal); each channel gets
the ``(n, k, s)`` whose ``s · F(n, k, θ)`` is closest to it, weighted by cos θ (the projected
solid angle a mirror reflects at that angle).

The scale ``s`` carries what the white balance does to a channel (gold's red under A exceeds
1 in sRGB; a Sharp channel of a saturated color can be negative), which a Fresnel factor
alone cannot reach.  Renderers with no per-channel factor (Cycles' Physical Conductor) take
the fit with ``scale=False`` (``s = 1``): a channel whose target exceeds 1 is then fitted as
closely as a Fresnel curve (never above 1) can.

This module is renderer-neutral: the Mitsuba and Cycles backends and the palette writer all
fit through :func:`fit_conductor`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from sharprgb.metals import fresnel_conductor

__all__ = ["FIT_COS", "ConductorFit", "fit_conductor"]

#: cos θ the fits tabulate the target at when none is given (every degree is too fine for
#: what changes; 91 steps in cos θ resolve the grazing dip).
FIT_COS = np.linspace(0.0, 1.0, 91)

_STARTS = ((0.2, 3.0), (1.0, 1.0), (2.5, 0.5), (0.05, 5.0))
#: Bounds of n and k: wide enough for every metal table shipped (gold's n reaches 0.04 in
#: the red, silver's k 7 at 830 nm) and for white-balanced channels near 1.
_N_BOUNDS = (1e-3, 20.0)
_K_BOUNDS = (0.0, 40.0)


@dataclass(frozen=True)
class ConductorFit:
    """Per-channel ``eta``, ``k`` and scale, and how closely ``s · F`` follows the target.

    ``rms`` and ``max_abs`` are per channel, over the tabulated angles (``rms`` weighted by
    cos θ as the fit is).  ``scale`` is all ones for a fit without scale.
    """

    eta: np.ndarray
    k: np.ndarray
    scale: np.ndarray
    rms: np.ndarray
    max_abs: np.ndarray

    def reflectance(self, cos_theta: np.ndarray) -> np.ndarray:
        """The fitted curve at ``cos_theta`` (...,) → (..., 3)."""
        cos_theta = np.asarray(cos_theta, dtype=np.float64)[..., None]
        return self.scale * fresnel_conductor(self.eta, self.k, cos_theta)

    def to_json(self) -> dict:
        """``eta``, ``k``, ``scale``, ``rms``, ``max_abs`` as lists (results, palettes)."""
        return {"eta": self.eta.tolist(), "k": self.k.tolist(), "scale": self.scale.tolist(),
                "rms": self.rms.tolist(), "max_abs": self.max_abs.tolist()}


def _fit_channel(cos_theta: np.ndarray, wanted: np.ndarray, weights: np.ndarray,
                 scale: bool):
    best = None
    for n0, k0 in _STARTS:
        if scale:
            s0 = wanted[-1] / float(fresnel_conductor(n0, k0, 1.0)) if wanted[-1] else 1.0

            def residual(p):
                return weights * (p[2] * fresnel_conductor(p[0], p[1], cos_theta) - wanted)

            start = [n0, k0, s0]
            bounds = ([_N_BOUNDS[0], _K_BOUNDS[0], -np.inf], [_N_BOUNDS[1], _K_BOUNDS[1], np.inf])
        else:

            def residual(p):
                return weights * (fresnel_conductor(p[0], p[1], cos_theta) - wanted)

            start = [n0, k0]
            bounds = ([_N_BOUNDS[0], _K_BOUNDS[0]], [_N_BOUNDS[1], _K_BOUNDS[1]])
        solution = least_squares(residual, start, bounds=bounds, xtol=1e-12, ftol=1e-12)
        if best is None or solution.cost < best.cost:
            best = solution
    n, k = best.x[:2]
    s = best.x[2] if scale else 1.0
    return float(n), float(k), float(s)


def fit_conductor(cos_theta: np.ndarray, target: np.ndarray, scale: bool = True) -> ConductorFit:
    """Fit ``(n, k, s)`` per channel so ``s · F(n, k, cos θ)`` matches ``target`` (angles, 3).

    Parameters
    ----------
    cos_theta
        (angles,) cosines the target is tabulated at, in [0, 1].
    target
        (angles, C) the prefiltered Fresnel reflectance per channel.
    scale
        ``True``: fit a per-channel factor ``s`` too (Mitsuba's ``specular_reflectance``);
        ``False``: ``s = 1`` (a renderer that takes n and k alone).

    Returns
    -------
    ConductorFit

    Examples
    --------
    >>> cos = np.linspace(0, 1, 46)
    >>> truth = np.stack([fresnel_conductor(n, k, cos) for n, k in
    ...                   [(0.2, 3.5), (0.5, 2.4), (1.3, 1.8)]], axis=-1)
    >>> fit = fit_conductor(cos, truth)
    >>> bool(fit.rms.max() < 1e-6)
    True
    >>> fit = fit_conductor(cos, truth, scale=False)
    >>> bool(fit.rms.max() < 1e-6), fit.scale.tolist()
    (True, [1.0, 1.0, 1.0])
    """
    cos_theta = np.asarray(cos_theta, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    weights = np.sqrt(np.maximum(cos_theta, 1e-3))
    results = []
    for channel in range(target.shape[-1]):
        wanted = target[:, channel]
        n, k, s = _fit_channel(cos_theta, wanted, weights, scale)
        curve = s * fresnel_conductor(n, k, cos_theta)
        results.append((n, k, s,
                        float(np.sqrt(np.sum(weights**2 * (curve - wanted) ** 2)
                                      / np.sum(weights**2))),
                        float(np.max(np.abs(curve - wanted)))))
    eta, k, scales, rms, max_abs = (np.array(column) for column in zip(*results, strict=True))
    return ConductorFit(eta, k, scales, rms, max_abs)
