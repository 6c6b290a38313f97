"""A prefiltered texel equals the palette of the same spectrum; RGB textures are one 3×3 matrix."""

from __future__ import annotations

import json

import numpy as np
import OpenImageIO as oiio
import pytest

from sharprgb.colorimetry import white_XYZ
from sharprgb.illuminants import get_illuminant
from sharprgb.palette.compute import compute_palette
from sharprgb.palette.materials import Material, MaterialSet, gather_materials
from sharprgb.palette.rgb_inputs import RGBEntry, srgb_decode, upsample
from sharprgb.prefilter import Prefilter
from sharprgb.rgb_prefilter import rgb_prefilter_matrix
from sharprgb.spaces import exr_chromaticities, get_space
from sharprgb.texture import Options, Target, colorchecker_mosaic, convert_texture, open_texture
from sharprgb.texture.matrix import texel_matrix
from sharprgb.texture.samples import write_envi, write_spectral_exr

FLOAT = Options(pixel_type="float")


def _read(path):
    image = oiio.ImageInput.open(str(path))
    spec = oiio.ImageSpec(image.spec())
    pixels = image.read_image(0, 0, 0, 3, oiio.FLOAT)
    image.close()
    return spec, np.asarray(pixels, dtype=np.float64)


def _palette_of(texels: np.ndarray, wavelengths: np.ndarray, illuminant: str, space: str):
    materials = tuple(
        Material(f"t{i}", "measured", "texels", "spectral", wavelengths, spectrum)
        for i, spectrum in enumerate(texels.reshape(-1, wavelengths.size).astype(np.float64))
    )
    return compute_palette(MaterialSet(materials, ()), illuminant, space).rgb


@pytest.mark.parametrize(
    "grid, illuminant, space",
    [
        (np.arange(380.0, 731.0, 5.0), "FL2", "sharp"),
        (np.arange(400.0, 701.0, 10.0), "A", "acescg"),
        (np.arange(400.0, 701.0, 10.0), "FL11", "xyz"),
    ],
)
def test_texel_equals_palette(tmp_path, grid, illuminant, space):
    cube = colorchecker_mosaic(grid, patch=2, noise=0.05)
    path = write_envi(tmp_path / "cc.hdr", cube, grid, "bil")
    source = open_texture(path)
    target = Target(get_illuminant(illuminant), get_space(space), tmp_path / "out.exr")
    convert_texture(source, [target], FLOAT)
    spec, rgb = _read(target.path)
    texels = source.read_rows(0, source.height)  # exactly what the converter read
    expected = _palette_of(texels, grid, illuminant, space)
    np.testing.assert_allclose(rgb.reshape(-1, 3), expected, atol=1e-6, rtol=0)
    assert tuple(spec.getattribute("chromaticities")) == pytest.approx(exr_chromaticities(space))
    side = json.loads(target.path.with_suffix(".json").read_text())
    assert side["settings"]["illuminant"] == get_illuminant(illuminant).name
    assert side["input"]["wavelengths_nm"] == pytest.approx(grid.tolist())


def test_stacked_targets_equal_separate(tmp_path):
    wl = np.arange(400.0, 701.0, 10.0)
    path = write_spectral_exr(tmp_path / "cc.exr", colorchecker_mosaic(wl, patch=2), wl)
    source = open_texture(path)
    pairs = [("A", "sharp"), ("FL2", "srgb"), ("D65", "rec2020")]
    together = [
        Target(get_illuminant(i), get_space(s), tmp_path / f"{i}_{s}.exr") for i, s in pairs
    ]
    convert_texture(source, together, FLOAT)
    for target in together:
        alone = Target(target.illuminant, target.space, tmp_path / "alone" / target.path.name)
        convert_texture(source, [alone], FLOAT)
        np.testing.assert_array_equal(_read(alone.path)[1], _read(target.path)[1])


def test_half_output_within_half_precision(tmp_path):
    wl = np.arange(400.0, 701.0, 10.0)
    path = write_spectral_exr(tmp_path / "cc.exr", colorchecker_mosaic(wl, patch=2), wl)
    source = open_texture(path)
    target = Target(get_illuminant("FL2"), get_space("sharp"), tmp_path / "half.exr")
    convert_texture(source, [target])
    spec, rgb = _read(target.path)
    assert spec.format == oiio.TypeDesc("half")
    expected = _palette_of(source.read_rows(0, source.height), wl, "FL2", "sharp")
    np.testing.assert_allclose(rgb.reshape(-1, 3), expected, rtol=2**-10, atol=1e-4)


def test_tiled_mipmapped_output(tmp_path):
    wl = np.arange(400.0, 701.0, 10.0)
    path = write_spectral_exr(tmp_path / "cc.exr", colorchecker_mosaic(wl, patch=16), wl)
    target = Target(get_illuminant("A"), get_space("acescg"), tmp_path / "tx.exr")
    convert_texture(open_texture(path), [target], Options(tiled=True, pixel_type="float"))
    image = oiio.ImageInput.open(str(target.path))
    spec = image.spec()
    levels = 0
    while image.seek_subimage(0, levels):
        levels += 1
    image.close()
    assert spec.tile_width == 64 and levels == 7  # 96×64, 48×32, ..., 3×2, 1×1
    assert tuple(spec.getattribute("chromaticities")) == pytest.approx(exr_chromaticities("acescg"))


