"""Writing the generated artifacts: atomically, with the permissions a normal file gets."""

from __future__ import annotations

import hashlib
import io
import os
import re
import stat
import zipfile
from pathlib import Path

from sharprgb.io_utils import FIXED_ZIP_TIME, atomic_write

__all__ = ["write_text", "archive_bytes", "write_archive", "publish_mode", "sha256_of", "slug"]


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


def archive_bytes(text: str, member: str = "config.ocio",
                  files: dict[str, str] | None = None) -> bytes:
    """An OCIO archive (``.ocioz``: a zip) holding ``text`` as ``member``, reproducibly.

    The entry is stamped :data:`~sharprgb.io_utils.FIXED_ZIP_TIME` and carries Unix mode
    0644 (a regular file), so the same text always gives the same bytes and an extracted
    ``config.ocio`` is readable by everyone (``Config.archive()`` leaves mode 000).

    Examples
    --------
    >>> info = zipfile.ZipFile(io.BytesIO(archive_bytes("x"))).getinfo("config.ocio")
    >>> oct(stat.S_IMODE(info.external_attr >> 16)), info.date_time
    ('0o644', (1980, 1, 1, 0, 0, 0))
    """
    buffer = io.BytesIO()
    with zipfile.ZipFile(buffer, "w") as archive:
        for name, content in {member: text, **dict(sorted((files or {}).items()))}.items():
            entry = zipfile.ZipInfo(name, date_time=FIXED_ZIP_TIME)
            entry.create_system = 3  # Unix, so that unzip and Python's tools read the mode
            entry.external_attr = (stat.S_IFREG | 0o644) << 16
            entry.compress_type = zipfile.ZIP_DEFLATED
            archive.writestr(entry, content.encode("utf-8"))
    return buffer.getvalue()


def write_archive(path: str | Path, text: str, files: dict[str, str] | None = None) -> Path:
    """Write :func:`archive_bytes` of ``text`` (and ``files``, by archive path) to ``path``
    (atomically); return the path.

    A file that already holds those bytes is left untouched.
    """
    path = Path(path)
    data = archive_bytes(text, files=files)
    if not (path.is_file() and path.read_bytes() == data):
        with atomic_write(path, "wb") as handle:
            handle.write(data)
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
