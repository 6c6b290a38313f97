"""A per-channel conductor (n, k and a scale) fitted to a prefiltered spectral Fresnel curve.

RGB renderers whose conductors take a complex index per channel (Mitsuba, pbrt) can follow a
metal's reflectance over angle far better than Schlick's curve on a normal-incidence color.
The target is the metal's *spectral* Fresnel reflectance at each angle, put through the same
prefilter as every other material (:attr:`sharprgb.render.shading.RGBTables.fresnel`); each
channel gets the ``(n, k, s)`` whose ``s · F(n, k, θ)`` is closest to it, weighted by cos θ
(the projected solid angle a mirror reflects at that angle).  The scale ``s`` carries what
the white balance does to a channel (gold's red under A exceeds 1 in sRGB; a Sharp channel of
a saturated color can be negative), which a Fresnel factor alone cannot reach.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from sharprgb.metals import fresnel_conductor

__all__ = ["ConductorFit", "fit_conductor"]

_STARTS = ((0.2, 3.0), (1.0, 1.0), (2.5, 0.5), (0.05, 5.0))


@dataclass(frozen=True)
class ConductorFit:
    """Per-channel ``eta``, ``k`` and scale, and how closely ``s · F`` follows the target.

    ``rms`` and ``max_abs`` are per channel, over the tabulated angles (``rms`` weighted by
    cos θ as the fit is).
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


def fit_conductor(cos_theta: np.ndarray, target: np.ndarray) -> ConductorFit:
    """Fit ``(n, k, s)`` per channel so ``s · F(n, k, cos θ)`` matches ``target`` (angles, 3).

    Examples
    --------
    >>> cos = np.linspace(0, 1, 46)
    >>> truth = np.stack([fresnel_conductor(n, k, cos) for n, k in
    ...                   [(0.2, 3.5), (0.5, 2.4), (1.3, 1.8)]], axis=-1)
    >>> fit = fit_conductor(cos, truth)
    >>> bool(fit.rms.max() < 1e-6)
    True
    """
    cos_theta = np.asarray(cos_theta, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    weights = np.sqrt(np.maximum(cos_theta, 1e-3))
    results = []
    for channel in range(target.shape[-1]):
        wanted = target[:, channel]
        best = None
        for n0, k0 in _STARTS:
            s0 = wanted[-1] / float(fresnel_conductor(n0, k0, 1.0)) if wanted[-1] else 1.0

            def residual(p, wanted=wanted):
                return weights * (p[2] * fresnel_conductor(p[0], p[1], cos_theta) - wanted)

            solution = least_squares(residual, [n0, k0, s0], bounds=(
                [1e-3, 0.0, -np.inf], [20.0, 40.0, np.inf]), xtol=1e-12, ftol=1e-12)
            if best is None or solution.cost < best.cost:
                best = solution
        n, k, s = best.x
        curve = s * fresnel_conductor(n, k, cos_theta)
        results.append((n, k, s,
                        float(np.sqrt(np.sum(weights**2 * (curve - wanted) ** 2)
                                      / np.sum(weights**2))),
                        float(np.max(np.abs(curve - wanted)))))
    eta, k, scale, rms, max_abs = (np.array(column) for column in zip(*results, strict=True))
    return ConductorFit(eta, k, scale, rms, max_abs)
