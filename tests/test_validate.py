"""The comparisons: exactness where theory says so, the paper's qualitative effects, determinism."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sharprgb.colorimetry import white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.render.validate import (
    DEFAULT_SPACES,
    EXACTNESS_THRESHOLD,
    combined_white,
    comparison_cases,
    run_validation,
)

WARD = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"
ROW_KEYS = ["lighting", "method", "dominant", "space", "de94_p50", "de94_p98", "de2000_p50",
            "de2000_p98", "de94_max", "adapt_in"]


@pytest.fixture(scope="module")
def scene(coarse_scene):
    return coarse_scene


@pytest.fixture(scope="module")
def result(scene):
    # 1 nm spectral reference (the default): exactness is a property of that integration.
    return run_validation(scene, resolution=64)


def test_rows_cover_table_1(result):
    assert result.bands == 471 and result.resolution == (64, 64)
    groups = list(dict.fromkeys((r.lighting, r.method, r.dominant) for r in result.rows))
    assert groups == [
        ("fluorescent", "naive", None), ("fluorescent", "prefiltered", "FL2"),
        ("tungsten", "naive", None), ("tungsten", "prefiltered", "A"),
        ("both", "naive", None), ("both", "prefiltered", "A"), ("both", "prefiltered", "FL2"),
        ("both", "groups", None),
    ]
    assert len(result.rows) == 8 * len(DEFAULT_SPACES)
    document = result.to_json()
    assert list(document["rows"][0]) == ROW_KEYS
    assert {"scene", "resolution", "bands", "rows", "exactness"} <= set(document)


def test_prefiltering_is_exact_where_the_theory_says(result):
    exactness = result.exactness
    assert exactness["passed"]
    assert exactness["worst_de94"] < EXACTNESS_THRESHOLD
    cases = exactness["cases"]
    assert {(c["lighting"], c["dominant"]) for c in cases} == {
        ("fluorescent", "FL2"), ("tungsten", "A"), ("both", "A"), ("both", "FL2"),
        ("both", "combined"),
    }
    for case in cases:
        exact = case["expected_exact"]
        assert exact["pixels"] > 0 and exact["de94_max"] < EXACTNESS_THRESHOLD, case
        # Gold is reported separately and is not exact in RGB.
        assert case["gold"]["pixels"] > 0 and case["gold"]["de94_max"] > 0.1
        if case["method"] == "groups":
            assert case["other_light"]["pixels"] == 0  # every lamp is its own pass's dominant
        elif case["lighting"] == "both":
            assert case["other_light"]["pixels"] > 0
            assert case["other_light"]["de94_max"] > 0.1
        else:
            assert case["other_light"]["pixels"] == 0
    # With a single light, every non-gold pixel is exact: p50 at rounding level.
    for row in result.rows:
        if row.method == "prefiltered" and row.lighting != "both":
            assert row.de94_p50 < 1e-9


def test_naive_shows_the_papers_ordering_under_tungsten(result):
    # The paper's main point, on its tungsten row: naive errors are largest in XYZ, then
    # sRGB, smallest in Sharp (ours: about 10 / 6 / 3 at the 98th percentile).
    p98 = {row.space: row.de94_p98 for row in result.rows
           if (row.lighting, row.method) == ("tungsten", "naive")}
    assert p98["xyz"] > p98["srgb"] > p98["sharp"]
    # Prefiltered Sharp beats naive Sharp under each single light.
    for lighting in ("fluorescent", "tungsten"):
        naive = result.row(lighting, "naive", None, "sharp")
        dominant = "FL2" if lighting == "fluorescent" else "A"
        prefiltered = result.row(lighting, "prefiltered", dominant, "sharp")
        assert prefiltered.de94_p98 < naive.de94_p98


def test_two_runs_are_bit_identical(scene):
    first = run_validation(scene, resolution=24, bands=20, spaces=["sharp", "srgb"])
    second = run_validation(scene, resolution=24, bands=20, spaces=["sharp", "srgb"])
    assert json.dumps(first.to_json()) == json.dumps(second.to_json())


def test_naive_white_with_both_lights_is_the_lumen_weighted_mix(scene):
    cases = comparison_cases(scene)
    naive_both = [c for c in cases if c.lighting.name == "both" and c.method == "naive"][0]
    expected = white_XYZ("A") + white_XYZ("FL2")
    np.testing.assert_allclose(naive_both.white, expected / expected[1], rtol=1e-14)
    np.testing.assert_allclose(combined_white(scene, (0,)), white_XYZ("A"), rtol=1e-14)
    assert naive_both.white_name == "combined"
    assert [c.key for c in cases] == [
        "fluorescent_naive", "fluorescent_prefiltered", "tungsten_naive",
        "tungsten_prefiltered", "both_naive", "both_prefiltered_A", "both_prefiltered_FL2",
        "both_groups",
    ]


def test_bad_space_is_refused(scene):
    with pytest.raises(SharpRGBError, match="sharp-e"):
        run_validation(scene, resolution=8, spaces=["sharp-e"])
    with pytest.raises(SharpRGBError):
        run_validation(scene, resolution=8, spaces=["prophoto"])


def test_light_groups_make_both_lights_exact(result):
    # Per-illuminant light groups: every non-gold pixel exact with both lamps on (issue 15),
    # where one dominant illuminant leaves the other lamp's pixels wrong.
    groups = [c for c in result.exactness["cases"] if c["method"] == "groups"]
    assert len(groups) == len(DEFAULT_SPACES)
    for case in groups:
        assert case["expected_exact"]["pixels"] > 0.9 * (64 * 64 - result.geometry["gold_pixels"])
        assert case["expected_exact"]["de94_max"] < EXACTNESS_THRESHOLD
    for space in DEFAULT_SPACES:
        grouped = result.row("both", "groups", None, space)
        best_single = min(result.row("both", "prefiltered", d, space).de94_p98
                          for d in ("A", "FL2"))
        assert grouped.de94_p98 < best_single, space
