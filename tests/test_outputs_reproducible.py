"""Two identical runs give byte-identical files of every format; USD palettes validate clean."""

from __future__ import annotations

import time
import zipfile
from pathlib import Path

import pytest

from sharprgb.cli import main

PALETTE = ["palette", "-m", "colorchecker", "-m", "gold", "-i", "FL2", "-s", "acescg",
           "--format", "all", "-q"]


@pytest.fixture(scope="module")
def two_runs(tmp_path_factory) -> tuple[Path, Path]:
    """The same --format all batch written twice, more than a second apart (time stamps)."""
    first, second = (tmp_path_factory.mktemp(name) for name in ("first", "second"))
    assert main([*PALETTE, "--out-dir", str(first)]) == 0
    time.sleep(1.1)
    assert main([*PALETTE, "--out-dir", str(second)]) == 0
    return first, second


def test_every_palette_format_is_byte_identical_across_runs(two_runs):
    first, second = two_runs
    names = sorted(p.name for p in first.iterdir())
    assert names == sorted(p.name for p in second.iterdir())
    assert {Path(n).suffix for n in names} >= {".exr", ".kpl", ".png", ".usda", ".mtlx", ".ase"}
    different = [n for n in names if (first / n).read_bytes() != (second / n).read_bytes()]
    assert different == []


def test_exr_has_no_write_time_and_kpl_entries_a_fixed_one(two_runs):
    import OpenImageIO as oiio

    first, _ = two_runs
    image = oiio.ImageInput.open(str(first / "FL2_acescg.exr"))
    try:
        assert image.spec().getattribute("DateTime") is None
    finally:
        image.close()
    with zipfile.ZipFile(first / "FL2_acescg.kpl") as archive:
        assert {info.date_time for info in archive.infolist()} == {(1980, 1, 1, 0, 0, 0)}
        assert archive.namelist()[0] == "mimetype"


def test_convert_is_byte_identical_across_runs(two_runs, tmp_path):
    # A PNG carries no DateTime, so OpenImageIO would stamp the EXR with the write time.
    first, _ = two_runs
    outputs = [tmp_path / "one.exr", tmp_path / "two.exr"]
    for k, output in enumerate(outputs):
        if k:
            time.sleep(1.1)
        assert main(["convert", str(first / "FL2_acescg.png"), str(output), "--to",
                     "ACEScg"]) == 0
    assert outputs[0].read_bytes() == outputs[1].read_bytes()


def test_usd_palette_validates_clean(two_runs):
    from pxr import Usd, UsdGeom, UsdValidation

    first, _ = two_runs
    stage = Usd.Stage.Open(str(first / "FL2_acescg.usda"))
    assert UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.y
    assert UsdGeom.GetStageMetersPerUnit(stage) == UsdGeom.LinearUnits.centimeters
    registry = UsdValidation.ValidationRegistry()
    context = UsdValidation.ValidationContext(registry.GetOrLoadAllValidators())
    errors = [(e.GetName(), e.GetMessage()) for e in context.Validate(stage)]
    assert errors == []
