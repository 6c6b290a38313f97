"""Color-space definitions against the paper, the OCIO notes and colour-science."""

from __future__ import annotations

import colour
import numpy as np
import pytest

from sharprgb.errors import UnknownNameError
from sharprgb.spaces import (
    CAT_SHARP,
    COLOR_SPACES,
    MATRIX_XYZ_D65_TO_SHARP,
    XYZ_D65,
    get_space,
)

PAPER_SHARP = np.array(
    [[1.2694, -0.0988, -0.1706], [-0.8364, 1.8006, 0.0357], [0.0297, -0.0315, 1.0018]]
)


def test_sharp_matrix_is_the_papers():
    np.testing.assert_array_equal(CAT_SHARP, PAPER_SHARP)
    np.testing.assert_array_equal(
        CAT_SHARP, colour.adaptation.CHROMATIC_ADAPTATION_TRANSFORMS["Sharp"]
    )


def test_d65_normalised_sharp_matrix():
    # Closed form from the OCIO notes: diag(1 / (M @ XYZ_D65)) @ M, printed to 6 digits.
    printed = [
        [1.376831, -0.107162, -0.185038],
        [-0.800767, 1.72389, 0.034179],
        [0.02731, -0.028965, 0.921179],
    ]
    np.testing.assert_allclose(MATRIX_XYZ_D65_TO_SHARP, printed, atol=3e-4)
    np.testing.assert_allclose(MATRIX_XYZ_D65_TO_SHARP @ XYZ_D65, 1.0, atol=1e-15)


@pytest.mark.parametrize(
    ("key", "reference"),
    [
        ("srgb", colour.models.RGB_COLOURSPACE_BT709),  # NPM-derived, as OCIO
        ("rec2020", colour.models.RGB_COLOURSPACE_BT2020),
        ("acescg", colour.models.RGB_COLOURSPACE_ACESCG),
        ("aces2065-1", colour.models.RGB_COLOURSPACE_ACES2065_1),
        ("p3-d65", colour.models.RGB_COLOURSPACE_DISPLAY_P3),
    ],
)
def test_rgb_spaces_match_colour_science(key, reference):
    rng = np.random.default_rng(1)
    XYZ = rng.uniform(0, 1, (100, 3))
    expected = colour.XYZ_to_RGB(
        XYZ, reference, illuminant=[0.3127, 0.3290], chromatic_adaptation_transform="Bradford"
    )
    np.testing.assert_allclose(COLOR_SPACES[key].from_XYZ(XYZ), expected, atol=1e-7)


def test_sharp_e_is_colour_science_sharp_rgb():
    space = COLOR_SPACES["sharp-e"]
    # colour derives its matrix from primaries rounded to 4 decimals: agreement to 2e-4.
    np.testing.assert_allclose(
        space.matrix_from_XYZ_D65,
        colour.models.RGB_COLOURSPACE_SHARP_RGB.matrix_XYZ_to_RGB,
        atol=2e-4,
    )
    np.testing.assert_allclose(space.from_XYZ(XYZ_D65), [0.922, 1.044, 1.088], atol=1e-3)


def test_white_balanced_spaces_map_d65_to_one():
    for space in COLOR_SPACES.values():
        if space.white_balanced and space.key != "xyz":
            np.testing.assert_allclose(space.from_XYZ(XYZ_D65), 1.0, atol=1e-12)


def test_sharp_primaries_reproduce_the_matrix():
    space = COLOR_SPACES["sharp"]
    npm = colour.models.normalised_primary_matrix(space.primaries, space.white_xy)
    np.testing.assert_allclose(np.linalg.inv(npm), space.matrix_from_XYZ_D65, atol=1e-9)


def test_lookup_by_alias_and_unknown_name():
    assert get_space("lin_rec709_scene").key == "srgb"
    assert get_space("linear sharp rgb").key == "sharp"
    with pytest.raises(UnknownNameError, match="closest"):
        get_space("sharpp")
