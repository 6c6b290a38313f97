"""docs/images/hosts/: one test chart through every view of the configs, as pictures.

The chart, in Linear Sharp RGB: the 24 ColorChecker patches (colour-science's
``ColorChecker24 - After November 2014``, D50 xyY adapted to D65 by Bradford), a grey
exposure ramp from -6 to +6 stops around 0.18, and the Rec.709 primaries and secondaries at
1x, 4x and 16x and white from 1x to 64x (emitters and highlights, where the tone maps
differ).  Each panel is the
chart through one display / view (and look) of the committed config, evaluated by OCIO.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import PyOpenColorIO as ocio

from sharprgb.io_utils import atomic_path
from sharprgb.spaces import COLOR_SPACES

__all__ = ["DOC_FIGURE", "PANELS", "chart_values", "through_view", "write_view_figure"]

#: Where the picture goes, relative to docs/.
DOC_FIGURE = "images/hosts/views.png"

#: (config file relative to ocio/, display, view, look) per panel, in reading order.
PANELS: tuple[tuple[str, str, str, str], ...] = (
    ("config.ocio", "sRGB - Display", "Un-tone-mapped", ""),
    ("config.ocio", "sRGB - Display", "ACES 1.0 - SDR Video", ""),
    ("config-v2.4.ocio", "sRGB - Display", "ACES 2.0 - SDR 100 nits (Rec.709)", ""),
    ("blender/config-v2.4.ocio", "sRGB", "Standard", ""),
    ("blender/config-v2.4.ocio", "sRGB", "AgX", ""),
    ("blender/config-v2.4.ocio", "sRGB", "AgX", "AgX - Punchy"),
    ("blender/config-v2.4.ocio", "sRGB", "AgX", "AgX - Greyscale"),
    ("blender/config-v2.4.ocio", "sRGB", "Khronos PBR Neutral", ""),
    ("blender/config-v2.4.ocio", "sRGB", "False Color", ""),
)

_COLUMNS = 12


def chart_values() -> np.ndarray:
    """The chart as (rows, 12, 3) Linear Sharp RGB (see the module docstring).

    Examples
    --------
    >>> chart_values().shape
    (5, 12, 3)
    """
    import colour

    checker = colour.CCS_COLOURCHECKERS["ColorChecker24 - After November 2014"]
    xyY = np.array(list(checker.data.values()))
    XYZ_D50 = colour.xyY_to_XYZ(xyY)
    XYZ = colour.chromatic_adaptation(XYZ_D50, colour.xy_to_XYZ(checker.illuminant),
                                      colour.xy_to_XYZ(colour.CCS_ILLUMINANTS[
                                          "CIE 1931 2 Degree Standard Observer"]["D65"]),
                                      method="Von Kries", transform="Bradford")
    sharp = COLOR_SPACES["sharp"].from_XYZ(XYZ)
    greys = 0.18 * 2.0 ** np.linspace(-6, 6, _COLUMNS)[:, None] * np.ones(3)
    rec709 = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 1, 1], [1, 0, 1], [1, 1, 0]], float)
    whites = 2.0 ** np.array([0, 1, 2, 3, 4, 6])[:, None] * np.ones(3)
    bright = np.vstack([rec709, 4 * rec709, 16 * rec709, whites])
    to_sharp = COLOR_SPACES["sharp"].matrix_from_XYZ_D65 @ COLOR_SPACES["srgb"].matrix_to_XYZ_D65
    rows = np.vstack([sharp, greys, bright @ to_sharp.T])
    return rows.reshape(-1, _COLUMNS, 3)


def through_view(config: ocio.Config, values: np.ndarray, display: str, view: str,
                 look: str = "") -> np.ndarray:
    """``values`` (Linear Sharp RGB) through ``display`` / ``view`` (/ ``look``), clipped."""
    transform = ocio.DisplayViewTransform("Linear Sharp RGB", display, view)
    if look:
        transform.setLooksBypass(False)
        context = config.getCurrentContext()
        processor = config.getProcessor(context, _with_look(config, transform, look),
                                        ocio.TRANSFORM_DIR_FORWARD)
    else:
        processor = config.getProcessor(transform)
    out = np.ascontiguousarray(values.reshape(-1, 3), dtype=np.float32).copy()
    processor.getDefaultCPUProcessor().applyRGB(out)
    return np.clip(out.reshape(values.shape), 0.0, 1.0)


def _with_look(config: ocio.Config, transform: ocio.DisplayViewTransform,
               look: str) -> ocio.Transform:
    """The look applied in its process space, then the display view (as hosts chain them)."""
    process = config.getLook(look).getProcessSpace()
    return ocio.GroupTransform([
        ocio.LookTransform("Linear Sharp RGB", process, look),
        ocio.ColorSpaceTransform(process, "Linear Sharp RGB"),
        transform,
    ])


def write_view_figure(path: str | Path, ocio_folder: str | Path = "ocio") -> Path:
    """Draw :data:`PANELS` through the committed configs in ``ocio_folder``; return ``path``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    chart = chart_values()
    configs: dict[str, ocio.Config] = {}
    with plt.style.context("default"):
        figure, axes = plt.subplots(3, 3, figsize=(11, 5.4), constrained_layout=True)
        for axis, (name, display, view, look) in zip(axes.ravel(), PANELS, strict=True):
            if name not in configs:
                configs[name] = ocio.Config.CreateFromFile(str(Path(ocio_folder) / name))
            shown = through_view(configs[name], chart, display, view, look)
            axis.imshow(np.round(shown * 255).astype(np.uint8), interpolation="nearest")
            title = f"{view}" + (f" + {look}" if look else "")
            axis.set_title(f"{title}\n{name} · {display}", fontsize=8)
            axis.set_axis_off()
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as temp:
            figure.savefig(temp, dpi=90, format="png", metadata={"Software": None})
        plt.close(figure)
    return path
