"""docs/validation.md's pictures and table are what `make artifacts` makes now (not stale)."""

from __future__ import annotations

import re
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


#: A printed rounding residue ("exact" to 5.3e-13): its digits depend on the CPU's BLAS.
_RESIDUE = re.compile(r"\b\d(?:\.\d+)?e-1\d\b")


def same_text_up_to_residues(fresh: str, committed: str) -> bool:
    """Equal texts, except that numbers below 1e-9 only need to be below 1e-9 in both.

    >>> same_text_up_to_residues("worst 5.3e-13, ok", "worst 5.7e-13, ok")
    True
    >>> same_text_up_to_residues("worst 5.3e-13", "worst 5.3e-03")
    False
    """
    return _RESIDUE.sub("<1e-9", fresh) == _RESIDUE.sub("<1e-9", committed)


def test_same_text_up_to_residues_can_fail():
    assert same_text_up_to_residues("a 5.3e-13 b", "a 6.1e-13 b")
    assert not same_text_up_to_residues("a 5.3e-13 b", "a 5.3e-3 b")
    assert not same_text_up_to_residues("a 0.1 b", "a 0.2 b")


def test_validation_doc_figures_are_current(tmp_path):
    docs = tmp_path / "docs"
    docs.mkdir()
    shutil.copy(DOCS / "validation.md", docs / "validation.md")
    write_validation_doc_figures(docs)
    for name in DOC_PICTURES.values():
        assert_same_picture(docs / "images/validation" / name,
                            DOCS / "images/validation" / name,
                            f"{name} is stale: run `make artifacts`")
    assert same_text_up_to_residues((docs / "images/validation/table.md").read_text(), (
        DOCS / "images/validation/table.md"
    ).read_text()), "docs/images/validation/table.md is stale: run `make artifacts`"
    assert same_text_up_to_residues((docs / "validation.md").read_text(),
                                    (DOCS / "validation.md").read_text()), (
        "the table in docs/validation.md is stale: run `make artifacts`"
    )
