"""Batches: one material set prefiltered for many illuminants × spaces, written in many formats.

Everything a user can get wrong is checked before the first file is written: every
illuminant and space must resolve, file names must not collide and the output folder must be
writable.  Then all palettes are computed, then written, each file atomically, with a rich
progress bar.  The metamerism summary says, per illuminant and space, how far naive colors
land from the exact ones (median and worst ΔE2000) and which materials move most.
"""

from __future__ import annotations

import csv
import io
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from rich.console import Console
from rich.progress import (
    BarColumn,
    MofNCompleteColumn,
    Progress,
    TextColumn,
    TimeElapsedColumn,
)
from rich.table import Table

from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant, get_illuminant, shipped_illuminant_names
from sharprgb.io_utils import atomic_write, ensure_writable_dir
from sharprgb.palette.compute import Palette, compute_palette
from sharprgb.palette.formats import FORMATS, WriteOptions, write_palette
from sharprgb.palette.materials import MaterialSet
from sharprgb.palette.names import slug
from sharprgb.spaces import RENDERING_SPACES, ColorSpace, get_space

__all__ = [
    "BatchResult",
    "resolve_illuminants",
    "resolve_spaces",
    "plan_files",
    "compute_palettes",
    "run_batch",
    "metamerism_rows",
    "summary_table",
    "write_summary_csv",
]

SUMMARY_FILE = "metamerism.csv"


@dataclass
class BatchResult:
    """What a batch made: the palettes by (illuminant name, space key), files, summary rows."""

    palettes: dict[tuple[str, str], Palette]
    files: list[Path] = field(default_factory=list)
    summary: list[dict] = field(default_factory=list)


def resolve_illuminants(names: Sequence[str | Illuminant]) -> list[Illuminant]:
    """Illuminants from ``--illuminant`` / ``--illuminants`` values (``all`` = every shipped one).

    Examples
    --------
    >>> [i.name for i in resolve_illuminants(["A", "F2", "FL2"])]
    ['A', 'FL2']
    """
    out: list[Illuminant] = []
    for name in names:
        is_all = isinstance(name, str) and name.strip().lower() == "all"
        wanted = shipped_illuminant_names() if is_all else [name]
        for one in wanted:
            illuminant = get_illuminant(one)
            same_name = next((i for i in out if i.name == illuminant.name), None)
            if same_name is None:
                out.append(illuminant)
            elif not _same_light(same_name, illuminant):
                raise SharpRGBError(
                    f'two different illuminants are both called "{illuminant.name}" '
                    f"({same_name.description}; {illuminant.description}): their palettes "
                    "would get the same file names; rename one of them (its column or "
                    "sample name, or the file where that names the spectrum)"
                )
    if not out:
        raise SharpRGBError(
            "say which light dominates the scene: --illuminant A "
            "(several allowed, or --illuminants all)"
        )
    return out


def _same_light(a: Illuminant, b: Illuminant) -> bool:
    """Whether ``a`` and ``b`` are one light named twice (same samples, same power)."""
    return a is b or (
        a.wavelengths.shape == b.wavelengths.shape
        and bool(np.array_equal(a.wavelengths, b.wavelengths))
        and bool(np.array_equal(a.power, b.power))
    )


def resolve_spaces(names: Sequence[str]) -> list[ColorSpace]:
    """Rendering spaces from ``--space`` values (``all`` = every rendering space)."""
    out: list[ColorSpace] = []
    for name in names or ["sharp"]:
        wanted = RENDERING_SPACES if str(name).strip().lower() == "all" else [name]
        for one in wanted:
            space = get_space(one)
            if space.key not in [s.key for s in out]:
                out.append(space)
    return out


def plan_files(
    illuminants: Sequence[Illuminant],
    spaces: Sequence[ColorSpace],
    formats: Sequence[str],
    out_dir: str | Path,
) -> dict[tuple[str, str, str], Path]:
    """File of each (illuminant, space, format): ``<out_dir>/<illuminant>_<space><ending>``."""
    out_dir = Path(out_dir)
    plan: dict[tuple[str, str, str], Path] = {}
    owners: dict[Path, str] = {}
    for illuminant in illuminants:
        for space in spaces:
            for fmt in formats:
                path = out_dir / f"{slug(illuminant.name)}_{slug(space.key)}{FORMATS[fmt].ending}"
                if path in owners:
                    raise SharpRGBError(
                        f'illuminants "{owners[path]}" and "{illuminant.name}" would both write '
                        f"{path.name}; rename one of the spectrum files"
                    )
                owners[path] = illuminant.name
                plan[(illuminant.name, space.key, fmt)] = path
    return plan


