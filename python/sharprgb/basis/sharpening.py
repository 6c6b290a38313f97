"""Finlayson, Drew & Funt (1994) sensor-based spectral sharpening of the CIE 1931 observer.

For a sensor matrix ``Q`` (bands × 3, here x̄ ȳ z̄) and a wavelength interval ``Ω``, the
sharpened sensor ``Q·t`` that puts the largest fraction of its energy inside ``Ω`` maximises
the Rayleigh quotient ``tᵀ Qᵀ Λ_Ω Q t / tᵀ Qᵀ Q t`` (``Λ_Ω`` the diagonal indicator of
``Ω``): ``t`` is the eigenvector of the largest eigenvalue of the generalised symmetric
problem ``(Qᵀ Λ_Ω Q) t = μ (Qᵀ Q) t`` — FDF's "minimise the energy outside Ω, keep it fixed
inside", whose Lagrangian is this eigenproblem.  One ``t`` per interval gives the three rows
of the sharpening transform.

FDF leave the intervals to the user.  Here they are the partition of 360-830 nm by two cut
wavelengths (searched on a 5 nm grid) that maximises the summed in-interval fractions: each
sensor as concentrated as the observer allows, and no band claimed twice.

References
----------
G. D. Finlayson, M. S. Drew, B. V. Funt, "Spectral sharpening: sensor transformations for
improved color constancy", J. Opt. Soc. Am. A 11(5), 1553-1563, 1994.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.linalg import eigh

from sharprgb.basis.constraints import normalise_rows
from sharprgb.colorimetry import INTEGRATION_WAVELENGTHS, get_cmfs

__all__ = ["sharpened_sensor", "fdf_sharpening"]

#: Search grid of the cut wavelengths (nm).
CUT_STEP_NM = 5.0


def sharpened_sensor(cmfs: np.ndarray, inside: np.ndarray) -> tuple[np.ndarray, float]:
    """The transform ``t`` (3,) whose sensor ``cmfs @ t`` is most concentrated in ``inside``.

    Returns ``(t, fraction)``: ``fraction`` is the share of ``‖cmfs @ t‖²`` inside, and ``t``
    is signed so the sensor's integral is positive.

    Examples
    --------
    >>> q = np.eye(3).repeat(2, axis=0)  # three disjoint sensors, two bands each
    >>> t, f = sharpened_sensor(q, np.array([1, 1, 0, 0, 0, 0], bool))
    >>> np.abs(t).round(6), round(f, 6)
    (array([ 1.,  0.,  0.]), 1.0)
    """
    inside_gram = cmfs[inside].T @ cmfs[inside]
    gram = cmfs.T @ cmfs
    values, vectors = eigh(inside_gram, gram)
    t = vectors[:, -1]
    if (cmfs @ t).sum() < 0:
        t = -t
    return t / np.linalg.norm(t), float(values[-1])


def _largest(inside_gram: np.ndarray, gram: np.ndarray) -> tuple[np.ndarray, float]:
    values, vectors = eigh(inside_gram, gram)
    return vectors[:, -1], float(values[-1])


@lru_cache(maxsize=4)
def _fdf(observer: str) -> tuple[tuple[float, float], np.ndarray]:
    wavelengths = INTEGRATION_WAVELENGTHS
    cmfs = get_cmfs(observer, wavelengths)
    # Gram matrix of every prefix of the bands: an interval's is a difference of two.
    prefix = np.concatenate([np.zeros((1, 3, 3)),
                             np.cumsum(cmfs[:, :, None] * cmfs[:, None, :], axis=0)])
    gram = prefix[-1]
    cuts = np.arange(wavelengths[0] + 40, wavelengths[-1] - 40 + 1e-9, CUT_STEP_NM)
    position = np.searchsorted(wavelengths, cuts)
    best = (-np.inf, (0.0, 0.0))
    for i, low in enumerate(position):
        blue = _largest(prefix[low], gram)[1]
        for j in range(i + 4, len(cuts)):
            high = position[j]
            total = (blue + _largest(prefix[high] - prefix[low], gram)[1]
                     + _largest(gram - prefix[high], gram)[1])
            if total > best[0]:
                best = (total, (float(cuts[i]), float(cuts[j])))
    low, high = best[1]
    bands = (wavelengths >= high, (wavelengths >= low) & (wavelengths < high), wavelengths < low)
    # Rows in R, G, B order: long-wave interval first.
    matrix = np.array([sharpened_sensor(cmfs, band)[0] for band in bands])
    return best[1], normalise_rows(matrix)


def fdf_sharpening(observer: str = "1931") -> tuple[np.ndarray, tuple[float, float]]:
    """The FDF-sharpened basis of ``observer`` (rows normalised to D65) and its cut points.

    Returns
    -------
    matrix
        (3, 3) XYZ-D65 → sharpened RGB, D65 at (1, 1, 1).
    cuts
        The two wavelengths (nm) separating the blue, green and red intervals.
    """
    cut, matrix = _fdf(str(observer))
    return matrix.copy(), cut
