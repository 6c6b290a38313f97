"""The report: EXRs with chromaticities, OCIO-displayed previews, figures, tables, the CLI."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import PyOpenColorIO as OCIO
import pytest

from sharprgb import cli
from sharprgb.errors import SharpRGBError
from sharprgb.render.report import (
    DISPLAY,
    XYZ_CHROMATICITIES,
    DisplayPipeline,
    ReportWriter,
    chromaticities,
    find_ocio_config,
)
from sharprgb.render.scene import load_scene
from sharprgb.render.validate import run_validation
from sharprgb.spaces import get_space

WARD = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"
PROJECT_CONFIG = Path(__file__).parents[1] / "ocio" / "config.ocio"
SPACES = ["xyz", "srgb", "sharp", "acescg", "rec2020"]


def _matrix16(matrix: np.ndarray) -> list[float]:
    full = np.eye(4)
    full[:3, :3] = matrix
    return [float(v) for v in full.reshape(-1)]


def minimal_config() -> OCIO.Config:
    """A stand-in for the project config: the rendering spaces and an sRGB display view.

    Reference space CIE XYZ-D65; each space by its matrix from sharprgb.spaces; the display
    view encodes linear Rec.709 with the sRGB curve.
    """
    config = OCIO.Config()
    config.setMajorVersion(2)
    config.setMinorVersion(1)
    config.addColorSpace(OCIO.ColorSpace(name="CIE XYZ-D65",
                                         referenceSpace=OCIO.REFERENCE_SPACE_SCENE))
    for key in SPACES[1:]:
        space = get_space(key)
        color_space = OCIO.ColorSpace(name=space.ocio_name,
                                      referenceSpace=OCIO.REFERENCE_SPACE_SCENE)
        color_space.setTransform(OCIO.MatrixTransform(_matrix16(space.matrix_to_XYZ_D65)),
                                 OCIO.COLORSPACE_DIR_TO_REFERENCE)
        config.addColorSpace(color_space)
    encoded = OCIO.ColorSpace(name="sRGB encoded", referenceSpace=OCIO.REFERENCE_SPACE_SCENE)
    encoded.setTransform(OCIO.GroupTransform([
        OCIO.MatrixTransform(_matrix16(get_space("srgb").matrix_from_XYZ_D65)),
        OCIO.ExponentWithLinearTransform(gamma=[2.4] * 3 + [1.0], offset=[0.055] * 3 + [0.0],
                                         direction=OCIO.TRANSFORM_DIR_INVERSE),
    ]), OCIO.COLORSPACE_DIR_FROM_REFERENCE)
    config.addColorSpace(encoded)
    config.addDisplayView(DISPLAY, "Standard", "sRGB encoded")
    config.setRole(OCIO.ROLE_SCENE_LINEAR, "Linear Sharp RGB")
    config.setRole(OCIO.ROLE_DEFAULT, "CIE XYZ-D65")
    config.validate()
    return config


def srgb_encode(linear: np.ndarray) -> np.ndarray:
    linear = np.clip(linear, 0, None)
    return np.where(linear <= 0.0031308, 12.92 * linear, 1.055 * linear ** (1 / 2.4) - 0.055)


@pytest.fixture(scope="module")
def scene(tmp_path_factory):
    path = tmp_path_factory.mktemp("scene") / "coarse.toml"
    path.write_text(WARD.read_text().replace("subdivisions = 5", "subdivisions = 3"))
    return path


@pytest.fixture(scope="module")
def report(tmp_path_factory, scene):
    out = tmp_path_factory.mktemp("validation")
    writer = ReportWriter(out, DisplayPipeline(minimal_config()))
    result = run_validation(load_scene(scene), resolution=32, bands=69, image_sink=writer)
    paths = writer.finish(result)
    return out, result, paths


def read(path: Path) -> tuple[np.ndarray, oiio.ImageSpec]:
    buffer = oiio.ImageBuf(str(path))
    assert not buffer.has_error, buffer.geterror()
    return buffer.get_pixels(oiio.FLOAT), buffer.spec()


def test_every_output_is_written(report):
    out, result, paths = report
    document = json.loads((out / "results.json").read_text())
    assert document["scene"] == "ward2002" and document["bands"] == 69
    assert len(document["rows"]) == 40
    for name in ("table", "html", "chart", "gamut", "de94_both", "de2000_tungsten"):
        assert paths[name].is_file() and paths[name].stat().st_size > 1000, name
    images = sorted(p.name for p in (out / "images").iterdir())
    # 40 renders and 5 references (naive and groups both: combined white; both: A and FL2).
    assert len([n for n in images if n.endswith(".exr")]) == 45
    assert len([n for n in images if n.endswith(".png")]) == 45
    assert "reference_both_combined-white.exr" in images
    assert not [n for n in images if n.startswith(".")]
    table = (out / "table.md").read_text()
    assert "| fluorescent | naive |" in table and "(10.4 / 45.9)" in table
    assert "| both | prefiltered, FL2 dominant |" in table and "(4.8 / 55.1)" in table
    html = (out / "index.html").read_text()
    assert "images/both_prefiltered_A_sharp.png" in html and "figures/errors.png" in html


@pytest.mark.parametrize("space", SPACES)
def test_exr_carries_its_space_and_the_png_is_the_ocio_view(report, space):
    out, result, _ = report
    pixels, spec = read(out / "images" / f"tungsten_prefiltered_{space}.exr")
    assert spec.width == spec.height == 32 and spec.format == oiio.HALF
    recorded = spec.getattribute("chromaticities")
    np.testing.assert_allclose(recorded, chromaticities(space), atol=1e-7)
    if space == "xyz":
        assert tuple(chromaticities(space)) == XYZ_CHROMATICITIES
    else:
        expected = [*get_space(space).primaries.reshape(-1), *get_space(space).white_xy]
        np.testing.assert_allclose(recorded, expected, atol=1e-7)
    # The preview is the sRGB encoding of the EXR's colors (independent of OCIO), to 8 bits.
    preview, png = read(out / "images" / f"tungsten_prefiltered_{space}.png")
    assert png.format == oiio.UINT8
    linear = get_space("srgb").from_XYZ(get_space(space).to_XYZ(pixels))
    np.testing.assert_allclose(preview, np.clip(srgb_encode(linear), 0, 1), atol=1.01 / 255)


def test_renders_of_one_lighting_share_the_exposure(report):
    out, result, _ = report
    # Prefiltered Sharp under tungsten is exact off the gold: its EXR, taken to XYZ, equals
    # the reference EXR (same exposure Y_n) to half-float precision there.
    render, _ = read(out / "images" / "tungsten_prefiltered_sharp.exr")
    reference, _ = read(out / "images" / "reference_tungsten_A-white.exr")
    xyz = get_space("sharp").to_XYZ(render)
    bright = reference[..., 1] > 0.05
    ratio = xyz[bright] / reference[bright]
    assert np.median(np.abs(ratio - 1)) < 1e-3
    assert 0.5 < np.percentile(reference[..., 1], 99) < 1.01


def test_project_config_has_what_the_previews_need():
    if not PROJECT_CONFIG.is_file():
        pytest.skip("ocio/config.ocio not generated yet")
    display = DisplayPipeline(PROJECT_CONFIG)
    for space in SPACES:
        image = np.full((2, 2, 3), 0.18, dtype=np.float32)
        out = display.to_display(image, get_space(space).ocio_name)
        assert np.all(np.isfinite(out))


def test_missing_config_is_a_clear_error(tmp_path, monkeypatch):
    monkeypatch.setenv("OCIO", str(tmp_path / "none.ocio"))
    with pytest.raises(Exception, match="OCIO config not found"):
        find_ocio_config(tmp_path / "none.ocio")


def test_cli_runs_and_reports_user_errors(tmp_path, scene, capsys):
    config = tmp_path / "config.ocio"
    config.write_text(minimal_config().serialize())
    out = tmp_path / "out"
    status = cli.main(["validate", "--scene", str(scene), "--resolution", "16", "--bands", "20",
                       "--spaces", "sharp,srgb", "--out", str(out), "--ocio", str(config),
                       "--quiet"])
    assert status == 0
    assert len(json.loads((out / "results.json").read_text())["rows"]) == 16
    capsys.readouterr()
    bad = tmp_path / "bad.toml"
    bad.write_text(scene.read_text().replace("lumens = 1000.0", "lumens = 0", 1))
    status = cli.main(["validate", "--scene", str(bad), "--out", str(out), "--ocio", str(config)])
    error = capsys.readouterr().err.strip().splitlines()
    assert status == 2 and len(error) == 1
    assert error[0].startswith("sharprgb: error: ") and "positive luminous power" in error[0]
    status = cli.main(["validate", "--scene", "ward2020", "--ocio", str(config)])
    assert status == 2
    assert 'unknown scene "ward2020"' in capsys.readouterr().err


def test_a_failed_image_write_stops_the_report(tmp_path, scene, monkeypatch):
    # Images are written on a worker thread; its error surfaces at a later image or at
    # finish(), before results.json, and what was written stays whole (atomic files only).
    import sharprgb.render.report as report_module

    written = []

    def failing_png(path, pixels):
        if len(written) == 2:
            raise SharpRGBError(f"cannot write {path}: disk full")
        written.append(path)

    monkeypatch.setattr(report_module, "write_png", failing_png)
    writer = ReportWriter(tmp_path / "out", DisplayPipeline(minimal_config()))
    with pytest.raises(SharpRGBError, match="disk full"):
        result = run_validation(load_scene(scene), resolution=16, bands=20, spaces=["sharp"],
                                image_sink=writer)
        writer.finish(result)
    assert not (tmp_path / "out" / "results.json").exists()
    assert not [p for p in (tmp_path / "out" / "images").iterdir() if p.name.startswith(".")]
