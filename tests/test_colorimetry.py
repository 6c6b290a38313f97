"""Eq. 1 against colour-science's own integration, and the spectral grid policy."""

from __future__ import annotations

import colour
import numpy as np
import pytest

from sharprgb.colorimetry import (
    INTEGRATION_WAVELENGTHS,
    grid_report,
    integration_wavelengths,
    resampling_matrix,
    tristimulus_weights,
    white_XYZ,
)
from sharprgb.datasets import load_materials

SHAPE_1NM = colour.SpectralShape(360, 830, 1)
CMFS = {
    "1931": colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"],
    "1964": colour.MSDS_CMFS["CIE 1964 10 Degree Standard Observer"],
}


def colour_reference(sd_set, illuminant: str, observer: str = "1931") -> np.ndarray:
    """colour-science's integration on the same 1 nm grid (Y of the white = 1)."""
    sds = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    return (
        np.array(
            [
                colour.sd_to_XYZ(
                    sds[name],
                    CMFS[observer],
                    colour.SDS_ILLUMINANTS[illuminant],
                    method="Integration",
                    shape=SHAPE_1NM,
                )
                for name in sd_set.names
            ]
        )
        / 100
    )


@pytest.mark.parametrize("illuminant", ["D65", "A", "FL2"])
@pytest.mark.parametrize("observer", ["1931", "1964"])
def test_colorchecker_xyz_matches_colour_science(colorchecker, illuminant, observer):
    # Same interpolators (Sprague for reflectances, linear for illuminants) and the same
    # 1 nm grid: agreement to rounding, 1e-12 absolute on Y = 1 scale.
    ours = colorchecker.values @ tristimulus_weights(illuminant, colorchecker.wavelengths, observer)
    np.testing.assert_allclose(
        ours, colour_reference(colorchecker, illuminant, observer), atol=1e-12
    )


def test_white_has_unit_luminance():
    for name in ["A", "D65", "FL2", "HP1", "LED-B3", "blackbody-5000K"]:
        assert white_XYZ(name)[1] == pytest.approx(1.0, abs=1e-14)


def test_d65_white_chromaticity():
    # The spectral D65 white has the CIE 15 chromaticity (0.31272, 0.32903) to 5 decimals.
    xy = colour.XYZ_to_xy(white_XYZ("D65"))
    np.testing.assert_allclose(xy, [0.31272, 0.32903], atol=1e-5)


def test_mgf_luminous_reflectance_matches_the_spec():
    # MGF's printed rd is Y under illuminant E of cspec/100 (1931 2°).
    mgf = load_materials("mgf")
    printed = {
        "beige_paint": 0.5078,
        "mottled_carpet": 0.1245,
        "reddish_cloth": 0.321,
        "burgundy_formica": 0.0402,
        "speckled_grey_formica": 0.555,
    }
    sds = colour.SpectralShape(400, 700, 10)
    for name, rd in printed.items():
        sd = colour.SpectralDistribution(dict(zip(mgf.wavelengths, mgf.get(name), strict=False)))
        Y = colour.sd_to_XYZ(sd, CMFS["1931"], colour.SDS_ILLUMINANTS["E"], shape=sds)[1] / 100
        assert Y == pytest.approx(rd, abs=6e-4)


def test_resampling_matrix_is_colour_science_interpolation():
    sd = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]["blue sky"].copy()
    expected = sd.copy().align(SHAPE_1NM).values
    matrix = resampling_matrix(sd.wavelengths, INTEGRATION_WAVELENGTHS)
    np.testing.assert_allclose(matrix @ sd.values, expected, atol=1e-14)


def test_fluorescent_is_brought_up_never_down(colorchecker):
    # A 10 nm reflectance under FL2 is integrated at 1 nm, and equals the 5 nm-native result:
    # resampling FL2 down to the reflectance's 10 nm grid would be far off.
    coarse = colorchecker.wavelengths[::2]
    assert np.array_equal(
        integration_wavelengths(coarse, colour.SDS_ILLUMINANTS["FL2"].wavelengths),
        INTEGRATION_WAVELENGTHS,
    )
    report = grid_report("FL2", coarse)
    assert "@1 nm" in report and "FL2" in report and "linear" in report
    fl2 = colour.SDS_ILLUMINANTS["FL2"]
    down = fl2.copy().interpolate(colour.SpectralShape(380, 780, 10))
    ours = colorchecker.values[:, ::2] @ tristimulus_weights("FL2", coarse)
    cmfs10 = CMFS["1931"].copy().align(colour.SpectralShape(380, 780, 10))
    naive = (colorchecker.values[:, ::2] * down.values) @ cmfs10.values
    naive /= down.values @ cmfs10.values[:, 1]
    white = colour.XYZ_to_xy(white_XYZ("FL2"))
    coarse_white = colour.XYZ_to_xy(
        (down.values @ cmfs10.values) / (down.values @ cmfs10.values[:, 1])
    )
    de = colour.delta_E(
        colour.XYZ_to_Lab(ours, white), colour.XYZ_to_Lab(naive, coarse_white), method="CIE 2000"
    )
    # Measured: max 3.6, median 1.1 (docs/spectral.md). The coarse grid really is wrong.
    assert 3.0 < de.max() < 4.5 and np.median(de) > 0.8


def test_leading_shapes(colorchecker):
    W = tristimulus_weights("A", colorchecker.wavelengths)
    stacked = colorchecker.values.reshape(4, 6, -1)
    np.testing.assert_allclose((stacked @ W).reshape(24, 3), colorchecker.values @ W, atol=1e-15)
