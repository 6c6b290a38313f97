"""Edge tints of metals for hosts whose metal model takes one, from prefiltered Fresnel colors.

Both models below start from two prefiltered colors of the same metal: ``F0`` (Fresnel
reflectance at normal incidence, the ``base_color``) and ``F82`` (at cos θ = 1/7, θ ≈ 81.8°),
each the spectral Fresnel curve prefiltered like any reflectance.

``f82_tint`` (OpenPBR ``specular_color``, Adobe Standard Material, MaterialX
``generalized_schlick_bsdf color82``)
    Hoffman's F82-tint model darkens Schlick's curve so that at cos θ = 1/7 it equals
    ``tint · Schlick(F0, 1/7)``; matching the true ``F82`` gives
    ``tint = F82 / Schlick(F0, 1/7)``.
``gulbrandsen_edge_color`` (Autodesk Standard Surface ``specular_color`` with metalness 1)
    MaterialX's ``artistic_ior`` (Gulbrandsen 2014) turns reflectivity ``r`` and edge color
    ``g`` into n and k; ``g`` is solved per channel so that the conductor Fresnel of those n, k
    at cos θ = 1/7 equals ``F82``.
"""

from __future__ import annotations

import numpy as np

from sharprgb.metals import fresnel_conductor

__all__ = ["schlick", "f82_tint", "artistic_ior", "gulbrandsen_edge_color"]

#: cos θ where both models are matched to the spectral Fresnel curve.
COS_82 = 1.0 / 7.0
#: MaterialX's artistic_ior clamps reflectivity here.
_MAX_REFLECTIVITY = 0.99


def schlick(F0: np.ndarray, cos_theta: float) -> np.ndarray:
    """Schlick's approximation ``F0 + (1 - F0)(1 - cos θ)^5``."""
    F0 = np.asarray(F0, dtype=np.float64)
    return F0 + (1.0 - F0) * (1.0 - cos_theta) ** 5


def f82_tint(F0: np.ndarray, F82: np.ndarray) -> np.ndarray:
    """The F82 tint that makes Hoffman's model pass through ``F82`` at cos θ = 1/7.

    Examples
    --------
    >>> F0 = np.array([0.9, 0.7, 0.4])
    >>> bool(np.allclose(f82_tint(F0, schlick(F0, 1 / 7)), 1))
    True
    """
    return np.asarray(F82, dtype=np.float64) / schlick(F0, COS_82)


def artistic_ior(reflectivity: np.ndarray, edge_color: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Gulbrandsen's n, k from reflectivity and edge color, as MaterialX's ``artistic_ior``."""
    r = np.clip(np.asarray(reflectivity, dtype=np.float64), 0.0, _MAX_REFLECTIVITY)
    g = np.asarray(edge_color, dtype=np.float64)
    r_sqrt = np.sqrt(r)
    n_min = (1.0 - r) / (1.0 + r)
    n_max = (1.0 + r_sqrt) / (1.0 - r_sqrt)
    n = n_max + (n_min - n_max) * g
    k2 = ((n + 1.0) ** 2 * r - (n - 1.0) ** 2) / (1.0 - r)
    return n, np.sqrt(np.maximum(k2, 0.0))


def gulbrandsen_edge_color(F0: np.ndarray, F82: np.ndarray, iterations: int = 60) -> np.ndarray:
    """Per-channel edge color ``g`` in [0, 1] whose artistic-IOR Fresnel matches ``F82``.

    Solved by bisection (the Fresnel at cos θ = 1/7 is monotonic in ``g``); where no ``g`` in
    [0, 1] reaches ``F82`` the nearer end is returned.

    Examples
    --------
    >>> n, k = artistic_ior(np.array([0.9]), np.array([0.3]))
    >>> F82 = fresnel_conductor(n, k, 1 / 7)
    >>> gulbrandsen_edge_color(np.array([0.9]), F82).round(6)
    array([ 0.3])
    """
    F0 = np.asarray(F0, dtype=np.float64)
    target = np.asarray(F82, dtype=np.float64)

    def residual(g: np.ndarray) -> np.ndarray:
        n, k = artistic_ior(F0, g)
        return fresnel_conductor(n, k, COS_82) - target

    low = np.zeros_like(F0)
    high = np.ones_like(F0)
    r_low, r_high = residual(low), residual(high)
    increasing = r_high >= r_low
    for _ in range(iterations):
        middle = 0.5 * (low + high)
        r_mid = residual(middle)
        go_up = np.where(increasing, r_mid < 0, r_mid > 0)
        low = np.where(go_up, middle, low)
        high = np.where(go_up, high, middle)
    g = 0.5 * (low + high)
    outside = np.sign(r_low) == np.sign(r_high)
    nearer_end = np.where(np.abs(r_low) <= np.abs(r_high), 0.0, 1.0)
    return np.where(outside, nearer_end, g)
