"""docs/images/hosts/views.png: current, and its colorimetric panel says true."""

from __future__ import annotations

from pathlib import Path

import colour
import numpy as np
import PyOpenColorIO as ocio

from sharprgb.ocio.view_figures import DOC_FIGURE, chart_values, through_view, write_view_figure
from test_doc_figures import assert_same_picture

ROOT = Path(__file__).resolve().parents[1]


def test_view_figure_is_current(tmp_path: Path) -> None:
    assert_same_picture(write_view_figure(tmp_path / "views.png", ROOT / "ocio"),
                        ROOT / "docs" / DOC_FIGURE,
                        "docs/images/hosts/views.png is stale: run `make artifacts`")


def test_standard_view_of_the_checker_is_colour_sciences_srgb() -> None:
    """The Blender build's Standard view on sRGB against colour-science's own sRGB encoding
    of the same ColorChecker (D50 -> D65 Bradford), in 8-bit code values."""
    config = ocio.Config.CreateFromFile(str(ROOT / "ocio" / "blender" / "config.ocio"))
    shown = through_view(config, chart_values()[:2], "sRGB", "Standard").reshape(-1, 3)
    checker = colour.CCS_COLOURCHECKERS["ColorChecker24 - After November 2014"]
    expected = colour.XYZ_to_sRGB(
        colour.xyY_to_XYZ(np.array(list(checker.data.values()))), checker.illuminant,
        chromatic_adaptation_transform="Bradford")
    assert np.abs(np.round(shown * 255) - np.round(np.clip(expected, 0, 1) * 255)).max() <= 1
