"""docs/spaces.md's fits, tables and picture are what `sharprgb artifacts` makes now."""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import pytest

from sharprgb.basis.candidates import standard_bases
from sharprgb.basis.doc_figures import DOC_CASES, FIGURE, FOLDER, write_basis_doc
from sharprgb.basis.fit import FitSettings
from sharprgb.basis.objective import evaluate
from sharprgb.commands.basis import _inputs

DOCS = Path(__file__).resolve().parents[1] / "docs"
STALE = "stale: run `sharprgb artifacts --only basis-figures`"


def pixels(path: Path) -> np.ndarray:
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    data = image.read_image(format="uint8")
    image.close()
    return np.asarray(data, dtype=np.int16)


def test_picture_and_tables_are_current(tmp_path):
    docs = tmp_path / "docs"
    (docs / FOLDER).mkdir(parents=True)
    shutil.copy(DOCS / "spaces.md", docs / "spaces.md")
    for stem in DOC_CASES:
        shutil.copy(DOCS / FOLDER / f"{stem}.json", docs / FOLDER / f"{stem}.json")
    write_basis_doc(docs, refit=False)
    fresh, committed = pixels(docs / FOLDER / FIGURE), pixels(DOCS / FOLDER / FIGURE)
    assert fresh.shape == committed.shape, f"{FIGURE} is {STALE}"
    # Another CPU's rounding may move a pixel by a code value; more is a stale picture.
    assert np.mean(np.abs(fresh - committed).max(axis=-1) > 1) < 1e-3, f"{FIGURE} is {STALE}"
    assert (docs / "spaces.md").read_text() == (DOCS / "spaces.md").read_text(), (
        f"the tables in docs/spaces.md are {STALE}")


@pytest.mark.parametrize("stem", list(DOC_CASES))
def test_committed_fit_numbers_are_what_the_code_computes(stem):
    """Re-score every basis of the committed fit on its own paths (no refit: seconds)."""
    document = json.loads((DOCS / FOLDER / f"{stem}.json").read_text())
    fit = document["fit"]
    assert {k: fit[k] for k in FitSettings().as_dict()} == FitSettings().as_dict(), STALE
    dominant, secondary = DOC_CASES[stem]
    args = argparse.Namespace(scene="ward2002", materials=None, illuminant=dominant,
                              secondary=[secondary], path_weights=None,
                              paths=f"{fit['bounces'][0]}-{fit['bounces'][1]}",
                              count=fit["count"], seed=fit["seed"], folds=5)
    materials, lights, _, paths = _inputs(args)  # weighted by ward2002's geometry
    assert list(materials.names) == fit["materials"]
    bases = {**standard_bases(), "fit": np.array(document["matrix_from_XYZ_D65"])}
    for key, matrix in bases.items():
        summary = evaluate(matrix, paths, fit["path_y"])
        committed = document["in_sample"][key]
        assert abs(summary.mean - committed["mean"]) < 1e-6, f"{stem}.json is {STALE}"
        assert abs(summary.p98 - committed["p98"]) < 1e-6, f"{stem}.json is {STALE}"
