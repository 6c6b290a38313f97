"""The matplotlib figures of a validation report: ΔE maps, the error chart, the u′v′ gamut plot.

The ΔE-map figures are laid out by hand: one image holds every panel as a block of a mosaic,
titles are text at fixed places.  A grid of up to 40 subplots under constrained layout cost
about 2 s of layout and drawing per figure.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb.io_utils import atomic_path
from sharprgb.render.report_table import label as _label
from sharprgb.render.validate import PAPER_TABLE1, ValidationResult
from sharprgb.spaces import get_space

__all__ = ["DE_SCALE_MAX", "THUMBNAIL", "write_figures", "thumbnail"]

#: Top of the ΔE false-color scale (values above are shown at the top color).
DE_SCALE_MAX = 10.0
#: Largest side of a ΔE map panel in the figures (a panel is ~1.6 in at 110 dpi).
THUMBNAIL = 192
#: Panel size and margins of the ΔE-map figures, in inches.
_PANEL = 1.6
_LEFT, _RIGHT, _TOP, _BOTTOM = 0.4, 0.95, 0.35, 0.1
_GAP, _TITLE = 0.06, 0.2


def write_figures(result: ValidationResult, renders: list[dict],
                  maps: dict[str, dict[str, np.ndarray]], folder: Path) -> dict[str, Path]:
    """Write the ΔE maps per metric and lighting, ``errors.png`` and ``gamut_uv.png``.

    Parameters
    ----------
    result
        The run's result (rows give the panel titles).
    renders
        The report's render entries (``key``, ``lighting``, ``method``, ``dominant``,
        ``space``), in the order they were rendered.
    maps
        ``{"de94": {key: map}, "de2000": {key: map}}``, each map (H, W).
    folder
        Where the PNGs go.

    Returns
    -------
    dict
        Figure name → path.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # A context, not a global update: later figures in the same process keep their style.
    with plt.rc_context({"font.size": 8, "svg.hashsalt": "sharprgb"}):
        paths = {}
        lightings = list(dict.fromkeys(r["lighting"] for r in renders))
        for metric in ("de94", "de2000"):
            for lighting in lightings:
                path = folder / f"{metric}_{lighting}.png"
                _error_maps(plt, result, renders, lighting, metric, maps[metric], path)
                paths[f"{metric}_{lighting}"] = path
        paths["chart"] = folder / "errors.png"
        _chart(plt, result, paths["chart"])
        paths["gamut"] = folder / "gamut_uv.png"
        _gamut_plot(plt, paths["gamut"])
        return paths


