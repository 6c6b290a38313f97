"""Shading the shared view geometry: the spectral reference and the RGB renders.

Both paths evaluate the same reflection model on the same surface points:

* **Lambertian diffuse** from every point light, with shadows: ``ρ(λ)/π · Σ_l G_l s_l(λ)``,
  where ``G_l`` is visibility · cos θ / r² · lumens/4π and ``s_l`` the light's spectrum
  normalised to unit luminance, so Y comes out in cd/m².
* **plastic**: the diffuse term weighted by ``1 - F0`` under a neutral clear coat that
  mirrors with the dielectric Fresnel reflectance ``F(θ)`` of the index whose normal
  incidence reflectance is ``F0`` (5 % for the paper's plastic sphere).
* **conductor**: a perfect mirror weighted by the metal's Fresnel reflectance.
* **one specular bounce**: a mirror ray sees the *direct-lit* diffuse radiance of what it hits
  (a mirror seen in a mirror is black; a point light has no area, so no highlight).

The spectral path builds the radiance ``L(λ)`` of every pixel on the spectral grid and
integrates it against the CIE colour-matching functions, chunk by chunk; gold uses the exact
Fresnel equations per wavelength.  The RGB path multiplies three-component colors; gold's
color is its prefiltered (or naive) normal-incidence reflectance ``F0`` and its angle
dependence Schlick's ``F0 + (1 - F0)(1 - cos θ)^5`` per channel, the curve most RGB renderers
put on a metal's base color.  (RGB renderers that take a per-channel n, k, such as Mitsuba's
and pbrt's conductors, are given one fitted to the prefiltered Fresnel curve over angle:
:attr:`RGBTables.fresnel` holds that curve, and the Mitsuba backend fits it.)
"""

from __future__ import annotations

import math
import os
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from sharprgb.colorimetry import (
    get_cmfs,
    illuminant_on_grid,
    integration_wavelengths,
    resampling_matrix,
)
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant
from sharprgb.metals import fresnel_conductor, normal_incidence_reflectance
from sharprgb.prefilter import (
    Prefilter,
    light_colors,
    light_group_transform,
    naive_light_color,
    naive_reflectance_colors,
)
from sharprgb.render.geometry import ViewGeometry
from sharprgb.render.scene import Scene

__all__ = [
    "FRESNEL_COS",
    "PAPER_BANDS_RANGE",
    "SpectralTables",
    "RGBTables",
    "spectral_grid",
    "spectral_tables",
    "rgb_tables",
    "render_spectral",
    "render_rgb",
    "dielectric_index",
    "schlick",
    "tabulated_fresnel",
    "CONDUCTOR_MODELS",
    "SPECULAR_NONE",
    "SPECULAR_DIELECTRIC",
    "SPECULAR_CONDUCTOR",
]

#: The paper's spectral range for ``--bands N`` (69 bands = 380-720 nm at 5 nm).
PAPER_BANDS_RANGE = (380.0, 720.0)

SPECULAR_NONE, SPECULAR_DIELECTRIC, SPECULAR_CONDUCTOR = 0, 1, 2

#: cos θ of the incidence angles a conductor's Fresnel curve is tabulated at (grazing to normal).
FRESNEL_COS = np.linspace(0.0, 1.0, 91)


def dielectric_index(f0: float) -> float:
    """Refractive index whose normal-incidence reflectance from air is ``f0``.

    Examples
    --------
    >>> round(dielectric_index(0.04), 4)
    1.5
    """
    root = math.sqrt(f0)
    return (1 + root) / (1 - root)


def schlick(f0: np.ndarray, cos_theta: np.ndarray) -> np.ndarray:
    """Schlick's approximation ``F0 + (1 - F0)(1 - cos θ)^5`` (``f0`` (..., 3), ``cos`` (...))."""
    weight = (1 - np.clip(cos_theta, 0.0, 1.0)) ** 5
    return f0 + (1 - f0) * weight[..., None]


