"""What a validation compares and what it returns: cases, rows, results, ΔE.

The data side of :mod:`sharprgb.render.validate`: the paper's Table 1, the comparison cases
of a scene (lighting × method × dominant), the combined white of several lamps, the light
groups of a lighting, CIELAB relative to a display white and the ΔE94 / ΔE2000 maps and
statistics, and the :class:`Row` / :class:`ValidationResult` a run returns.
"""

from __future__ import annotations

import os
import warnings
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import colour
import numpy as np

from sharprgb.colorimetry import white_XYZ
from sharprgb.illuminants import Illuminant
from sharprgb.prefilter import ADAPT_IN_SPACE
from sharprgb.render.scene import Lighting, Scene

__all__ = [
    "PAPER_TABLE1",
    "PAPER_TABLE1_AVERAGE",
    "Case",
    "Row",
    "ValidationResult",
    "comparison_cases",
    "combined_white",
    "light_groups",
    "delta_e_maps",
]


#: The paper's Table 1: (lighting, method, dominant) → space → (ΔE94 50th, 98th percentile).
PAPER_TABLE1: dict[tuple[str, str, str | None], dict[str, tuple[float, float]]] = {
    ("fluorescent", "naive", None): {"xyz": (10.4, 45.9), "srgb": (4.8, 15.4), "sharp": (0.8, 5.1)},
    ("fluorescent", "prefiltered", "FL2"): {
        "xyz": (2.3, 5.7), "srgb": (0.6, 1.5), "sharp": (0.5, 0.9)},
    ("tungsten", "naive", None): {"xyz": (6.1, 32.0), "srgb": (5.8, 39.2), "sharp": (1.1, 6.0)},
    ("tungsten", "prefiltered", "A"): {"xyz": (2.0, 6.6), "srgb": (0.4, 1.2), "sharp": (0.4, 0.8)},
    ("both", "naive", None): {"xyz": (5.6, 31.6), "srgb": (4.5, 21.5), "sharp": (0.6, 2.8)},
    ("both", "prefiltered", "A"): {"xyz": (4.9, 15.1), "srgb": (0.5, 2.0), "sharp": (0.7, 2.2)},
    ("both", "prefiltered", "FL2"): {"xyz": (4.8, 55.1), "srgb": (0.6, 6.5), "sharp": (0.7, 8.6)},
}
#: The paper's printed Average row (two of its 50 % cells differ from the mean of its rows).
PAPER_TABLE1_AVERAGE: dict[str, tuple[float, float]] = {
    "xyz": (5.7, 27.4), "srgb": (2.8, 12.5), "sharp": (0.7, 3.8)
}


@dataclass(frozen=True, eq=False)
class Case:
    """One way of rendering one lighting: a method, its dominant illuminant, its white.

    ``white`` is the scene white (Y = 1) the von Kries step starts from.
    """

    lighting: Lighting
    light_indices: tuple[int, ...]
    method: str
    dominant: Illuminant | None
    white: np.ndarray
    white_source: str = ""

    @property
    def key(self) -> str:
        """File-name stem: ``fluorescent_naive``, ``both_prefiltered_A``."""
        parts = [self.lighting.name, self.method]
        if self.dominant is not None and len(self.light_indices) > 1:
            parts.append(self.dominant.name)
        return "_".join(_slug(p) for p in parts)

    @property
    def white_name(self) -> str:
        """The white the von Kries step starts from: an illuminant's name or ``combined``."""
        if self.dominant is not None:
            return self.dominant.name
        return self.white_source

    @property
    def label(self) -> str:
        """Human label: ``prefiltered, A dominant``."""
        if self.method == "groups":
            return "prefiltered, per-illuminant groups"
        if self.dominant is None:
            return self.method
        return f"{self.method}, {self.dominant.name} dominant"


@dataclass(frozen=True)
class Row:
    """One line of the results table (ΔE over every pixel of the image)."""

    lighting: str
    method: str
    dominant: str | None
    space: str
    de94_p50: float
    de94_p98: float
    de2000_p50: float
    de2000_p98: float
    de94_max: float
    adapt_in: str = "sharp"


@dataclass(eq=False)
class ValidationResult:
    """Everything ``sharprgb validate`` measured; :meth:`to_json` is ``results.json``."""

    scene: str
    resolution: tuple[int, int]
    bands: int
    spaces: tuple[str, ...]
    rows: list[Row]
    exactness: dict
    lab_white: dict
    geometry: dict
    spectral: dict
    by_surface: list = field(default_factory=list)
    timings: dict = field(default_factory=dict)
    settings: dict = field(default_factory=lambda: {"backend": "pyrender"})
    noise_floor: dict | None = None
    conductor_fits: list = field(default_factory=list)

    @property
    def backend(self) -> str:
        """The renderer that made the images."""
        return self.settings.get("backend", "pyrender")

    def to_json(self) -> dict:
        """The ``results.json`` document.

        The deterministic pyrender backend's has no timings, so two runs give identical
        files; a path-traced backend's adds its settings, noise floor, conductor fits and
        per-row timings.
        """
        if self.backend == "pyrender":
            return self._common_json()
        return {
            **self._common_json(),
            **self.settings,
            "noise_floor": self.noise_floor,
            "conductor_fits": self.conductor_fits,
            "timings": self.timings,
        }

    def _common_json(self) -> dict:
        return {
            "scene": self.scene,
            "resolution": list(self.resolution),
            "bands": self.bands,
            "spaces": list(self.spaces),
            "rows": [row.__dict__ for row in self.rows],
            "exactness": self.exactness,
            "lab_white": self.lab_white,
            "geometry": self.geometry,
            "spectral": self.spectral,
            "by_surface": self.by_surface,
        }

    def row(self, lighting: str, method: str, dominant: str | None, space: str,
            adapt_in: str | None = "sharp") -> Row:
        """The row for one comparison; ``adapt_in=None``: the Sharp-balanced one if there is
        one, else the own-space one."""
        wanted = ("sharp", ADAPT_IN_SPACE) if adapt_in is None else (adapt_in,)
        for adapt in wanted:
            for row in self.rows:
                if (row.lighting, row.method, row.dominant, row.space, row.adapt_in) == (
                    lighting, method, dominant, space, adapt
                ):
                    return row
        raise KeyError((lighting, method, dominant, space, adapt_in))


