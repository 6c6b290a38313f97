"""Writing files so that nothing half-written is ever left behind and reruns give equal bytes."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from sharprgb import interrupts
from sharprgb.errors import SharpRGBError

__all__ = ["atomic_write", "atomic_path", "ensure_writable_dir", "without_write_time",
           "write_generated_section",
           "FIXED_ZIP_TIME"]

#: The time stamped on every zip entry (the earliest a zip can hold): reruns are byte-identical.
FIXED_ZIP_TIME = (1980, 1, 1, 0, 0, 0)


def ensure_writable_dir(folder: str | Path) -> Path:
    """Create ``folder`` if needed and check it can be written; raise :class:`SharpRGBError`."""
    folder = Path(folder)
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise SharpRGBError(f"cannot create output folder {folder}: {error.strerror}") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise SharpRGBError(f"output folder {folder} is not writable")
    try:  # root passes os.access everywhere; /proc and /sys still refuse new files
        handle, probe = tempfile.mkstemp(prefix=".sharprgb-probe.", dir=folder)
    except OSError as error:
        raise SharpRGBError(
            f"output folder {folder} is not writable: {error.strerror or error}"
        ) from None
    os.close(handle)
    os.unlink(probe)
    return folder


def _current_umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | Path, suffix: str | None = None) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``, else delete it.

    Use for writers that want a file name (OpenImageIO, MaterialX, usd-core).  ``suffix``
    defaults to the target's own, since some writers choose the format from it.
    """
    path = Path(path)
    if path.is_dir():
        raise SharpRGBError(f"cannot write {path}: it is a folder; give a file name")
    ensure_writable_dir(path.parent if str(path.parent) else Path("."))
    try:
        handle, temp = tempfile.mkstemp(
            prefix=f".{path.stem}.",
            suffix=suffix if suffix is not None else path.suffix,
            dir=path.parent,
        )
    except OSError as error:
        raise SharpRGBError(f"cannot write {path}: {error.strerror or error}") from None
    os.close(handle)
    temp_path = Path(temp)
    try:
        yield temp_path
        interrupts.check()  # Ctrl-C swallowed by a native writer: commit nothing
        # mkstemp creates 0600; give the result the permissions a plain open() would.
        os.chmod(temp_path, 0o666 & ~_current_umask())
        try:
            os.replace(temp_path, path)
        except OSError as error:
            raise SharpRGBError(f"cannot write {path}: {error.strerror or error}") from None
    finally:
        with contextlib.suppress(OSError):
            if temp_path.exists():
                temp_path.unlink()


@contextlib.contextmanager
def atomic_write(path: str | Path, mode: str = "w", encoding: str | None = "utf-8") -> Iterator[IO]:
    """Open a temporary file beside ``path`` for writing; rename it to ``path`` on success.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "p.csv"
    >>> with atomic_write(target) as f:
    ...     _ = f.write("name,r,g,b\\n")
    >>> target.read_text()
    'name,r,g,b\\n'
    """
    with atomic_path(path) as temp:
        kwargs = {} if "b" in mode else {"encoding": encoding, "newline": ""}
        with open(temp, mode, **kwargs) as handle:
            yield handle


def without_write_time(spec) -> None:
    """Keep OpenImageIO from stamping the write time into an image (``DateTime``).

    ``spec`` is an ``OpenImageIO.ImageSpec``; a ``DateTime`` it already carries (copied from an
    input image) is kept, since it belongs to the picture, not to this run.
    """
    if not spec.getattribute("DateTime"):
        spec.attribute("DateTime", "")  # empty: the EXR writer then writes none


def write_generated_section(page: str | Path, begin: str, end: str, body: str) -> bool:
    r"""Replace what lies between the ``begin`` and ``end`` comments of ``page`` by ``body``.

    The page is rewritten atomically, and only when it exists and carries ``begin`` (a
    generator run on a copy of the docs without the section writes nothing).  ``body`` is
    written between the markers with exactly one line break after it.

    Returns
    -------
    bool
        Whether the page was rewritten.

    Examples
    --------
    >>> import tempfile
    >>> page = Path(tempfile.mkdtemp()) / "page.md"
    >>> _ = page.write_text("intro\n<!-- a -->\nold\n<!-- b -->\nrest\n")
    >>> write_generated_section(page, "<!-- a -->", "<!-- b -->", "new\n\n")
    True
    >>> page.read_text()
    'intro\n<!-- a -->\nnew\n<!-- b -->\nrest\n'
    """
    page = Path(page)
    if not page.is_file():
        return False
    text = page.read_text(encoding="utf-8")
    if begin not in text:
        return False
    head, rest = text.split(begin, 1)
    tail = rest.split(end, 1)[1]
    body = body.rstrip("\n")
    with atomic_write(page) as handle:
        handle.write(f"{head}{begin}\n{body}\n{end}{tail}")
    return True
