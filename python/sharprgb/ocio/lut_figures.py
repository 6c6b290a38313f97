"""Where the baked 3D LUTs err, as a picture: error maps over the CIE 1976 u′v′ diagram.

:func:`lut_error_map` sends every chromaticity inside the spectral locus, at a given scene
luminance, through the config's view and through a LUT file read back by OCIO, and returns
the largest per-channel difference in display code values (both clamped to [0, 1]).
:func:`write_lut_figure` draws the Sharp Log ``.cube`` beside the matrix-first ``.clf`` of
one ACES view at two exposures (``docs/images/luts/``; ``sharprgb artifacts`` regenerates
it and a test fails when it is stale).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from sharprgb.io_utils import atomic_path

__all__ = ["DOC_FIGURE", "ErrorMap", "lut_error_map", "write_lut_figure"]

#: The committed picture, relative to the repository's docs/ folder.
DOC_FIGURE = Path("images/luts/aces_lut_error_uv.png")
#: Scene luminances of the two rows: mid grey and a bright surface (Y of XYZ-D65).
LUMINANCES = (0.18, 0.9)
#: Display and view drawn, and the two files compared.
DISPLAY, VIEW = "sRGB - Display", "ACES 1.0 - SDR Video"
SUFFIXES = ((".cube", "Sharp Log .cube (one file)"),
            (".clf", "matrix-first .clf (ACEScg, 3D LUT, curve)"))


@dataclass(frozen=True)
class ErrorMap:
    """Error of one LUT file over the u′v′ diagram at one luminance.

    Attributes
    ----------
    error
        (n, n) largest per-channel difference in code values; NaN outside the locus.
    extent
        (u_min, u_max, v_min, v_max) of the map.
    locus
        (m, 2) u′v′ of the spectral locus, closed.
    """

    error: np.ndarray
    extent: tuple[float, float, float, float]
    locus: np.ndarray

    @property
    def p99(self) -> float:
        """99th percentile over the chromaticities inside the locus."""
        return float(np.nanquantile(self.error, 0.99))


def _locus_uv() -> np.ndarray:
    import colour

    from sharprgb.colorimetry import spectral_locus_xy

    uv = colour.xy_to_Luv_uv(spectral_locus_xy("1931"))
    return np.vstack([uv, uv[:1]])


def lut_error_map(
    lut_path: str | Path, display: str, view: str, luminance: float, size: int = 200,
    config=None,
) -> ErrorMap:
    """Compare a LUT file with the config's ``display`` / ``view`` across u′v′.

    Parameters
    ----------
    lut_path
        A LUT or CLF whose input is Linear Sharp RGB (read by OCIO as a FileTransform).
    display, view
        The config's display and view the file was baked from.
    luminance
        Scene luminance Y of every color (XYZ relative to a D65 white of Y = 1).
    size
        Pixels per axis of the map.
    config
        An ``ocio.Config`` (default: the sharprgb config, built in memory).

    Examples
    --------
    >>> import pathlib
    >>> luts = pathlib.Path(__file__).resolve().parents[3] / "luts"
    >>> found = lut_error_map(luts / "srgb_display_un_tone_mapped.clf", "sRGB - Display",
    ...                       "Un-tone-mapped", 0.18, size=16)
    >>> bool(np.nanmax(found.error) < 1e-5)  # the exact CLF
    True
    """
    import colour
    import PyOpenColorIO as ocio
    from matplotlib.path import Path as Polygon

    from sharprgb.ocio.config import build_config
    from sharprgb.spaces import COLOR_SPACES

    config = config or build_config()
    locus = _locus_uv()
    u = np.linspace(0.0, 0.63, size)
    v = np.linspace(0.0, 0.6, size)
    uv = np.stack(np.meshgrid(u, v, indexing="xy"), -1).reshape(-1, 2)
    inside = Polygon(locus).contains_points(uv)
    xy = colour.Luv_uv_to_xy(uv[inside])
    XYZ = np.stack([xy[:, 0] / xy[:, 1], np.ones(len(xy)), (1 - xy.sum(1)) / xy[:, 1]], -1)
    sharp = np.ascontiguousarray(
        (luminance * XYZ) @ COLOR_SPACES["sharp"].matrix_from_XYZ_D65.T, dtype=np.float32)
    view_transform = ocio.DisplayViewTransform(COLOR_SPACES["sharp"].ocio_name, display, view)
    reference, baked = sharp.copy(), sharp.copy()
    config.getProcessor(view_transform).getDefaultCPUProcessor().applyRGB(reference)
    file_transform = ocio.FileTransform(str(lut_path), interpolation=ocio.INTERP_BEST)
    ocio.Config.CreateRaw().getProcessor(file_transform).getDefaultCPUProcessor().applyRGB(baked)
    difference = np.abs(np.clip(baked, 0, 1) - np.clip(reference, 0, 1)).max(axis=-1)
    error = np.full(len(uv), np.nan)
    error[inside] = difference
    return ErrorMap(error.reshape(size, size), (u[0], u[-1], v[0], v[-1]), locus)


def write_lut_figure(path: str | Path, luts: str | Path = "luts", size: int = 200) -> Path:
    """Draw the Sharp Log ``.cube`` and the matrix-first ``.clf`` error maps; return ``path``."""
    import colour
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.colors import LogNorm

    from sharprgb.ocio.config import build_config
    from sharprgb.ocio.luts import lut_stem
    from sharprgb.spaces import COLOR_SPACES

    config = build_config()
    stem = Path(luts) / lut_stem(DISPLAY, VIEW)
    srgb = colour.xy_to_Luv_uv(np.asarray(COLOR_SPACES["srgb"].primaries))
    srgb = np.vstack([srgb, srgb[:1]])
    # Matplotlib's defaults, whatever another figure of this process set (a stable picture).
    with plt.style.context("default"):
        figure, axes = plt.subplots(len(LUMINANCES), len(SUFFIXES), figsize=(9.4, 8.2),
                                    constrained_layout=True, sharex=True, sharey=True)
        norm = LogNorm(1e-4, 0.3)
        image = None
        for row, luminance in enumerate(LUMINANCES):
            for column, (suffix, label) in enumerate(SUFFIXES):
                found = lut_error_map(stem.with_suffix(suffix), DISPLAY, VIEW, luminance, size,
                                      config)
                axis = axes[row, column]
                image = axis.imshow(np.clip(found.error, 1e-4, None), origin="lower",
                                    extent=found.extent, norm=norm, cmap="magma",
                                    interpolation="nearest")
                axis.plot(*found.locus.T, color="black", lw=0.8)
                axis.plot(*srgb.T, color="white", lw=0.8, ls="--", label="sRGB gamut")
                axis.set_title(f"{label}\nY = {luminance:g}: p99 {found.p99:.3f}, "
                               f"max {np.nanmax(found.error):.3f}", fontsize=9)
                axis.set_xlim(0, 0.63)
                axis.set_ylim(0, 0.6)
                if row == len(LUMINANCES) - 1:
                    axis.set_xlabel("u′")
                if column == 0:
                    axis.set_ylabel("v′")
        axes[0, 0].legend(loc="lower right", fontsize=8, facecolor="0.5")
        bar = figure.colorbar(image, ax=axes, shrink=0.8)
        bar.set_label(f"|LUT - config| in display code values ({DISPLAY} / {VIEW}, 33³)")
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        with atomic_path(path) as temp:
            figure.savefig(temp, dpi=90, format="png", metadata={"Software": None})
        plt.close(figure)
    return path