def spectral_grid(scene: Scene, bands: int | None = None) -> tuple[np.ndarray, np.ndarray, float]:
    """The spectral sampling of the reference.

    Returns ``(fine, box, width)``: the integration grid (1 nm over 360-830 nm, finer if an
    input is), the (bands, fine) band-averaging matrix, and the band width in nm.  With
    ``bands=None`` every fine sample is a band (``box`` is the identity).  With ``bands=N``
    the bands are ``N`` boxes centred on ``linspace(380, 720, N)`` (69 = the paper's 5 nm
    sampling); lights, reflectances and colour-matching functions are *averaged* over each
    box, so a fluorescent line keeps its energy instead of being point-sampled away.
    """
    inputs = [m.wavelengths for m in scene.materials.values() if m.wavelengths is not None]
    inputs += [light.illuminant.wavelengths for light in scene.lights]
    fine = integration_wavelengths(*inputs)
    step = float(fine[1] - fine[0])
    if bands is None:
        return fine, np.eye(fine.size), step
    if bands < 3:
        raise SharpRGBError(f"--bands must be at least 3, got {bands}")
    low, high = PAPER_BANDS_RANGE
    centres = np.linspace(low, high, bands)
    width = (high - low) / (bands - 1)
    if width < step:
        raise SharpRGBError(
            f"{bands} bands over {low:g}-{high:g} nm are narrower than the {step:g} nm "
            "integration grid; use fewer bands or the default (every grid sample)"
        )
    box = np.zeros((bands, fine.size))
    for index, centre in enumerate(centres):
        inside = (fine >= centre - width / 2 - 1e-9) & (fine < centre + width / 2 - 1e-9)
        box[index, inside] = 1.0 / inside.sum()
    return fine, box, width


@dataclass(frozen=True, eq=False)
class SpectralTables:
    """Per-surface spectra on the reference's bands (last row: a ray that hit nothing).

    Attributes
    ----------
    wavelengths
        Band centres (nm).
    cmf_weights
        (bands, 3): ``XYZ = L @ cmf_weights`` (colour-matching functions times band width).
    light_spectra
        (lights, bands), each at unit luminance.
    diffuse
        (surfaces + 1, bands): diffuse reflectance times the diffuse weight.
    specular_kind
        (surfaces + 1,): ``SPECULAR_NONE``, ``_DIELECTRIC`` or ``_CONDUCTOR``.
    eta
        (surfaces + 1,) dielectric index of a plastic's coat.
    metal_n, metal_k
        (surfaces + 1, bands) a conductor's complex index.
    """

    wavelengths: np.ndarray
    cmf_weights: np.ndarray
    light_spectra: np.ndarray
    diffuse: np.ndarray
    specular_kind: np.ndarray
    eta: np.ndarray
    metal_n: np.ndarray
    metal_k: np.ndarray

    @property
    def bands(self) -> int:
        """Number of spectral bands."""
        return self.wavelengths.size


def _unit_luminance(illuminant: Illuminant, fine: np.ndarray, ybar: np.ndarray, step: float):
    power = illuminant_on_grid(illuminant, fine)
    return power / (power @ ybar * step)


def spectral_tables(
    scene: Scene, bands: int | None = None, observer: str = "1931"
) -> SpectralTables:
    """Build the reference's spectra for ``scene`` on the grid of :func:`spectral_grid`."""
    fine, box, width = spectral_grid(scene, bands)
    cmfs = get_cmfs(observer, fine)
    step = float(fine[1] - fine[0])
    lights = np.array([
        box @ _unit_luminance(light.illuminant, fine, cmfs[:, 1], step) for light in scene.lights
    ])
    band_centres = fine if bands is None else np.linspace(*PAPER_BANDS_RANGE, bands)
    surfaces = scene.surfaces
    count = len(surfaces) + 1
    diffuse = np.zeros((count, box.shape[0]))
    kind = np.zeros(count, dtype=np.int64)
    eta = np.ones(count)
    metal_n = np.ones((count, box.shape[0]))
    metal_k = np.zeros((count, box.shape[0]))
    for index, surface in enumerate(surfaces):
        material = scene.materials[surface.material]
        if material.kind == "conductor":
            kind[index] = SPECULAR_CONDUCTOR
            metal_n[index], metal_k[index] = material.metal.nk_at(band_centres)
            continue
        reflectance = resampling_matrix(material.wavelengths, fine) @ material.reflectance
        diffuse[index] = box @ reflectance * (1 - material.specular)
        if material.kind == "plastic":
            kind[index] = SPECULAR_DIELECTRIC
            eta[index] = dielectric_index(material.specular)
    return SpectralTables(
        wavelengths=band_centres,
        cmf_weights=(box @ cmfs) * width,
        light_spectra=lights,
        diffuse=diffuse,
        specular_kind=kind,
        eta=eta,
        metal_n=metal_n,
        metal_k=metal_k,
    )


