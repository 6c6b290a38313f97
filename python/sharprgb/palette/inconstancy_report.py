"""The color inconstancy report's outputs: CSV, JSON, a rich table and a side-by-side chart.

Files (``write_inconstancy``): ``inconstancy.csv`` (one row per swatch, worst first:
``name, kind, max_delta_e2000, worst_lamp, delta_e2000_<lamp>...``, then one row per
metamerism pair, ``kind`` = ``pair``), ``inconstancy.json`` (schema ``sharprgb-inconstancy``
1: settings, inputs, swatches with their CIELAB under every lamp, pairs) and
``inconstancy.png`` — per swatch (worst first) and test lamp, the swatch as seen under the
reference lamp (left) beside it under the test lamp (right), each adapted to its own lamp,
through the OCIO config's ``sRGB - Display`` view, with the ΔE2000.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
from rich.table import Table

from sharprgb import __version__
from sharprgb.io_utils import atomic_write, ensure_writable_dir
from sharprgb.palette.display import DisplayEncoder, clip_flags
from sharprgb.palette.inconstancy import InconstancyReport
from sharprgb.spaces import get_space

__all__ = [
    "REPORT_FILES",
    "inconstancy_csv_text",
    "inconstancy_document",
    "inconstancy_table",
    "inconstancy_chart_png",
    "write_inconstancy_chart",
    "write_inconstancy",
]

#: The files :func:`write_inconstancy` writes, by kind.
REPORT_FILES = {"csv": "inconstancy.csv", "json": "inconstancy.json", "png": "inconstancy.png"}
#: From this ΔE2000 up the difference is plain side by side (flagged in the table and chart).
NOTICEABLE = 5.0


def _cell(value) -> str:
    return "" if value is None else repr(float(value))


def inconstancy_csv_text(report: InconstancyReport) -> str:
    """The report as CSV text (swatches worst-first, then the metamerism pairs)."""
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    lamps = [lamp.name for lamp in report.lamps]
    writer.writerow(
        ["name", "kind", "max_delta_e2000", "worst_lamp", *(f"delta_e2000_{n}" for n in lamps)]
    )
    for row in report.rows():
        writer.writerow(
            [
                row["name"],
                row["kind"],
                _cell(row["max_delta_e2000"]),
                row["worst_lamp"] or "",
                *(_cell(row["delta_e2000"][n]) for n in lamps),
            ]
        )
    for pair in report.pairs:
        writer.writerow(
            [
                f"{pair.standard} / {pair.sample}",
                "pair",
                _cell(np.max(pair.index)),
                lamps[int(np.argmax(pair.index))],
                *(_cell(v) for v in pair.index),
            ]
        )
    return buffer.getvalue()


def inconstancy_document(report: InconstancyReport) -> dict:
    """The JSON report as a dict (``schema`` ``sharprgb-inconstancy``, version 1)."""
    return {
        "schema": "sharprgb-inconstancy",
        "schema_version": 1,
        "generator": {"name": "sharprgb", "version": __version__},
        "method": (
            "per swatch, CIEDE2000 between its CIELAB under each test lamp and under the "
            "reference lamp, each lamp's XYZ adapted by von Kries to the display white "
            "(CIELAB relative to the display white); pairs: CIE special metamerism index for a "
            "change in illuminant, additive CIELAB correction (ISO 18314-4), CIEDE2000"
        ),
        "reference": report.reference.name,
        "lamps": [lamp.name for lamp in report.lamps],
        "display_white": report.display_white,
        "cat": report.cat,
        "observer": report.observer,
        "inputs": list(report.inputs),
        "swatches": report.rows(),
        "pairs": [
            {
                "standard": pair.standard,
                "sample": pair.sample,
                "reference_delta_e2000": pair.reference_delta_e,
                "metamerism_index": {
                    lamp.name: float(v) for lamp, v in zip(report.lamps, pair.index, strict=True)
                },
            }
            for pair in report.pairs
        ],
    }


def _fmt(value) -> str:
    if value is None:
        return "—"
    text = f"{value:.2f}"
    return f"[bold orange3]{text}[/]" if value >= NOTICEABLE else text


def inconstancy_table(report: InconstancyReport, top: int | None = None) -> Table:
    """The report as a rich table, worst swatch first (``top`` rows, default all)."""
    table = Table(
        title=f"color inconstancy vs {report.reference.name}, ΔE2000 (adapted to each lamp)",
        title_justify="left",
    )
    table.add_column("swatch")
    table.add_column("worst", justify="right")
    for lamp in report.lamps:
        table.add_column(lamp.name, justify="right")
    rows = report.rows()
    for row in rows[:top] if top else rows:
        table.add_row(
            row["name"],
            _fmt(row["max_delta_e2000"]),
            *(_fmt(row["delta_e2000"][lamp.name]) for lamp in report.lamps),
        )
    for pair in report.pairs:
        table.add_row(
            f"M_t {pair.standard} / {pair.sample}",
            _fmt(float(np.max(pair.index))),
            *(_fmt(float(v)) for v in pair.index),
            style="italic",
        )
    return table


def _encoded(report: InconstancyReport, encoder: DisplayEncoder) -> np.ndarray:
    """(1 + lamps, n, 3) display-encoded appearance under every lamp (NaN stays NaN)."""
    srgb = get_space("srgb")
    linear = srgb.from_XYZ(np.nan_to_num(report.XYZ))
    return encoder.encode(linear, srgb.ocio_name)


def inconstancy_chart_png(
    report: InconstancyReport, encoder: DisplayEncoder, top: int = 24
) -> bytes:
    """The side-by-side chart (``top`` worst swatches) as PNG bytes, drawn by matplotlib.

    Each cell holds the swatch under the reference lamp (left half) and under the test lamp
    (right half); a swatch the display cannot show is clipped and marked "(clipped)".
    """
    from matplotlib.figure import Figure
    from matplotlib.patches import Rectangle

    order = [i for i in report.order() if np.isfinite(report.worst[i])][:top]
    encoded = _encoded(report, encoder)
    clipped = clip_flags(encoded)
    shown = np.clip(encoded, 0.0, 1.0)
    lamps = report.lamps
    rows, columns = max(len(order), 1), len(lamps)
    figure = Figure(figsize=(1.8 + 1.6 * columns, 0.9 + 0.42 * rows), dpi=100)
    figure.patch.set_facecolor("#1a1a1a")
    axes = figure.add_axes((0.0, 0.0, 1.0, 1.0))
    axes.set_xlim(0, 1.8 + 1.6 * columns)
    axes.set_ylim(0.9 + 0.42 * rows, 0)
    axes.axis("off")
    text = {"color": "#e6e6e6", "fontsize": 8, "va": "center"}
    axes.text(0.1, 0.3, f"reference {report.reference.name} (left) vs each lamp (right), "
              f"adapted to its own white; ΔE2000", **{**text, "fontsize": 9})
    for c, lamp in enumerate(lamps):
        axes.text(1.8 + 1.6 * c + 0.7, 0.65, lamp.name, ha="center", **text)
    for r, i in enumerate(order):
        y = 0.9 + 0.42 * r
        label = report.names[i] + (" (clipped)" if np.any(clipped[:, i]) else "")
        axes.text(0.1, y + 0.18, label[:24], **text)
        for c in range(columns):
            x = 1.8 + 1.6 * c
            axes.add_patch(Rectangle((x, y), 0.5, 0.36, color=tuple(shown[0, i])))
            axes.add_patch(Rectangle((x + 0.5, y), 0.5, 0.36, color=tuple(shown[c + 1, i])))
            value = report.delta_e[i, c]
            color = "#ff9e33" if value >= NOTICEABLE else "#e6e6e6"
            axes.text(x + 1.07, y + 0.18, f"{value:.1f}", **{**text, "color": color})
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", facecolor=figure.get_facecolor(),
                   metadata={"Software": None})
    return buffer.getvalue()


def write_inconstancy_chart(
    report: InconstancyReport, path: str | Path, encoder: DisplayEncoder, top: int = 24
) -> Path:
    """Write :func:`inconstancy_chart_png` to ``path`` atomically; return the path."""
    data = inconstancy_chart_png(report, encoder, top)
    with atomic_write(path, "wb") as handle:
        handle.write(data)
    return Path(path)


def write_inconstancy(
    report: InconstancyReport, out_dir: str | Path, encoder: DisplayEncoder | None = None
) -> list[Path]:
    """Write ``inconstancy.csv``, ``.json`` and ``.png`` into ``out_dir``; return the paths.

    All three are made before the first is written, so a failure leaves none behind.
    """
    folder = ensure_writable_dir(out_dir)
    contents = {
        "csv": inconstancy_csv_text(report).encode("utf-8"),
        "json": (
            json.dumps(inconstancy_document(report), indent=2, ensure_ascii=False,
                       allow_nan=False) + "\n"
        ).encode("utf-8"),
        "png": inconstancy_chart_png(report, encoder or DisplayEncoder()),
    }
    written = []
    for kind, data in contents.items():
        with atomic_write(folder / REPORT_FILES[kind], "wb") as handle:
            handle.write(data)
        written.append(folder / REPORT_FILES[kind])
    return written
