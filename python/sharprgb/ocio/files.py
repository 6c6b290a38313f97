"""Writing the generated artifacts: atomically, with the permissions a normal file gets."""

from __future__ import annotations

import hashlib
import os
import re
from pathlib import Path

from sharprgb.io_utils import atomic_write

__all__ = ["write_text", "publish_mode", "sha256_of", "slug"]


def publish_mode(path: str | Path) -> None:
    """Give ``path`` the mode a plain ``open()`` would (a temp file is created ``0600``)."""
    mask = os.umask(0)
    os.umask(mask)
    os.chmod(path, 0o666 & ~mask)


def write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` to ``path`` through a temp file in the same folder; return the path."""
    path = Path(path)
    with atomic_write(path) as handle:
        handle.write(text)
    publish_mode(path)
    return path


def sha256_of(text: str) -> str:
    """Hex SHA-256 of ``text`` encoded as UTF-8."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def slug(text: str) -> str:
    """Lower-case identifier of ``text`` for aliases and file names.

    Examples
    --------
    >>> slug("ACES 1.0 - SDR Video")
    'aces_1_0_sdr_video'
    """
    return re.sub(r"[^0-9a-z]+", "_", text.lower()).strip("_")
