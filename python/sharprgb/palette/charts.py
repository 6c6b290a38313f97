"""Swatch charts to check a palette by eye: linear EXR, labelled PNG, naive-vs-prefiltered PNG.

Patches are laid out like the ColorChecker (six per row, in input order).  The EXR holds the
rendering-space values themselves (float32, no labels) with the space's primaries and white in
its ``chromaticities`` attribute; the PNGs hold what the OCIO config's ``sRGB - Display`` view
makes of the colors, 8-bit, with each patch's name below it.  The comparison chart splits every
patch: left half the naive render under the illuminant (white-balanced after rendering), right
half the prefiltered one (exact for direct light), with their ΔE2000 in the label.

Every image is written by OpenImageIO.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import matplotlib
import numpy as np
import OpenImageIO as oiio

from sharprgb.colorimetry import display_white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, without_write_time
from sharprgb.palette.compute import Palette
from sharprgb.palette.display import DisplayEncoder, clip_flags
from sharprgb.spaces import exr_chromaticities as exr_chromaticities_of

__all__ = [
    "ChartLayout",
    "chart_layout",
    "exr_chromaticities",
    "write_exr_chart",
    "write_png_chart",
    "write_comparison_chart",
]

#: Chart geometry in pixels.
PATCH = 112
GAP = 14
LABEL = 36
TITLE = 44
COLUMNS = 6
FONT_SIZE = 12
#: Background, as a fraction of the white reflector (dark enough for white labels).
BACKGROUND = 0.05


@dataclass(frozen=True)
class ChartLayout:
    """Where each patch sits: ``boxes[i] = (x0, y0, x1, y1)`` (x1, y1 exclusive)."""

    width: int
    height: int
    boxes: tuple[tuple[int, int, int, int], ...]

    def label_origin(self, i: int) -> tuple[int, int]:
        """Left end of the baseline of patch ``i``'s first label line."""
        x0, _, _, y1 = self.boxes[i]
        return x0, y1 + FONT_SIZE + 3


