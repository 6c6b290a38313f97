"""White balance in the rendering space's own primaries (``--adapt-in space``, ``cat="space"``)."""

from __future__ import annotations

import csv
import subprocess
import sys

import colour
import numpy as np
import pytest

from sharprgb.datasets import load_materials
from sharprgb.errors import UnknownNameError
from sharprgb.prefilter import Prefilter, get_cat, light_colors


def _own_space_reference(space_name: str, illuminant: str) -> np.ndarray:
    """colour-science alone: XYZ under the lamp, von Kries in the space's RGB, to the space."""
    cc = load_materials("colorchecker")
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(
        colour.SpectralShape(360, 830, 1))
    lamp = colour.SDS_ILLUMINANTS[illuminant].copy().align(cmfs.shape)
    XYZ = []
    for values in cc.values:
        sd = colour.SpectralDistribution(dict(zip(cc.wavelengths, values, strict=True)))
        XYZ.append(colour.sd_to_XYZ(sd, cmfs, lamp, method="Integration", k=1.0))
    XYZ = np.array(XYZ)
    white = colour.sd_to_XYZ(colour.sd_ones(cmfs.shape), cmfs, lamp, method="Integration", k=1.0)
    XYZ, white = XYZ / white[1], white / white[1]
    d65_lamp = colour.SDS_ILLUMINANTS["D65"].copy().align(cmfs.shape)
    d65 = colour.sd_to_XYZ(colour.sd_ones(cmfs.shape), cmfs, d65_lamp, method="Integration",
                           k=1.0)
    d65_xy = colour.XYZ_to_xy(d65)

    def to_rgb(values):
        # The renderer's channels: XYZ relative to D65, Bradford-adapted to a space's own
        # white where it is not D65 (ACEScg), as OCIO's ACES configs do.
        return colour.XYZ_to_RGB(values, space_name, illuminant=d65_xy,
                                 chromatic_adaptation_transform="Bradford")

    gains = to_rgb(d65 / d65[1]) / to_rgb(white)
    return to_rgb(XYZ) * gains


@pytest.mark.parametrize(("key", "name"), [("srgb", "sRGB"), ("acescg", "ACEScg"),
                                           ("rec2020", "ITU-R BT.2020")])
def test_own_space_balance_is_a_diagonal_in_the_space(key, name):
    cc = load_materials("colorchecker")
    ours = Prefilter.build(cc.wavelengths, "A", key, cat="space").apply(cc.values)
    reference = _own_space_reference(name, "A")
    # Independent integration (colour-science's 1 nm alignment, display white from its D65
    # table) agrees to the interpolation difference, measured below 2e-3.
    np.testing.assert_allclose(ours, reference, atol=2e-3)
    sharp = Prefilter.build(cc.wavelengths, "A", key).apply(cc.values)
    assert np.abs(ours - sharp).max() > 5e-3, "own-space balance must differ from Sharp's"
    np.testing.assert_allclose(light_colors(["A"], "A", key, cat="space")[0], 1.0, atol=1e-12)


def test_space_cat_needs_a_space():
    with pytest.raises(UnknownNameError):
        get_cat("space")
    np.testing.assert_allclose(get_cat("space", "xyz"), np.eye(3))


def test_palette_adapt_in_space(tmp_path):
    outputs = {}
    for adapt in ("sharp", "space"):
        path = tmp_path / f"{adapt}.csv"
        subprocess.run([sys.executable, "-m", "sharprgb", "palette", "--materials",
                        "colorchecker", "--illuminant", "A", "--space", "srgb", "--adapt-in",
                        adapt, "--format", "csv", "--output", str(path)], check=True,
                       capture_output=True, timeout=120)
        with open(path, newline="") as handle:
            outputs[adapt] = [row for row in csv.reader(handle) if row and
                              not row[0].startswith("#")]
    assert outputs["sharp"][0] == outputs["space"][0]
    assert outputs["sharp"][1:] != outputs["space"][1:]


def test_texture_matrix_takes_the_own_space_balance():
    from sharprgb.illuminants import get_illuminant
    from sharprgb.palette.compute import compute_palette
    from sharprgb.palette.materials import gather_materials
    from sharprgb.spaces import get_space
    from sharprgb.texture.cube import TextureSource
    from sharprgb.texture.matrix import texel_matrix

    cc = load_materials("colorchecker")
    source = TextureSource("t.exr", "openexr", "reflective", 1, 1, cc.wavelengths)
    own = texel_matrix(source, get_illuminant("A"), get_space("acescg"), cat="space")
    texels = own.apply(cc.values)
    palette = compute_palette(gather_materials(["colorchecker"]), "A", "acescg", cat="space")
    # A texel is the palette color of the same spectrum (float32 texels: 1e-6).
    np.testing.assert_allclose(texels, palette.rgb, atol=1e-6)
    sharp = texel_matrix(source, get_illuminant("A"), get_space("acescg")).apply(cc.values)
    assert np.abs(texels - sharp).max() > 5e-3
