"""The memory budget: how many bytes one step may ask for, checked before the allocation.

An input whose size would need more than :data:`MEMORY_FRACTION` (50 %) of the memory available
when the step starts is refused up front with one line that names the file and the numbers,
instead of swapping the machine to a halt or dying of the kernel's out-of-memory killer with no
message.  *Available* is the smallest of what the operating system reports
(``MemAvailable`` in ``/proc/meminfo`` on Linux, ``sysconf`` pages elsewhere) and the room left
under a cgroup limit (v2 ``memory.max`` − ``memory.current``, v1 ``memory.limit_in_bytes`` −
``memory.usage_in_bytes``): a container sees its own limit, not the host's memory.
:data:`MEMORY_LIMIT_VARIABLE` (``SHARPRGB_MEMORY_LIMIT=4G``) replaces the whole budget, for CI and
for users who know better.  Where nothing can be read the check is skipped.

The estimates are made where a size is known before anything large exists — a file's size and
first lines, an image or texture header, a scene's triangle count, a render's pixel count — and
are calibrated against measured peaks (see each caller).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path

from sharprgb.errors import InputError, SharpRGBError

__all__ = [
    "MEMORY_FRACTION",
    "MEMORY_LIMIT_VARIABLE",
    "TRIANGLE_BYTES",
    "VALIDATE_BYTES_PER_PIXEL",
    "Budget",
    "available_memory",
    "estimate_validate_bytes",
    "format_bytes",
    "memory_budget",
    "parse_size",
    "require",
]

#: Fraction of the available memory one step may plan to use.
MEMORY_FRACTION = 0.5
#: Environment variable that sets the budget in bytes (``4G``, ``512M``, ``1.5GiB``, ``2000000``).
MEMORY_LIMIT_VARIABLE = "SHARPRGB_MEMORY_LIMIT"

_UNITS = {"": 1, "k": 2**10, "m": 2**20, "g": 2**30, "t": 2**40}
_SIZE = re.compile(r"\s*(\d+(?:\.\d*)?|\.\d+)\s*([kmgt]?)(?:i?b)?\s*", re.IGNORECASE)
_NO_LIMIT = 2**60  # cgroup v1 writes 9223372036854771712 for "no limit"


def parse_size(text: str) -> int:
    """Bytes in ``text``: a number with an optional binary unit (K, M, G, T; ``B``/``iB`` allowed).

    Examples
    --------
    >>> parse_size("4G"), parse_size("1.5 GiB"), parse_size("512m"), parse_size("1000")
    (4294967296, 1610612736, 536870912, 1000)
    """
    match = _SIZE.fullmatch(str(text))
    if match is None:
        raise SharpRGBError(
            f'{MEMORY_LIMIT_VARIABLE}="{text}" is not a size: write bytes or a number with K, M, '
            "G or T, e.g. 4G"
        )
    return int(float(match[1]) * _UNITS[match[2].lower()])


def format_bytes(count: float) -> str:
    """``count`` bytes for people: ``"35.2 GiB"``.

    Examples
    --------
    >>> format_bytes(37_800_000_000), format_bytes(1536), format_bytes(12)
    ('35.2 GiB', '1.5 KiB', '12 B')
    """
    for unit, size in (("TiB", 2**40), ("GiB", 2**30), ("MiB", 2**20), ("KiB", 2**10)):
        if count >= size:
            return f"{count / size:.1f} {unit}"
    return f"{int(count)} B"


def _read_number(path: str) -> int | None:
    try:
        text = Path(path).read_text().strip()
    except (OSError, UnicodeDecodeError):
        return None
    return int(text) if text.isdigit() else None


def _meminfo_available(path: str = "/proc/meminfo") -> int | None:
    try:
        with open(path) as handle:
            for line in handle:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        return None
    return None


def _cgroup_room(root: str = "/sys/fs/cgroup") -> int | None:
    """Bytes left under this process's cgroup limit, or ``None`` when there is none."""
    rooms = []
    for limit_file, usage_file in (
        ("memory.max", "memory.current"),  # v2 (unified)
        ("memory/memory.limit_in_bytes", "memory/memory.usage_in_bytes"),  # v1
    ):
        limit = _read_number(f"{root}/{limit_file}")  # v2 "max" is not a number: no limit
        if limit is not None and limit < _NO_LIMIT:
            usage = _read_number(f"{root}/{usage_file}") or 0
            rooms.append(max(0, limit - usage))
    return min(rooms) if rooms else None


