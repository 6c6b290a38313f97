"""What ``sharprgb validate`` leaves behind: EXRs, previews, figures, tables and an HTML page.

Every image is written through OpenImageIO: the renders as scene-linear EXR in their rendering
space (white-balanced to D65, divided by the Lab white ``Y_n`` so 1.0 is the exposure's
white) with the space's ``chromaticities`` attribute, and as PNG previews made by the OCIO
config's ``sRGB - Display`` view from the EXR's color space.  ΔE maps, the error chart and the
u′v′ gamut plot are matplotlib figures.  Files appear atomically (temporary file + rename).
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, atomic_write, ensure_writable_dir, without_write_time
from sharprgb.render.report_table import label as _label
from sharprgb.render.report_table import table_html as _markdown_table_html
from sharprgb.render.report_table import table_markdown
from sharprgb.render.validate import (
    EXACTNESS_THRESHOLD,
    PAPER_TABLE1,
    ValidationResult,
)
from sharprgb.spaces import XYZ_CHROMATICITIES, exr_chromaticities, get_space

__all__ = [
    "DISPLAY",
    "DE_SCALE_MAX",
    "XYZ_CHROMATICITIES",
    "find_ocio_config",
    "DisplayPipeline",
    "chromaticities",
    "write_exr",
    "write_png",
    "ReportWriter",
    "table_markdown",
]

#: The display every preview is made for.
DISPLAY = "sRGB - Display"
#: Top of the ΔE false-color scale (values above are shown at the top color).
DE_SCALE_MAX = 10.0


def find_ocio_config(explicit: str | os.PathLike | None = None):
    """The OCIO config previews go through: ``explicit`` (``--ocio``), else the project's.

    See :mod:`sharprgb.ocio.locate`: ``$SHARPRGB_OCIO``, then ``ocio/config.ocio`` of the
    source tree, else the same config built in memory.  Returns a loaded config.
    """
    from sharprgb.ocio.locate import load_config

    if explicit and not Path(explicit).is_file():
        raise SharpRGBError(f"OCIO config not found: {explicit}")
    return load_config(explicit)


class DisplayPipeline:
    """OCIO display-view processors from scene-linear color spaces to ``sRGB - Display``.

    Parameters
    ----------
    config
        A ``PyOpenColorIO.Config`` or the path of a ``.ocio`` file.
    display
        The display; must exist in the config.
    view
        The view; default: the config's default view of that display.
    """

    def __init__(self, config, display: str = DISPLAY, view: str | None = None) -> None:
        import PyOpenColorIO as OCIO

        self._ocio = OCIO
        if not isinstance(config, OCIO.Config):
            try:
                config = OCIO.Config.CreateFromFile(str(config))
            except OCIO.Exception as error:
                raise SharpRGBError(f"cannot load OCIO config {config}: {error}") from None
        displays = list(config.getDisplays())
        if display not in displays:
            raise SharpRGBError(
                f'the OCIO config has no display "{display}" (it has: {", ".join(displays)})'
            )
        self.config = config
        self.display = display
        self.view = view or config.getDefaultView(display)
        self._processors: dict[str, object] = {}

    def require(self, color_space: str) -> None:
        """Raise now (before any rendering) if the previews of ``color_space`` cannot be made."""
        self._processor(color_space)

    def _processor(self, color_space: str):
        if color_space not in self._processors:
            if self.config.getColorSpace(color_space) is None:
                hint = ""
                if "fitted basis" in color_space:
                    hint = ("; build a config with it (sharprgb ocio build --basis FIT.json "
                            "--output DIR/config.ocio) and pass --ocio DIR/config.ocio")
                raise SharpRGBError(f'the OCIO config has no color space "{color_space}"'
                                    f"{hint}")
            transform = self._ocio.DisplayViewTransform(
                src=color_space, display=self.display, view=self.view
            )
            processor = self.config.getProcessor(transform)
            self._processors[color_space] = processor.getDefaultCPUProcessor()
        return self._processors[color_space]

    def to_display(self, pixels: np.ndarray, color_space: str) -> np.ndarray:
        """Display-encoded float32 copy of ``pixels`` (H, W, 3) in OCIO ``color_space``."""
        image = np.ascontiguousarray(pixels, dtype=np.float32).copy()
        self._processor(color_space).applyRGB(image)
        return image


def chromaticities(space: str) -> tuple[float, ...]:
    """OpenEXR ``chromaticities`` (R, G, B, white xy) of a rendering space."""
    return exr_chromaticities(space)


def write_exr(path: Path, pixels: np.ndarray, space: str, pixel_type: str = "half") -> None:
    """Write scene-linear ``pixels`` (H, W, 3) as EXR with the ``chromaticities`` of ``space``."""
    import OpenImageIO as oiio

    height, width = pixels.shape[:2]
    spec = oiio.ImageSpec(width, height, 3, pixel_type)
    spec.attribute("chromaticities", oiio.TypeDesc("float[8]"), chromaticities(space))
    spec.attribute("compression", "zip")
    spec.attribute("oiio:ColorSpace", get_space(space).ocio_name)
    _write(path, spec, np.ascontiguousarray(pixels, dtype=np.float32))


def write_png(path: Path, display_pixels: np.ndarray) -> None:
    """Write display-encoded ``display_pixels`` (H, W, 3 or 4, 0-1) as an 8-bit PNG."""
    import OpenImageIO as oiio

    height, width, channels = display_pixels.shape
    spec = oiio.ImageSpec(width, height, channels, "uint8")
    _write(path, spec, np.ascontiguousarray(np.clip(display_pixels, 0, 1), dtype=np.float32))


def _write(path: Path, spec, pixels: np.ndarray) -> None:
    import OpenImageIO as oiio

    without_write_time(spec)  # two runs give byte-identical images
    with atomic_path(path) as temp:
        output = oiio.ImageOutput.create(str(temp))
        if output is None or not output.open(str(temp), spec):
            raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")
        ok = output.write_image(pixels)
        output.close()
        if not ok:
            raise SharpRGBError(f"cannot write {path}: {output.geterror()}")


def _case_title(lighting: str, method: str, dominant: str | None) -> str:
    if dominant is None:
        return f"{lighting}, {method}"
    return f"{lighting}, {method} ({dominant} dominant)"


class ReportWriter:
    """Collects the images of a validation run and writes the whole report.

    Use an instance as the ``image_sink`` of :func:`~sharprgb.render.validate.run_validation`,
    then call :meth:`finish` with the result.

    Parameters
    ----------
    out
        Output folder (created).
    display
        The :class:`DisplayPipeline` previews go through.
    """

    def __init__(self, out: str | os.PathLike, display: DisplayPipeline) -> None:
        self.out = ensure_writable_dir(out)
        self.images = ensure_writable_dir(self.out / "images")
        self.figures = ensure_writable_dir(self.out / "figures")
        self.display = display
        self.references: list[dict] = []
        self.renders: list[dict] = []
        self._de94: dict[str, np.ndarray] = {}
        self._de2000: dict[str, np.ndarray] = {}

    def __call__(self, *, kind, key, space, display_xyz, white_Y, de94, de2000, case, shape):
        """Write one image (EXR + PNG preview) and keep its ΔE maps for the figures."""
        color_space = get_space(space)
        pixels = color_space.from_XYZ(display_xyz / white_Y).reshape(*shape, 3)
        write_exr(self.images / f"{key}.exr", pixels, space)
        write_png(self.images / f"{key}.png",
                  self.display.to_display(pixels, color_space.ocio_name))
        entry = {
            "key": key,
            "space": space,
            "lighting": case.lighting.name,
            "method": case.method,
            "dominant": None if case.dominant is None else case.dominant.name,
            "white": case.white_name,
        }
        if kind == "reference":
            self.references.append(entry)
            return
        entry["de94_max"] = float(de94.max())
        self.renders.append(entry)
        self._de94[key] = de94.reshape(shape).astype(np.float32)
        self._de2000[key] = de2000.reshape(shape).astype(np.float32)

    def finish(self, result: ValidationResult) -> dict[str, Path]:
        """Write ``results.json``, ``table.md``, the figures and ``index.html``."""
        paths = {}
        paths["results"] = self.out / "results.json"
        with atomic_write(paths["results"]) as handle:
            json.dump(result.to_json(), handle, indent=1, sort_keys=False)
            handle.write("\n")
        paths["table"] = self.out / "table.md"
        with atomic_write(paths["table"]) as handle:
            handle.write(table_markdown(result))
        paths.update(self._figures(result))
        paths["html"] = self.out / "index.html"
        with atomic_write(paths["html"]) as handle:
            handle.write(self._html(result))
        return paths

    # -- figures -----------------------------------------------------------------------
    def _figures(self, result: ValidationResult) -> dict[str, Path]:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        # A context, not a global update: later figures in the same process keep their style.
        with plt.rc_context({"font.size": 8, "svg.hashsalt": "sharprgb"}):
            return self._draw_figures(plt, result)

    def _draw_figures(self, plt, result: ValidationResult) -> dict[str, Path]:
        paths = {}
        lightings = list(dict.fromkeys(r["lighting"] for r in self.renders))
        for metric, maps in (("de94", self._de94), ("de2000", self._de2000)):
            for lighting in lightings:
                path = self.figures / f"{metric}_{lighting}.png"
                self._error_maps(plt, result, lighting, metric, maps, path)
                paths[f"{metric}_{lighting}"] = path
        paths["chart"] = self.figures / "errors.png"
        self._chart(plt, result, paths["chart"])
        paths["gamut"] = self.figures / "gamut_uv.png"
        _gamut_plot(plt, paths["gamut"])
        return paths

    def _error_maps(self, plt, result, lighting, metric, maps, path) -> None:
        renders = [r for r in self.renders if r["lighting"] == lighting]
        cases = list(dict.fromkeys((r["method"], r["dominant"]) for r in renders))
        spaces = list(result.spaces)
        figure, axes = plt.subplots(
            len(cases), len(spaces), figsize=(1.6 * len(spaces) + 0.9, 1.6 * len(cases) + 0.5),
            squeeze=False, constrained_layout=True,
        )
        image = None
        for i, (method, dominant) in enumerate(cases):
            for j, space in enumerate(spaces):
                axis = axes[i, j]
                axis.set_xticks([])
                axis.set_yticks([])
                match = [r for r in renders if (r["method"], r["dominant"], r["space"])
                         == (method, dominant, space)]
                if not match:
                    axis.set_visible(False)
                    continue
                image = axis.imshow(_thumbnail(maps[match[0]["key"]]), cmap="inferno",
                                    vmin=0, vmax=DE_SCALE_MAX, interpolation="nearest")
                row = result.row(lighting, method, dominant, space, None)
                p50, p98 = (row.de94_p50, row.de94_p98) if metric == "de94" else (
                    row.de2000_p50, row.de2000_p98)
                axis.set_title(f"{_label(space)}: {p50:.2f} / {p98:.2f}", fontsize=7)
                if j == 0:
                    axis.set_ylabel(method if dominant is None else f"{method}\n{dominant} dom.",
                                    fontsize=7)
        name = "ΔE*94" if metric == "de94" else "ΔE2000"
        if image is not None:
            bar = figure.colorbar(image, ax=axes, shrink=0.8, extend="max")
            bar.set_label(f"{name} (scale clipped at {DE_SCALE_MAX:g})")
        figure.suptitle(f"{name} per pixel, {lighting} (titles: 50th / 98th percentile)")
        _save(plt, figure, path)

    def _chart(self, plt, result: ValidationResult, path: Path) -> None:
        groups = list(dict.fromkeys((r.lighting, r.method, r.dominant) for r in result.rows))
        spaces = list(result.spaces)
        figure, axes = plt.subplots(2, 1, figsize=(8.5, 5.6), constrained_layout=True)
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

    # -- HTML ----------------------------------------------------------------------------
    def _html(self, result: ValidationResult) -> str:
        e = html.escape
        exact = result.exactness
        verdict = {True: "holds", False: "FAILS", None: "not checked"}[exact["passed"]]
        parts = [
            "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
            f"<title>sharprgb validation: {e(result.scene)}</title>",
            "<style>body{font-family:sans-serif;max-width:1200px;margin:1em auto;padding:0 1em}"
            "table{border-collapse:collapse;font-size:90%}td,th{border:1px solid #ccc;"
            "padding:2px 6px;text-align:right}th{background:#eee}td.l{text-align:left}"
            "img{max-width:100%}.grid img{width:150px;height:auto}.grid td{text-align:center;"
            "font-size:75%}.ok{color:#060}.bad{color:#a00}</style></head><body>",
            f"<h1>Spectral prefiltering validation: scene “{e(result.scene)}”</h1>",
            f"<p>{result.resolution[0]}×{result.resolution[1]} pixels, spectral reference on "
            f"{result.bands} bands ({e(result.spectral['sampling'])}, "
            f"{result.spectral['first_nm']:g}–{result.spectral['last_nm']:g} nm). "
            "Direct lighting from point lights with exact shadows plus one mirror bounce: "
            "<b>no interreflections</b>, unlike the paper's path-traced Table 1.</p>",
            f"<h2>Exactness: <span class='{'bad' if exact['passed'] is False else 'ok'}'>"
            f"{verdict}</span></h2>",
            "" if exact["applies"] else
            "<p>The reference used coarse box bands, so the numbers below measure that "
            "quadrature as well; the exactness bound applies to the default 1 nm reference."
            "</p>",
            "<p>Where the theory says prefiltering is exact (single illuminant or pixels lit "
            "only by the dominant one, diffuse and neutral-specular surfaces) every rendering "
            f"space must match the spectral reference to ΔE94 &lt; {EXACTNESS_THRESHOLD:g}. "
            f"Worst such pixel: ΔE94 = {exact['worst_de94']:.2e}. Gold and pixels reached by "
            "another illuminant are listed separately: they are where RGB rendering is "
            "approximate.</p>",
            self._exactness_table(result),
            "<h2>ΔE*94 against the spectral reference (ours, paper in brackets)</h2>",
            _markdown_table_html(result),
            "<p>Each cell: 50th / 98th percentile over all pixels. The Lab white is D65 at "
            f"Y<sub>n</sub> = the {result.lab_white['Y_percentile']:g}th percentile of the "
            "reference luminance of the lighting (also the previews' exposure).</p>",
            "<h2>Errors by space and method</h2><img src='figures/errors.png' alt='chart'>",
            "<h2>Median ΔE*94 by surface</h2><p>Neutral surfaces are nearly exact in every "
            "method once the image is white-balanced, so the share of the image they cover "
            "sets the medians above; the colored walls and the spheres carry the errors.</p>",
            self._surface_table(result),
        ]
        for lighting in dict.fromkeys(r["lighting"] for r in self.renders):
            parts.append(f"<h2>{e(lighting)}: renders and ΔE maps</h2>")
            parts.append(self._image_grid(result, lighting))
            parts.append(f"<p><img src='figures/de94_{e(lighting)}.png' alt='ΔE94 maps'></p>")
            parts.append(f"<p><a href='figures/de2000_{e(lighting)}.png'>ΔE2000 maps</a></p>")
        parts += [
            "<h2>Gamuts</h2><p>The Sharp primaries enclose more of the spectral locus than "
            "sRGB's, and their sharper (more spectrally narrow) sensitivities are what makes "
            "von Kries white balance and per-channel products accurate.</p>"
            "<img src='figures/gamut_uv.png' alt='gamut'>",
            "<h2>How to read this</h2><ul>"
            "<li><b>naive</b>: material colors as under equal-energy light, lights in their own "
            "colors, white-balanced after rendering from the lighting's white (for both lights, "
            "their lumen-weighted combined white).</li>"
            "<li><b>prefiltered</b>: materials integrated under the dominant illuminant and "
            "white-balanced to D65 before rendering (XYZ: balanced after), the other light "
            "relative to it.</li>"
            "<li>Every reference is the spectral XYZ taken through the same Sharp von Kries "
            "step from the same white as the render it is compared with.</li>"
            "<li>Images: <code>images/*.exr</code> are scene-linear in their rendering space "
            "(chromaticities attribute set), divided by Y<sub>n</sub>; the PNGs went through "
            f"the OCIO view “{e(self.display.view)}” of “{e(self.display.display)}”.</li></ul>",
            "</body></html>\n",
        ]
        return "\n".join(parts)

    def _surface_table(self, result: ValidationResult) -> str:
        names = list(result.geometry["surface_pixels"])
        names = [n for n in names if result.geometry["surface_pixels"][n]]
        total = result.geometry["pixels"]
        rows = ["<table><tr><th>lighting</th><th>method</th><th>space</th>"
                + "".join(f"<th>{html.escape(n)}<br>"
                          f"{100 * result.geometry['surface_pixels'][n] / total:.0f} %</th>"
                          for n in names) + "</tr>"]
        for entry in result.by_surface:
            method = entry["method"] + (f", {entry['dominant']}" if entry["dominant"]
                                        and entry["lighting"] == "both" else "")
            cells = "".join(
                f"<td>{entry['surfaces'][n]['de94_p50']:.2f}</td>" if n in entry["surfaces"]
                else "<td>–</td>" for n in names
            )
            rows.append(f"<tr><td class='l'>{html.escape(entry['lighting'])}</td>"
                        f"<td class='l'>{html.escape(method)}</td>"
                        f"<td class='l'>{_label(entry['space'])}</td>{cells}</tr>")
        rows.append("</table>")
        return "\n".join(rows)

    def _exactness_table(self, result: ValidationResult) -> str:
        rows = ["<table><tr><th>lighting</th><th>dominant</th><th>space</th>"
                "<th>exact-class pixels</th><th>max ΔE94</th><th>gold pixels</th>"
                "<th>gold p50 / p98 / max</th><th>other-light pixels</th>"
                "<th>other-light p50 / p98 / max</th></tr>"]

        def triple(stats):
            if not stats["pixels"]:
                return "–"
            return (f"{stats['de94_p50']:.2f} / {stats['de94_p98']:.2f} / "
                    f"{stats['de94_max']:.2f}")

        for case in result.exactness["cases"]:
            exact = case["expected_exact"]
            mark = "ok" if (exact["de94_max"] or 0) < EXACTNESS_THRESHOLD else "bad"
            rows.append(
                f"<tr><td class='l'>{html.escape(case['lighting'])}</td>"
                f"<td class='l'>{html.escape(case['dominant'])}</td>"
                f"<td class='l'>{_label(case['space'])}</td><td>{exact['pixels']}</td>"
                f"<td class='{mark}'>{(exact['de94_max'] or 0):.1e}</td>"
                f"<td>{case['gold']['pixels']}</td><td>{triple(case['gold'])}</td>"
                f"<td>{case['other_light']['pixels']}</td><td>{triple(case['other_light'])}</td>"
                "</tr>"
            )
        rows.append("</table>")
        return "\n".join(rows)

    def _image_grid(self, result: ValidationResult, lighting: str) -> str:
        e = html.escape
        cells = ["<table class='grid'><tr>"]
        for reference in (r for r in self.references if r["lighting"] == lighting):
            key = e(reference["key"])
            cells.append(
                f"<td><a href='images/{key}.png'><img src='images/{key}.png' alt='{key}'></a>"
                f"<br>spectral reference<br>({e(reference['white'])} white) "
                f"<a href='images/{key}.exr'>EXR</a></td>"
            )
        cells.append("</tr></table><table class='grid'>")
        renders = [r for r in self.renders if r["lighting"] == lighting]
        for method, dominant in dict.fromkeys((r["method"], r["dominant"]) for r in renders):
            cells.append(f"<tr><td>{e(_case_title(lighting, method, dominant))}</td>")
            for space in result.spaces:
                match = [r for r in renders if (r["method"], r["dominant"], r["space"])
                         == (method, dominant, space)]
                if not match:
                    cells.append("<td></td>")
                    continue
                key = e(match[0]["key"])
                row = result.row(lighting, method, dominant, space, None)
                cells.append(
                    f"<td><a href='images/{key}.png'><img src='images/{key}.png' alt='{key}'>"
                    f"</a><br>{_label(space)}: {row.de94_p50:.2f} / {row.de94_p98:.2f} "
                    f"<a href='images/{key}.exr'>EXR</a></td>"
                )
            cells.append("</tr>")
        cells.append("</table>")
        return "\n".join(cells)


#: Largest side of a ΔE map panel in the figures (a panel is ~1.6 in at 110 dpi).
THUMBNAIL = 192


def _thumbnail(image: np.ndarray) -> np.ndarray:
    """The map at no more than :data:`THUMBNAIL` pixels a side, each the max of its block.

    The figure shows a panel at under 200 pixels; the maximum keeps a single bad pixel
    visible, which a mean or a subsample would hide.  (The EXR maps keep every pixel.)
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
