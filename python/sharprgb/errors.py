"""Exception types for mistakes a user can make; the CLI prints them as one line and exits 2."""

from __future__ import annotations

from pathlib import Path

__all__ = ["SharpRGBError", "InputError", "UnknownNameError"]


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
        where = self.path or "<input>"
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
