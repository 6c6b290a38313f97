"""The config's prefiltered texture input spaces: texel by texel what `sharprgb texture` does."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio
import pytest

from sharprgb.illuminants import get_illuminant
from sharprgb.ocio import definitions as d
from sharprgb.ocio.adaptation import adaptation_for
from sharprgb.ocio.config import build_config
from sharprgb.palette.rgb_inputs import RGBEntry, srgb_decode, upsample
from sharprgb.prefilter import Prefilter
from sharprgb.spaces import get_space

REPO = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def config() -> ocio.Config:
    return ocio.Config.CreateFromFile(str(REPO / "ocio" / "config.ocio"))


def _through(config: ocio.Config, source: str, values: np.ndarray) -> np.ndarray:
    processor = config.getProcessor(source, d.SCENE_LINEAR)
    out = np.ascontiguousarray(values, dtype=np.float32).copy()
    processor.getOptimizedCPUProcessor(ocio.OPTIMIZATION_LOSSLESS).applyRGB(out)
    return out.astype(np.float64)


def test_every_light_has_the_three_texture_spaces(config: ocio.Config) -> None:
    for light in d.ADAPTATION_ILLUMINANTS:
        slug = adaptation_for(light).slug
        for texture in d.TEXTURE_INPUTS:
            space = config.getColorSpace(f"{texture.alias}_prefiltered_{slug}")
            assert space is not None, (light, texture.name)
            assert space.getName() == f"{texture.name} - prefiltered for {light}"
            assert "texture" in list(space.getCategories())


@pytest.mark.parametrize("light", ["A", "FL2", "LED-B3"])
def test_texel_by_texel_equals_upsample_then_integrate(config: ocio.Config, light: str) -> None:
    """OCIO at texture load = Mallett 2019 upsampling integrated under the light, per texel."""
    rng = np.random.default_rng(7)
    encoded = rng.integers(0, 256, (40, 3)) / 255.0
    linear_srgb = srgb_decode(encoded)
    acescg = get_space("acescg").from_XYZ(get_space("srgb").to_XYZ(linear_srgb))
    expected = []
    for rgb in linear_srgb:
        wavelengths, spectrum = upsample(RGBEntry("texel", rgb, "srgb"), "mallett2019")
        expected.append(Prefilter.build(wavelengths, light, "sharp").apply(spectrum))
    expected = np.array(expected)
    for texture, texels in zip(d.TEXTURE_INPUTS, (encoded, linear_srgb, acescg), strict=True):
        name = f"{texture.name} - prefiltered for {light}"
        # float32 processing: a few 1e-7 per channel
        np.testing.assert_allclose(
            _through(config, name, texels), expected, atol=2e-6, err_msg=name
        )


def test_measured_light_gets_texture_spaces(tmp_path: Path) -> None:
    wavelengths = np.arange(380.0, 781.0, 5.0)
    power = np.exp(-0.5 * ((wavelengths - 450) / 12) ** 2) + np.exp(
        -0.5 * ((wavelengths - 590) / 60) ** 2
    )
    lamp = tmp_path / "lamp.csv"
    rows = "\n".join(f"{w},{p}" for w, p in zip(wavelengths, power, strict=True))
    lamp.write_text("wavelength,Lamp\n" + rows + "\n")
    config = build_config([adaptation_for(lamp, label="Studio LED")])
    white = np.ones((1, 3))
    for texture in d.TEXTURE_INPUTS:
        name = f"{texture.name} - prefiltered for Studio LED"
        assert config.getColorSpace(name) is not None
        # a white texture under the scene's own light is white after its white balance
        np.testing.assert_allclose(_through(config, name, white), white, atol=1e-6)
    lamp_light = get_illuminant(lamp)
    grey = np.full((1, 3), 0.18)
    from sharprgb.rgb_prefilter import rgb_prefilter_matrix

    np.testing.assert_allclose(
        _through(
            config,
            f"{d.TEXTURE_INPUTS[2].name} - prefiltered for Studio LED",
            get_space("acescg").from_XYZ(get_space("srgb").to_XYZ(grey)),
        ),
        grey @ rgb_prefilter_matrix("srgb", lamp_light, "sharp"),
        atol=1e-6,
    )