def test_emitter_with_the_dominant_spectrum_is_white(tmp_path):
    wl = np.arange(380.0, 781.0, 5.0)
    light = get_illuminant("A")
    power = np.interp(wl, light.wavelengths, light.power)
    # scale so that ∫ S ȳ dλ = 2.5: the dominant light at Y = 2.5 must come out (2.5, 2.5, 2.5)
    source = open_texture(
        write_spectral_exr(tmp_path / "s.exr", np.ones((1, 2, 1)) * power, wl, layer="S0")
    )
    matrix = texel_matrix(source, light, get_space("sharp"))
    unit = texel_matrix(source, light, get_space("xyz")).apply(power)[1]
    rgb = matrix.apply(power * (2.5 / unit))
    np.testing.assert_allclose(rgb, 2.5, rtol=2e-3)  # 5 nm linear vs the 1 nm reference
    xyz = texel_matrix(source, light, get_space("xyz")).apply(power)
    np.testing.assert_allclose(xyz / xyz[1], white_XYZ(light), rtol=2e-3)


def _random_rgb(count: int, seed: int = 1) -> np.ndarray:
    return np.random.default_rng(seed).uniform(0.0, 1.0, (count, 3))


@pytest.mark.parametrize("illuminant, space", [("FL2", "sharp"), ("A", "acescg"), ("D50", "srgb")])
def test_rgb_matrix_equals_upsample_then_integrate(illuminant, space):
    linear = _random_rgb(50)
    M = rgb_prefilter_matrix("srgb", illuminant, space)
    for rgb in linear:
        wl, spectrum = upsample(RGBEntry("x", rgb, "srgb"), "mallett2019")
        expected = Prefilter.build(wl, illuminant, space).apply(spectrum)
        np.testing.assert_allclose(rgb @ M, expected, atol=1e-9)


def test_rgb_texture_texel_by_texel_equals_palette(tmp_path):
    """ACEScg and sRGB-encoded textures through the converter, against the palette of RGB lists."""
    # ACEScg texels of in-gamut sRGB colors, as a float EXR tagged with AP1 chromaticities
    srgb_linear = _random_rgb(12).reshape(3, 4, 3) * 0.9 + 0.05
    ap1 = get_space("acescg").from_XYZ(get_space("srgb").to_XYZ(srgb_linear))
    spec = oiio.ImageSpec(4, 3, 3, "float")
    spec.attribute("chromaticities", oiio.TypeDesc("float[8]"), exr_chromaticities("acescg"))
    exr = tmp_path / "albedo_acescg.exr"
    buffer = oiio.ImageBuf(spec)
    buffer.set_pixels(oiio.ROI(), ap1.astype(np.float32))
    assert buffer.write(str(exr))
    # sRGB-encoded 8-bit PNG
    codes = np.random.default_rng(3).integers(0, 256, (3, 4, 3))
    png = tmp_path / "albedo.png"
    buffer = oiio.ImageBuf(oiio.ImageSpec(4, 3, 3, "uint8"))
    buffer.set_pixels(oiio.ROI(), (codes / 255.0).astype(np.float32))
    assert buffer.write(str(png))
    for path, texels, rgb_space in (
        (exr, ap1.astype(np.float32).astype(np.float64), "acescg"),
        (png, srgb_decode(codes / 255.0), "srgb"),
    ):
        source = open_texture(path)
        assert source.rgb_space == rgb_space
        target = Target(
            get_illuminant("FL2"), get_space("sharp"), tmp_path / f"{path.stem}.out.exr"
        )
        convert_texture(source, [target], FLOAT)
        listing = tmp_path / f"{path.stem}.json"
        listing.write_text(
            json.dumps(
                {
                    "encoding": "linear",
                    "space": rgb_space,
                    "materials": [
                        {"name": f"t{i}", "rgb": list(v)}
                        for i, v in enumerate(texels.reshape(-1, 3))
                    ],
                }
            )
        )
        palette = compute_palette(gather_materials([str(listing)]), "FL2", "sharp")
        np.testing.assert_allclose(_read(target.path)[1].reshape(-1, 3), palette.rgb, atol=2e-6)


def test_rgb_space_unknown_is_an_error(tmp_path):
    spec = oiio.ImageSpec(2, 2, 3, "float")
    exr = tmp_path / "plain.exr"
    buffer = oiio.ImageBuf(spec)
    assert buffer.write(str(exr))
    from sharprgb.errors import InputError

    with pytest.raises(InputError, match="unknown color space"):
        open_texture(exr)
    assert open_texture(exr, rgb_space="srgb-texture").details["encoded"]


def test_metal_map_texels_are_the_palette_metals(tmp_path):
    """Gold, silver, copper stripes at 5 nm against the palettes' metals (1 nm Fresnel)."""
    from sharprgb.texture.samples import metal_map

    wl = np.arange(380.0, 731.0, 5.0)
    path = write_spectral_exr(tmp_path / "metals.exr", metal_map(wl, width=6, height=1), wl)
    target = Target(get_illuminant("FL2"), get_space("sharp"), tmp_path / "m.exr")
    convert_texture(open_texture(path), [target], FLOAT)
    texels = _read(target.path)[1][0, ::2]
    palette = compute_palette(gather_materials(["gold", "silver", "copper"]), "FL2", "sharp")
    # the texture samples the Fresnel curve every 5 nm and interpolates (Sprague): close, not equal
    np.testing.assert_allclose(texels, palette.rgb, atol=3e-3)
    assert texels[0, 0] > texels[0, 2] and texels[2, 0] > texels[2, 2]  # gold and copper warm