def _slug(text: str) -> str:
    return "".join(c if c.isalnum() or c in "-." else "-" for c in text).strip("-")


def combined_white(
    scene: Scene, light_indices: Sequence[int], observer: str = "1931"
) -> np.ndarray:
    """XYZ (Y = 1) of the lights together: unit-luminance whites weighted by lumens."""
    total = np.zeros(3)
    for index in light_indices:
        light = scene.lights[index]
        total += light.lumens * white_XYZ(light.illuminant, observer)
    return total / total[1]


def comparison_cases(scene: Scene, observer: str = "1931") -> list[Case]:
    """Per lighting: naive, prefiltered with each distinct illuminant as dominant, groups."""
    names = [light.name for light in scene.lights]
    cases = []
    for lighting in scene.lightings:
        indices = tuple(names.index(n) for n in lighting.lights)
        kinds = list(dict.fromkeys(scene.lights[i].illuminant.name for i in indices))
        source = kinds[0] if len(kinds) == 1 else "combined"
        cases.append(Case(lighting, indices, "naive", None,
                          combined_white(scene, indices, observer), source))
        seen: list[str] = []
        for index in indices:
            illuminant = scene.lights[index].illuminant
            if illuminant.name in seen:
                continue
            seen.append(illuminant.name)
            cases.append(Case(lighting, indices, "prefiltered", illuminant,
                              white_XYZ(illuminant, observer)))
        if len(kinds) > 1:
            cases.append(Case(lighting, indices, "groups", None,
                              combined_white(scene, indices, observer), "combined"))
    return cases


def light_groups(scene: Scene, light_indices: Sequence[int]) -> list[tuple[Illuminant,
                                                                              tuple[int, ...]]]:
    """The lamps of ``light_indices`` grouped by spectrum: (illuminant, its lamps), in order."""
    groups: dict[str, tuple[Illuminant, list[int]]] = {}
    for index in light_indices:
        illuminant = scene.lights[index].illuminant
        groups.setdefault(illuminant.name, (illuminant, []))[1].append(index)
    return [(illuminant, tuple(lamps)) for illuminant, lamps in groups.values()]


#: Pixels per thread of the per-pixel colorimetry (a multiple of every SIMD width, so each
#: pixel meets the same ufunc loop as in one call over the whole image).
ROWS_PER_THREAD = 32768


def _by_rows(function, *arrays: np.ndarray) -> tuple[np.ndarray, ...]:
    """``function`` applied to (P, 3) ``arrays`` in row chunks on threads, results joined.

    numpy releases the GIL in its loops, so colour-science's per-pixel formulas run on every
    core; each row's result is the one a single call gives (the formulas are per pixel).
    """
    rows = arrays[0].shape[0]
    workers = min(os.cpu_count() or 1, -(-rows // ROWS_PER_THREAD))
    if arrays[0].ndim != 2 or workers < 2:
        return function(*arrays)
    starts = range(0, rows, ROWS_PER_THREAD)
    with ThreadPoolExecutor(workers) as pool:
        parts = list(pool.map(lambda s: function(*(a[s:s + ROWS_PER_THREAD] for a in arrays)),
                              starts))
    return tuple(np.concatenate(chunks) for chunks in zip(*parts, strict=True))


def _lab(XYZ: np.ndarray, white_Y: float, display_white: np.ndarray) -> np.ndarray:
    xy = colour.XYZ_to_xy(display_white)

    def lab(values: np.ndarray) -> tuple[np.ndarray]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            return (colour.XYZ_to_Lab(values / white_Y, xy),)

    return _by_rows(lab, np.asarray(XYZ))[0]


def delta_e_maps(lab_reference: np.ndarray, lab_test: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel ΔE94 (graphic arts weights) and ΔE2000 between two Lab images.

    colour-science computes both; a (P, 3) image is split into row chunks over threads.
    """
    def maps(reference: np.ndarray, test: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            de94 = colour.delta_E(reference, test, method="CIE 1994")
            de2000 = colour.delta_E(reference, test, method="CIE 2000")
        return np.asarray(de94), np.asarray(de2000)

    return _by_rows(maps, np.asarray(lab_reference), np.asarray(lab_test))


def _apply(values: np.ndarray, matrix: np.ndarray) -> np.ndarray:
    """``values @ matrix.T`` for (..., 3) values, with the transpose made C-contiguous.

    numpy multiplies (P, 3) by a transposed (non-contiguous) 3x3 without BLAS, about ten
    times slower on a 512² image; the contiguous copy gives the same products.
    """
    return values @ np.ascontiguousarray(matrix.T)


def _stats(values: np.ndarray) -> dict:
    if values.size == 0:
        return {"pixels": 0, "de94_p50": None, "de94_p98": None, "de94_max": None}
    p50, p98 = np.percentile(values, [50, 98])
    return {"pixels": int(values.size), "de94_p50": float(p50), "de94_p98": float(p98),
            "de94_max": float(values.max())}
