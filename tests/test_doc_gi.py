"""docs/validation.md's path-traced table is what its inputs make now (not stale).

Re-rendering takes minutes, so the check is on the digest of everything the numbers depend
on (scene, settings, the deciding modules, Mitsuba's version): change one, and this fails
until ``sharprgb artifacts --only validation-gi`` has been run.
"""

from __future__ import annotations

import json
from pathlib import Path

from sharprgb.render.doc_figures import table_rows
from sharprgb.render.doc_gi import FOLDER, GI_SETTINGS, GI_TABLE_BEGIN, GI_TABLE_END, inputs_digest

DOCS = Path(__file__).resolve().parents[1] / "docs"


def test_gi_table_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(), (
        "the GI table's inputs changed: run `sharprgb artifacts --only validation-gi`")


def test_gi_table_in_the_page_is_the_generated_one():
    table = (DOCS / FOLDER / "table.md").read_text(encoding="utf-8")
    page = (DOCS / "validation.md").read_text(encoding="utf-8")
    block = page.split(GI_TABLE_BEGIN, 1)[1].split(GI_TABLE_END, 1)[0].strip()
    assert block == table_rows(table)


def test_gi_results_carry_the_path_tracer_settings():
    results = json.loads((DOCS / FOLDER / "results.json").read_text())
    assert results["backend"] == "mitsuba"
    assert results["max_depth"] == GI_SETTINGS["max_depth"]
    assert results["spp"] == {"reference": GI_SETTINGS["spp_reference"],
                              "rgb": GI_SETTINGS["spp_rgb"]}
    assert results["noise_floor"]["de94_p98"] > 0
    lightings = {row["lighting"] for row in results["rows"]}
    assert lightings == {"fluorescent", "tungsten", "both"}
    assert {row["adapt_in"] for row in results["rows"]} == {"sharp", "space"}
