"""What ``sharprgb validate`` leaves behind: EXRs, previews, figures, tables and an HTML page.

Every image is written through OpenImageIO: the renders as scene-linear EXR in their rendering
space (white-balanced to D65, divided by the Lab white ``Y_n`` so 1.0 is the exposure's
white) with the space's ``chromaticities`` attribute, and as PNG previews made by the OCIO
config's ``sRGB - Display`` view from the EXR's color space, on a worker thread while the run
goes on.  ΔE maps, the error chart and the u′v′ gamut plot are matplotlib figures
(:mod:`sharprgb.render.report_figures`).  Files appear atomically (temporary file + rename).
"""

from __future__ import annotations

import html
import json
import os
from collections import deque
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, atomic_write, ensure_writable_dir, without_write_time
from sharprgb.render.report_figures import DE_SCALE_MAX, write_figures
from sharprgb.render.report_table import label as _label
from sharprgb.render.report_table import table_html as _markdown_table_html
from sharprgb.render.report_table import table_markdown
from sharprgb.render.validate import EXACTNESS_THRESHOLD, ValidationResult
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
#: Images a :class:`ReportWriter` holds queued for writing at most (each is P x 3 floats).
PENDING_IMAGES = 3
#: OpenImageIO attributes of the PNG previews (libpng's "sub" filter, zlib level 4).
PNG_SETTINGS = {"png:filter": 16, "png:compressionLevel": 4}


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
    # One row filter instead of libpng's adaptive choice of all five: ~3x faster to write,
    # files ~20 % larger, pixels the same.
    for name, value in PNG_SETTINGS.items():
        spec.attribute(name, value)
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
        # Images are written on one worker thread while the next render is computed
        # (OpenImageIO and OCIO work outside the GIL); at most PENDING_IMAGES wait.
        self._pool = ThreadPoolExecutor(1, thread_name_prefix="sharprgb-report")
        self._pending: deque = deque()

    def __call__(self, *, kind, key, space, display_xyz, white_Y, de94, de2000, case, shape):
        """Queue one image (EXR + PNG preview) and keep its ΔE maps for the figures."""
        while len(self._pending) >= PENDING_IMAGES:
            self._pending.popleft().result()
        self._pending.append(self._pool.submit(self._write_image, key, space, display_xyz,
                                               white_Y, shape))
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

    def _write_image(self, key: str, space: str, display_xyz: np.ndarray, white_Y: float,
                     shape: tuple[int, int]) -> None:
        color_space = get_space(space)
        # A C-contiguous matrix: numpy's (P, 3) @ (3, 3).T skips BLAS and is ~10x slower.
        matrix = np.ascontiguousarray(color_space.matrix_from_XYZ_D65.T)
        pixels = ((display_xyz / white_Y) @ matrix).reshape(*shape, 3)
        write_exr(self.images / f"{key}.exr", pixels, space)
        write_png(self.images / f"{key}.png",
                  self.display.to_display(pixels, color_space.ocio_name))

    def wait(self) -> None:
        """Block until every queued image is written (re-raising a write's error)."""
        while self._pending:
            self._pending.popleft().result()

    def finish(self, result: ValidationResult) -> dict[str, Path]:
        """Write ``results.json``, ``table.md``, the figures and ``index.html``."""
        self.wait()  # a failed image write stops the report before results.json
        paths = {}
        paths["results"] = self.out / "results.json"
        with atomic_write(paths["results"]) as handle:
            json.dump(result.to_json(), handle, indent=1, sort_keys=False)
            handle.write("\n")
        paths["table"] = self.out / "table.md"
        with atomic_write(paths["table"]) as handle:
            handle.write(table_markdown(result))
        maps = {"de94": self._de94, "de2000": self._de2000}
        paths.update(write_figures(result, self.renders, maps, self.figures))
        paths["html"] = self.out / "index.html"
        with atomic_write(paths["html"]) as handle:
            handle.write(self._html(result))
        return paths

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
