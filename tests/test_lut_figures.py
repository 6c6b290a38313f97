"""docs/images/luts/: the LUT error picture is what `make artifacts` makes now, and says true."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio

from sharprgb.ocio.lut_figures import DOC_FIGURE, lut_error_map, write_lut_figure
from test_doc_figures import assert_same_picture

ROOT = Path(__file__).resolve().parents[1]
LUTS = ROOT / "luts"


def test_lut_figure_is_current(tmp_path: Path) -> None:
    assert_same_picture(write_lut_figure(tmp_path / "figure.png", LUTS),
                        ROOT / "docs" / DOC_FIGURE,
                        "docs/images/luts/ is stale: run `make artifacts`")


def test_error_map_against_a_direct_evaluation() -> None:
    """One chromaticity by hand: D65 white at Y = 0.18 through the .cube and the view."""
    found = lut_error_map(LUTS / "srgb_display_aces_1_0_sdr_video.cube", "sRGB - Display",
                          "ACES 1.0 - SDR Video", 0.18, size=41)
    assert np.isnan(found.error[0, -1])  # u' = 0.63, v' = 0: outside the locus
    # The pixel nearest D65 (u' 0.1978, v' 0.4683), evaluated directly.
    u = np.linspace(found.extent[0], found.extent[1], 41)
    v = np.linspace(found.extent[2], found.extent[3], 41)
    i, j = np.abs(v - 0.4683).argmin(), np.abs(u - 0.1978).argmin()
    x, y = 9 * u[j] / (6 * u[j] - 16 * v[i] + 12), 4 * v[i] / (6 * u[j] - 16 * v[i] + 12)
    from sharprgb.spaces import COLOR_SPACES

    XYZ = 0.18 * np.array([x / y, 1.0, (1 - x - y) / y])
    sharp = np.array([XYZ @ COLOR_SPACES["sharp"].matrix_from_XYZ_D65.T], np.float32)
    from sharprgb.ocio.config import build_config

    config = build_config()
    view = ocio.DisplayViewTransform("Linear Sharp RGB", "sRGB - Display", "ACES 1.0 - SDR Video")
    reference, baked = sharp.copy(), sharp.copy()
    config.getProcessor(view).getDefaultCPUProcessor().applyRGB(reference)
    transform = ocio.FileTransform(str(LUTS / "srgb_display_aces_1_0_sdr_video.cube"),
                                   interpolation=ocio.INTERP_BEST)
    ocio.Config.CreateRaw().getProcessor(transform).getDefaultCPUProcessor().applyRGB(baked)
    expected = np.abs(np.clip(baked, 0, 1) - np.clip(reference, 0, 1)).max()
    assert abs(found.error[i, j] - expected) < 1e-7
    assert found.error[i, j] < 5e-3  # near-grey: the .cube holds greys
