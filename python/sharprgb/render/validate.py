"""The comparisons: every RGB render of a scene against its spectral reference, in ΔE94 and ΔE2000.

For each lighting of the scene (for ``ward2002``: fluorescent, tungsten, both) the spectral
reference is rendered once; then, in every rendering space, the scene is rendered

* **naive**: materials as under equal energy, lights in their own colors; the image is
  white-balanced *after* rendering by a Sharp von Kries step from the lighting's white;
* **prefiltered**, once for each distinct illuminant of the lighting as the dominant one:
  materials and lights from :mod:`sharprgb.prefilter`, white-balanced *before* rendering
  (``xyz``: after, from the dominant's white, as the paper's XYZ method prescribes).

The white a naive render with several lights is balanced from is their *combined* white: the
XYZ of their unit-luminance spectra weighted by luminous power (the white a camera would
measure off a grey card lit by all of them).  The reference of each comparison is the
spectral XYZ taken through the same von Kries step from the same white, so the comparison
measures the rendering, not the white balance.

Errors are per pixel, in CIELAB relative to the display white (D65) scaled to ``Y_n``, the
99th percentile of the reference luminance of that lighting (the same for every method and
space of the lighting, and the exposure of the previews).
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import colour
import numpy as np

from sharprgb.colorimetry import display_white_XYZ, white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant
from sharprgb.prefilter import display_matrix
from sharprgb.render.geometry import ViewGeometry, compute_view
from sharprgb.render.scene import Lighting, Scene
from sharprgb.render.shading import (
    SPECULAR_CONDUCTOR,
    render_rgb,
    render_spectral,
    rgb_tables,
    spectral_tables,
)
from sharprgb.spaces import get_space

__all__ = [
    "DEFAULT_SPACES",
    "EXACTNESS_THRESHOLD",
    "LAB_WHITE_PERCENTILE",
    "PAPER_TABLE1",
    "Case",
    "Row",
    "ValidationResult",
    "comparison_cases",
    "combined_white",
    "run_validation",
    "delta_e_maps",
]

#: Rendering spaces compared by default, in report order.
DEFAULT_SPACES: tuple[str, ...] = ("xyz", "srgb", "sharp", "acescg", "rec2020")

#: Largest ΔE94 allowed where the theory says prefiltering is exact.
EXACTNESS_THRESHOLD = 1e-3

#: The Lab white's luminance: this percentile of the reference luminance.
LAB_WHITE_PERCENTILE = 99.0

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

    def to_json(self) -> dict:
        """The ``results.json`` document (no timings, so two runs give identical files)."""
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

    def row(self, lighting: str, method: str, dominant: str | None, space: str) -> Row:
        """The row for one comparison."""
        for row in self.rows:
            if (row.lighting, row.method, row.dominant, row.space) == (
                lighting, method, dominant, space
            ):
                return row
        raise KeyError((lighting, method, dominant, space))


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
    """Naive, then prefiltered with each distinct illuminant as dominant, per lighting."""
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
    return cases


def _lab(XYZ: np.ndarray, white_Y: float, display_white: np.ndarray) -> np.ndarray:
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return colour.XYZ_to_Lab(XYZ / white_Y, colour.XYZ_to_xy(display_white))


def delta_e_maps(lab_reference: np.ndarray, lab_test: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel ΔE94 (graphic arts weights) and ΔE2000 between two Lab images."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        de94 = colour.delta_E(lab_reference, lab_test, method="CIE 1994")
        de2000 = colour.delta_E(lab_reference, lab_test, method="CIE 2000")
    return np.asarray(de94), np.asarray(de2000)


def _stats(values: np.ndarray) -> dict:
    if values.size == 0:
        return {"pixels": 0, "de94_p50": None, "de94_p98": None, "de94_max": None}
    p50, p98 = np.percentile(values, [50, 98])
    return {"pixels": int(values.size), "de94_p50": float(p50), "de94_p98": float(p98),
            "de94_max": float(values.max())}


def _pixel_lights(view: ViewGeometry) -> np.ndarray:
    """(P, lights) bool: which lights reach the eye through each pixel (directly or mirrored)."""
    lit = view.direct > 0
    lit[view.mirror] |= view.reflected_direct > 0
    return lit


def _check_spaces(spaces: Sequence[str]) -> tuple[str, ...]:
    keys = []
    for name in spaces:
        key = get_space(name).key
        if key == "sharp-e":
            raise SharpRGBError(
                "sharp-e is not white-balanced and cannot be a prefiltered rendering space "
                "here; use sharp"
            )
        if key not in keys:
            keys.append(key)
    if not keys:
        raise SharpRGBError("no rendering spaces given")
    return tuple(keys)


ImageSink = Callable[..., None]


def run_validation(
    scene: Scene,
    resolution: int = 512,
    bands: int | None = None,
    spaces: Sequence[str] = DEFAULT_SPACES,
    display_white: str = "D65",
    observer: str = "1931",
    image_sink: ImageSink | None = None,
    progress=None,
) -> ValidationResult:
    """Render ``scene`` spectrally and in RGB and measure every comparison.

    Parameters
    ----------
    scene
        A loaded scene (:func:`sharprgb.render.scene.load_scene`).
    resolution
        Image width in pixels (height from the camera's aspect).
    bands
        ``None``: the spectral reference uses every sample of the 1 nm integration grid;
        ``N``: N box bands over 380-720 nm (69 is the paper's sampling).
    spaces
        Rendering spaces to compare (keys or names from :mod:`sharprgb.spaces`).
    image_sink
        Called as ``image_sink(kind=..., key=..., space=..., display_xyz=..., white_Y=...,
        de94=..., de2000=..., case=..., shape=...)`` for the reference (``kind="reference"``)
        and every render (``kind="render"``), so a report can write them as they come.
    progress
        Optional object with ``start(name, total)`` and ``advance(amount=1)``.

    Returns
    -------
    ValidationResult

    Examples
    --------
    >>> from sharprgb.render.scene import load_scene
    >>> result = run_validation(load_scene("ward2002"), resolution=16, spaces=["sharp", "srgb"])
    >>> result.exactness["passed"], len(result.rows)
    (True, 14)
    """
    spaces = _check_spaces(spaces)
    progress = progress or _Silent()
    timings: dict[str, float] = {}
    start = time.perf_counter()
    progress.start("geometry", 3)
    view = compute_view(scene, resolution, progress=lambda _name: progress.advance())
    timings["geometry_s"] = time.perf_counter() - start
    height, width = view.height, view.width
    cases = comparison_cases(scene, observer)

    start = time.perf_counter()
    tables = spectral_tables(scene, bands, observer)
    lightings = [lighting for lighting in scene.lightings]
    names = [light.name for light in scene.lights]
    light_sets = [tuple(names.index(n) for n in lighting.lights) for lighting in lightings]
    progress.start("spectral reference", view.pixels)
    references = render_spectral(view, tables, light_sets, progress=progress.advance)
    timings["spectral_s"] = time.perf_counter() - start

    white = display_white_XYZ(display_white, observer)
    white_Y = {
        lighting.name: float(np.percentile(ref[:, 1], LAB_WHITE_PERCENTILE))
        for lighting, ref in zip(lightings, references, strict=True)
    }
    for name, value in white_Y.items():
        if not value > 0:
            raise SharpRGBError(f'lighting "{name}" leaves the image black: check the lights')
    reference_of = {lighting.name: ref for lighting, ref in zip(lightings, references, strict=True)}

    surface = view.primary.surface
    gold = tables.specular_kind[surface] == SPECULAR_CONDUCTOR
    pixel_lights = _pixel_lights(view)

    rows: list[Row] = []
    exact_cases: list[dict] = []
    by_surface: list[dict] = []
    surface_names = [s.name for s in scene.surfaces]
    surface_pixels = [np.flatnonzero(surface == i) for i in range(len(surface_names))]
    timings["rgb_shading_s"] = 0.0
    timings["delta_e_s"] = 0.0
    references_sent: set[str] = set()
    progress.start("RGB renders", len(cases) * len(spaces))
    for case in cases:
        adaptation = display_matrix("xyz", "prefiltered", case.white, display_white, "sharp",
                                    observer)
        reference_xyz = reference_of[case.lighting.name] @ adaptation.T
        Y_n = white_Y[case.lighting.name]
        lab_reference = _lab(reference_xyz, Y_n, white)
        reference_key = f"reference_{_slug(case.lighting.name)}_{_slug(case.white_name)}-white"
        if image_sink is not None and reference_key not in references_sent:
            references_sent.add(reference_key)
            image_sink(kind="reference", key=reference_key, space="xyz",
                       display_xyz=reference_xyz, white_Y=Y_n, de94=None, de2000=None,
                       case=case, shape=(height, width))
        other_light = np.zeros(view.pixels, dtype=bool)
        if case.dominant is not None:
            for index in case.light_indices:
                if scene.lights[index].illuminant.name != case.dominant.name:
                    other_light |= pixel_lights[:, index]
        for space in spaces:
            t0 = time.perf_counter()
            rgb_table = rgb_tables(scene, space, case.method, case.dominant, display_white,
                                   "sharp", observer)
            rendered = render_rgb(view, rgb_table, case.light_indices)
            timings["rgb_shading_s"] += time.perf_counter() - t0
            t0 = time.perf_counter()
            to_display = display_matrix(space, case.method, case.white, display_white, "sharp",
                                        observer)
            display_xyz = rendered @ to_display.T
            de94, de2000 = delta_e_maps(lab_reference, _lab(display_xyz, Y_n, white))
            timings["delta_e_s"] += time.perf_counter() - t0
            p94 = np.percentile(de94, [50, 98])
            p2000 = np.percentile(de2000, [50, 98])
            rows.append(Row(
                lighting=case.lighting.name,
                method=case.method,
                dominant=None if case.dominant is None else case.dominant.name,
                space=space,
                de94_p50=float(p94[0]),
                de94_p98=float(p94[1]),
                de2000_p50=float(p2000[0]),
                de2000_p98=float(p2000[1]),
                de94_max=float(de94.max()),
            ))
            by_surface.append({
                "lighting": case.lighting.name,
                "method": case.method,
                "dominant": None if case.dominant is None else case.dominant.name,
                "space": space,
                "surfaces": {
                    name: _stats(de94[pixels])
                    for name, pixels in zip(surface_names, surface_pixels, strict=True)
                    if pixels.size
                },
            })
            if case.method == "prefiltered":
                expected = ~gold & ~other_light
                exact_cases.append({
                    "lighting": case.lighting.name,
                    "dominant": case.dominant.name,
                    "space": space,
                    "expected_exact": _stats(de94[expected]),
                    "gold": _stats(de94[gold]),
                    "other_light": _stats(de94[other_light & ~gold]),
                })
            if image_sink is not None:
                image_sink(kind="render", key=f"{case.key}_{space}", space=space,
                           display_xyz=display_xyz, white_Y=Y_n, de94=de94, de2000=de2000,
                           case=case, shape=(height, width))
            progress.advance()
    worst = max([c["expected_exact"]["de94_max"] or 0.0 for c in exact_cases], default=0.0)
    # The bound is a property of the reference integrating on the prefilter's own grid; with
    # coarse box bands the same numbers measure the coarser quadrature instead.
    exactness = {
        "threshold_de94": EXACTNESS_THRESHOLD,
        "applies": bands is None,
        "passed": bool(worst < EXACTNESS_THRESHOLD) if bands is None else None,
        "worst_de94": worst,
        "classes": {
            "expected_exact": "not gold, and every light reaching the pixel (directly or in a "
                              "mirror) has the dominant illuminant's spectrum",
            "gold": "the conductor's pixels (colored specular: approximate in RGB)",
            "other_light": "non-gold pixels lit partly or wholly by a non-dominant illuminant",
        },
        "cases": exact_cases,
    }
    stats = view.stats
    geometry = {
        "pixels": view.pixels,
        "pixels_rasterized": stats["pixels_rasterized"],
        "pixels_cast": stats["pixels_cast"],
        "pixels_missed": stats["pixels_missed"],
        "raster_disagreements": stats["raster_disagreements"],
        "mirror_pixels": stats["mirror_pixels"],
        "gold_pixels": int(gold.sum()),
        "surface_pixels": {
            name: int(pixels.size)
            for name, pixels in zip(surface_names, surface_pixels, strict=True)
        },
    }
    spectral = {
        "bands": tables.bands,
        "first_nm": float(tables.wavelengths[0]),
        "last_nm": float(tables.wavelengths[-1]),
        "sampling": "every sample of the integration grid" if bands is None
        else f"{bands} box bands over 380-720 nm",
    }
    lab_white = {
        "display_white": display_white,
        "xy": [float(v) for v in colour.XYZ_to_xy(white)],
        "Y_percentile": LAB_WHITE_PERCENTILE,
        "Y_n": white_Y,
    }
    timings["total_s"] = sum(timings.values())
    return ValidationResult(
        scene=scene.name,
        resolution=(width, height),
        bands=tables.bands,
        spaces=spaces,
        rows=rows,
        exactness=exactness,
        lab_white=lab_white,
        geometry=geometry,
        spectral=spectral,
        by_surface=by_surface,
        timings=timings,
    )


class _Silent:
    def start(self, name: str, total: int) -> None:
        pass

    def advance(self, amount: int = 1) -> None:
        pass
