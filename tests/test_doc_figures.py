"""docs/validation.md's pictures and table are what `make artifacts` makes now (not stale)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from sharprgb.render.doc_figures import DOC_PICTURES, write_validation_doc_figures

ROOT = Path(__file__).resolve().parents[1]
DOCS = ROOT / "docs"


def pixels(path: Path) -> np.ndarray:
    image = oiio.ImageInput.open(str(path))
    assert image is not None, oiio.geterror()
    data = image.read_image(format="uint8")
    image.close()
    return np.asarray(data, dtype=np.int16)


def assert_same_picture(fresh_path: Path, committed_path: Path, message: str) -> None:
    """The committed picture is the fresh one, up to a code value on a few pixels."""
    fresh, committed = pixels(fresh_path), pixels(committed_path)
    assert fresh.shape == committed.shape, message
    # A CPU with other rounding may move a pixel by a code value; more is a stale picture.
    differing = np.mean(np.abs(fresh - committed).max(axis=-1) > 1)
    assert differing < 1e-3, message


def test_validation_doc_figures_are_current(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    shutil.copy(DOCS / "validation.md", docs / "validation.md")
    write_validation_doc_figures(docs)
    for name in DOC_PICTURES.values():
        assert_same_picture(docs / "images/validation" / name,
                            DOCS / "images/validation" / name,
                            f"{name} is stale: run `make artifacts`")
    assert (docs / "images/validation/table.md").read_text() == (
        DOCS / "images/validation/table.md"
    ).read_text(), "docs/images/validation/table.md is stale: run `make artifacts`"
    assert (docs / "validation.md").read_text() == (DOCS / "validation.md").read_text(), (
        "the table in docs/validation.md is stale: run `make artifacts`"
    )