def _progress(console: Console | None, enabled: bool) -> Progress:
    return Progress(
        TextColumn("[progress.description]{task.description:<30}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console or Console(stderr=True),
        disable=not enabled,
        transient=False,
    )


def compute_palettes(
    materials: MaterialSet,
    illuminants: Sequence[Illuminant],
    spaces: Sequence[ColorSpace],
    *,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
    secondary: Sequence[str] = (),
    progress: Progress | None = None,
) -> dict[tuple[str, str], Palette]:
    """Every (illuminant, space) palette of ``materials``, keyed by (illuminant name, space key)."""
    task = None
    if progress is not None:
        task = progress.add_task("prefiltering", total=len(illuminants) * len(spaces))
    palettes = {}
    for illuminant in illuminants:
        for space in spaces:
            if progress is not None:
                progress.update(task, description=f"prefiltering {illuminant.name} / {space.key}")
            palettes[(illuminant.name, space.key)] = compute_palette(
                materials, illuminant, space, display_white, cat, observer, secondary
            )
            if progress is not None:
                progress.advance(task)
    if progress is not None:
        progress.update(task, description="prefiltered")
    return palettes


def run_batch(
    materials: MaterialSet,
    illuminants: Sequence[str | Illuminant],
    spaces: Sequence[str] = ("sharp",),
    formats: Sequence[str] = ("csv",),
    out_dir: str | Path = ".",
    *,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
    secondary: Sequence[str] = (),
    options: WriteOptions | None = None,
    show_progress: bool = True,
    console: Console | None = None,
    summary_file: bool = True,
) -> BatchResult:
    """Prefilter ``materials`` for every illuminant × space and write every format to ``out_dir``.

    Returns
    -------
    BatchResult
        The palettes, the files written (in order) and the metamerism summary rows.

    Examples
    --------
    >>> import tempfile
    >>> from sharprgb.palette.materials import gather_materials
    >>> result = run_batch(gather_materials(["colorchecker"]), ["A", "FL2"], ["sharp", "srgb"],
    ...                    ["csv"], tempfile.mkdtemp(), show_progress=False)
    >>> len(result.palettes), [p.name for p in result.files][:2]
    (4, ['A_sharp.csv', 'A_srgb.csv'])
    """
    lights = resolve_illuminants(illuminants)
    space_list = resolve_spaces(list(spaces))
    for light in secondary:
        get_illuminant(light)
    out_dir = ensure_writable_dir(out_dir)
    plan = plan_files(lights, space_list, formats, out_dir)
    options = options or WriteOptions()
    with _progress(console, show_progress) as progress:
        palettes = compute_palettes(
            materials,
            lights,
            space_list,
            display_white=display_white,
            cat=cat,
            observer=observer,
            secondary=secondary,
            progress=progress,
        )
        if any(FORMATS[f].display_referred for f in formats):
            options.display_encoder()
        writing = progress.add_task("writing", total=len(plan))
        files = []
        for (light, space, fmt), path in plan.items():
            progress.update(writing, description=f"writing {path.name}"[:30])
            files.append(write_palette(palettes[(light, space)], fmt, path, options))
            progress.advance(writing)
        progress.update(writing, description=f"wrote {len(files)} files")
    rows = metamerism_rows(palettes.values())
    if summary_file:
        files.append(write_summary_csv(rows, out_dir / SUMMARY_FILE))
    return BatchResult(palettes, files, rows)


def metamerism_rows(palettes: Iterable[Palette], top: int = 3) -> list[dict]:
    """One row per palette: illuminant, space, median and worst ΔE2000, the top movers."""
    rows = []
    for palette in palettes:
        stats = palette.statistics(top)
        rows.append(
            {
                "illuminant": palette.illuminant.name,
                "space": palette.space.key,
                "count": stats["count"],
                "median": stats["median"],
                "max": stats["max"],
                "worst": [(w["name"], w["delta_e2000"]) for w in stats["worst"]],
            }
        )
    return rows


def _fmt(value: float | None) -> str:
    return "" if value is None or not np.isfinite(value) else f"{value:.2f}"


def summary_table(rows: list[dict], title: str = "naive vs prefiltered, ΔE2000") -> Table:
    """The metamerism summary as a rich table (illuminants in rows, worst materials named)."""
    table = Table(title=title, title_justify="left")
    table.add_column("illuminant")
    table.add_column("space")
    table.add_column("median", justify="right")
    table.add_column("worst", justify="right")
    table.add_column("materials that move most")
    for row in rows:
        movers = ", ".join(f"{name} {value:.1f}" for name, value in row["worst"])
        table.add_row(
            row["illuminant"], row["space"], _fmt(row["median"]), _fmt(row["max"]), movers
        )
    return table


def summary_csv_text(rows: list[dict]) -> str:
    """The summary as CSV text (``illuminant,space,count,median,max,worst_1,...``)."""
    top = max((len(r["worst"]) for r in rows), default=0)
    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    header = ["illuminant", "space", "count", "median_delta_e2000", "max_delta_e2000"]
    for k in range(1, top + 1):
        header += [f"worst_{k}", f"worst_{k}_delta_e2000"]
    writer.writerow(header)
    for row in rows:
        cells = [
            row["illuminant"],
            row["space"],
            row["count"],
            "" if row["median"] is None else repr(row["median"]),
            "" if row["max"] is None else repr(row["max"]),
        ]
        for name, value in row["worst"]:
            cells += [name, repr(value)]
        writer.writerow(cells)
    return buffer.getvalue()


def write_summary_csv(rows: list[dict], path: str | Path) -> Path:
    """Write the metamerism summary CSV atomically; return the path."""
    with atomic_write(path) as handle:
        handle.write(summary_csv_text(rows))
    return Path(path)
