"""The Jakob 2019 texture LUTs (luts/textures/): current, pure CLF v3, and as close as stated.

The dense measurement is done by ``sharprgb texture luts`` (luts/textures/manifest.json);
here a few committed nodes are regenerated, the files are re-measured on fresh texels against
a path computed with colour-science alone, and parsed as CLF v3.
"""

from __future__ import annotations

import hashlib
import json
import xml.etree.ElementTree as ElementTree
from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio
import pytest
from colour.recovery.jakob2019 import SPECTRAL_SHAPE_JAKOB2019, handle_spectral_arguments

from sharprgb.cli import main
from sharprgb.illuminants import get_illuminant
from sharprgb.spaces import get_space
from sharprgb.texture.jakob2019 import (
    jakob2019_coefficients,
    jakob2019_prefilter,
    jakob2019_reflectances,
)
from sharprgb.texture.jakob_luts import (
    DEFAULT_ILLUMINANTS,
    LUT_INPUTS,
    REACHED_DELTA_E76,
    LutInput,
    build_texture_luts,
    clf_text,
)
from test_luts import CLF_V3_ELEMENTS

REPO = Path(__file__).resolve().parents[1]
FOLDER = REPO / "luts" / "textures"
D65 = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]


@pytest.fixture(scope="module")
def manifest() -> dict:
    return json.loads((FOLDER / "manifest.json").read_text())


def _evaluate(path: Path, texels: np.ndarray) -> np.ndarray:
    transform = ocio.FileTransform(str(path), interpolation=ocio.INTERP_BEST)
    cpu = ocio.Config.CreateRaw().getProcessor(transform).getDefaultCPUProcessor()
    values = np.ascontiguousarray(texels, dtype=np.float32)
    cpu.applyRGB(values)
    return values.astype(np.float64)


def _input(row: dict) -> LutInput:
    return next(i for i in LUT_INPUTS.values() if i.name == row["input"])


def _array(path: Path) -> tuple[int, np.ndarray]:
    root = ElementTree.parse(path).getroot()
    array = root.find("LUT3D/Array")
    size = int(array.get("dim").split()[0])
    return size, np.array(array.text.split(), dtype=np.float64).reshape(-1, 3)


def test_manifest_lists_every_file_with_its_hash(manifest: dict) -> None:
    files = {row["file"] for row in manifest["files"]}
    assert files == {p.name for p in FOLDER.glob("*.clf")}
    assert len(files) == len(DEFAULT_ILLUMINANTS) * len(LUT_INPUTS)
    for row in manifest["files"]:
        assert hashlib.sha256((FOLDER / row["file"]).read_bytes()).hexdigest() == row["sha256"]
        assert row["file_vs_bake_max_abs"] <= 1e-4
    readme = (FOLDER / "README.md").read_text()
    assert all(f"`{row['file']}`" in readme for row in manifest["files"])


def test_committed_nodes_regenerate(manifest: dict) -> None:
    """A sample of committed nodes equals a fresh solve + prefilter, up to float32 rounding."""
    rng = np.random.default_rng(7)
    for row in manifest["files"][::3]:
        size, table = _array(FOLDER / row["file"])
        assert size == manifest["size"]
        index = rng.choice(size**3, 40, replace=False)
        ijk = np.stack(np.unravel_index(index, (size,) * 3), -1) / (size - 1)  # blue fastest
        linear = colour.cctf_decoding(ijk, "sRGB")
        fresh = jakob2019_prefilter(linear, row["illuminant"], _input(row).rgb_space)
        np.testing.assert_allclose(table[index], fresh, atol=2e-6, rtol=1e-6)


def _colour_only_path(linear_srgb: np.ndarray, illuminant: str) -> np.ndarray:
    """XYZ at D65 via colour-science alone: its optimiser, sd_Jakob2019, sd_to_XYZ, von Kries."""
    shape = colour.SpectralShape(360, 830, 1)  # the reflectance brought up to the lamp's grid
    lamp = colour.SDS_ILLUMINANTS[illuminant]
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].copy().align(shape)
    white = colour.sd_to_XYZ(colour.sd_ones(shape), cmfs, lamp, method="Integration") / 100
    out = []
    for rgb in linear_srgb:
        XYZ = colour.RGB_to_XYZ(rgb, "sRGB", apply_cctf_decoding=False)
        coefficients, _ = colour.recovery.find_coefficients_Jakob2019(XYZ)
        sd = colour.recovery.sd_Jakob2019(coefficients, shape)
        XYZ_m = colour.sd_to_XYZ(sd, cmfs, lamp, method="Integration") / 100
        out.append(colour.adaptation.chromatic_adaptation_VonKries(
            XYZ_m, white / white[1], colour.xy_to_XYZ(D65), transform="Sharp"))
    return np.array(out)


