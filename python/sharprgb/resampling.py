"""Resampling operators for spectra with many bands, as sparse matrices built in linear time.

:func:`sharprgb.colorimetry.resampling_matrix` builds its dense (target × source) matrix by
interpolating one unit vector per source band: fine for the few hundred bands of a
spectrophotometer, but a 10⁶-row spectroradiometer export would cost O(bands²) time and a
(grid × bands) matrix of tens of GiB.  The interpolators are linear and (nearly) local, so the
same matrix is built here from a fixed number of *probes*: probe ``r`` interpolates the sum of
the unit vectors of every ``K``-th band starting at ``r``, and each target sample takes the
value it sees from the one band of that class near it.

* Sprague (uniform data) uses at most 6 consecutive bands per target sample, also at the ends
  where colour-science pads the data from the first and last 6: ``K = 12`` makes the result
  exact.
* A cubic spline has global support, but the influence of a band falls by about 0.27 per band
  of distance (2 - √3 for uniform knots, more slowly for irregular ones); ``K = 64`` keeps
  everything within 32 bands: on random irregular grids the result matches the dense operator
  to about 1e-15 of its largest weight (``K = 32`` would leave 1e-9).
* Linear interpolation uses 2 bands (``K = 4``), exact.

The matrix comes back as ``scipy.sparse.csr_array`` with at most ``K`` entries per target row,
in O(K · (bands + targets)) time and memory.
"""

from __future__ import annotations

import numpy as np
from colour.algebra import SpragueInterpolator
from scipy import sparse
from scipy.interpolate import CubicSpline

__all__ = ["PROBE_STRIDE", "sparse_resampling_matrix"]

#: Bands between two probes of one class, per interpolator (see the module docstring).
PROBE_STRIDE = {"sprague": 12, "cubic": 64, "linear": 4}
#: Columns interpolated at once by the cubic spline (memory: bands × this × 8 bytes).
_SPLINE_BATCH = 8


def _probes(bands: int, stride: int, residues: np.ndarray) -> np.ndarray:
    """Probe columns: column ``c`` is 1 at every band ``j`` with ``j % stride == residues[c]``."""
    return (np.arange(bands)[:, None] % stride == residues[None, :]).astype(np.float64)


def _interpolate(kind: str, source: np.ndarray, stride: int, points: np.ndarray) -> np.ndarray:
    """Every probe of ``stride`` interpolated at ``points``: shape (len(points), stride)."""
    out = []
    for start in range(0, stride, _SPLINE_BATCH):  # a few probes at a time bounds the memory
        block = _probes(source.size, stride, np.arange(start, min(start + _SPLINE_BATCH, stride)))
        if kind == "linear":
            out += [np.interp(points, source, v)[:, None] for v in block.T]
        elif kind == "sprague":
            out += [np.asarray(SpragueInterpolator(source, v)(points))[:, None] for v in block.T]
        else:  # the same not-a-knot spline as colour's CubicSplineInterpolator, banded solver
            out.append(CubicSpline(source, block, axis=0, bc_type="not-a-knot")(points))
    return np.concatenate(out, axis=1)


def sparse_resampling_matrix(source: np.ndarray, target: np.ndarray, kind: str) -> sparse.csr_array:
    """The operator taking samples at ``source`` to ``target`` with interpolator ``kind``.

    Parameters
    ----------
    source
        Strictly increasing source wavelengths (at least 6 for ``"sprague"``, 4 for ``"cubic"``).
    target
        Target wavelengths; outside the source range the end values are held (CIE 15:2004),
        and a target equal to a source sample takes that sample.
    kind
        ``"sprague"``, ``"cubic"`` or ``"linear"``.

    Returns
    -------
    scipy.sparse.csr_array
        Shape (len(target), len(source)).

    Examples
    --------
    >>> from sharprgb.colorimetry import resampling_matrix
    >>> source = np.sort(np.random.default_rng(1).uniform(350, 850, 300))
    >>> target = np.arange(360.0, 831.0, 1.0)
    >>> dense = resampling_matrix(source, target)
    >>> bool(np.allclose(sparse_resampling_matrix(source, target, "cubic").toarray(), dense,
    ...                  rtol=0, atol=1e-9))
    True
    """
    source = np.asarray(source, dtype=np.float64)
    target = np.asarray(target, dtype=np.float64)
    stride = min(PROBE_STRIDE[kind], source.size)
    inside = np.flatnonzero((target >= source[0]) & (target <= source[-1]))
    points = target[inside]
    # The band each probe class owns near each target point: nearest to its interval's middle.
    interval = np.clip(np.searchsorted(source, points, side="right") - 1, 0, source.size - 2)
    centre = interval + 0.5
    residues = np.arange(stride)
    owner = centre[:, None] - ((centre[:, None] - residues[None, :]) % stride)
    owner = np.where(centre[:, None] - owner > stride / 2, owner + stride, owner)
    owner = np.rint(owner).astype(np.int64)
    seen = _interpolate(kind, source, stride, points)
    valid = (owner >= 0) & (owner < source.size)
    rows = np.broadcast_to(inside[:, None], owner.shape)[valid]
    cols, data = owner[valid], seen[valid]
    keep = data != 0
    rows, cols, data = rows[keep], cols[keep], data[keep]
    # CIE 15 constant extrapolation, and exact samples taken as they are.
    below, above = np.flatnonzero(target < source[0]), np.flatnonzero(target > source[-1])
    exact = np.flatnonzero(np.isin(target, source))
    drop = np.isin(rows, exact)
    rows = np.concatenate([rows[~drop], below, above, exact])
    cols = np.concatenate([cols[~drop], np.zeros(below.size, np.int64),
                           np.full(above.size, source.size - 1, np.int64),
                           np.searchsorted(source, target[exact])])
    data = np.concatenate([data[~drop], np.ones(below.size + above.size + exact.size)])
    return sparse.csr_array((data, (rows, cols)), shape=(target.size, source.size))