def _sysconf_available() -> int | None:
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (AttributeError, ValueError, OSError):
        return None


def available_memory() -> int | None:
    """Bytes of memory available to this process now, or ``None`` when it cannot be read.

    The smallest of ``MemAvailable`` (Linux; else free pages from ``sysconf``) and the room
    under a cgroup v2 or v1 memory limit.
    """
    system = _meminfo_available()
    if system is None:
        system = _sysconf_available()
    candidates = [n for n in (system, _cgroup_room()) if n is not None and n > 0]
    return min(candidates) if candidates else None


@dataclass(frozen=True)
class Budget:
    """The bytes one step may plan to use, and where that number comes from (for messages)."""

    limit: int | None
    source: str

    def describe(self) -> str:
        """``"50 % of the 23.4 GiB available"`` or ``"SHARPRGB_MEMORY_LIMIT=4G"``."""
        return self.source


def memory_budget() -> Budget:
    """The budget now: :data:`MEMORY_LIMIT_VARIABLE` if set, else :data:`MEMORY_FRACTION` of
    :func:`available_memory` (``limit=None``: unknown, nothing is refused).

    Examples
    --------
    >>> import os
    >>> saved = os.environ.get("SHARPRGB_MEMORY_LIMIT")
    >>> os.environ["SHARPRGB_MEMORY_LIMIT"] = "2G"
    >>> memory_budget()
    Budget(limit=2147483648, source='the limit SHARPRGB_MEMORY_LIMIT=2G')
    >>> _ = os.environ.pop("SHARPRGB_MEMORY_LIMIT") if saved is None else os.environ.update(
    ...     SHARPRGB_MEMORY_LIMIT=saved)
    """
    setting = os.environ.get(MEMORY_LIMIT_VARIABLE, "").strip()
    if setting:
        return Budget(parse_size(setting), f"the limit {MEMORY_LIMIT_VARIABLE}={setting}")
    available = available_memory()
    if available is None:
        return Budget(None, "an unknown amount of memory")
    return Budget(int(available * MEMORY_FRACTION),
                  f"{MEMORY_FRACTION:.0%} of the {format_bytes(available)} available")


def require(
    nbytes: float, what: str, path: str | Path | None = None, hint: str | None = None
) -> None:
    """Refuse up front a step whose estimate ``nbytes`` is over the :func:`memory_budget`.

    Parameters
    ----------
    nbytes
        Estimated peak bytes the step will allocate.
    what
        What needs them, as the start of a sentence ("reading 1,000,000 rows × 81 bands").
    path
        The input responsible; the error then names it (:class:`InputError`).
    hint
        What the user can change; a generic one otherwise.

    Raises
    ------
    InputError
        ``path`` given and the estimate over budget.
    SharpRGBError
        No ``path`` and the estimate over budget.

    Examples
    --------
    >>> import os
    >>> saved = os.environ.get("SHARPRGB_MEMORY_LIMIT")
    >>> os.environ["SHARPRGB_MEMORY_LIMIT"] = "1G"
    >>> require(2**29, "a small step")
    >>> try:
    ...     require(3 * 2**30, "reading 10 rows", "big.csv")
    ... except InputError as error:
    ...     print(error)  # doctest: +NORMALIZE_WHITESPACE
    big.csv: reading 10 rows needs 3.0 GiB, more than the limit SHARPRGB_MEMORY_LIMIT=1G;
    use a smaller input, or raise SHARPRGB_MEMORY_LIMIT
    >>> _ = os.environ.pop("SHARPRGB_MEMORY_LIMIT") if saved is None else os.environ.update(
    ...     SHARPRGB_MEMORY_LIMIT=saved)
    """
    budget = memory_budget()
    if budget.limit is None or nbytes <= budget.limit:
        return
    advice = hint or "use a smaller input"
    message = (
        f"{what} needs {format_bytes(nbytes)}, more than {budget.describe()} "
        f"({format_bytes(budget.limit)}); {advice}, or set {MEMORY_LIMIT_VARIABLE} "
        "(e.g. 16G) if more memory is free"
    )
    if budget.source.startswith("the limit"):  # the limit already names the variable
        message = (f"{what} needs {format_bytes(nbytes)}, more than {budget.describe()}; "
                   f"{advice}, or raise {MEMORY_LIMIT_VARIABLE}")
    if path is None:
        raise SharpRGBError(message)
    raise InputError(path, message)


