"""Checked reading of scene-file values: numbers, vectors, known keys and relative paths.

Each helper raises :class:`~sharprgb.errors.InputError` naming the file and the field.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb.errors import InputError, closest_names

__all__ = ["vector", "number", "check_keys", "resolve"]


def vector(value, path, where: str, size: int = 3) -> np.ndarray:
    array = None
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        pass
    if array is None or array.shape != (size,) or not np.all(np.isfinite(array)):
        raise InputError(path, f"expected {size} finite numbers, got {value!r}", field=where)
    return array


def number(value, path, where: str, low: float | None = None, strict: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise InputError(path, f"expected a number, got {value!r}", field=where)
    if low is not None and (value < low or (strict and value == low)):
        relation = "greater than" if strict else "at least"
        raise InputError(path, f"must be {relation} {low:g}, got {value:g}", field=where)
    return float(value)


def check_keys(table: dict, allowed: tuple[str, ...], path, where: str) -> None:
    for key in table:
        if key not in allowed:
            hint = closest_names(key, list(allowed), n=1)
            suggestion = f' (did you mean "{hint[0]}"?)' if hint else ""
            raise InputError(path, f'unknown key "{key}"{suggestion}', field=f"{where}.{key}")


def resolve(path: Path, text: str) -> Path:
    candidate = Path(text).expanduser()
    return candidate if candidate.is_absolute() else path.parent / candidate
