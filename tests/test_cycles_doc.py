"""docs/images/blender/: the Cycles pictures are what their inputs make now (not stale).

Rendering needs Blender and takes minutes, so the check is on the digest of everything the
pictures depend on: change one, and this fails until ``sharprgb artifacts --only
cycles-figures`` has been run.
"""

from __future__ import annotations

import json
from pathlib import Path

from sharprgb.render.cycles.doc_figures import (
    CYCLES_DOC_SETTINGS,
    FOLDER,
    PICTURE,
    inputs_digest,
)

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_cycles_pictures_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(), (
        "the Cycles pictures' inputs changed: run `sharprgb artifacts --only cycles-figures`")


def test_cycles_results_are_cycles_and_the_page_shows_them():
    results = json.loads((DOCS / FOLDER / "results.json").read_text())
    assert results["backend"] == "cycles"
    assert results["resolution"][0] == CYCLES_DOC_SETTINGS["resolution"]
    assert str(results["blender"]).startswith(CYCLES_DOC_SETTINGS["blender_version"])
    prefiltered = [r for r in results["rows"] if r["lighting"] == "tungsten"
                   and r["method"] == "prefiltered"]
    naive = [r for r in results["rows"] if r["lighting"] == "tungsten" and r["method"] == "naive"]
    assert prefiltered[0]["de94_p98"] < naive[0]["de94_p98"]
    assert f"images/blender/{PICTURE}" in (DOCS / "blender.md").read_text()
