"""The study as one table (terminal or Markdown): every basis, in sample and held out."""

from __future__ import annotations

from rich.table import Table

from sharprgb.basis.candidates import LABELS
from sharprgb.basis.constraints import condition_number
from sharprgb.basis.study import BasisStudy

__all__ = ["table_rows", "rich_table", "markdown_table"]

COLUMNS = ("space", "mean", "p98", "max", "held-out mean", "held-out p98", "held-out max", "κ")


def table_rows(study: BasisStudy) -> list[list[str]]:
    """One row of formatted cells per basis, in the study's order."""
    rows = []
    for key, summary in study.in_sample.items():
        held = study.held_out.pooled.get(key) if study.held_out else None
        cells = [LABELS.get(key, key), f"{summary.mean:.2f}", f"{summary.p98:.2f}",
                 f"{summary.max:.2f}"]
        cells += ([f"{held.mean:.2f}", f"{held.p98:.2f}", f"{held.max:.2f}"] if held
                  else ["–", "–", "–"])
        cells.append(f"{condition_number(study.bases[key]):.2f}")
        rows.append(cells)
    return rows


def _title(study: BasisStudy) -> str:
    s = study.settings
    lights = " + ".join(study.lights)
    held = (f"; held out: {study.held_out.materials} shipped materials in "
            f"{study.held_out.folds} folds" if study.held_out else "")
    return (f"path ΔE2000, {s.count} paths of {s.min_bounces}-{s.max_bounces} bounces over "
            f"{len(study.materials)} materials under {lights} (seed {s.seed}){held}")


def rich_table(study: BasisStudy) -> Table:
    """The table for the terminal."""
    table = Table(title=_title(study))
    for column in COLUMNS:
        table.add_column(column, justify="left" if column == "space" else "right")
    for row in table_rows(study):
        table.add_row(*row)
    return table


def markdown_table(study: BasisStudy) -> str:
    """The table as Markdown (docs/spaces.md), with its caption line first."""
    lines = [f"*{_title(study)}*", "", "| " + " | ".join(COLUMNS) + " |",
             "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(row) + " |" for row in table_rows(study)]
    return "\n".join(lines) + "\n"
