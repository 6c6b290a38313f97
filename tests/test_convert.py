"""``sharprgb convert``: pixels against colour-science, channels kept, chromaticities, errors."""

from __future__ import annotations

from pathlib import Path

import colour
import numpy as np
import OpenImageIO as oiio
import pytest

from sharprgb.cli import main
from sharprgb.colorimetry import white_XYZ
from sharprgb.errors import InputError, SharpRGBError, UnknownNameError
from sharprgb.ocio.convert import apply_processor, convert_image, default_config

XYZ_D65 = colour.xy_to_XYZ(colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"])
SHARP = np.diag(1 / (colour.adaptation.CAT_SHARP @ XYZ_D65)) @ colour.adaptation.CAT_SHARP


def write_exr(path: Path, pixels: np.ndarray, names: tuple[str, ...], fmt: str = "float",
              alpha: int = -1) -> Path:
    height, width, channels = pixels.shape
    spec = oiio.ImageSpec(width, height, channels, fmt)
    spec.channelnames = names
    spec.alpha_channel = alpha
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec) and out.write_image(pixels.astype(np.float32))
    out.close()
    return path


def read(path: Path) -> tuple[oiio.ImageSpec, np.ndarray]:
    image = oiio.ImageInput.open(str(path))
    spec = oiio.ImageSpec(image.spec())
    pixels = image.read_image(0, 0, 0, spec.nchannels, oiio.FLOAT)
    image.close()
    return spec, pixels


def acescg_to_sharp(rgb: np.ndarray) -> np.ndarray:
    """Independent: colour's ACEScg → XYZ (Bradford to D65) → D65-normalised CAT_SHARP."""
    space = colour.models.RGB_COLOURSPACE_ACESCG
    XYZ = colour.RGB_to_XYZ(rgb, space, illuminant=colour.XYZ_to_xy(XYZ_D65),
                            chromatic_adaptation_transform="Bradford")
    return XYZ @ SHARP.T


@pytest.fixture
def image(tmp_path: Path) -> tuple[Path, np.ndarray]:
    rng = np.random.default_rng(11)
    pixels = rng.uniform(0.0, 2.0, (48, 40, 5)).astype(np.float32)
    pixels[..., 3] = rng.uniform(0.2, 1.0, (48, 40))
    return write_exr(tmp_path / "in.exr", pixels, ("R", "G", "B", "A", "Z"), alpha=3), pixels


def test_acescg_to_sharp_matches_colour_and_keeps_channels(tmp_path: Path, image) -> None:
    source, pixels = image
    done = convert_image(source, tmp_path / "out.exr", "ACEScg", "Linear Sharp RGB")
    spec, out = read(tmp_path / "out.exr")
    np.testing.assert_allclose(out[..., :3], acescg_to_sharp(pixels[..., :3]), atol=2e-6,
                               rtol=1e-6)
    np.testing.assert_array_equal(out[..., 3:], pixels[..., 3:])  # alpha and depth untouched
    assert spec.channelnames == ("R", "G", "B", "A", "Z") and done.channels == (("R", "G", "B"),)
    # EXR chromaticities: the primaries are the columns of the inverse Sharp matrix.
    columns = np.linalg.inv(colour.adaptation.CAT_SHARP).T
    primaries = columns[:, :2] / columns.sum(axis=1, keepdims=True)
    expected = (*primaries.ravel(), 0.3127, 0.3290)
    np.testing.assert_allclose(spec.getattribute("chromaticities"), expected, atol=1e-6)
    assert done.target == "Linear Sharp RGB" and done.source == "ACEScg"


def test_display_view_output_is_encoded_display_rgb(tmp_path: Path, image) -> None:
    source, pixels = image
    done = convert_image(source, tmp_path / "display.exr", "ACEScg", display="sRGB - Display",
                         view="Un-tone-mapped", unpremultiply=True)
    _, out = read(tmp_path / "display.exr")
    convert_image(source, tmp_path / "straight.exr", "ACEScg", display="sRGB - Display")
    _, straight = read(tmp_path / "straight.exr")
    XYZ = colour.RGB_to_XYZ(pixels[..., :3], colour.models.RGB_COLOURSPACE_ACESCG,
                            illuminant=colour.XYZ_to_xy(XYZ_D65),
                            chromatic_adaptation_transform="Bradford")
    srgb = colour.models.RGB_COLOURSPACE_sRGB.copy()
    srgb.use_derived_transformation_matrices(True)
    linear = colour.XYZ_to_RGB(XYZ, srgb, illuminant=colour.XYZ_to_xy(XYZ_D65))
    # With unpremultiply the curve acts on color / alpha; without, on the color as stored.
    alpha = pixels[..., 3:4]
    inside = np.all(linear > 0, axis=-1)
    expected = colour.cctf_encoding(linear / alpha, "sRGB") * alpha
    np.testing.assert_allclose(out[..., :3][inside], expected[inside], atol=5e-4)
    expected = colour.cctf_encoding(linear, "sRGB")
    np.testing.assert_allclose(straight[..., :3][inside], expected[inside], atol=5e-4)
    assert done.chromaticities[:6] == (0.64, 0.33, 0.3, 0.6, 0.15, 0.06)
    assert done.target == "sRGB - Display / Un-tone-mapped"


