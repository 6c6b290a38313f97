"""Names that files and hosts accept: file-name slugs and unique element identifiers."""

from __future__ import annotations

import re
import unicodedata
from collections.abc import Iterable

__all__ = ["slug", "identifiers", "unique"]


def slug(text: str) -> str:
    """A file-name-safe form of ``text``: ASCII letters, digits, ``.``, ``-``, ``_``.

    Examples
    --------
    >>> slug("ISO 7589 Studio Tungsten"), slug("FL3.1"), slug("blackbody-3200K")
    ('ISO-7589-Studio-Tungsten', 'FL3.1', 'blackbody-3200K')
    """
    ascii_text = unicodedata.normalize("NFKD", str(text)).encode("ascii", "ignore").decode()
    cleaned = re.sub(r"[^A-Za-z0-9._-]+", "-", ascii_text).strip("-.")
    return cleaned or "unnamed"


def unique(bases: Iterable[str], separator: str = "_") -> list[str]:
    """``bases`` made distinct by appending ``<separator>2``, ``<separator>3`` ... to repeats.

    Examples
    --------
    >>> unique(["a", "b", "a", "a"], "-")
    ['a', 'b', 'a-2', 'a-3']
    """
    out: list[str] = []
    seen: set[str] = set()
    for base in bases:
        candidate, count = base, 1
        while candidate in seen:
            count += 1
            candidate = f"{base}{separator}{count}"
        seen.add(candidate)
        out.append(candidate)
    return out


def identifiers(names: Iterable[str], prefix: str = "") -> list[str]:
    """Unique identifiers (``[A-Za-z_][A-Za-z0-9_]*``) for ``names``, in order.

    MaterialX element names and USD prim names must be identifiers; distinct names that map to
    the same identifier get ``_2``, ``_3`` ... so no material overwrites another.

    Examples
    --------
    >>> identifiers(["dark skin", "dark-skin", "1 red"])
    ['dark_skin', 'dark_skin_2', '_1_red']
    """
    bases = []
    for name in names:
        ascii_text = unicodedata.normalize("NFKD", str(name)).encode("ascii", "ignore").decode()
        base = prefix + re.sub(r"[^A-Za-z0-9_]+", "_", ascii_text).strip("_")
        if not base or not (base[0].isalpha() or base[0] == "_"):
            base = "_" + base
        bases.append(base)
    return unique(bases, "_")
