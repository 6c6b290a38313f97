"""docs/images/blender/light-groups/: the add-on's light groups measured, not stale, and saying
what the page says.

Rendering needs Blender (about two minutes), so staleness is checked on the digest of what the
numbers depend on; the page's table is rebuilt from the committed results.json; and the claims
of docs/blender.md ("Light groups through the add-on, measured") are checked on its numbers.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from sharprgb.render.cycles.groups_study import (
    BEGIN,
    END,
    FOLDER,
    GROUPS_SETTINGS,
    PAGE,
    PICTURE,
    groups_table,
    inputs_digest,
)

DOCS = Path(__file__).resolve().parents[1] / "docs"
REGENERATE = "run `sharprgb artifacts --only cycles-light-groups`"


@pytest.fixture(scope="module")
def results() -> dict:
    return json.loads((DOCS / FOLDER / "results.json").read_text(encoding="utf-8"))


def _runs(results: dict, space: str | None = None) -> list[dict]:
    return [run for run in results["runs"] if space is None or run["space"] == space]


def test_inputs_are_unchanged():
    committed = (DOCS / FOLDER / "inputs.sha256").read_text().strip()
    assert committed == inputs_digest(), (
        f"the light-groups study's inputs changed: {REGENERATE}")


def test_page_block_is_what_results_json_makes(results):
    page = (DOCS / PAGE).read_text(encoding="utf-8")
    block = page.split(BEGIN, 1)[1].split(END, 1)[0]
    assert block == "\n" + groups_table(results), f"docs/{PAGE} is stale: {REGENERATE}"
    assert f"{FOLDER.as_posix()}/{PICTURE}" in page
    assert (DOCS / FOLDER / PICTURE).stat().st_size > 10_000


def test_results_are_of_the_committed_settings(results):
    assert results["settings"] == GROUPS_SETTINGS
    measured = {(run["blender"].split()[0], run["space"]) for run in results["runs"]}
    wanted = {(version, space) for version, entry in GROUPS_SETTINGS["blender"].items()
              for space in entry["spaces"]}
    assert measured == wanted
    for run in results["runs"]:
        # The add-on really built what the study says: two groups, the metal model asked for.
        assert run["addon_scene"]["lightgroups"] == {"tungsten": "sharprgb_A",
                                                     "fluorescent": "sharprgb_FL2"}
        assert run["addon_scene"]["metal_model"] == run["metal_model"]
        gold_node = run["addon_scene"]["surfaces"]["gold"]
        assert gold_node == ("ShaderNodeBsdfMetallic" if run["metal_model"] ==
                             "PHYSICAL_CONDUCTOR" else "ShaderNodeBsdfPrincipled")
        assert run["validate_settings"]["metal_model"] == run["metal_model"]
        assert run["validate_settings"]["spp"] == GROUPS_SETTINGS["spp"]


def test_validate_images_reproduce_its_rows(results):
    """The half-float EXRs read back give validate's own all-pixel statistics."""
    for run in results["runs"]:
        assert run["exr_roundoff"] < 0.05, run["blender"]
        assert run["validate_rows"]["groups"]["p50"] < 1e-3  # single-lamp renders: exact


def _run_ids(results) -> list[str]:
    return [f"{run['blender']} {run['space']}" for run in results["runs"]]


def test_addon_matches_the_numpy_sum_and_beats_one_dominant_in_every_space(results):
    assert {run["space"] for run in results["runs"]} >= {"sharp", "acescg", "rec2020"}
    for run, label in zip(results["runs"], _run_ids(results), strict=True):
        addon = run["addon"]["non_metal"]["p98"]
        numpy_sum = run["validate_groups_A_white"]["non_metal"]["p98"]
        dominant = run["validate_dominant"]["non_metal"]["p98"]
        noise = run["noise"]["non_metal"]["p98"]
        assert noise > 0.05, label  # two seeds differ: the noise is measured, not assumed
        assert abs(addon - numpy_sum) < noise, label
        assert dominant - addon > noise, label
        # At four times the samples the compositor meets the numpy sum (within validate's
        # noise).
        check = run["addon_check_spp"]["non_metal"]["p98"]
        assert abs(check - numpy_sum) < run["validate_noise"]["all"]["p98"], label
        # Both whites tell the same story: the numpy sum at its own (combined) white, and
        # the add-on brought there, differ by less than the noise too.
        assert abs(run["addon_combined_white"]["non_metal"]["p98"]
                   - run["validate_groups"]["non_metal"]["p98"]) < noise, label


@pytest.mark.parametrize("version", sorted(GROUPS_SETTINGS["blender"]))
def test_sharp_groups_improve_gold(results, version):
    run = next(r for r in _runs(results, "sharp") if r["blender"].startswith(version))
    for percentile in ("p50", "p98"):
        assert run["addon"]["gold"][percentile] < run["validate_dominant"]["gold"][percentile]


def test_physical_conductor_gold_beats_f82_gold(results):
    sharp = {run["metal_model"]: run for run in _runs(results, "sharp")}
    conductor, f82 = sharp["PHYSICAL_CONDUCTOR"], sharp["F82"]
    assert conductor["addon"]["gold"]["p50"] < f82["addon"]["gold"]["p50"] - 0.1


def test_the_median_error_is_sampling_and_not_seen_by_two_seeds(results):
    for run in _runs(results, "sharp"):
        median = run["addon"]["non_metal"]["p50"]
        assert run["noise"]["non_metal"]["p50"] < median / 10  # seeds agree at the median
        assert run["addon_check_spp"]["non_metal"]["p50"] < median / 2  # yet it falls with spp


def test_gold_meets_the_numpy_sum_at_more_samples_in_every_space(results):
    """The palettes' light-group values make the groups exact outside Sharp too.

    Without them (each spectrum's plain palette under lamps colored for A) gold's median
    stayed 0.4-0.5 above the numpy sum in ACEScg and Rec.2020 at four times the samples.
    """
    for run, label in zip(results["runs"], _run_ids(results), strict=True):
        gap = run["addon_check_spp"]["gold"]["p50"] - run["validate_groups_A_white"]["gold"][
            "p50"]
        assert gap < 0.1, label
