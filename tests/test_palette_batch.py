"""Batches: every shipped illuminant × the ColorChecker × 3 spaces, with progress and summary."""

from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from rich.console import Console

from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import get_illuminant, shipped_illuminant_names
from sharprgb.palette.batch import plan_files, resolve_illuminants, resolve_spaces, run_batch
from sharprgb.palette.materials import gather_materials
from sharprgb.prefilter import delta_E_naive, prefilter_reflectances


def test_every_shipped_illuminant_three_spaces(tmp_path, colorchecker):
    stream = io.StringIO()
    console = Console(file=stream, force_terminal=True, width=120)
    spaces = ["sharp", "srgb", "acescg"]
    result = run_batch(
        gather_materials(["colorchecker"]), ["all"], spaces, ["csv"], tmp_path, console=console
    )
    count = len(shipped_illuminant_names()) * 3
    assert len(result.palettes) == count and len(result.files) == count + 1
    shown = stream.getvalue()
    assert "prefiltered" in shown and f"wrote {count} files" in shown and "━" in shown
    # Spot-check against the core, file by file.
    for name in ("FL2", "HP1", "LED-V2", "ISO 7589 Studio Tungsten"):
        path = tmp_path / f"{name.replace(' ', '-')}_srgb.csv"
        with open(path, newline="") as handle:
            rows = list(csv.DictReader(handle))
        got = np.array([[float(r[c]) for c in "rgb"] for r in rows])
        expected = prefilter_reflectances(
            colorchecker.values, colorchecker.wavelengths, get_illuminant(name), "srgb"
        )
        assert np.array_equal(got, expected)
    # The metamerism summary is the core's ΔE, summarised.
    row = next(r for r in result.summary if r["illuminant"] == "FL2" and r["space"] == "srgb")
    delta_e = delta_E_naive(colorchecker.values, colorchecker.wavelengths, "FL2", "srgb")
    assert row["median"] == pytest.approx(np.median(delta_e))
    assert row["max"] == pytest.approx(delta_e.max())
    assert row["worst"][0][0] == colorchecker.names[int(np.argmax(delta_e))]
    with open(tmp_path / "metamerism.csv", newline="") as handle:
        summary = list(csv.DictReader(handle))
    assert len(summary) == count and summary[0]["worst_1"]
    # Sharp keeps naive colors closer than sRGB under the fluorescent lamp (the paper's point).
    sharp = next(r for r in result.summary if r["illuminant"] == "FL2" and r["space"] == "sharp")
    assert sharp["median"] < row["median"]


def test_illuminant_and_space_lists():
    assert [i.name for i in resolve_illuminants(["cool-white", "FL2", "tungsten"])] == ["FL2", "A"]
    assert [s.key for s in resolve_spaces(["all"])][:3] == ["sharp", "sharp-e", "srgb"]
    with pytest.raises(SharpRGBError, match="--illuminant"):
        resolve_illuminants([])


def test_file_names_that_would_collide_are_refused(tmp_path):
    first = tmp_path / "lamp.csv"
    first.write_text("wavelength_nm,my lamp\n" + "\n".join(f"{w},1" for w in range(380, 781, 5)))
    second = tmp_path / "other" / "lamp.csv"
    second.parent.mkdir()
    second.write_text(first.read_text())
    lights = [get_illuminant(str(first)), get_illuminant(str(second))]
    with pytest.raises(SharpRGBError, match="would both write"):
        plan_files(lights, resolve_spaces(["sharp"]), ["csv"], tmp_path)
