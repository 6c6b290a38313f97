"""Which OCIO config the display-referred formats use, and how they go through it."""

from __future__ import annotations

import colour
import numpy as np
import PyOpenColorIO as ocio
import pytest
from numpy.testing import assert_allclose

from sharprgb.errors import SharpRGBError
from sharprgb.palette.display import (
    DISPLAY,
    ENV_VAR,
    VIEW,
    DisplayEncoder,
    clip_flags,
    find_ocio_config,
    load_ocio_config,
)
from sharprgb.spaces import get_space


def _minimal_config() -> ocio.Config:
    """A config with only a display *color space* named like ours (no displays/views)."""
    config = ocio.Config.CreateRaw()
    linear = ocio.ColorSpace(name="Linear Rec.709 (sRGB)")
    config.addColorSpace(linear)
    display = ocio.ColorSpace(name=DISPLAY)
    display.setTransform(
        ocio.ExponentWithLinearTransform(
            gamma=[2.4] * 3 + [1], offset=[0.055] * 3 + [0], direction=ocio.TRANSFORM_DIR_INVERSE
        ),
        ocio.COLORSPACE_DIR_FROM_REFERENCE,
    )
    config.addColorSpace(display)
    for display_name in list(config.getDisplays()):
        for view in list(config.getViews(display_name)):
            config.removeDisplayView(display_name, view)
    return config


def test_project_config_has_the_display_and_view():
    config = load_ocio_config()
    assert DISPLAY in config.getDisplays() and VIEW in config.getViews(DISPLAY)
    encoder = DisplayEncoder(config)
    # Through the real config, linear Sharp white is display white and 18 % grey is sRGB's.
    encoded = encoder.encode(np.array([[1.0, 1.0, 1.0], [0.18, 0.18, 0.18]]), "Linear Sharp RGB")
    assert_allclose(encoded[0], 1.0, atol=1e-5)
    assert_allclose(encoded[1], colour.cctf_encoding(0.18, "sRGB"), atol=1e-6)
    assert not clip_flags(encoded).any()


def test_config_named_by_environment(tmp_path, monkeypatch):
    path = tmp_path / "config.ocio"
    path.write_text(load_ocio_config().serialize())
    monkeypatch.setenv(ENV_VAR, str(path))
    assert find_ocio_config() == str(path)
    assert load_ocio_config().getName() == "sharprgb"
    monkeypatch.setenv(ENV_VAR, str(tmp_path / "missing.ocio"))
    with pytest.raises(SharpRGBError, match="OCIO config not found"):
        load_ocio_config()


def test_display_color_space_fallback_and_errors():
    encoder = DisplayEncoder(_minimal_config())
    linear = get_space("srgb").from_XYZ(np.array([[0.2, 0.3, 0.1]]))
    assert_allclose(
        encoder.encode(linear, "Linear Rec.709 (sRGB)"),
        colour.cctf_encoding(linear, "sRGB"),
        atol=1e-6,
    )
    with pytest.raises(SharpRGBError, match='no color space "Linear Sharp RGB"'):
        encoder.encode(linear, "Linear Sharp RGB")
    with pytest.raises(SharpRGBError, match='no view "Filmic"'):
        DisplayEncoder(load_ocio_config(), view="Filmic").encode(linear, "Linear Rec.709 (sRGB)")


def test_clip_flags_tolerate_float32_noise_only():
    values = np.array([[1.000004, 0.5, 0.0], [1.001, 0.5, 0.5], [0.2, -0.01, 0.3]])
    assert clip_flags(values).tolist() == [False, True, True]