@pytest.mark.parametrize("illuminant", ["FL2", "A"])
def test_clf_equals_the_direct_jakob_path(manifest: dict, illuminant: str) -> None:
    """Fresh random texels through the OCIO-read CLF against colour-science's own path."""
    linear = np.random.default_rng(12 + len(illuminant)).uniform(0.02, 0.95, (3, 3))
    expected = _colour_only_path(linear, illuminant)
    sharp = get_space("sharp")
    for lut_input in LUT_INPUTS.values():
        row = next(r for r in manifest["files"]
                   if r["illuminant"] == illuminant and r["input"] == lut_input.name)
        texels = colour.cctf_encoding(linear, "sRGB") if lut_input.encoded else linear
        if lut_input.rgb_space == "acescg":  # the same colors, by colour's own conversion
            texels = colour.RGB_to_RGB(linear, "sRGB", "ACEScg",
                                       chromatic_adaptation_transform="Bradford")
        got = sharp.to_XYZ(_evaluate(FOLDER / row["file"], texels))
        delta_E = colour.delta_E(colour.XYZ_to_Lab(got, D65), colour.XYZ_to_Lab(expected, D65),
                                 method="CIE 2000")
        # colour's optimiser stops at ΔE76 0.023; the LUT's stated worst sits on top of that
        # (in-gamut colors: for ACEScg, the error stated for its in-gamut texels)
        stated = row.get("lut_vs_direct_reached", row["lut_vs_direct"])
        assert delta_E.max() < stated["delta_E2000"]["max"] + 0.05, delta_E


def test_solver_reaches_the_color_through_colours_model() -> None:
    """The vectorised solve's spectra have their colors: colour's sd_Jakob2019 and sd_to_XYZ."""
    rgb = np.random.default_rng(3).random((6, 3))
    coefficients, delta_E = jakob2019_coefficients(rgb)
    assert delta_E.max() < 1e-6
    cmfs, d65 = handle_spectral_arguments(None, None, shape_default=SPECTRAL_SHAPE_JAKOB2019)
    white_xy = colour.XYZ_to_xy(colour.sd_to_XYZ(d65, cmfs, method="Integration"))
    for value, c in zip(rgb, coefficients, strict=True):
        sd = colour.recovery.sd_Jakob2019(c, SPECTRAL_SHAPE_JAKOB2019)
        XYZ = colour.sd_to_XYZ(sd, cmfs, d65, method="Integration") / 100
        target = get_space("srgb").to_XYZ(value)
        error = np.linalg.norm(colour.XYZ_to_Lab(XYZ, white_xy)
                               - colour.XYZ_to_Lab(target, white_xy))
        assert error < 1e-4, error


def test_every_file_is_pure_clf_v3() -> None:
    for path in sorted(FOLDER.glob("*.clf")):
        root = ElementTree.parse(path).getroot()
        tags = {element.tag for element in root.iter()}
        assert tags <= CLF_V3_ELEMENTS, tags - CLF_V3_ELEMENTS
        assert root.get("compCLFversion") == "3"
        operators = [c.tag for c in root if c.tag not in ("Description", "Info",
                                                          "InputDescriptor", "OutputDescriptor")]
        linear = not path.name.startswith("srgb_texture")
        assert operators == (["Exponent", "LUT3D"] if linear else ["LUT3D"]), operators
        assert root.find("LUT3D").get("interpolation") == "tetrahedral"
        if linear:
            exponent = root.find("Exponent")
            assert exponent.get("style") == "monCurveRev"
            params = exponent.find("ExponentParams")
            assert (float(params.get("exponent")), float(params.get("offset"))) == (2.4, 0.055)
        for tag in ("Description", "InputDescriptor", "OutputDescriptor"):
            assert root.find(tag) is not None and root.find(tag).text.strip()


def test_grey_in_grey_out(manifest: dict) -> None:
    """Neutral texels come out neutral: the illuminant's own white maps to D65's."""
    levels = np.linspace(0.0, 1.0, 21)[:, None] * np.ones(3)
    for row in manifest["files"]:
        out = _evaluate(FOLDER / row["file"], levels)
        linear = levels if not _input(row).encoded else colour.cctf_decoding(levels, "sRGB")
        # measured ≤ 6.7e-5 off neutral: sRGB's D65 (0.3127, 0.3290) vs colour's D65 spectrum
        assert np.abs(out - out.mean(axis=1, keepdims=True)).max() < 2e-4, row["file"]
        np.testing.assert_allclose(out, linear, atol=1e-3)


def test_clf_text_round_trips_through_ocio(tmp_path: Path) -> None:
    """A small bake, written and read back by OCIO, gives the table at its nodes."""
    table = np.random.default_rng(5).random((5**3, 3))
    for lut_input in LUT_INPUTS.values():
        path = tmp_path / f"{lut_input.key}.clf"
        path.write_text(clf_text(table, 5, get_illuminant("A"), lut_input))
        axis = np.linspace(0, 1, 5)
        nodes = np.stack(np.meshgrid(axis, axis, axis, indexing="ij"), -1).reshape(-1, 3)
        texels = nodes if lut_input.encoded else colour.cctf_decoding(nodes, "sRGB")
        np.testing.assert_allclose(_evaluate(path, texels), table, atol=1e-4)


