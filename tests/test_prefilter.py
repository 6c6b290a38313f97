"""Eq. 2 and the exactness identity the product rests on."""

from __future__ import annotations

import colour
import numpy as np
import pytest

from sharprgb.colorimetry import display_white_XYZ, white_XYZ
from sharprgb.illuminants import shipped_illuminant_names
from sharprgb.prefilter import (
    Prefilter,
    adaptation_matrix,
    delta_E_naive,
    display_matrix,
    gamut_flags,
    light_colors,
    naive_light_color,
    naive_reflectance_colors,
    prefilter_reflectances,
)
from sharprgb.spaces import CAT_SHARP, COLOR_SPACES, RENDERING_SPACES

ILLUMINANTS = shipped_illuminant_names()
WHITE_BALANCED = [s for s in RENDERING_SPACES if COLOR_SPACES[s].white_balanced]


@pytest.mark.parametrize("illuminant", ["A", "FL2", "FL11", "LED-B3", "HP1", "D50"])
@pytest.mark.parametrize("cat", ["sharp", "bradford", "cat02", "cat16"])
def test_von_kries_maps_dominant_white_to_display_white(illuminant, cat):
    M = adaptation_matrix(illuminant, "D65", cat)
    np.testing.assert_allclose(M @ white_XYZ(illuminant), display_white_XYZ("D65"), atol=1e-14)


@pytest.mark.parametrize("illuminant", ["A", "FL2", "LED-B1"])
@pytest.mark.parametrize(
    ("cat", "colour_name"),
    [("sharp", "Sharp"), ("bradford", "Bradford"), ("cat02", "CAT02"), ("cat16", "CAT16")],
)
def test_adaptation_equals_colour_science(illuminant, cat, colour_name):
    expected = colour.adaptation.matrix_chromatic_adaptation_VonKries(
        white_XYZ(illuminant), display_white_XYZ("D65"), transform=colour_name
    )
    np.testing.assert_allclose(adaptation_matrix(illuminant, "D65", cat), expected, atol=1e-13)


@pytest.mark.parametrize("space", WHITE_BALANCED)
@pytest.mark.parametrize("illuminant", ILLUMINANTS)
def test_perfect_reflector_renders_white(space, illuminant):
    wl = np.arange(380.0, 781.0, 5.0)
    rgb = prefilter_reflectances(np.ones(wl.size), wl, illuminant, space)
    np.testing.assert_allclose(rgb, 1.0, atol=1e-12)


def test_sharp_e_white_is_sharp_of_display_white():
    wl = np.arange(380.0, 781.0, 5.0)
    rgb = prefilter_reflectances(np.ones(wl.size), wl, "A", "sharp-e")
    np.testing.assert_allclose(rgb, CAT_SHARP @ display_white_XYZ("D65"), atol=1e-12)


def test_display_white_d50():
    wl = np.arange(380.0, 781.0, 5.0)
    XYZ = COLOR_SPACES["srgb"].to_XYZ(
        prefilter_reflectances(np.ones(wl.size), wl, "A", "srgb", "D50")
    )
    np.testing.assert_allclose(colour.XYZ_to_xy(XYZ), [0.3457, 0.3585], atol=1e-12)