def _light_mask(scene_lights: int, lights) -> np.ndarray:
    mask = np.zeros(scene_lights)
    mask[list(lights)] = 1.0
    return mask


def render_spectral(
    view: ViewGeometry,
    tables: SpectralTables,
    lightings: list[tuple[int, ...]],
    chunk: int = 4096,
    progress=None,
) -> list[np.ndarray]:
    """Spectral reference XYZ (unadapted, Y in cd/m²) of every pixel, one array per lighting.

    Each lighting is a tuple of light indices that are on.  Per chunk of pixels the radiance
    ``L(λ)`` is built on every band and integrated, ``XYZ = L @ cmf_weights``; the chunk's
    reflectances and Fresnel factors are shared by all lightings.

    ``progress`` is an optional callable given the number of pixels done after each chunk.
    Chunks are shaded on one thread per core (numpy releases the GIL in its loops); each
    writes only its own rows, so the result does not depend on the number of threads.
    """
    pixels = view.pixels
    mirror_slot = np.full(pixels, -1, dtype=np.int64)
    mirror_slot[view.mirror] = np.arange(view.mirror.size)
    masks = [_light_mask(view.direct.shape[1], lights) for lights in lightings]
    outputs = [np.zeros((pixels, 3)) for _ in lightings]
    surface = view.primary.surface

    def shade(begin: int) -> None:
        end = min(begin + chunk, pixels)
        rho = tables.diffuse[surface[begin:end]]
        slots = mirror_slot[begin:end]
        local = np.flatnonzero(slots >= 0)
        slots = slots[local]
        fresnel = None
        if local.size:
            surface_m = surface[begin:end][local]
            cos_view = view.cos_view[begin:end][local]
            fresnel = np.zeros((local.size, tables.bands))
            dielectric = tables.specular_kind[surface_m] == SPECULAR_DIELECTRIC
            conductor = tables.specular_kind[surface_m] == SPECULAR_CONDUCTOR
            if np.any(dielectric):
                fresnel[dielectric] = fresnel_conductor(
                    tables.eta[surface_m[dielectric]], 0.0, cos_view[dielectric]
                )[:, None]
            if np.any(conductor):
                fresnel[conductor] = fresnel_conductor(
                    tables.metal_n[surface_m[conductor]],
                    tables.metal_k[surface_m[conductor]],
                    cos_view[conductor][:, None],
                )
            rho_reflected = tables.diffuse[view.reflected.surface[slots]]
        for mask, output in zip(masks, outputs, strict=True):
            # Irradiance / π per band; times ρ(λ) it is the radiance L(λ) of each pixel.
            spectra = tables.light_spectra * (mask / math.pi)[:, None]
            radiance = view.direct[begin:end] @ spectra
            np.multiply(radiance, rho, out=radiance)
            if local.size:
                mirrored = view.reflected_direct[slots] @ spectra
                np.multiply(mirrored, rho_reflected, out=mirrored)
                np.multiply(mirrored, fresnel, out=mirrored)
                radiance[local] += mirrored
            output[begin:end] = radiance @ tables.cmf_weights
        if progress is not None:
            progress(end - begin)

    with ThreadPoolExecutor(os.cpu_count() or 1) as pool:
        list(pool.map(shade, range(0, pixels, chunk)))
    return outputs