def test_build_writes_nothing_for_a_bad_illuminant(tmp_path: Path, capsys) -> None:
    out = tmp_path / "luts"
    assert main(["texture", "luts", "-i", "A", "-i", "NOT-A-LAMP", "--output", str(out)]) == 2
    assert len(capsys.readouterr().err.strip().splitlines()) == 1
    assert not out.exists() or not any(out.iterdir())
    assert main(["texture", "luts", "scan.exr", "--output", str(out)]) == 2


def test_small_build_without_measurement(tmp_path: Path) -> None:
    paths = build_texture_luts(tmp_path, ["FL11"], size=3, cache=False, measure=False)
    assert sorted(p.name for p in paths) == [
        "README.md", "acescg_jakob2019_fl11.clf", "lin_rec709_jakob2019_fl11.clf",
        "manifest.json", "srgb_texture_jakob2019_fl11.clf"]
    assert not list(tmp_path.glob(".*"))  # no temporary file left behind


def test_a_failed_check_replaces_nothing(tmp_path: Path, monkeypatch) -> None:
    import sharprgb.texture.jakob_luts as jakob_luts
    from sharprgb.errors import SharpRGBError

    (tmp_path / "manifest.json").write_text("{}")
    monkeypatch.setattr(jakob_luts, "FILE_TOLERANCE", -1.0)  # every file fails its read-back
    with pytest.raises(SharpRGBError, match="nothing was replaced"):
        build_texture_luts(tmp_path, ["A"], size=2, cache=False, measure=False)
    assert [p.name for p in tmp_path.iterdir()] == ["manifest.json"]
    assert (tmp_path / "manifest.json").read_text() == "{}"


def test_docs_table_is_the_readme_table() -> None:
    """docs/textures.md shows the measured errors the build wrote, not older ones."""
    docs = (REPO / "docs" / "textures.md").read_text()
    rows = [line for line in (FOLDER / "README.md").read_text().splitlines()
            if line.startswith("| `")]
    assert rows and all(row in docs for row in rows)


def test_acescg_in_gamut_is_the_srgb_solve_out_of_gamut_a_stated_best_fit() -> None:
    """ACEScg texels of sRGB colors solve as those colors; beyond the reflectance gamut (AP1's
    primaries) the solver keeps a finite best fit whose miss is what colour's model gives."""
    srgb = np.random.default_rng(4).uniform(0.05, 0.95, (4, 3))
    acescg = colour.RGB_to_RGB(srgb, "sRGB", "ACEScg", chromatic_adaptation_transform="Bradford")
    from_srgb, _ = jakob2019_coefficients(srgb, "srgb")
    from_acescg, delta_E = jakob2019_coefficients(acescg, "acescg")
    assert delta_E.max() < 1e-6
    # the same spectra (colour's and sharprgb's ACEScg white differ by 5e-5 in XYZ)
    wavelengths = np.arange(360.0, 831.0)
    np.testing.assert_allclose(jakob2019_reflectances(from_acescg, wavelengths),
                               jakob2019_reflectances(from_srgb, wavelengths), atol=5e-4)

    primaries = np.eye(3)  # ACEScg red, green, blue: no reflectance has these colors
    coefficients, delta_E = jakob2019_coefficients(primaries, "acescg")
    assert np.isfinite(coefficients).all() and (delta_E > REACHED_DELTA_E76).all()
    cmfs, d65 = handle_spectral_arguments(None, None, shape_default=SPECTRAL_SHAPE_JAKOB2019)
    white_xy = colour.XYZ_to_xy(colour.sd_to_XYZ(d65, cmfs, method="Integration"))
    target = colour.RGB_to_XYZ(primaries, "ACEScg", illuminant=white_xy,
                               chromatic_adaptation_transform="Bradford")
    for c, XYZ, stated in zip(coefficients, target, delta_E, strict=True):
        sd = colour.recovery.sd_Jakob2019(c, SPECTRAL_SHAPE_JAKOB2019)
        fitted = colour.sd_to_XYZ(sd, cmfs, d65, method="Integration") / 100
        lab, target_lab = colour.XYZ_to_Lab(fitted, white_xy), colour.XYZ_to_Lab(XYZ, white_xy)
        miss = np.linalg.norm(lab - target_lab)
        assert abs(miss - stated) < 0.05 * stated, (miss, stated)


def test_manifest_states_the_fit_per_input(manifest: dict) -> None:
    fits = {fit["input"]: fit for fit in manifest["fit"]}
    assert set(fits) == {i.name for i in LUT_INPUTS.values()}
    for lut_input in LUT_INPUTS.values():
        fit = fits[lut_input.name]
        if lut_input.rgb_space == "srgb":  # every 0-1 sRGB color is a reflectance's
            assert fit["out_of_gamut_share"] == 0 and fit["fit_delta_E76_out_of_gamut"] is None
        else:
            assert 0 < fit["out_of_gamut_share"] < 1
            assert fit["fit_delta_E76_out_of_gamut"]["max"] > REACHED_DELTA_E76
    readme = (FOLDER / "README.md").read_text()
    assert all(f"| {name} |" in readme for name in fits)