def chart_layout(count: int, columns: int = COLUMNS) -> ChartLayout:
    """The layout of a chart of ``count`` patches.

    Examples
    --------
    >>> layout = chart_layout(24)
    >>> len(layout.boxes), layout.boxes[6][:2] == (14, 44 + 14 + 112 + 36 + 14)
    (24, True)
    """
    if count < 1:
        raise SharpRGBError("a chart needs at least one material")
    columns = min(columns, max(count, 3))
    rows = -(-count // columns)
    width = GAP + columns * (PATCH + GAP)
    height = TITLE + GAP + rows * (PATCH + LABEL + GAP)
    boxes = []
    for i in range(count):
        row, column = divmod(i, columns)
        x0 = GAP + column * (PATCH + GAP)
        y0 = TITLE + GAP + row * (PATCH + LABEL + GAP)
        boxes.append((x0, y0, x0 + PATCH, y0 + PATCH))
    return ChartLayout(width, height, tuple(boxes))


def exr_chromaticities(palette: Palette) -> tuple[float, ...]:
    """OpenEXR ``chromaticities`` (rx, ry, gx, gy, bx, by, wx, wy) of the palette's space.

    For the XYZ method the values are XYZ-like, so the CIE XYZ convention of the OpenEXR
    documentation is used (red (1, 0), green (0, 1), blue (0, 0), white (1/3, 1/3)).
    """
    return exr_chromaticities_of(palette.space)


def _white_in_space(palette: Palette) -> np.ndarray:
    """The white reflector's value in the palette's own terms (XYZ method: (1, 1, 1))."""
    if palette.space.key == "xyz":
        return np.ones(3)
    return _display_white(palette)


def _display_white(palette: Palette) -> np.ndarray:
    """The display white (what a white reflector is shown as), in the rendering space."""
    white = display_white_XYZ(palette.display_white, palette.observer)
    return palette.space.from_XYZ(white)


def _display_background(palette: Palette, encoder: DisplayEncoder) -> np.ndarray:
    return encoder.encode(BACKGROUND * _display_white(palette), palette.space.ocio_name)


def _canvas(layout: ChartLayout, background: np.ndarray) -> np.ndarray:
    image = np.empty((layout.height, layout.width, 3), dtype=np.float32)
    image[...] = background
    return image


def _paint(image: np.ndarray, layout: ChartLayout, colors: np.ndarray, half: str = "") -> None:
    for (x0, y0, x1, y1), color in zip(layout.boxes, colors, strict=True):
        if half == "left":
            x1 = (x0 + x1) // 2
        elif half == "right":
            x0 = (x0 + x1) // 2
        if np.all(np.isfinite(color)):
            image[y0:y1, x0:x1] = color


def _title(palette: Palette, what: str) -> str:
    source = palette.materials.inputs
    inputs = ", ".join(i.argument for i in source[:3]) + (" ..." if len(source) > 3 else "")
    return f"{inputs} under {palette.illuminant.name}: {what}, in {palette.space.ocio_name}"


def write_exr_chart(palette: Palette, path: str | Path) -> Path:
    """Write the linear chart (rendering-space float32 values) as an OpenEXR file."""
    layout = chart_layout(len(palette.names))
    image = _canvas(layout, BACKGROUND * _white_in_space(palette))
    _paint(image, layout, palette.rgb.astype(np.float32))
    spec = oiio.ImageSpec(layout.width, layout.height, 3, oiio.FLOAT)
    spec.attribute("chromaticities", oiio.TypeDesc("float[8]"), exr_chromaticities(palette))
    spec.attribute("oiio:ColorSpace", palette.space.ocio_name)
    spec.attribute("compression", "zip")
    spec.attribute("sharprgb:illuminant", palette.illuminant.name)
    spec.attribute("sharprgb:materials", "; ".join(palette.names))
    spec.attribute("ImageDescription", _title(palette, "prefiltered, scene-linear"))
    _write(image, spec, path)
    return Path(path)


def _write(image: np.ndarray, spec: oiio.ImageSpec, path: str | Path) -> None:
    without_write_time(spec)
    with atomic_path(path) as temp:
        output = oiio.ImageOutput.create(str(temp))
        if output is None or not output.open(str(temp), spec):
            raise SharpRGBError(f"cannot write {path}: {oiio.geterror()}")
        try:
            if not output.write_image(image):
                raise SharpRGBError(f"cannot write {path}: {output.geterror()}")
        finally:
            output.close()


def _write_buffer(buffer: oiio.ImageBuf, path: str | Path, fmt) -> None:
    without_write_time(buffer.specmod())
    with atomic_path(path) as temp:
        if not buffer.write(str(temp), fmt):
            raise SharpRGBError(f"cannot write {path}: {buffer.geterror()}")


@lru_cache(maxsize=1)
def _font() -> str:
    """DejaVu Sans (it has Δ), shipped with matplotlib; OpenImageIO's default otherwise."""
    path = Path(matplotlib.get_data_path()) / "fonts" / "ttf" / "DejaVuSans.ttf"
    return str(path) if path.is_file() else ""


@lru_cache(maxsize=4096)
def _fit(text: str, width: int, size: int = FONT_SIZE) -> str:
    """``text``, shortened with an ellipsis until it is at most ``width`` pixels wide."""
    if _text_width(text, size) <= width:
        return text
    while text and _text_width(text + "…", size) > width:
        text = text[:-1]
    return text + "…"


def _text_width(text: str, size: int = FONT_SIZE) -> int:
    return oiio.ImageBufAlgo.text_size(text, size, _font()).width


def _text(
    buffer: oiio.ImageBuf,
    x: int,
    y: int,
    text: str,
    color=(0.92, 0.92, 0.92),
    size: int = FONT_SIZE,
) -> None:
    if not _font():
        text = text.replace("Δ", "d")
    oiio.ImageBufAlgo.render_text(buffer, x, y, text, size, _font(), color)


def _display_buffer(image: np.ndarray) -> oiio.ImageBuf:
    """An 8-bit buffer of display-encoded ``image`` (rounded to nearest, clipped to [0, 1])."""
    height, width = image.shape[:2]
    codes = np.rint(np.clip(image, 0.0, 1.0) * 255.0).astype(np.uint8)
    buffer = oiio.ImageBuf(oiio.ImageSpec(width, height, 3, oiio.UINT8))
    buffer.set_pixels(oiio.ROI(0, width, 0, height), codes)
    return buffer


def _encoded(palette: Palette, encoder: DisplayEncoder, method: str) -> np.ndarray:
    rendered = palette.space.from_XYZ(palette.rendered_XYZ(method))
    return encoder.encode(rendered, palette.space.ocio_name)


def _png_spec(buffer: oiio.ImageBuf, palette: Palette, encoder: DisplayEncoder, title: str):
    buffer.specmod().attribute("oiio:ColorSpace", "sRGB")
    buffer.specmod().attribute("ImageDescription", f"{title}; {encoder.describe()}")


def write_png_chart(palette: Palette, path: str | Path, encoder: DisplayEncoder) -> Path:
    """Write the labelled chart through the OCIO ``sRGB - Display`` view as an 8-bit PNG.

    Patches that the display cannot show get "(clipped)" after their name.
    """
    layout = chart_layout(len(palette.names))
    encoded = _encoded(palette, encoder, "prefiltered")
    clipped = clip_flags(encoded)
    background = _display_background(palette, encoder)
    image = _canvas(layout, background)
    _paint(image, layout, encoded.astype(np.float32))
    buffer = _display_buffer(image)
    title = _title(palette, "prefiltered")
    _text(buffer, GAP, 28, _fit(title, layout.width - 2 * GAP, 15), size=15)
    for i, name in enumerate(palette.names):
        x, y = layout.label_origin(i)
        _text(buffer, x, y, _fit(name, PATCH))
        if clipped[i]:
            _text(buffer, x, y + FONT_SIZE + 3, "(clipped)", color=(1.0, 0.62, 0.2))
    _png_spec(buffer, palette, encoder, title)
    _write_buffer(buffer, path, oiio.UINT8)
    return Path(path)


def write_comparison_chart(palette: Palette, path: str | Path, encoder: DisplayEncoder) -> Path:
    """Write the naive (left half) vs prefiltered (right half) chart as an 8-bit PNG.

    Both halves are the material lit by the dominant illuminant alone and shown at the display
    white; the label gives their ΔE2000 (orange from 5 up, where side-by-side differences
    are plainly visible).  Pass-through RGB materials have no naive render: their left half is
    left as background.
    """
    layout = chart_layout(len(palette.names))
    naive = _encoded(palette, encoder, "naive")
    prefiltered = _encoded(palette, encoder, "prefiltered")
    background = _display_background(palette, encoder)
    image = _canvas(layout, background)
    _paint(image, layout, naive.astype(np.float32), "left")
    _paint(image, layout, prefiltered.astype(np.float32), "right")
    buffer = _display_buffer(image)
    title = _title(palette, "naive (left) vs prefiltered (right)")
    _text(buffer, GAP, 28, _fit(title, layout.width - 2 * GAP, 15), size=15)
    for i, name in enumerate(palette.names):
        x, y = layout.label_origin(i)
        _text(buffer, x, y, _fit(name, PATCH))
        value = palette.delta_e[i]
        if np.isfinite(value):
            color = (1.0, 0.62, 0.2) if value >= 5 else (0.92, 0.92, 0.92)
            _text(buffer, x, y + FONT_SIZE + 3, f"ΔE2000 {value:.1f}", color=color)
        else:
            _text(buffer, x, y + FONT_SIZE + 3, "no spectrum", color=(0.6, 0.6, 0.6))
    _png_spec(buffer, palette, encoder, title)
    _write_buffer(buffer, path, oiio.UINT8)
    return Path(path)