@dataclass(frozen=True, eq=False)
class RGBTables:
    """Per-surface colors and per-light colors of one RGB render.

    ``diffuse`` (surfaces + 1, 3) already includes the diffuse weight; ``reflectance`` is the
    same color without it (what a renderer's own plastic model takes); ``f0`` (surfaces + 1,
    3) is a conductor's normal-incidence color, ``eta`` a plastic coat's index; ``fresnel``
    (surfaces + 1, angles, 3) a conductor's spectral Fresnel reflectance at ``fresnel_cos``
    (cos θ of incidence), put through the same colors as its materials.
    """

    space: str
    method: str
    dominant: str | None
    light_colors: np.ndarray
    diffuse: np.ndarray
    specular_kind: np.ndarray
    eta: np.ndarray
    f0: np.ndarray
    reflectance: np.ndarray | None = None
    fresnel_cos: np.ndarray | None = None
    fresnel: np.ndarray | None = None
    cat: str = "sharp"
    scene_white: tuple[float, ...] = ()

    @property
    def key(self) -> tuple:
        """What fixes the material colors: space, method, dominant, white balance."""
        return (self.space, self.method, self.dominant, self.cat, self.scene_white)


def rgb_tables(
    scene: Scene,
    space: str,
    method: str,
    dominant: Illuminant | None = None,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
    scene_white: np.ndarray | None = None,
) -> RGBTables:
    """Colors for an RGB render in ``space`` by ``method``.

    ``prefiltered`` colors come from :class:`sharprgb.prefilter.Prefilter` for the
    ``dominant`` illuminant, lights from :func:`~sharprgb.prefilter.light_colors`; ``naive``
    ones from :func:`~sharprgb.prefilter.naive_reflectance_colors` and
    :func:`~sharprgb.prefilter.naive_light_color`; ``groups`` are one per-illuminant light
    group's (:func:`~sharprgb.prefilter.light_group_transform`): materials prefiltered for
    ``dominant``, balanced from ``scene_white``, and only the lamps of that spectrum lit.  A
    conductor's ``F0`` is its spectral normal-incidence reflectance (from n, k on the
    integration grid) put through the same.
    """
    if method not in ("prefiltered", "naive", "groups"):
        raise SharpRGBError(
            f'method must be "prefiltered", "naive" or "groups", not "{method}"')
    if method in ("prefiltered", "groups") and dominant is None:
        raise SharpRGBError(f"a {method} render needs a dominant illuminant")
    if method == "groups" and scene_white is None:
        raise SharpRGBError("a light-group render needs the scene white it is balanced from")
    illuminants = [light.illuminant for light in scene.lights]
    fine, _, _ = spectral_grid(scene)
    if method == "groups":
        transform, group_light = light_group_transform(dominant, scene_white, space,
                                                       display_white, cat, observer)

    def color(wavelengths: np.ndarray, reflectance: np.ndarray) -> np.ndarray:
        if method == "naive":
            return naive_reflectance_colors(reflectance, wavelengths, space, observer)
        prefilter = Prefilter.build(wavelengths, dominant, space, display_white, cat, observer)
        if method == "groups":
            return prefilter.xyz(reflectance) @ transform.T / group_light
        return prefilter.apply(reflectance)

    if method == "naive":
        lights = np.array([naive_light_color(i, space, observer) for i in illuminants])
    elif method == "groups":
        lights = np.array([group_light if i.name == dominant.name else np.zeros(3)
                           for i in illuminants])
    else:
        lights = light_colors(illuminants, dominant, space, display_white, cat, observer)
    surfaces = scene.surfaces
    count = len(surfaces) + 1
    diffuse = np.zeros((count, 3))
    reflectance = np.zeros((count, 3))
    kind = np.zeros(count, dtype=np.int64)
    eta = np.ones(count)
    f0 = np.zeros((count, 3))
    fresnel = np.zeros((count, FRESNEL_COS.size, 3))
    for index, surface in enumerate(surfaces):
        material = scene.materials[surface.material]
        if material.kind == "conductor":
            kind[index] = SPECULAR_CONDUCTOR
            n, k = material.metal.nk_at(fine)
            f0[index] = color(fine, normal_incidence_reflectance(n, k))
            fresnel[index] = color(fine, fresnel_conductor(n, k, FRESNEL_COS[:, None]))
            continue
        reflectance[index] = color(material.wavelengths, material.reflectance)
        diffuse[index] = reflectance[index] * (1 - material.specular)
        if material.kind == "plastic":
            kind[index] = SPECULAR_DIELECTRIC
            eta[index] = dielectric_index(material.specular)
    return RGBTables(
        space=space,
        method=method,
        dominant=None if dominant is None else dominant.name,
        light_colors=np.asarray(lights, dtype=np.float64),
        diffuse=diffuse,
        specular_kind=kind,
        eta=eta,
        f0=f0,
        reflectance=reflectance,
        fresnel_cos=FRESNEL_COS,
        fresnel=fresnel,
        cat=cat,
        scene_white=() if method != "groups" else tuple(float(v) for v in scene_white),
    )


