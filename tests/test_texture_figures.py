"""docs/images/textures/: the picture is what `make artifacts` makes now, and its numbers hold."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb.prefilter import delta_E_naive
from sharprgb.texture.figures import DOC_FIGURE, doc_texture, write_texture_figure
from test_doc_figures import assert_same_picture

ROOT = Path(__file__).resolve().parents[1]


def test_texture_figure_is_current(tmp_path: Path) -> None:
    assert_same_picture(
        write_texture_figure(tmp_path / "figure.png"),
        ROOT / "docs" / DOC_FIGURE,
        "docs/images/textures/ is stale: run `make artifacts`",
    )


def test_doc_texture_metamerism_under_fl2_exceeds_a() -> None:
    """The picture's claim: FL2 moves the naive render further than A (docs/textures.md)."""
    wavelengths, texels = doc_texture(patch=2)
    fl2 = delta_E_naive(texels, wavelengths, "FL2", "sharp")
    a = delta_E_naive(texels, wavelengths, "A", "sharp")
    assert np.median(fl2) > 1.5 * np.median(a)
    assert fl2.max() > 8.0
