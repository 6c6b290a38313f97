"""``sharprgb convert``: pixels against colour-science, channels kept, chromaticities, errors."""

from __future__ import annotations

from pathlib import Path

import colour
import numpy as np
import OpenImageIO as oiio
import PyOpenColorIO as ocio
import pytest

from sharprgb.cli import main
from sharprgb.colorimetry import white_XYZ
from sharprgb.errors import InputError, SharpRGBError, UnknownNameError
from sharprgb.ocio.convert import (
    apply_processor,
    convert_image,
    cpu_processor,
    default_config,
)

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
    with pytest.raises(ValueError, match="float16"):
        apply_processor(cpu, pixels.astype(np.float16))  # a float32 processor


def write_half(path: Path, pixels: np.ndarray, names: tuple[str, ...], alpha: int) -> Path:
    height, width, channels = pixels.shape
    spec = oiio.ImageSpec(width, height, channels, "half")
    spec.channelnames, spec.alpha_channel = names, alpha
    spec.attribute("compression", "zip")
    out = oiio.ImageOutput.create(str(path))
    assert out.open(str(path), spec) and out.write_image(pixels.astype(np.float16))
    out.close()
    return path


@pytest.mark.parametrize("names, alpha", [(("R", "G", "B", "A"), 3), (("R", "G", "B"), -1),
                                          (("A", "B", "G", "R", "Z"), 0)])
@pytest.mark.parametrize("conversion", [
    {"source": "ACEScg", "target": "sRGB Encoded Rec.709 (sRGB)"},
    {"source": "Linear Sharp RGB", "display": "sRGB - Display",
     "view": "ACES 1.0 - SDR Video", "looks": ("A to D65",)},
])
def test_half_images_equal_float_processing_rounded_to_half(
    tmp_path: Path, names, alpha, conversion
) -> None:
    """Half files go through OCIO in half; the result must be float32 processing, rounded."""
    rng = np.random.default_rng(5)
    pixels = rng.uniform(-0.05, 6.0, (37, 29, len(names))).astype(np.float16)
    pixels[..., alpha] = rng.uniform(0, 1, (37, 29)) if alpha >= 0 else pixels[..., alpha]
    source = write_half(tmp_path / "half.exr", pixels, names, alpha)
    stored, pixels = read(source)  # OpenEXR may store the channels in its own order
    names = stored.channelnames
    convert_image(source, tmp_path / "out.exr", **conversion)
    spec, out = read(tmp_path / "out.exr")
    assert spec.format == oiio.TypeHalf and spec.channelnames == names
    # Independent route: the same processor on float32 pixels, then rounded to half.
    config = default_config()
    if "display" in conversion:
        processor = config.getProcessor(ocio.GroupTransform([
            ocio.LookTransform(conversion["source"], conversion["source"], "A to D65"),
            ocio.DisplayViewTransform(conversion["source"], conversion["display"],
                                      conversion["view"]),
        ]))
    else:
        processor = config.getProcessor(conversion["source"], conversion["target"])
    rgb = [names.index(c) for c in "RGB"]
    expected = np.ascontiguousarray(pixels[..., rgb].astype(np.float32))
    apply_processor(cpu_processor(processor), expected)
    np.testing.assert_array_equal(out[..., rgb], expected.astype(np.float16).astype(np.float32))
    others = [i for i in range(len(names)) if i not in rgb]
    np.testing.assert_array_equal(out[..., others], pixels[..., others])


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


REPO = Path(__file__).resolve().parents[1]


def _xy(XYZ: np.ndarray) -> np.ndarray:
    return XYZ[..., :2] / XYZ.sum(axis=-1, keepdims=True)


def _expected_chromaticities() -> dict[str, tuple[float, ...]]:
    """Independent values: sharprgb.spaces / colour-science, for every space the config has."""
    from sharprgb.ocio import definitions as d
    from sharprgb.ocio.adaptation import standard_adaptations
    from sharprgb.spaces import COLOR_SPACES

    def of(key: str) -> tuple[float, ...]:
        space = COLOR_SPACES[key]
        return (*np.ravel(space.primaries), *space.white_xy)

    # CIE XYZ as RGB: the EXR convention, (1, 1, 1) is equal-energy white.
    xyz = (1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1 / 3, 1 / 3)
    # Sharp with E white: colour's CAT_SHARP, unadapted; (1, 1, 1) is what its inverse gives.
    sharp_e_inverse = np.linalg.inv(colour.adaptation.CAT_SHARP)
    sharp_e = (*_xy(sharp_e_inverse.T).ravel(), *_xy(sharp_e_inverse @ np.ones(3)))

    def aces(space: colour.RGB_Colourspace) -> tuple[float, ...]:
        # ACES files carry the standard, unadapted primaries and the ACES white.
        return (*np.ravel(space.primaries), *space.whitepoint)

    special = {"xyz": xyz, "sharp-e": sharp_e,
               "aces2065-1": aces(colour.models.RGB_COLOURSPACE_ACES2065_1),
               "acescg": aces(colour.models.RGB_COLOURSPACE_ACESCG)}
    table = {d.DISPLAY_REFERENCE.name: xyz}
    for definition in d.SCENE_SPACES:
        if definition.space is not None:
            table[definition.ocio_name] = special.get(definition.space) or of(definition.space)
    for display in d.DISPLAYS:
        table[display.name] = of(display.space)
        for view in d.display_views(display):
            table[f"{display.name} ({view})"] = of(display.space)  # baked output spaces
            table[f"{display.name} / {view}"] = of(display.space)
    sharp_inverse = np.linalg.inv(SHARP)
    for adaptation in standard_adaptations():
        # Von Kries gains 1 / (Sharp RGB of the scene white), then Sharp -> XYZ: (1, 1, 1)
        # lands on this white; the primaries stay Sharp's.
        gains = 1 / (SHARP @ white_XYZ(adaptation.illuminant.name))
        table[adaptation.color_space_name] = (*of("sharp")[:6],
                                              *_xy(sharp_inverse @ gains))
    return table