#: How an RGB render colors a conductor's reflection over angle.
CONDUCTOR_MODELS = ("schlick", "fresnel-table")


def tabulated_fresnel(tables: RGBTables, surfaces: np.ndarray, cos_theta: np.ndarray
                      ) -> np.ndarray:
    """A conductor's prefiltered spectral Fresnel curve, interpolated at ``cos_theta``.

    The curve a renderer can take as a 1D texture over cos θ (the add-on's node option): at
    each tabulated angle, the metal's spectral reflectance put through the same prefilter as
    every material, so its angle dependence follows n(λ), k(λ), not Schlick's curve.
    """
    out = np.empty((len(surfaces), 3))
    for channel in range(3):
        for surface in np.unique(surfaces):
            rows = surfaces == surface
            out[rows, channel] = np.interp(np.clip(cos_theta[rows], 0, 1), tables.fresnel_cos,
                                           tables.fresnel[surface, :, channel])
    return out


def render_rgb(view: ViewGeometry, tables: RGBTables, lights: tuple[int, ...],
               conductor_model: str = "schlick") -> np.ndarray:
    """An RGB render (P, 3) in the tables' space, with the lights ``lights`` on.

    ``conductor_model`` is ``schlick`` (Schlick's curve on the prefiltered normal-incidence
    color, what most RGB renderers do) or ``fresnel-table`` (:func:`tabulated_fresnel`).
    """
    if conductor_model not in CONDUCTOR_MODELS:
        raise SharpRGBError(f"conductor model must be one of {', '.join(CONDUCTOR_MODELS)}")
    mask = _light_mask(view.direct.shape[1], lights)
    colors = tables.light_colors * mask[:, None]
    surface = view.primary.surface
    rgb = tables.diffuse[surface] * (view.direct @ colors) / math.pi
    if view.mirror.size:
        surface_m = surface[view.mirror]
        cos_view = view.cos_view[view.mirror]
        fresnel = np.zeros((view.mirror.size, 3))
        dielectric = tables.specular_kind[surface_m] == SPECULAR_DIELECTRIC
        conductor = tables.specular_kind[surface_m] == SPECULAR_CONDUCTOR
        fresnel[dielectric] = fresnel_conductor(
            tables.eta[surface_m[dielectric]], 0.0, cos_view[dielectric]
        )[:, None]
        if conductor_model == "schlick":
            fresnel[conductor] = schlick(tables.f0[surface_m[conductor]], cos_view[conductor])
        else:
            fresnel[conductor] = tabulated_fresnel(tables, surface_m[conductor],
                                                   cos_view[conductor])
        reflected = tables.diffuse[view.reflected.surface] * (
            view.reflected_direct @ colors
        ) / math.pi
        rgb[view.mirror] += fresnel * reflected
    return rgb
