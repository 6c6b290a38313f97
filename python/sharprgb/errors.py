"""Exception types for mistakes a user can make; the CLI prints them as one line and exits 2."""

from __future__ import annotations

from pathlib import Path

__all__ = ["SharpRGBError", "InputError", "UnknownNameError", "SharpRGBWarning", "one_line"]

#: The longest message :func:`one_line` lets through; longer ones keep their start and end.
MAX_MESSAGE_CHARS = 600
#: The longest file name an :class:`InputError` prints in full.
MAX_PATH_CHARS = 200


class SharpRGBWarning(UserWarning):
    """Something sharprgb changed in a user's data (clipped noise, dropped samples): one line."""


def one_line(text: str, limit: int = MAX_MESSAGE_CHARS) -> str:
    """``text`` as one printable line: line breaks and tabs become spaces, other control bytes
    ``\\xNN`` escapes, runs of spaces one, and the middle of an over-long text an ellipsis.

    Examples
    --------
    >>> one_line("cannot write a.exr:\\n  bad header\\x00\\r\\n")
    'cannot write a.exr: bad header\\\\x00'
    """
    cleaned = "".join(
        " " if c in "\r\n\t\v\f\x85\u2028\u2029"
        else (f"\\x{ord(c):02x}" if (ord(c) < 32 or 0x7F <= ord(c) < 0xA0) else c)
        for c in str(text)
    )
    cleaned = " ".join(cleaned.split())
    if len(cleaned) > limit:
        half = (limit - 1) // 2
        cleaned = f"{cleaned[:half]}…{cleaned[-half:]}"
    return cleaned


class SharpRGBError(Exception):
    """Base class of every error sharprgb raises for a user's input or request."""


class InputError(SharpRGBError):
    """Bad data in a user's file.

    Parameters
    ----------
    path
        The file that holds the bad data (or ``None`` for in-memory input).
    message
        What is wrong and, where it helps, what to change.
    line
        1-based line number in ``path``, when known.
    field
        The column, keyword or field name, when known.

    Examples
    --------
    >>> str(InputError("swatches.csv", "value is NaN", line=4, field="blue sky"))
    'swatches.csv:4: field "blue sky": value is NaN'
    """

    def __init__(
        self,
        path: str | Path | None,
        message: str,
        *,
        line: int | None = None,
        field: str | None = None,
    ) -> None:
        self.path = None if path is None else str(path)
        self.message = message
        self.line = line
        self.field = field
        super().__init__(str(self))

    def __str__(self) -> str:
        where = one_line(self.path or "<input>", MAX_PATH_CHARS)
        if self.line is not None:
            where += f":{self.line}"
        what = f'field "{self.field}": ' if self.field is not None else ""
        return f"{where}: {what}{self.message}"


class UnknownNameError(SharpRGBError, KeyError):
    """A name (illuminant, material, space, look, ...) that is not known, with the closest ones.

    Examples
    --------
    >>> str(UnknownNameError("illuminant", "FL22", ["FL2", "FL12", "FL3.2"]))
    'unknown illuminant "FL22"; closest: FL2, FL12, FL3.2'
    """

    def __init__(self, kind: str, name: str, closest: list[str]) -> None:
        self.kind = kind
        self.name = name
        self.closest = list(closest)
        super().__init__(str(self))

    def __str__(self) -> str:
        hint = f"; closest: {', '.join(self.closest)}" if self.closest else ""
        return f'unknown {self.kind} "{self.name}"{hint}'


def closest_names(name: str, candidates: list[str], n: int = 5) -> list[str]:
    """Return up to ``n`` candidates closest to ``name`` (case-insensitive)."""
    import difflib

    lowered = {c.lower(): c for c in candidates}
    hits = difflib.get_close_matches(name.lower(), list(lowered), n=n, cutoff=0.4)
    prefix = [c for c in candidates if c.lower().startswith(name.lower()[:2])] if name else []
    ordered = [lowered[h] for h in hits] + [p for p in prefix if lowered.get(p.lower()) not in hits]
    seen: list[str] = []
    for c in ordered:
        if c not in seen:
            seen.append(c)
    return seen[:n]
