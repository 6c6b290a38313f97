"""The one small interface every renderer of ``sharprgb validate`` sits behind.

A backend is given a scene and returns, per lighting, the spectral reference's XYZ image and,
per RGB render, the image in the rendering space.  It never computes a color of its own: the
RGB colors come in as :class:`~sharprgb.render.shading.RGBTables` (the same prefilter the
palettes use), and the comparison, metrics and report are shared
(:mod:`sharprgb.render.validate`).  Three backends exist:

* :class:`PyrenderBackend` (the default and the exactness proof): pyrender's visibility
  buffer, float64 shading, direct light and one mirror bounce;
* :class:`sharprgb.render.mitsuba.backend.MitsubaBackend`: Mitsuba 3 path tracing with
  interreflections, spectral variant as reference, RGB variant as the renderer;
* :class:`sharprgb.render.cycles.backend.CyclesBackend`: Blender's Cycles, colors set by the
  sharprgb add-on, against the pyrender reference (Mitsuba's with interreflections); a
  backend with ``second_render`` (its own noise) gets its noise floor from two seeds of its
  renders when its reference is exact.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.render.scene import Scene
from sharprgb.render.shading import RGBTables

__all__ = ["Frame", "Backend", "PyrenderBackend", "BACKENDS"]

#: Backend names ``sharprgb validate --backend`` accepts.
BACKENDS = ("pyrender", "mitsuba", "cycles")


@dataclass(frozen=True, eq=False)
class Frame:
    """What a backend tells the comparison about its image before any color is rendered.

    Attributes
    ----------
    width, height
        Image size in pixels.
    surface
        (P,) index into ``scene.surfaces`` of what each pixel's centre sees (-1: nothing).
    pixel_lights
        (P, lights) bool: which lights reach the eye through the pixel by the transport the
        backend models, for the exactness classes; ``None`` when every light reaches every
        pixel by some path (global illumination), where no pixel is exact by construction.
    geometry, spectral
        Descriptions for ``results.json``.
    settings
        The backend's settings for ``results.json`` (``backend``, ``spp``, ``max_depth``...).
    """

    width: int
    height: int
    surface: np.ndarray
    pixel_lights: np.ndarray | None
    geometry: dict = field(default_factory=dict)
    spectral: dict = field(default_factory=dict)
    settings: dict = field(default_factory=dict)

    @property
    def pixels(self) -> int:
        """Number of pixels."""
        return self.width * self.height


class Backend(Protocol):
    """A renderer of validation scenes (see the module docstring)."""

    name: str

    def prepare(self, scene: Scene, progress) -> Frame:
        """Set up the view of ``scene``; ``progress`` has ``start(name, total)``/``advance()``."""

    def references(self, light_sets: list[tuple[int, ...]], progress) -> list[np.ndarray]:
        """Unadapted spectral XYZ (P, 3), Y in cd/m², one image per tuple of lights on."""

    def second_references(self, light_sets: list[tuple[int, ...]]) -> list[np.ndarray] | None:
        """The same with independent random numbers (the noise floor), or ``None`` if exact."""

    def render(self, tables: RGBTables, lights: tuple[int, ...]) -> np.ndarray:
        """An RGB render (P, 3) in ``tables.space`` with the lights ``lights`` on."""

    def render_seconds(self, tables: RGBTables, lights: tuple[int, ...]) -> float:
        """Seconds spent rendering what :meth:`render` returned (shared renders included)."""


class PyrenderBackend:
    """Direct light and one mirror bounce on pyrender's visibility buffer, shaded in float64.

    Parameters
    ----------
    resolution
        Image width in pixels.
    bands
        The reference's spectral sampling (see :func:`sharprgb.render.shading.spectral_grid`).
    observer
        Colour-matching functions.
    """

    name = "pyrender"

    def __init__(self, resolution: int = 512, bands: int | None = None,
                 observer: str = "1931") -> None:
        self.resolution = resolution
        self.bands = bands
        self.observer = observer
        self.view = None
        self.tables = None
        self._seconds: dict = {}

    def prepare(self, scene: Scene, progress) -> Frame:
        """Rasterize and shadow the view (see :func:`sharprgb.render.geometry.compute_view`)."""
        from sharprgb.render.geometry import compute_view
        from sharprgb.render.shading import spectral_tables

        areas = [light.name for light in scene.lights if light.shape != "point"]
        if areas:
            raise SharpRGBError(
                f"{scene.path}: lights {', '.join(areas)} are area lights, which the pyrender "
                "backend (point lights, direct light) cannot render; use --backend mitsuba"
            )
        progress.start("geometry", 3)
        view = compute_view(scene, self.resolution, progress=lambda _name: progress.advance())
        self.view = view
        self.tables = spectral_tables(scene, self.bands, self.observer)
        lit = view.direct > 0
        lit[view.mirror] |= view.reflected_direct > 0
        stats = view.stats
        geometry = {
            "pixels": view.pixels,
            "pixels_rasterized": stats["pixels_rasterized"],
            "pixels_cast": stats["pixels_cast"],
            "pixels_missed": stats["pixels_missed"],
            "raster_disagreements": stats["raster_disagreements"],
            "mirror_pixels": stats["mirror_pixels"],
        }
        spectral = {
            "bands": self.tables.bands,
            "first_nm": float(self.tables.wavelengths[0]),
            "last_nm": float(self.tables.wavelengths[-1]),
            "sampling": "every sample of the integration grid" if self.bands is None
            else f"{self.bands} box bands over 380-720 nm",
        }
        return Frame(view.width, view.height, view.primary.surface, lit, geometry, spectral,
                     {"backend": self.name})

    def references(self, light_sets, progress) -> list[np.ndarray]:
        """The float64 spectral shading of every pixel (:func:`~.shading.render_spectral`)."""
        from sharprgb.render.shading import render_spectral

        progress.start("spectral reference", self.view.pixels)
        return render_spectral(self.view, self.tables, light_sets, progress=progress.advance)

    def second_references(self, light_sets) -> None:
        """None: the shading is deterministic, there is no noise to measure."""
        return None

    def render(self, tables: RGBTables, lights: tuple[int, ...]) -> np.ndarray:
        """The float64 RGB shading (:func:`~.shading.render_rgb`)."""
        import time

        from sharprgb.render.shading import render_rgb

        start = time.perf_counter()
        image = render_rgb(self.view, tables, lights)
        self._seconds[(tables.key, tuple(lights))] = time.perf_counter() - start
        return image

    def gold_with_table(self, tables: RGBTables, lights: tuple[int, ...]) -> np.ndarray:
        """The render again with conductors colored by their tabulated prefiltered Fresnel."""
        from sharprgb.render.shading import render_rgb

        return render_rgb(self.view, tables, lights, conductor_model="fresnel-table")

    def render_seconds(self, tables: RGBTables, lights: tuple[int, ...]) -> float:
        """Seconds the last :meth:`render` of these colors and lights took."""
        return self._seconds.get((tables.key, tuple(lights)), 0.0)