#: Peak bytes per pixel of ``sharprgb validate`` above its start-up (imports, OpenGL context,
#: report figures drawn from thumbnails of at most 192 pixels).  pyrender measured with
#: ``/usr/bin/time -f %M sharprgb validate --resolution R`` on ward2002: peak RSS 373 / 420 /
#: 474 / 605 MiB at 64² / 128² / 256² / 512², 696 B per added pixel from 256² to 512² (the
#: issue's 48 GB at 8192² is 715); 800 rounds that up, and the estimate at 512², 225 MiB,
#: against the measured 232 MiB rise from 64² is 1.03.  Mitsuba (``--quality test``): 338 / 381
#: MiB at 64² / 128², 3668 B per added pixel (pyrender over the same step: 4008, most of it the
#: report's figures, which stop growing at 192 px); no larger size measured, so 4× pyrender's
#: large-image rate, as the pixel caps in ``commands/validate.py`` (1024² against 2048²)
#: imply.  Cycles is not measured and shares Mitsuba's figure.
VALIDATE_BYTES_PER_PIXEL = {"pyrender": 800, "mitsuba": 3200, "cycles": 3200}

#: Peak bytes per triangle of a scene's gathered mesh (:func:`sharprgb.render.geometry.scene_mesh`:
#: vertices, normals, faces, corners, edges, face normals, BVH), measured with tracemalloc on
#: ward2002's 40 972 triangles: 514; with the surfaces themselves (72 for a sphere) 586.
TRIANGLE_BYTES = 640


def estimate_validate_bytes(scene, resolution: int, backend: str) -> int:
    """Peak bytes ``sharprgb validate`` allocates for ``scene`` at ``resolution`` on ``backend``.

    Parameters
    ----------
    scene
        A loaded :class:`sharprgb.render.scene.Scene`.
    resolution
        Image width in pixels (the height follows the camera's aspect).
    backend
        ``pyrender``, ``mitsuba`` or ``cycles``.

    Returns
    -------
    int
        Pixels × :data:`VALIDATE_BYTES_PER_PIXEL` (visibility buffers, surface points, shadow
        factors, every method's XYZ image) + triangles × :data:`TRIANGLE_BYTES`.

    Examples
    --------
    >>> from sharprgb.render.scene import load_scene
    >>> round(estimate_validate_bytes(load_scene("ward2002"), 512, "pyrender") / 2**20)
    225
    """
    width, height = scene.camera.size(resolution)
    triangles = sum(len(surface.faces) for surface in scene.surfaces)
    per_pixel = VALIDATE_BYTES_PER_PIXEL.get(backend, max(VALIDATE_BYTES_PER_PIXEL.values()))
    return int(width * height * per_pixel + triangles * TRIANGLE_BYTES)
