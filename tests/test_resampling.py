"""Sparse resampling of many-band spectra: the dense operator's numbers, without its size."""

from __future__ import annotations

import colour
import numpy as np
import pytest
from numpy.testing import assert_allclose

from sharprgb.colorimetry import (
    INTEGRATION_WAVELENGTHS,
    SPARSE_FROM_BANDS,
    resampling_matrix,
    tristimulus_weights,
)
from sharprgb.resampling import PROBE_STRIDE, sparse_resampling_matrix

RNG = np.random.default_rng(14)


def _dense_reference(source: np.ndarray, target: np.ndarray, kind: str) -> np.ndarray:
    """colour-science's interpolators applied to every unit vector: the operator by definition."""
    interpolator = {"sprague": colour.SpragueInterpolator,
                    "cubic": colour.CubicSplineInterpolator}.get(kind)
    out = np.zeros((target.size, source.size))
    inside = (target >= source[0]) & (target <= source[-1])
    for j, unit in enumerate(np.eye(source.size)):
        out[inside, j] = (np.interp(target[inside], source, unit) if interpolator is None
                          else interpolator(source, unit)(target[inside]))
    out[target < source[0], 0] = 1
    out[target > source[-1], -1] = 1
    return out


@pytest.mark.parametrize(("kind", "source"), [
    ("sprague", np.arange(300.0, 900.5, 2.5)),
    ("cubic", np.sort(RNG.uniform(350.0, 850.0, 300))),
    ("cubic", np.sort(RNG.uniform(390.0, 720.0, 400))),  # held ends on both sides
    ("linear", np.sort(RNG.uniform(350.0, 850.0, 300))),
])
def test_sparse_operator_equals_the_dense_one(kind, source):
    target = INTEGRATION_WAVELENGTHS
    ours = sparse_resampling_matrix(source, target, kind)
    reference = _dense_reference(source, target, kind)
    scale = np.abs(reference).max()
    assert_allclose(ours.toarray(), reference, rtol=0, atol=1e-12 * scale)
    assert ours.nnz <= PROBE_STRIDE[kind] * target.size


def test_many_bands_give_a_small_operator():
    source = np.sort(RNG.uniform(350.0, 850.0, 100_000))
    matrix = resampling_matrix(source, np.linspace(360.0, 830.0, 4701))
    assert matrix.shape == (4701, source.size)
    assert matrix.nnz <= PROBE_STRIDE["cubic"] * 4701  # a dense one would be 3.8 GB
    assert_allclose(matrix @ np.ones(source.size), 1.0, rtol=0, atol=1e-9)


def test_tristimulus_weights_of_a_finely_sampled_reflectance_match_colour():
    wavelengths = np.linspace(350.0, 850.0, 4 * SPARSE_FROM_BANDS)  # above the sparse threshold
    reflectance = 0.3 + 0.25 * np.sin(wavelengths / 37.0)
    ours = reflectance @ tristimulus_weights("D65", wavelengths)
    sd = colour.SpectralDistribution(reflectance, wavelengths)
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    expected = colour.sd_to_XYZ(sd, cmfs, colour.SDS_ILLUMINANTS["D65"],
                                method="Integration") / 100
    assert_allclose(ours, expected, rtol=0, atol=2e-5)
