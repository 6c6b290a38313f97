"""Mitsuba 3 as a validation backend: path-traced spectral reference against RGB renders.

The spectral variant renders the reference, the RGB variant the "ordinary RGB renderer" fed
the project's own colors (:func:`sharprgb.render.shading.rgb_tables`), unclamped, with the
same geometry, camera, sampler, integrator and seed scheme.  Because light transport is
linear in the lights, and an RGB renderer's channels never mix, each light is rendered once
per set of material colors with a *white* emitter; a lighting's image is then the sum over
its lights of each light's color times its image, per channel.  A lighting therefore costs
nothing beyond its lights, and the lights' colors (which differ per method and dominant
illuminant) cost no render at all.

Random numbers: pass ``i`` of a render uses seed ``4 · i + stream`` with stream 0 for the
reference, 1 for the second, independent reference (the noise floor), 2 for the RGB
renders and 3 for their second seed (:meth:`MitsubaBackend.rgb_again`), so none share samples.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from sharprgb.conductor_fit import ConductorFit, fit_conductor
from sharprgb.errors import SharpRGBError
from sharprgb.render.backends import Frame
from sharprgb.render.mitsuba.llvm import import_mitsuba
from sharprgb.render.mitsuba.scene_dict import (
    RGB_VARIANT,
    SPECTRAL_VARIANT,
    constant_texel,
    rgb_scene_dict,
    spectral_scene_dict,
    surface_id,
)
from sharprgb.render.mitsuba.schlick_bsdf import register_schlick_conductor
from sharprgb.render.scene import Scene
from sharprgb.render.shading import SPECULAR_CONDUCTOR, SPECULAR_DIELECTRIC, RGBTables

__all__ = ["QUALITY", "CONDUCTOR_MODELS", "MitsubaSettings", "MitsubaBackend"]

#: How the RGB renders build a conductor (:attr:`MitsubaSettings.conductor`).
CONDUCTOR_MODELS = ("fit", "schlick")

#: Samples per pixel of ``--quality``: (spectral reference, RGB renders).
QUALITY: dict[str, tuple[int, int]] = {
    "test": (128, 64),
    "preview": (512, 256),
    "final": (16384, 8192),
}


@dataclass(frozen=True)
class MitsubaSettings:
    """How the Mitsuba backend renders.

    Attributes
    ----------
    resolution
        Image width in pixels.
    spp_reference, spp_rgb
        Samples per pixel of each spectral and each RGB render.
    max_depth
        Mitsuba's path depth: 2 is emitted light plus one bounce (direct light only), 16
        full global illumination (with Russian roulette from depth 5).
    pass_spp
        Samples per render call; calls are averaged, so memory stays bounded.
    conductor
        How the RGB renders build a conductor (:data:`CONDUCTOR_MODELS`): ``fit`` (Mitsuba's
        ``conductor`` with per-channel n, k and scale fitted to the prefiltered Fresnel
        curve) or ``schlick`` (Schlick's curve on the prefiltered F0, what most RGB
        renderers do: the "before").
    """

    resolution: int = 128
    spp_reference: int = 1024
    spp_rgb: int = 512
    max_depth: int = 16
    pass_spp: int = 256
    conductor: str = "fit"

    def __post_init__(self) -> None:
        if self.conductor not in CONDUCTOR_MODELS:
            raise SharpRGBError(f'Mitsuba conductor model "{self.conductor}" is not one of '
                                f"{', '.join(CONDUCTOR_MODELS)}")

    def to_json(self) -> dict:
        """The settings as ``results.json`` reports them."""
        return {"backend": "mitsuba", "spp": {"reference": self.spp_reference,
                                              "rgb": self.spp_rgb},
                "max_depth": self.max_depth, "pass_spp": self.pass_spp,
                "variants": [SPECTRAL_VARIANT, RGB_VARIANT], "integrator": "path",
                "sampler": "multijitter", "filter": "box", "conductor": self.conductor}


class MitsubaBackend:
    """Mitsuba 3 path tracing (see the module docstring)."""

    name = "mitsuba"

    def __init__(self, settings: MitsubaSettings) -> None:
        self.settings = settings
        self.mi = import_mitsuba()
        self.mi.set_log_level(self.mi.LogLevel.Error)
        self.scene: Scene | None = None
        self.width = self.height = 0
        self._rgb_scenes: dict[tuple[str, int], object] = {}
        self._rgb_cache: dict[tuple, tuple[np.ndarray, float]] = {}
        self._references: dict[tuple[int, int], np.ndarray] = {}
        self.conductor_fits: dict[tuple, dict] = {}
        self.timings: dict[str, float] = {"compile_and_load_s": 0.0, "reference_s": 0.0,
                                          "rgb_s": 0.0}

    # -- set-up -------------------------------------------------------------------------
    def prepare(self, scene: Scene, progress) -> Frame:
        """Check the scene, build one RGB scene per light, and find each pixel's surface."""
        self.scene = scene
        self.width, self.height = scene.camera.size(self.settings.resolution)
        _check_renderable(scene)
        progress.start("mitsuba scenes", len(scene.lights))
        start = time.perf_counter()
        for index in range(len(scene.lights)):
            self._rgb_scene(self.settings.conductor, index)
            progress.advance()
        surface = self._pixel_surfaces(self._rgb_scene(self.settings.conductor, 0))
        self.timings["compile_and_load_s"] += time.perf_counter() - start
        geometry = {"pixels": self.width * self.height,
                    "pixels_missed": int(np.sum(surface < 0))}
        spectral = {"sampling": "Mitsuba's spectral sampling of 360-830 nm (hero wavelengths), "
                                "spectra given on the integration grid",
                    "first_nm": 360.0, "last_nm": 830.0, "bands": None}
        return Frame(self.width, self.height, surface, None, geometry, spectral,
                     self.settings.to_json())

    def _rgb_scene(self, model: str, light: int):
        """The RGB scene of ``light`` with conductors built as ``model`` (loaded once)."""
        key = (model, light)
        mi = self.mi
        mi.set_variant(RGB_VARIANT)
        if key not in self._rgb_scenes:
            if model == "schlick":
                register_schlick_conductor(mi)
            self._rgb_scenes[key] = mi.load_dict(rgb_scene_dict(
                mi, self.scene, light, self.width, self.height, self.settings.pass_spp,
                self.settings.max_depth, conductor=model))
        return self._rgb_scenes[key]

    def _pixel_surfaces(self, mi_scene) -> np.ndarray:
        """Surface index seen through each pixel centre (-1: nothing), row-major, row 0 top."""
        mi = self.mi
        x, y = np.meshgrid((np.arange(self.width) + 0.5) / self.width,
                           (np.arange(self.height) + 0.5) / self.height)
        sensor = mi_scene.sensors()[0]
        ray, _ = sensor.sample_ray(0.0, 0.5, mi.Point2f(x.ravel(), y.ravel()),
                                   mi.Point2f(0.5, 0.5))
        hit = mi_scene.ray_intersect(ray)
        surface = np.full(self.width * self.height, -1, dtype=np.int64)
        ids = {surface_id(i): i for i in range(len(self.scene.surfaces))}
        for shape in mi_scene.shapes():
            if shape.id() in ids:
                surface[np.array(hit.shape == mi.ShapePtr(shape), dtype=bool)] = ids[shape.id()]
        return surface

    # -- rendering ----------------------------------------------------------------------
    def _render(self, mi_scene, spp: int, stream: int) -> np.ndarray:
        passes = max(1, -(-spp // self.settings.pass_spp))
        total = np.zeros((self.height, self.width, 3))
        for index in range(passes):
            image = self.mi.render(mi_scene, spp=self.settings.pass_spp, seed=4 * index + stream)
            total += np.asarray(image, dtype=np.float64)[..., :3]
        return (total / passes).reshape(-1, 3)

    def _reference(self, light: int, stream: int) -> np.ndarray:
        key = (light, stream)
        if key not in self._references:
            mi = self.mi
            start = time.perf_counter()
            mi.set_variant(SPECTRAL_VARIANT)
            mi_scene = mi.load_dict(spectral_scene_dict(
                mi, self.scene, light, self.width, self.height, self.settings.pass_spp,
                self.settings.max_depth))
            self._references[key] = self._render(mi_scene, self.settings.spp_reference, stream)
            self.timings["reference_s"] += time.perf_counter() - start
        return self._references[key]

    def references(self, light_sets, progress) -> list[np.ndarray]:
        """Spectral XYZ per light set: the sum of its lights' reference images."""
        lights = sorted({i for lights in light_sets for i in lights})
        progress.start("spectral reference (2 seeds)", 2 * len(lights))
        for stream in (0, 1):
            for light in lights:
                self._reference(light, stream)
                progress.advance()
        return [sum(self._reference(i, 0) for i in lights) for lights in light_sets]

    def second_references(self, light_sets) -> list[np.ndarray]:
        """The references again from independent random numbers (the noise floor)."""
        return [sum(self._reference(i, 1) for i in lights) for lights in light_sets]

    def _apply_colors(self, mi_scene, tables: RGBTables, model: str) -> None:
        mi = self.mi
        params = mi.traverse(mi_scene)

        def put(key: str, rgb) -> None:
            params[key] = mi.TensorXf(constant_texel(rgb))

        fit = self._conductor_fit(tables) if model == "fit" else {}
        for index in range(len(self.scene.surfaces)):
            prefix = f"{surface_id(index)}.bsdf"
            kind = tables.specular_kind[index]
            if kind == SPECULAR_CONDUCTOR and model == "schlick":
                put(f"{prefix}.f0.data", tables.f0[index])
            elif kind == SPECULAR_CONDUCTOR:
                put(f"{prefix}.eta.data", fit[index].eta)
                put(f"{prefix}.k.data", fit[index].k)
                put(f"{prefix}.specular_reflectance.data", fit[index].scale)
            elif kind == SPECULAR_DIELECTRIC:
                put(f"{prefix}.diffuse_reflectance.data", tables.reflectance[index])
            else:
                put(f"{prefix}.reflectance.data", tables.reflectance[index])
        params.update()

    def _conductor_fit(self, tables: RGBTables) -> dict[int, ConductorFit]:
        fits: dict[int, ConductorFit] = {}
        for index in np.flatnonzero(tables.specular_kind[:-1] == SPECULAR_CONDUCTOR):
            fit = fit_conductor(tables.fresnel_cos, tables.fresnel[index])
            fits[int(index)] = fit
            name = self.scene.materials[self.scene.surfaces[index].material].name
            self.conductor_fits[(*tables.key, name)] = {
                "material": name, "space": tables.space, "method": tables.method,
                "dominant": tables.dominant, "adapt_in": tables.cat,
                "eta": fit.eta.tolist(), "k": fit.k.tolist(), "scale": fit.scale.tolist(),
                "rms": fit.rms.tolist(), "max_abs": fit.max_abs.tolist(),
            }
        return fits

    def _white_light_image(self, tables: RGBTables, light: int, model: str | None = None,
                           stream: int = 2) -> tuple[np.ndarray, float]:
        model = model or self.settings.conductor
        key = (tables.key, light, model, stream)
        if key not in self._rgb_cache:
            start = time.perf_counter()
            mi_scene = self._rgb_scene(model, light)
            self.mi.set_variant(RGB_VARIANT)
            self._apply_colors(mi_scene, tables, model)
            image = self._render(mi_scene, self.settings.spp_rgb, stream)
            seconds = time.perf_counter() - start
            self.timings["rgb_s"] += seconds
            self._rgb_cache[key] = (image, seconds)
        return self._rgb_cache[key]

    def render(self, tables: RGBTables, lights: tuple[int, ...], conductor: str | None = None
               ) -> np.ndarray:
        """Σ over ``lights`` of the light's color times its white-light image, per channel.

        ``conductor``: how conductors are built (:data:`CONDUCTOR_MODELS`; ``None``: the
        settings').
        """
        return sum(self._white_light_image(tables, i, conductor)[0] * tables.light_colors[i]
                   for i in lights)

    def rgb_again(self, tables: RGBTables, lights: tuple[int, ...], conductor: str | None = None
                  ) -> np.ndarray:
        """:meth:`render` from independent random numbers (stream 3): the RGB renders' noise."""
        return sum(self._white_light_image(tables, i, conductor, 3)[0] * tables.light_colors[i]
                   for i in lights)

    def render_seconds(self, tables: RGBTables, lights: tuple[int, ...]) -> float:
        """Seconds of the (shared) renders of these colors and lights."""
        return sum(self._white_light_image(tables, i)[1] for i in lights)


def _check_renderable(scene: Scene) -> None:
    supported = {"diffuse", "plastic", "conductor"}
    for name, material in scene.materials.items():
        if material.kind not in supported:
            raise SharpRGBError(f"{scene.path}: materials.{name}: the Mitsuba backend cannot "
                                f'render a "{material.kind}" material')
    for light in scene.lights:
        if light.shape not in ("point", "rectangle"):
            raise SharpRGBError(f'{scene.path}: light "{light.name}": the Mitsuba backend '
                                f'cannot render a "{light.shape}" light')
