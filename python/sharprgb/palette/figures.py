"""The pictures docs/palettes.md shows, made by the palette code itself (for ``make artifacts``)."""

from __future__ import annotations

from pathlib import Path

from sharprgb.palette.compute import compute_palette
from sharprgb.palette.formats import WriteOptions, write_palette
from sharprgb.palette.materials import gather_materials

__all__ = ["DOC_FIGURES", "INCONSTANCY_FIGURE", "write_doc_figures"]

#: File name → (illuminant, space, format) of each picture, all of the ColorChecker plus gold.
DOC_FIGURES: dict[str, tuple[str, str, str]] = {
    "colorchecker_gold_FL2_sharp_compare.png": ("FL2", "sharp", "compare"),
    "colorchecker_gold_FL2_srgb_compare.png": ("FL2", "srgb", "compare"),
    "colorchecker_gold_A_sharp_chart.png": ("A", "sharp", "png"),
}

#: The color inconstancy chart: the same materials, reference A, test lamps FL2 and LED-B3.
INCONSTANCY_FIGURE = "colorchecker_gold_inconstancy_A_FL2_LED-B3.png"
INCONSTANCY_LAMPS = ("A", "FL2", "LED-B3")

#: Where the docs keep them, relative to the repository root.
DOC_FOLDER = Path("docs") / "images" / "palettes"


def write_doc_figures(folder: str | Path = DOC_FOLDER) -> list[Path]:
    """Write every picture of :data:`DOC_FIGURES` and the inconstancy chart; return the paths.

    The same as ``sharprgb palette -m colorchecker -m gold -i FL2 -i A -s sharp -s srgb
    -f png -f compare --out-dir ...`` and ``sharprgb palette --inconstancy -m colorchecker
    -m gold -i A -i FL2 -i LED-B3 --out-dir ...`` with the files renamed.
    """
    from sharprgb.palette.inconstancy import compute_inconstancy
    from sharprgb.palette.inconstancy_report import write_inconstancy_chart

    materials = gather_materials(["colorchecker", "gold"])
    options = WriteOptions()
    folder = Path(folder)
    written = []
    for name, (illuminant, space, fmt) in DOC_FIGURES.items():
        palette = compute_palette(materials, illuminant, space)
        written.append(write_palette(palette, fmt, folder / name, options))
    report = compute_inconstancy(materials, INCONSTANCY_LAMPS)
    written.append(
        write_inconstancy_chart(report, folder / INCONSTANCY_FIGURE, options.display_encoder())
    )
    return written


if __name__ == "__main__":
    for path in write_doc_figures():
        print(path)
