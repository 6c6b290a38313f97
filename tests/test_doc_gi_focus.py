"""docs/validation.md's focused path-traced study is what its inputs make now (not stale).

Rendering takes about ten minutes, so the checks are on the digest of its inputs (the GI
table's inputs at the focus settings, the fit file), and on the committed table and verdicts
being the ones its committed ``results.json`` gives: change one, and this fails until
``sharprgb artifacts --only validation-gi-focus`` has been run.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sharprgb.render.doc_gi_focus import (
    FOCUS_BEGIN,
    FOCUS_END,
    FOCUS_SETTINGS,
    FOLDER,
    _emitter_colored,
    focus_markdown,
    inputs_digest,
    verdicts,
)

DOCS = Path(__file__).resolve().parents[1] / "docs"


@pytest.fixture(scope="module")
def results() -> dict:
    return json.loads((DOCS / FOLDER / "results.json").read_text(encoding="utf-8"))


def test_focus_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(FOCUS_SETTINGS, DOCS), (
        "the focused GI study's inputs changed: run "
        "`sharprgb artifacts --only validation-gi-focus`")


def test_focus_results_carry_the_settings(results):
    assert results["settings"] == FOCUS_SETTINGS
    assert results["backend"]["spp"] == {"reference": FOCUS_SETTINGS["spp_reference"],
                                         "rgb": FOCUS_SETTINGS["spp_rgb"]}
    assert results["backend"]["max_depth"] == FOCUS_SETTINGS["max_depth"]
    assert {row["lighting"] for row in results["rows"]} == set(FOCUS_SETTINGS["lightings"])
    assert {row["space"] for row in results["rows"]} == set(FOCUS_SETTINGS["spaces"])
    assert results["noise_floor"]["de94_p98"] > 0


def test_focus_table_and_page_are_the_generated_ones(results):
    table = (DOCS / FOLDER / "table.md").read_text(encoding="utf-8")
    assert table == focus_markdown(results)
    page = (DOCS / "validation.md").read_text(encoding="utf-8")
    block = page.split(FOCUS_BEGIN, 1)[1].split(FOCUS_END, 1)[0]
    assert block.strip() == table.strip()


def test_focus_verdicts_follow_from_the_rows(results):
    assert results["verdicts"] == verdicts(results)
    # Independently of verdicts(): the groups' margin over the best single dominant, per space.
    floor = results["noise_floor"]["de94_p98"]
    p98 = {(r["method"], r["dominant"], r["space"]): r["de94_p98"]
           for r in results["rows"] if r["lighting"] == "both"}
    for space, stated in results["verdicts"]["groups_vs_best_single"].items():
        best = min(p98[("prefiltered", d, space)] for d in ("A", "FL2"))
        margin = best - p98[("groups", None, space)]
        assert stated["margin"] == pytest.approx(margin, abs=1e-12)
        assert stated["beyond_floor"] == (margin > floor)


def test_emitter_colored_scales_only_the_rgb_emission():
    light = {"type": "point", "position": [0.0, 1.0, 2.0],
             "intensity": {"type": "rgb", "value": [2.0, 2.0, 2.0]}}
    colored = _emitter_colored(light, [0.5, 1.0, -0.25])
    assert colored["intensity"]["value"] == [1.0, 2.0, -0.5]
    assert colored["position"] == [0.0, 1.0, 2.0]
    assert light["intensity"]["value"] == [2.0, 2.0, 2.0]  # the input is not changed