def _error_maps(plt, result, renders, lighting, metric, maps, path) -> None:
    renders = [r for r in renders if r["lighting"] == lighting]
    cases = list(dict.fromkeys((r["method"], r["dominant"]) for r in renders))
    spaces = list(result.spaces)
    panels = {}
    for i, (method, dominant) in enumerate(cases):
        for j, space in enumerate(spaces):
            match = [r for r in renders if (r["method"], r["dominant"], r["space"])
                     == (method, dominant, space)]
            if match:
                panels[i, j] = thumbnail(maps[match[0]["key"]])
    width = _LEFT + len(spaces) * _PANEL + _RIGHT
    height = _TOP + len(cases) * (_PANEL + _TITLE) + _BOTTOM
    figure = plt.figure(figsize=(width, height))
    # One axes in inch coordinates (y down), one image: every panel is a block of a mosaic
    # (NaN between panels, drawn transparent), so matplotlib resamples one image, not 40.
    axis = figure.add_axes((0, 0, 1, 1))
    axis.set_axis_off()
    name = "ΔE*94" if metric == "de94" else "ΔE2000"
    if panels:
        rows, columns = next(iter(panels.values())).shape
        inch = (_PANEL - _GAP) / max(rows, columns)  # inches per thumbnail pixel
        cell_w, cell_h = round(_PANEL / inch), round((_PANEL + _TITLE) / inch)
        title, gap = cell_h - round(_PANEL / inch), (cell_w - columns) // 2
        mosaic = np.full((len(cases) * cell_h, len(spaces) * cell_w), np.nan, np.float32)
        for (i, j), panel in panels.items():
            y0, x0 = i * cell_h + title, j * cell_w + gap
            mosaic[y0:y0 + rows, x0:x0 + columns] = panel
            left, top = _LEFT + x0 * inch, _TOP + y0 * inch
            axis.add_patch(plt.Rectangle((left, top), columns * inch, rows * inch, fill=False,
                                         lw=0.8, edgecolor="black"))
            row = result.row(lighting, cases[i][0], cases[i][1], spaces[j], None)
            p50, p98 = (row.de94_p50, row.de94_p98) if metric == "de94" else (
                row.de2000_p50, row.de2000_p98)
            axis.text(left + columns * inch / 2, top - 0.05,
                      f"{_label(spaces[j])}: {p50:.2f} / {p98:.2f}",
                      ha="center", va="bottom", fontsize=7)
        colormap = plt.get_cmap("inferno").with_extremes(bad=(1, 1, 1, 0))
        image = axis.imshow(mosaic, cmap=colormap, vmin=0, vmax=DE_SCALE_MAX,
                            interpolation="nearest", aspect="auto",
                            extent=(_LEFT, _LEFT + mosaic.shape[1] * inch,
                                    _TOP + mosaic.shape[0] * inch, _TOP))
        for i, (method, dominant) in enumerate(cases):
            axis.text(_LEFT - 0.08, _TOP + (i * cell_h + title + rows / 2) * inch,
                      method if dominant is None else f"{method}\n{dominant} dom.",
                      rotation=90, ha="right", va="center", fontsize=7,
                      multialignment="center")
        grid_top, grid_height = _TOP + title * inch, len(cases) * cell_h * inch - title * inch
        bar_height = 0.8 * grid_height
        bar_axis = figure.add_axes((
            (width - _RIGHT + 0.3) / width,
            1 - (grid_top + (grid_height + bar_height) / 2) / height,
            0.15 / width, bar_height / height))
        bar = figure.colorbar(image, cax=bar_axis, extend="max")
        bar.set_label(f"{name} (scale clipped at {DE_SCALE_MAX:g})")
    axis.set_xlim(0, width)
    axis.set_ylim(height, 0)
    figure.text(0.5, 1 - 0.06 / height,
                f"{name} per pixel, {lighting} (titles: 50th / 98th percentile)",
                ha="center", va="top", fontsize=10)
    _save(plt, figure, path)


def _chart(plt, result: ValidationResult, path: Path) -> None:
    groups = list(dict.fromkeys((r.lighting, r.method, r.dominant) for r in result.rows))
    spaces = list(result.spaces)
    # Fixed margins (room for three lines of tick labels), not constrained layout: a third
    # of the time.
    figure, axes = plt.subplots(2, 1, figsize=(8.5, 5.6))
    figure.subplots_adjust(left=0.07, right=0.99, top=0.93, bottom=0.11, hspace=0.45)
    width = 0.8 / len(spaces)
    colors = plt.get_cmap("tab10")
    for axis, percentile in zip(axes, ("p50", "p98"), strict=True):
        for j, space in enumerate(spaces):
            values = [getattr(result.row(*g, space, None), f"de94_{percentile}")
                      for g in groups]
            positions = np.arange(len(groups)) + (j - (len(spaces) - 1) / 2) * width
            axis.bar(positions, values, width, label=_label(space), color=colors(j))
            paper = [PAPER_TABLE1.get(g, {}).get(space) for g in groups]
            if result.scene == "ward2002" and any(p is not None for p in paper):
                index = 0 if percentile == "p50" else 1
                xs = [x for x, p in zip(positions, paper, strict=True) if p is not None]
                ys = [p[index] for p in paper if p is not None]
                axis.scatter(xs, ys, marker="_", s=120, color="black", zorder=3,
                             label="paper (path-traced)" if j == 0 else None)
        axis.set_xticks(np.arange(len(groups)))
        axis.set_xticklabels(
            [f"{g[0]}\n{g[1]}" + (f"\n{g[2]} dom." if g[2] and g[0] == "both" else "")
             for g in groups], fontsize=7,
        )
        axis.set_ylabel(f"ΔE*94, {percentile[1:]}th percentile")
        axis.grid(axis="y", alpha=0.3)
    axes[0].legend(ncol=len(spaces) + 1, fontsize=7, loc="upper right")
    figure.suptitle("Error of each RGB render against the spectral reference (cf. the paper's "
                    "Figure 7)")
    _save(plt, figure, path)


