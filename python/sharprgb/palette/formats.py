"""The palette file formats by name: what each writes, its file name, and the writer to call."""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from sharprgb.errors import SharpRGBError, UnknownNameError, closest_names
from sharprgb.palette.compute import Palette
from sharprgb.palette.display import DisplayEncoder

__all__ = [
    "Format",
    "FORMATS",
    "WriteOptions",
    "resolve_formats",
    "format_for_path",
    "write_palette",
]


@dataclass
class WriteOptions:
    """Settings some writers need; the display encoder is created on first use."""

    shader: str = "open_pbr_surface"
    mtlx_colorspace: str = "acescg"
    extra_provenance: dict = field(default_factory=dict)
    encoder: DisplayEncoder | None = None

    def display_encoder(self) -> DisplayEncoder:
        """The OCIO display encoder (loads the config once)."""
        if self.encoder is None:
            self.encoder = DisplayEncoder()
        return self.encoder


def _csv(palette, path, options):
    from sharprgb.palette.tabular import write_csv

    return write_csv(palette, path)


def _json(palette, path, options):
    from sharprgb.palette.tabular import write_json

    return write_json(palette, path, options.extra_provenance)


def _mtlx(palette, path, options):
    from sharprgb.palette.materialx import write_materialx

    return write_materialx(palette, path, options.shader, options.mtlx_colorspace)


def _usda(palette, path, options):
    from sharprgb.palette.usd import write_usd

    return write_usd(palette, path)


def _cxf(palette, path, options):
    from sharprgb.palette.cxf_writer import write_cxf

    return write_cxf(palette, path)


def _swatch_writer(name: str):
    def write(palette, path, options):
        from sharprgb.palette import swatches

        swatch_set = swatches.swatch_set(palette, options.display_encoder())
        return getattr(swatches, f"write_{name}")(swatch_set, path)

    return write


def _exr(palette, path, options):
    from sharprgb.palette.charts import write_exr_chart

    return write_exr_chart(palette, path)


def _png(palette, path, options):
    from sharprgb.palette.charts import write_png_chart

    return write_png_chart(palette, path, options.display_encoder())


def _compare(palette, path, options):
    from sharprgb.palette.charts import write_comparison_chart

    return write_comparison_chart(palette, path, options.display_encoder())


@dataclass(frozen=True)
class Format:
    """A palette format: its name, the file-name ending, what it holds and its writer."""

    name: str
    ending: str
    description: str
    writer: Callable[[Palette, Path, WriteOptions], Path]
    display_referred: bool = False


#: Every format, in the order ``--format all`` writes them.
FORMATS: dict[str, Format] = {
    f.name: f
    for f in (
        Format(
            "csv", ".csv", "scene-linear table: name,r,g,b, naive, ΔE2000, gamut, edge tints", _csv
        ),
        Format(
            "json",
            ".json",
            "scene-linear values with full provenance (schema sharprgb-palette/1)",
            _json,
        ),
        Format(
            "mtlx",
            ".mtlx",
            "MaterialX: one open_pbr_surface (or standard_surface) per swatch",
            _mtlx,
        ),
        Format("usda", ".usda", "USD: one UsdPreviewSurface material per swatch", _usda),
        Format(
            "cxf",
            ".cxf",
            "CxF3 (ISO 17972-1): spectra and prefiltered RGB (CustomColorSpace) per swatch",
            _cxf,
        ),
        Format(
            "ase",
            ".ase",
            "Adobe Swatch Exchange, display-encoded sRGB floats",
            _swatch_writer("ase"),
            True,
        ),
        Format(
            "gpl",
            ".gpl",
            "GIMP / Inkscape palette, display-encoded 8-bit sRGB",
            _swatch_writer("gpl"),
            True,
        ),
        Format("kpl", ".kpl", "Krita palette, display-encoded sRGB", _swatch_writer("kpl"), True),
        Format(
            "css",
            ".css",
            "CSS custom properties, display-encoded #rrggbb",
            _swatch_writer("css"),
            True,
        ),
        Format(
            "exr", ".exr", "linear swatch chart in the rendering space (with chromaticities)", _exr
        ),
        Format("png", ".png", "labelled swatch chart through the sRGB - Display view", _png, True),
        Format(
            "compare",
            "_compare.png",
            "naive vs prefiltered chart through the sRGB - Display view",
            _compare,
            True,
        ),
    )
}

_ALIASES = {
    "usd": "usda",
    "materialx": "mtlx",
    "chart": "png",
    "comparison": "compare",
    "gimp": "gpl",
    "krita": "kpl",
    "adobe": "ase",
}


def resolve_formats(names: Sequence[str]) -> list[str]:
    """Format names from ``--format`` values (comma lists, ``all``, aliases), in order, unique.

    Examples
    --------
    >>> resolve_formats(["csv,json", "usd", "csv"])
    ['csv', 'json', 'usda']
    """
    out: list[str] = []
    for value in names:
        for part in str(value).split(","):
            key = part.strip().lower()
            if not key:
                continue
            if key == "all":
                chosen = list(FORMATS)
            else:
                key = _ALIASES.get(key, key)
                if key not in FORMATS:
                    raise UnknownNameError(
                        "palette format",
                        part.strip(),
                        closest_names(part.strip(), [*FORMATS, "all"]),
                    )
                chosen = [key]
            out.extend(c for c in chosen if c not in out)
    return out


def format_for_path(path: str | Path) -> str:
    """The format a file name asks for (``p.csv`` → ``csv``, ``x_compare.png`` → ``compare``)."""
    name = Path(path).name.lower()
    for fmt in sorted(FORMATS.values(), key=lambda f: -len(f.ending)):
        if name.endswith(fmt.ending):
            return fmt.name
    if name.endswith(".usd"):
        return "usda"
    raise SharpRGBError(
        f"cannot tell the format of {path} from its name; add --format ({', '.join(FORMATS)})"
    )


def write_palette(
    palette: Palette, fmt: str, path: str | Path, options: WriteOptions | None = None
) -> Path:
    """Write ``palette`` in format ``fmt`` to ``path`` (atomically); return the path."""
    options = options or WriteOptions()
    return FORMATS[fmt].writer(palette, Path(path), options)