@pytest.mark.parametrize("config", ["built", "file"])
def test_chromaticities_are_measured_from_the_config(config) -> None:
    from sharprgb.ocio.convert import chromaticities_for, load_config

    config = default_config() if config == "built" else load_config(REPO / "ocio/config.ocio")
    expected = _expected_chromaticities()
    assert len(expected) > 40
    for name, values in expected.items():
        got = chromaticities_for(config, name)
        assert got is not None, name
        np.testing.assert_allclose(got, values, atol=1e-6, rtol=0, err_msg=name)
    # A per-channel curve cancels: log and encoded spaces carry their linear twin's values.
    for curve, linear in (("ACEScct", "ACEScg"), ("Sharp Log", "Linear Sharp RGB"),
                          ("sRGB Encoded Rec.709 (sRGB)", "Linear Rec.709 (sRGB)")):
        np.testing.assert_allclose(chromaticities_for(config, curve),
                                   chromaticities_for(config, linear), atol=1e-6)
    assert chromaticities_for(config, "Raw") is None
    assert chromaticities_for(config, "sRGB - Display / Raw") is None


def test_chromaticities_of_other_configs() -> None:
    import PyOpenColorIO as ocio

    from sharprgb.ocio.convert import chromaticities_for

    builtin = ocio.Config.CreateFromFile("ocio://cg-config-latest")
    srgb = colour.models.RGB_COLOURSPACE_sRGB
    np.testing.assert_allclose(chromaticities_for(builtin, "Linear Rec.709 (sRGB)"),
                               (*srgb.primaries.ravel(), *srgb.whitepoint), atol=1e-6)
    # A tone-mapping default view transform links scene and display: nothing to measure.
    toned = ocio.Config.CreateFromFile(str(REPO / "ocio/config.ocio"))
    toned.setDefaultViewTransformName("ACES 1.0 - SDR Video")
    assert chromaticities_for(toned, "Linear Sharp RGB") is None
    assert chromaticities_for(toned, "sRGB - Display") is not None  # display to display
    # A tone map mixes channels: the primaries depend on the level, so none are claimed.
    mixed = ocio.Config.CreateFromFile(str(REPO / "ocio/config.ocio"))
    space = ocio.ColorSpace(ocio.REFERENCE_SPACE_SCENE, "Tone-mapped XYZ")
    space.setTransform(ocio.BuiltinTransform("ACES-OUTPUT - ACES2065-1_to_CIE-XYZ-D65 - "
                                             "SDR-VIDEO_1.0"), ocio.COLORSPACE_DIR_FROM_REFERENCE)
    mixed.addColorSpace(space)
    assert chromaticities_for(mixed, "Tone-mapped XYZ") is None
    # No cie_xyz_d65_interchange role: no XYZ to measure against.
    bare = ocio.Config.CreateFromFile(str(REPO / "ocio/config.ocio"))
    bare.setRole(ocio.ROLE_INTERCHANGE_DISPLAY, "")
    assert chromaticities_for(bare, "Linear Sharp RGB") is None


def test_help_lists_every_command_and_convert_skips_colour(tmp_path: Path, image) -> None:
    import subprocess
    import sys

    from sharprgb.cli import COMMANDS

    top = subprocess.run([sys.executable, "-m", "sharprgb", "--help"], capture_output=True,
                         text=True, check=True).stdout
    listed = top.split("positional arguments:")[1]
    assert all(f"\n    {name}" in listed for name in COMMANDS)
    assert "--to SPACE" in subprocess.run(
        [sys.executable, "-m", "sharprgb", "convert", "--help"], capture_output=True, text=True,
        check=True).stdout
    # Converting imports neither colour-science nor matplotlib (start-up time).
    source, _ = image
    code = (
        "import sys\nfrom sharprgb.cli import main\n"
        f"status = main(['convert', {str(source)!r}, {str(tmp_path / 'o.exr')!r}, '--from',"
        f" 'ACEScg', '--to', 'Linear Sharp RGB', '--config', {str(REPO / 'ocio/config.ocio')!r}])"
        "\nprint(status, sorted(m for m in sys.modules if m.split('.')[0] in"
        " ('colour', 'matplotlib', 'scipy') or m in ('sharprgb.spaces', 'sharprgb.colorimetry',"
        " 'sharprgb.illuminants')))"
    )
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                            check=True)
    assert result.stdout.strip().endswith("0 []"), result.stdout
    _, out = read(tmp_path / "o.exr")
    assert out.shape == (48, 40, 5)