@pytest.mark.parametrize("space", RENDERING_SPACES)
def test_exactness_identity_every_patch_every_illuminant(colorchecker, space):
    """A white light times the prefiltered color, displayed, is the adapted spectral XYZ."""
    worst = 0.0
    white_xy = colour.XYZ_to_xy(display_white_XYZ("D65"))
    for illuminant in ILLUMINANTS:
        prefilter = Prefilter.build(colorchecker.wavelengths, illuminant, space)
        materials = prefilter.apply(colorchecker.values)
        light = light_colors([illuminant], illuminant, space)[0]
        if space != "xyz":
            np.testing.assert_allclose(light, 1.0, atol=1e-12)
        shown = (materials * light) @ display_matrix(space, "prefiltered", illuminant).T
        # Independent reference: colour-science's integration and its von Kries.
        reference = (
            colour.msds_to_XYZ(
                colour.MultiSpectralDistributions(
                    dict(zip(colorchecker.wavelengths, colorchecker.values.T, strict=False))
                ),
                colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"],
                colour.SDS_ILLUMINANTS[illuminant],
                method="Integration",
                shape=colour.SpectralShape(360, 830, 1),
            )
            / 100
        )
        reference = colour.chromatic_adaptation(
            reference,
            white_XYZ(illuminant),
            display_white_XYZ("D65"),
            method="Von Kries",
            transform="Sharp",
        )
        de = colour.delta_E(
            colour.XYZ_to_Lab(shown, white_xy),
            colour.XYZ_to_Lab(reference, white_xy),
            method="CIE 2000",
        )
        worst = max(worst, float(de.max()))
    assert worst < 1e-6


def test_sharp_light_colors_are_the_papers_ratios():
    # In Sharp space the consistent reading equals the paper's literal R_s/R_w, G_s/G_w, B_s/B_w.
    colors = light_colors(["A", "FL2"], "A", "sharp")
    ratio = (CAT_SHARP @ white_XYZ("FL2")) / (CAT_SHARP @ white_XYZ("A"))
    np.testing.assert_allclose(colors[0], 1.0, atol=1e-14)
    np.testing.assert_allclose(colors[1], ratio, atol=1e-12)


def test_secondary_light_keeps_its_adapted_color():
    # A white surface lit by FL2 in an A-dominant prefiltered render shows FL2's XYZ through
    # the same white balance as the materials.
    for space in ["sharp", "srgb", "acescg"]:
        color = light_colors(["FL2"], "A", space)[0]
        shown = COLOR_SPACES[space].to_XYZ(color)
        expected = adaptation_matrix("A") @ white_XYZ("FL2")
        np.testing.assert_allclose(shown, expected, atol=1e-12)


def test_naive_is_exact_for_white_and_wrong_for_colors(colorchecker):
    wl = colorchecker.wavelengths
    white = naive_reflectance_colors(np.ones(wl.size), wl, "srgb") * naive_light_color(
        "FL2", "srgb"
    )
    shown = display_matrix("srgb", "naive", "FL2") @ white
    np.testing.assert_allclose(shown, display_white_XYZ("D65"), atol=1e-12)
    de = delta_E_naive(colorchecker.values, wl, "FL2", "srgb")
    assert de.shape == (24,) and de.max() > 5 and np.median(de) > 1
    # Under equal-energy light the naive method is the prefiltered one.
    np.testing.assert_allclose(delta_E_naive(colorchecker.values, wl, "E", "srgb"), 0, atol=1e-6)


def test_any_leading_shape_and_nan(colorchecker):
    prefilter = Prefilter.build(colorchecker.wavelengths, "A", "sharp")
    cube = colorchecker.values.reshape(2, 3, 4, -1)
    np.testing.assert_allclose(
        prefilter.apply(cube).reshape(24, 3), prefilter.apply(colorchecker.values), atol=1e-15
    )
    bad = colorchecker.values[:2].copy()
    bad[1, 10] = np.nan
    out = prefilter.apply(bad)
    assert np.all(np.isfinite(out[0])) and np.all(np.isnan(out[1]))


def test_out_of_gamut_is_kept_and_flagged(colorchecker):
    from sharprgb.metals import get_metal

    wl = np.arange(360.0, 831.0)
    gold = prefilter_reflectances(get_metal("gold").reflectance(wl), wl, "D65", "srgb")
    assert gold[0] > 1.0
    assert gamut_flags(gold) == "above-1"
    cyan = prefilter_reflectances(colorchecker.get("cyan"), colorchecker.wavelengths, "A", "srgb")
    assert cyan.min() < 0 and gamut_flags(cyan) == "negative"
    assert gamut_flags(np.array([0.5, 0.5, 0.5])) == ""