def thumbnail(image: np.ndarray) -> np.ndarray:
    """The map at no more than :data:`THUMBNAIL` pixels a side, each the max of its block.

    The figure shows a panel at under 200 pixels; the maximum keeps a single bad pixel
    visible, which a mean or a subsample would hide.  (The EXR maps keep every pixel.)

    Examples
    --------
    >>> thumbnail(np.arange(400.0 * 400).reshape(400, 400)).shape
    (134, 134)
    """
    step = -(-max(image.shape[:2]) // THUMBNAIL)
    if step <= 1:
        return image
    height, width = (-(-n // step) * step for n in image.shape[:2])
    padded = np.pad(image, ((0, height - image.shape[0]), (0, width - image.shape[1])),
                    mode="edge")
    return padded.reshape(height // step, step, width // step, step).max(axis=(1, 3))


def _save(plt, figure, path: Path) -> None:
    with atomic_path(path) as temp:
        figure.savefig(temp, dpi=110, metadata={"Software": None})
    plt.close(figure)


def _gamut_plot(plt, path: Path) -> None:
    """The paper's Figure 1: sRGB and Sharp primaries on the CIE 1976 u′v′ diagram."""
    import colour

    from sharprgb.colorimetry import spectral_locus_xy
    from sharprgb.datasets import load_materials
    from sharprgb.prefilter import Prefilter

    locus = colour.xy_to_Luv_uv(spectral_locus_xy("1931"))
    figure, axis = plt.subplots(figsize=(5.2, 4.8), constrained_layout=True)
    axis.plot(*np.vstack([locus, locus[:1]]).T, color="black", lw=1, label="spectral locus")
    styles = {"srgb": ("tab:blue", "-"), "sharp": ("tab:red", "-"),
              "acescg": ("tab:green", ":"), "rec2020": ("tab:purple", ":")}
    for key, (color, style) in styles.items():
        primaries = colour.xy_to_Luv_uv(np.asarray(get_space(key).primaries))
        axis.plot(*np.vstack([primaries, primaries[:1]]).T, color=color, ls=style,
                  lw=1.6 if style == "-" else 1, label=f"{_label(key)} primaries")
    checker = load_materials("colorchecker")
    XYZ = Prefilter.build(checker.wavelengths, "D65", "xyz").xyz(checker.values)
    points = colour.xy_to_Luv_uv(colour.XYZ_to_xy(XYZ))
    axis.scatter(*points.T, s=10, color="0.3", label="ColorChecker under D65", zorder=3)
    white = colour.xy_to_Luv_uv(np.array([0.3127, 0.3290]))
    axis.scatter(*white, marker="+", s=60, color="black", label="D65")
    axis.set_xlabel("u′")
    axis.set_ylabel("v′")
    axis.set_xlim(-0.05, 0.7)
    axis.set_ylim(-0.05, 0.65)
    axis.set_aspect("equal")
    axis.grid(alpha=0.3)
    axis.legend(fontsize=7, loc="lower right")
    axis.set_title("Sharp vs sRGB primaries, CIE 1976 u′v′ (cf. the paper's Figure 1)")
    _save(plt, figure, path)
