"""The colored-specular study (issue 15): gold before and after, and its committed table.

Rendering the committed table takes minutes (Mitsuba and Cycles), so the staleness check is on
the digest of its inputs, as for the other generated docs; the study itself is exercised on
the pyrender backend alone (deterministic, a second), against an independent computation.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from sharprgb.illuminants import get_illuminant
from sharprgb.render.scene import load_scene
from sharprgb.render.shading import SPECULAR_CONDUCTOR, render_rgb, rgb_tables
from sharprgb.render.specular_study import (
    FOLDER,
    STUDY_SETTINGS,
    TABLE_BEGIN,
    TABLE_END,
    gold_study,
    inputs_digest,
    pyrender_renderer,
    study_markdown,
)
from sharprgb.render.validate import _Silent

DOCS = Path(__file__).resolve().parents[1] / "docs"


@pytest.fixture(scope="module")
def pyrender_study():
    return gold_study(load_scene("ward2002"), [pyrender_renderer(32)], spaces=["sharp", "srgb"])


def test_table_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(), (
        "the colored-specular table's inputs changed: run "
        "`sharprgb artifacts --only specular-study`")


def test_page_shows_the_committed_table():
    page = (DOCS / "validation.md").read_text()
    table = (DOCS / FOLDER / "table.md").read_text()
    start = page.index(TABLE_BEGIN) + len(TABLE_BEGIN)
    assert page[start:page.index(TABLE_END)].strip() == table.strip()
    results = json.loads((DOCS / FOLDER / "results.json").read_text())
    names = [r["name"] for r in results["renderers"]]
    assert names[:2] == ["pyrender", "Mitsuba 3"] and names[2].startswith("Cycles 5")
    assert results["resolution"][0] == STUDY_SETTINGS["resolution"]
    for renderer in results["renderers"]:
        for cell in renderer["cells"]:
            if cell["space"] != "srgb":  # sRGB under A: gold's red F0 exceeds 1 (Cycles)
                assert cell["after"]["de94_p50"] < cell["before"]["de94_p50"]
        if renderer["name"] != "pyrender":
            assert renderer["noise_floor"], renderer["name"]


def test_pyrender_cells_match_an_independent_shading(pyrender_study):
    """Each cell's counts and ordering; the table's after render equals render_rgb with the
    tabulated curve, its before Schlick's (the two differ only on gold pixels)."""
    scene = load_scene("ward2002")
    entry = pyrender_study["renderers"][0]
    assert entry["gold_pixels"] > 50 and entry["noise_floor"] == []
    assert sorted((c["lighting"], c["dominant"], c["space"]) for c in entry["cells"]) == [
        ("fluorescent", "FL2", "sharp"), ("fluorescent", "FL2", "srgb"),
        ("tungsten", "A", "sharp"), ("tungsten", "A", "srgb")]
    for cell in entry["cells"]:
        assert cell["before"]["pixels"] == cell["after"]["pixels"] == entry["gold_pixels"]
        # The tabulated curve is the prefiltered spectral one: measured p50 0.05-0.07 at
        # 64², Schlick 0.5-0.8 (what is left is the RGB product with the reflected walls).
        assert cell["after"]["de94_p50"] < 0.2 < cell["before"]["de94_p50"]
        assert cell["fit"] is None
    renderer = pyrender_renderer(32)
    tables = rgb_tables(scene, "sharp", "prefiltered", get_illuminant("A"))
    backend = renderer.backend
    frame = backend.prepare(scene, _Silent())
    gold = np.isin(frame.surface, np.flatnonzero(tables.specular_kind == SPECULAR_CONDUCTOR))
    before = renderer.render(tables, (0,), False)
    after = renderer.render(tables, (0,), True)
    np.testing.assert_array_equal(before, render_rgb(backend.view, tables, (0,)))
    np.testing.assert_array_equal(after[~gold], before[~gold])
    assert np.abs(after - before)[gold].max() > 1e-3


def test_markdown_has_every_cell_and_the_noise_column(pyrender_study):
    text = study_markdown(pyrender_study)
    rows = [line for line in text.splitlines() if line.startswith("| pyrender |")]
    assert sum(row.count("→") for row in rows) == 4 and "0 (deterministic)" in text
    assert "Linear Sharp RGB" in text and "| pyrender | tungsten (A) |" in text
