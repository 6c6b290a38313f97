"""docs/spaces.md's "ward2002 fit on other scenes" section is what its committed runs make.

Re-rendering takes minutes (Mitsuba), so these tests check the digest of everything the
numbers depend on, that the committed runs carry the settings of
:data:`sharprgb.basis.other_scenes.RUNS`, and that the section is the one generated from them.
"""

from __future__ import annotations

import copy
from pathlib import Path

import pytest

from sharprgb.basis.other_scenes import (
    _BEGIN,
    _END,
    FIT,
    FOLDER,
    RUNS,
    SCENES,
    committed_results,
    inputs_digest,
    section_markdown,
    validate_arguments,
)

DOCS = Path(__file__).resolve().parents[1] / "docs"
STALE = "stale: run `sharprgb artifacts --only basis-other-scenes`"


def test_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(DOCS), f"the runs' inputs changed: {STALE}"


def test_section_in_the_page_is_the_generated_one():
    page = (DOCS / "spaces.md").read_text(encoding="utf-8")
    block = page.split(_BEGIN, 1)[1].split(_END, 1)[0]
    assert block.strip() == section_markdown(*committed_results(DOCS)).strip(), STALE


@pytest.mark.parametrize("scene", SCENES)
@pytest.mark.parametrize("run", list(RUNS))
def test_committed_runs_carry_their_settings(scene, run):
    results, log, _ = committed_results(DOCS)
    result, settings = results[scene][run], RUNS[run]
    assert result["scene"] == scene
    assert result["resolution"][0] == settings["resolution"]
    # The fit is named by its path, which depends on `sharprgb artifacts --root`.
    assert [s if not s.startswith("fit:") else "fit" for s in result["spaces"]] == (
        settings["spaces"])
    assert [s for s in result["spaces"] if s.startswith("fit:")][0].endswith(
        f"{FOLDER.parent / FIT}.json")
    # Sharp's own primaries are Sharp's; validate balances XYZ renders after rendering.
    assert {r["adapt_in"] for r in result["rows"] if r["method"] != "naive"
            and r["space"] not in ("sharp", "xyz")} == set(settings["adapt_in"])
    assert log[f"{scene}_{run}"]["command"] == "sharprgb " + " ".join(validate_arguments(
        scene, run, f"docs/{FOLDER.parent / FIT}.json", "CONFIG.ocio", "OUT"))
    if settings["backend"] == "mitsuba":
        assert result["backend"] == "mitsuba"
        assert result["max_depth"] == settings["max_depth"]
        assert result["spp"] == {"reference": 2 * settings["spp"], "rgb": settings["spp"]}
        assert result["noise_floor"]["de94_p98"] > 0
    else:
        assert "backend" not in result  # pyrender's results name no backend


@pytest.mark.parametrize("scene", SCENES)
def test_committed_path_models_score_the_fit_with_the_guard(scene):
    """Each scene's path model has the fit's row and the guard's verdict on it."""
    text = committed_results(DOCS)[2][scene]
    assert text.startswith("*path ΔE2000, 2000 paths of 1-4 bounces")
    assert "| fitted basis |" in text
    assert sum(line.lower().startswith("guard: ") for line in text.splitlines()) == 1
    assert text.strip().splitlines()[-1].startswith("recommendation: render in ")


def _row(space, p98, lighting="both", adapt_in="space"):
    return {"lighting": lighting, "method": "prefiltered", "dominant": "D65", "space": space,
            "adapt_in": adapt_in, "de94_p50": p98 / 3, "de94_p98": p98}


def test_section_counts_where_the_fit_loses():
    """A constructed run: the fit loses to Sharp in one row, beats it in one, ties one."""
    rows = []
    for lighting, sharp, fit in (("a", 1.0, 2.0), ("b", 2.0, 1.0), ("c", 1.0, 1.01)):
        rows += [_row("sharp", sharp, lighting, "sharp"), _row("fit:x.json", fit, lighting),
                 _row("acescg", 0.5, lighting)]
    rows.append({**_row("sharp", 9.0, "a", "sharp"), "method": "naive", "dominant": None})
    direct = {"scene": "demo", "resolution": [8, 8], "spaces": ["sharp", "acescg", "fit:x.json"],
              "rows": rows}
    log = {"demo_direct": {"wall_s": 60.0}, "demo_gi": {"wall_s": 120.0}}
    gi = copy.deepcopy(direct) | {"backend": "mitsuba", "max_depth": 16,
                                  "spp": {"reference": 2, "rgb": 1},
                                  "noise_floor": {"de94_p50": 0.1, "de94_p98": 1.5,
                                                  "cases": [{"lighting": "a", "white": "D65",
                                                             "de94_p98": 1.5}]}}
    text = section_markdown({"demo": {"direct": direct, "gi": gi}}, log)
    direct_part, gi_part = text.split("Mitsuba", 1)
    assert "against Sharp: worse in 1, better in 1, tied in 1 of 3 rows" in direct_part
    assert "against ACEScg: worse in 3, better in 0, tied in 0 of 3 rows" in direct_part
    assert "| a | 0.33 / 1.00 | **0.17 / 0.50** | 0.67 / 2.00 |" in direct_part
    assert "| mean p98 | 1.33 | 0.50 | 1.34 |" in direct_part
    # With interreflections a 1.5 noise floor makes every difference a tie.
    assert "against Sharp: worse in 0, better in 0, tied in 3 of 3 rows" in gi_part
    assert "9.00" not in text  # naive rows are not the prefiltered comparison