def test_look_balances_the_illuminant_white(tmp_path: Path) -> None:
    white = (SHARP @ white_XYZ("FL2")).astype(np.float32)
    source = write_exr(tmp_path / "fl2.exr", np.broadcast_to(white, (4, 4, 3)).copy(),
                       ("R", "G", "B"))
    done = convert_image(source, tmp_path / "balanced.exr", "Linear Sharp RGB",
                         "Linear Sharp RGB", looks=["FL2 to D65"])
    np.testing.assert_allclose(read(tmp_path / "balanced.exr")[1], 1.0, atol=1e-6)
    assert done.looks == ("FL2 to D65",)
    # The adapted input space does the same as a color space conversion.
    convert_image(source, tmp_path / "as_space.exr",
                  "Linear Sharp RGB (FL2 scene white, adapted to D65)", "Linear Sharp RGB")
    np.testing.assert_allclose(read(tmp_path / "as_space.exr")[1], 1.0, atol=1e-6)


def test_source_defaults_to_the_file_rules(tmp_path: Path, image) -> None:
    source, pixels = image
    done = convert_image(source, tmp_path / "out.exr", target="ACES2065-1")
    assert done.source == "Linear Sharp RGB"


def test_png_output_keeps_rgba_and_reports_dropped(tmp_path: Path, image) -> None:
    source, _ = image
    done = convert_image(source, tmp_path / "preview.png", "ACEScg", display="sRGB - Display")
    spec, _ = read(tmp_path / "preview.png")
    assert spec.channelnames == ("R", "G", "B", "A") and done.dropped == ("Z",)


def test_threads_do_not_change_results() -> None:
    config = default_config()
    cpu = config.getProcessor(
        "ACEScg", "sRGB Encoded Rec.709 (sRGB)").getDefaultCPUProcessor()
    pixels = np.random.default_rng(2).uniform(0, 1, (301, 97, 3)).astype(np.float32)
    one = apply_processor(cpu, pixels.copy(), threads=1)
    many = apply_processor(cpu, pixels.copy(), threads=3)
    np.testing.assert_array_equal(one, many)
    with pytest.raises(ValueError):
        apply_processor(cpu, pixels.astype(np.float64))


@pytest.mark.parametrize("kwargs, kind, closest", [
    ({"source": "ACEScgg", "target": "Linear Sharp RGB"}, "color space", "ACEScg"),
    ({"source": "ACEScg", "target": "Linear Sharp"}, "color space", "Linear Sharp RGB"),
    ({"source": "ACEScg", "display": "sRGB"}, "display", "sRGB - Display"),
    ({"source": "ACEScg", "display": "sRGB - Display", "view": "ACES"}, "view",
     "ACES 1.0 - SDR Video"),
    ({"source": "ACEScg", "target": "ACEScg", "looks": ["FL2 to D6"]}, "look", "FL2 to D65"),
])
def test_unknown_names_suggest_the_closest(tmp_path: Path, image, kwargs, kind, closest) -> None:
    source, _ = image
    with pytest.raises(UnknownNameError) as caught:
        convert_image(source, tmp_path / "out.exr", **kwargs)
    assert caught.value.kind == kind and closest in caught.value.closest
    assert not (tmp_path / "out.exr").exists()


def test_bad_images_write_nothing(tmp_path: Path) -> None:
    junk = tmp_path / "junk.exr"
    junk.write_text("not an image")
    grey = write_exr(tmp_path / "grey.exr", np.ones((4, 4, 1)), ("Y",))
    for path, message in ((tmp_path / "missing.exr", "not found"),
                          (junk, "cannot read"), (grey, "no R, G and B")):
        with pytest.raises(InputError, match=message):
            convert_image(path, tmp_path / "out.exr", "ACEScg", "Linear Sharp RGB")
    with pytest.raises(SharpRGBError, match="either"):
        convert_image(grey, tmp_path / "out.exr", "ACEScg")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["grey.exr", "junk.exr"]


def test_convert_command(tmp_path: Path, image, capsys) -> None:
    source, _ = image
    output = tmp_path / "out.exr"
    assert main(["convert", str(source), str(output), "--from", "ACEScg",
                 "--to", "Linear Sharp RGB"]) == 0
    assert "ACEScg -> Linear Sharp RGB" in capsys.readouterr().out and output.is_file()
    assert main(["convert", str(source), str(output), "--from", "ACEScgg",
                 "--to", "Linear Sharp RGB"]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("sharprgb: error: unknown color space") and "\n" not in error
    assert main(["convert", str(tmp_path / "nope.exr"), str(tmp_path / "x.exr"),
                 "--to", "ACEScg"]) == 2
    assert "image not found" in capsys.readouterr().err
    assert main(["convert", str(source), str(output), "--to", "ACEScg", "--view", "Raw"]) == 2
