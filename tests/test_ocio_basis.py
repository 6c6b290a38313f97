"""`sharprgb ocio build --basis FIT.json`: a fitted rendering basis inside the generated config."""

from __future__ import annotations

import json
from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio
import pytest

from sharprgb.cli import main
from test_ocio_versions import VERSIONS, run_checker, venv_python

ROOT = Path(__file__).resolve().parents[1]
FIT = ROOT / "docs" / "images" / "spaces" / "ward2002_A_FL2.json"
NAME = "Linear ward2002_A_FL2 (fitted basis)"


@pytest.fixture(scope="module")
def built(tmp_path_factory) -> Path:
    output = tmp_path_factory.mktemp("basis") / "config.ocio"
    assert main(["ocio", "build", "--basis", str(FIT), "--basis-scene-linear",
                 "--output", str(output)]) == 0
    return output


def _apply(config: ocio.Config, processor_of, values: np.ndarray) -> np.ndarray:
    out = np.ascontiguousarray(values, dtype=np.float32).copy()
    processor_of(config).getDefaultCPUProcessor().applyRGB(out)
    return out


def test_the_basis_is_the_fits_matrix_and_scene_linear(built: Path) -> None:
    config = ocio.Config.CreateFromFile(str(built))
    assert config.getColorSpace("scene_linear").getName() == NAME
    assert config.getColorSpace("rendering").getName() == NAME
    fit = np.array(json.loads(FIT.read_text())["matrix_from_XYZ_D65"])
    XYZ = np.array([[0.2, 0.3, 0.1], [0.9505, 1.0, 1.089], [0.05, 0.02, 0.4]])
    got = _apply(config, lambda c: c.getProcessor("CIE XYZ-D65", NAME), XYZ)
    np.testing.assert_allclose(got, XYZ @ fit.T, atol=2e-6)
    # round trip through the reference with two processors (OCIO cannot cancel them)
    values = np.random.default_rng(3).uniform(-0.25, 2.0, (200, 3))
    there = _apply(config, lambda c: c.getProcessor(NAME, "CIE XYZ-D65"), values)
    back = _apply(config, lambda c: c.getProcessor("CIE XYZ-D65", NAME), there)
    np.testing.assert_allclose(back, values, atol=1e-5)


@pytest.mark.parametrize("illuminant", ["A", "FL2", "D50"])
def test_basis_looks_are_von_kries_in_its_own_primaries(built: Path, illuminant: str) -> None:
    """The illuminant's white (colour-science's spectrum, CIE 1931 2°) lands on (1, 1, 1)."""
    config = ocio.Config.CreateFromFile(str(built))
    fit = np.array(json.loads(FIT.read_text())["matrix_from_XYZ_D65"])
    # colour's plain integration on the illuminant's own grid, the policy sharprgb follows
    # (ASTM E308's weighting tables differ by up to 8e-4 for FL2)
    white = colour.sd_to_XYZ(colour.SDS_ILLUMINANTS[illuminant],
                             colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"],
                             method="Integration")
    white = white / white[1]
    in_basis = (fit @ white)[None]
    look = ocio.LookTransform(NAME, NAME, f"{illuminant} to D65 in {NAME}")
    np.testing.assert_allclose(_apply(config, lambda c: c.getProcessor(look), in_basis),
                               [[1.0, 1.0, 1.0]], atol=2e-6)
    named = config.getNamedTransform(f"{illuminant} to D65 - {NAME} von Kries")
    np.testing.assert_allclose(
        _apply(config, lambda c: c.getProcessor(named.getTransform(
            ocio.TRANSFORM_DIR_FORWARD)), in_basis), [[1.0, 1.0, 1.0]], atol=2e-6)


@pytest.mark.parametrize("version", VERSIONS)
def test_the_config_with_a_basis_validates_on_every_ocio_release(built: Path,
                                                                version: str) -> None:
    library = tuple(int(part) for part in version.split(".")[:2])
    files = [built, built.with_name("config-v2.0.ocio")]
    files += [built.with_name(f"config-v{p}.ocio") for p in ("2.4", "2.5")
              if tuple(int(x) for x in p.split(".")) <= library]
    returncode, report = run_checker(venv_python(version), files)
    problems = {r["config"]: r["problems"] for r in report["results"] if r["problems"]}
    assert returncode == 0 and not problems, problems


@pytest.mark.parametrize("arguments, message", [
    (["--basis-scene-linear"], "needs exactly one --basis"),
    (["--basis", str(FIT), "--basis", str(FIT), "--basis-scene-linear"],
     "needs exactly one --basis"),
    (["--basis", "{missing}"], "fit file not found"),
])
def test_bad_basis_requests_write_nothing(tmp_path: Path, capsys, arguments, message) -> None:
    output = tmp_path / "out" / "config.ocio"
    arguments = [a.format(missing=tmp_path / "nope.json") for a in arguments]
    assert main(["ocio", "build", "--output", str(output), *arguments]) == 2
    error = capsys.readouterr().err.strip()
    assert error.startswith("sharprgb: error:") and message in error and "\n" not in error
    assert not output.parent.exists()


def test_validate_with_a_basis_the_preview_config_lacks_fails_before_rendering(
        tmp_path: Path, capsys) -> None:
    out = tmp_path / "report"
    assert main(["validate", "--resolution", "16", "--spaces", f"sharp,fit:{FIT}", "--quiet",
                 "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert f'no color space "{NAME}"' in error and "--basis FIT.json" in error
    assert "\n" not in error and not out.exists()
