"""Light-group values of a palette (``groups``): against colour-science, and read by the add-on.

A palette for ``L`` made with ``--secondary D`` carries, per swatch, the color for ``L``'s
light group when ``D`` dominates.  Times lamp ``L``'s color for ``D`` (what the add-on sets),
it must be the material's XYZ under ``L`` through ``D``'s white balance, in any space.  The
reference here is colour-science: ``sd_to_XYZ`` under ``L`` at 1 nm and its own von Kries
(``matrix_chromatic_adaptation_VonKries``, Sharp), not the prefilter's code.
"""

from __future__ import annotations

import json

import colour
import numpy as np
import pytest

from sharprgb.palette.compute import compute_palette
from sharprgb.palette.materials import gather_materials
from sharprgb.palette.metal_tints import f82_tint
from sharprgb.palette.tabular import PALETTE_JSON_SCHEMA, palette_document
from sharprgb.spaces import get_space
from test_blender_addon import _plain_module


def _reader():
    return _plain_module("palette_file")


@pytest.fixture(scope="module")
def materials():
    return gather_materials(["colorchecker", "gold"])


@pytest.fixture(scope="module")
def batch(materials):
    return {(light, space): compute_palette(materials, light, space, secondary=["A", "FL2"])
            for light in ("A", "FL2") for space in ("sharp", "acescg", "rec2020")}


def _colour_XYZ(name: str, illuminant: str) -> np.ndarray:
    """XYZ of a ColorChecker swatch under ``illuminant``, white Y = 1 (colour-science)."""
    shape = colour.SpectralShape(360, 780, 1)
    sd = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"][name].copy().align(shape)
    light = colour.SDS_ILLUMINANTS[illuminant].copy().align(shape)
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(shape)
    return colour.sd_to_XYZ(sd, cmfs, light, method="Integration") / 100.0


@pytest.mark.parametrize("space", ["acescg", "rec2020"])
def test_group_color_times_lamp_is_the_material_balanced_for_the_dominant(batch, space):
    group = batch[("FL2", space)].groups["A"]
    lamp = batch[("A", space)].lights[1]
    assert lamp.name == "FL2"
    np.testing.assert_allclose(group.lamp, lamp.rgb, rtol=0, atol=1e-12)  # the add-on's lamp
    white_A = colour.sd_to_XYZ(colour.SDS_ILLUMINANTS["A"].copy().align(
        colour.SpectralShape(360, 780, 1)), method="Integration")
    white_A = white_A / white_A[1]
    D65 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
    von_kries = colour.adaptation.matrix_chromatic_adaptation_VonKries(
        white_A, colour.xy_to_XYZ(D65), transform="Sharp")
    to_space = get_space(space).matrix_from_XYZ_D65
    palette = batch[("FL2", space)]
    for name in ("dark skin", "blue", "green", "red", "yellow", "cyan"):
        index = palette.names.index(name)
        expected = to_space @ von_kries @ _colour_XYZ(name, "FL2")
        # colour-science integrates at 1 nm from its own interpolation of the swatch; the
        # prefilter's grid policy differs from it by 1e-6-2e-6 here.
        np.testing.assert_allclose(group.rgb[index] * group.lamp, expected, atol=1e-5,
                                   err_msg=name)
        # ... and the plain palette color under the same lamp is off by 2e-3 to 1e-2.
        assert np.abs(palette.rgb[index] * group.lamp - expected).max() > 1e-3, name


def test_in_sharp_the_group_values_are_the_palette_values(batch):
    for light, other in (("A", "FL2"), ("FL2", "A")):
        palette = batch[(light, "sharp")]
        group = palette.groups[other]
        np.testing.assert_allclose(group.rgb, palette.rgb, rtol=0, atol=1e-12)
        gold = palette.names.index("gold")
        np.testing.assert_allclose(group.conductor_ior[gold], palette.conductor_ior[gold],
                                   atol=1e-6)
    assert set(batch[("A", "acescg")].groups) == {"FL2"}  # none for the dominant itself


def test_group_metal_values_follow_the_group_fresnel_curve(batch):
    palette = batch[("FL2", "acescg")]
    group = palette.groups["A"]
    gold = palette.names.index("gold")
    # The conductor fit of the group-balanced curve at normal incidence is the group F0.
    n, k = group.conductor_ior[gold], group.conductor_extinction[gold]
    F0 = ((n - 1) ** 2 + k ** 2) / ((n + 1) ** 2 + k ** 2)
    np.testing.assert_allclose(F0, group.rgb[gold], atol=3e-3)
    assert group.conductor_rms[gold].max() < 2e-3
    assert np.all(np.isfinite(group.f82_tint[gold]))
    assert np.all(np.isnan(group.f82_tint[palette.names.index("red")]))
    # The tint is F82 / Schlick(F0) of group values, not the plain palette's tint.
    assert not np.allclose(group.f82_tint[gold], palette.f82_tint[gold], atol=1e-5)
    assert f82_tint(group.rgb[gold], group.rgb[gold]).shape == (3,)


def test_json_carries_groups_and_the_addon_reads_them(batch):
    palette = batch[("FL2", "acescg")]
    document = json.loads(json.dumps(palette_document(palette)))
    assert "groups" in PALETTE_JSON_SCHEMA["properties"]["materials"]["items"]["properties"]
    reader = _reader()
    swatches = reader.Palette(document, "FL2_acescg.json").swatches
    gold, red = palette.names.index("gold"), palette.names.index("red")
    np.testing.assert_array_equal(swatches["red"]["groups"]["A"]["rgb"],
                                  palette.groups["A"].rgb[red])
    np.testing.assert_array_equal(swatches["gold"]["groups"]["A"]["conductor"]["ior"],
                                  palette.groups["A"].conductor_ior[gold])
    assert swatches["red"]["groups"]["A"]["f82_tint"] is None
    plain = palette_document(compute_palette(gather_materials(["colorchecker"]), "A", "sharp"))
    assert "groups" not in plain["materials"][0]  # no --secondary: no groups
    assert reader.Palette(plain, "A.json").swatches["red"]["groups"] == {}
    entry = next(m for m in document["materials"] if m["name"] == "gold")
    for value, message in (
            ([1, 2], "materials[24].groups: must be an object keyed by illuminant name"),
            ({"A": {"f82_tint": [1, 1, 1]}}, "materials[24].groups.A.rgb: missing"),
            ({"A": {"rgb": [1, 1, 1], "f82_tint": [1, 1, 1], "conductor": {"ior": [1, 1]}}},
             "materials[24].groups.A.conductor.ior: must be three finite numbers")):
        entry["groups"] = value
        with pytest.raises(reader.PaletteError, match=message.replace("[", r"\[")):
            reader.Palette(document, "FL2_acescg.json")
