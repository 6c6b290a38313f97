"""The pictures docs/palettes.md shows, made by the palette code itself (for ``make artifacts``)."""

from __future__ import annotations

from pathlib import Path

from sharprgb.palette.compute import compute_palette
from sharprgb.palette.formats import WriteOptions, write_palette
from sharprgb.palette.materials import gather_materials

__all__ = ["DOC_FIGURES", "write_doc_figures"]

#: File name → (illuminant, space, format) of each picture, all of the ColorChecker plus gold.
DOC_FIGURES: dict[str, tuple[str, str, str]] = {
    "colorchecker_gold_FL2_sharp_compare.png": ("FL2", "sharp", "compare"),
    "colorchecker_gold_FL2_srgb_compare.png": ("FL2", "srgb", "compare"),
    "colorchecker_gold_A_sharp_chart.png": ("A", "sharp", "png"),
}

#: Where the docs keep them, relative to the repository root.
DOC_FOLDER = Path("docs") / "images" / "palettes"


def write_doc_figures(folder: str | Path = DOC_FOLDER) -> list[Path]:
    """Write every picture of :data:`DOC_FIGURES` into ``folder``; return the paths.

    The same as ``sharprgb palette -m colorchecker -m gold -i FL2 -i A -s sharp -s srgb
    -f png -f compare --out-dir ...`` with the files renamed.
    """
    materials = gather_materials(["colorchecker", "gold"])
    options = WriteOptions()
    folder = Path(folder)
    written = []
    for name, (illuminant, space, fmt) in DOC_FIGURES.items():
        palette = compute_palette(materials, illuminant, space)
        written.append(write_palette(palette, fmt, folder / name, options))
    return written


if __name__ == "__main__":
    for path in write_doc_figures():
        print(path)
