"""One palette: a material set prefiltered for one dominant illuminant in one rendering space.

Every number comes from the core (:mod:`sharprgb.prefilter`): the prefiltered color, the naive
color and their ΔE2000, the gamut flags and the light colors.  Nothing is clipped here; writers
that must encode display-referred values clip there and flag the swatch.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from sharprgb import __version__
from sharprgb.colorimetry import display_white_XYZ, grid_report, observer_name, white_XYZ
from sharprgb.conductor_fit import FIT_COS, fit_conductor
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.palette.groups import GroupColors, group_transform, to_group
from sharprgb.palette.materials import MaterialSet
from sharprgb.palette.metal_tints import COS_82, f82_tint, gulbrandsen_edge_color
from sharprgb.palette.rgb_inputs import RGB_METHODS
from sharprgb.prefilter import (
    Prefilter,
    delta_E_naive,
    display_matrix,
    gamut_flags,
    get_cat,
    light_colors,
    naive_light_color,
    naive_reflectance_colors,
)
from sharprgb.spaces import XYZ_D65, ColorSpace, get_space, matrix_adaptation

__all__ = ["Light", "Palette", "compute_palette", "passthrough_colors"]


@dataclass(frozen=True)
class Light:
    """A light's color in a prefiltered render (``rgb``) and in a naive one (``naive``)."""

    name: str
    role: str
    rgb: np.ndarray
    naive: np.ndarray


@dataclass(frozen=True, eq=False)
class Palette:
    """Prefiltered colors of a material set under one illuminant, in one rendering space.

    Attributes
    ----------
    materials
        The inputs, in order.
    illuminant, space, display_white, cat, observer
        The settings it was computed for.
    rgb
        (n, 3) rendering-space diffuse colors (``base_color``); a white reflector is (1, 1, 1)
        in white-balanced spaces.  Out-of-gamut values are kept.
    naive
        (n, 3) naive colors (as under equal-energy light); NaN for pass-through RGB.
    delta_e
        (n,) ΔE2000 between the naive and the prefiltered render under the illuminant; NaN
        for pass-through RGB.
    gamut
        (n,) ``""``, ``"negative"``, ``"above-1"`` or ``"negative+above-1"``.
    f82_tint, edge_color
        (n, 3) metals' OpenPBR F82 tint and Standard Surface edge color; NaN for others.
    conductor_ior, conductor_extinction, conductor_rms
        (n, 3) metals' per-channel n, k fitted (without scale) so the conductor Fresnel
        curve matches the metal's spectral Fresnel curve prefiltered at every angle
        (:func:`sharprgb.conductor_fit.fit_conductor`: what Cycles' Physical Conductor,
        Mitsuba and pbrt take), and the fit's cos θ-weighted RMS; NaN for others.
    lights
        The dominant light (white) and any secondary lights, relative to it.
    groups
        Per secondary illuminant ``D`` (by name): the materials for this illuminant's light
        group when ``D`` is the scene's dominant (:mod:`sharprgb.palette.groups`).
    grids
        One sentence per wavelength grid on how it was integrated.
    """

    materials: MaterialSet
    illuminant: Illuminant
    space: ColorSpace
    display_white: str
    cat: str
    observer: str
    rgb: np.ndarray
    naive: np.ndarray
    delta_e: np.ndarray
    gamut: np.ndarray
    f82_tint: np.ndarray
    edge_color: np.ndarray
    lights: tuple[Light, ...] = ()
    grids: tuple[str, ...] = ()
    extra: dict = field(default_factory=dict)
    conductor_ior: np.ndarray | None = None
    conductor_extinction: np.ndarray | None = None
    conductor_rms: np.ndarray | None = None
    groups: dict[str, GroupColors] = field(default_factory=dict)

    @property
    def names(self) -> tuple[str, ...]:
        """Material names in order."""
        return self.materials.names

    def rendered_XYZ(self, method: str = "prefiltered") -> np.ndarray:
        """(n, 3) XYZ at the display white of each material lit by the dominant light alone.

        ``prefiltered`` is exact for spectral materials (their spectral XYZ under the light,
        adapted by the palette's von Kries transform); ``naive`` is what a naive render shows.
        Pass-through materials have no naive color: their rows are NaN for ``naive``.
        """
        if method == "naive":
            rendered = self.naive * naive_light_color(
                self.illuminant, self.space.key, self.observer
            )
        elif self.space.key == "xyz":
            rendered = self.rgb * white_XYZ(self.illuminant, self.observer)
        else:
            rendered = self.rgb
        matrix = display_matrix(
            self.space.key, method, self.illuminant, self.display_white, self.cat, self.observer
        )
        return rendered @ matrix.T

    def recompute(self, space: str | ColorSpace) -> Palette:
        """The same palette (materials, light, white, CAT, observer) in another ``space``."""
        return compute_palette(
            self.materials,
            self.illuminant,
            space,
            self.display_white,
            self.cat,
            self.observer,
            secondary=self.extra.get("secondary", ()),
        )

    def description(self, index: int, gamut: str | None = None) -> str:
        """One line on material ``index``: kind, method, input, naive ΔE, gamut flag.

        ``gamut`` overrides this palette's flag (a writer that converted the colors to another
        space reports the flag of what it wrote).
        """
        material = self.materials.materials[index]
        text = f"{material.name} ({material.kind}, {material.method}, from {material.input})"
        if np.isfinite(self.delta_e[index]):
            text += f"; naive ΔE2000 {self.delta_e[index]:.2f}"
        gamut = self.gamut[index] if gamut is None else gamut
        if gamut:
            text += f"; out of gamut: {gamut}"
        return text

    def statistics(self, top: int = 3) -> dict:
        """Median and worst ΔE2000 (naive vs prefiltered) and the materials that move most."""
        finite = np.isfinite(self.delta_e)
        if not np.any(finite):
            return {"count": 0, "median": None, "max": None, "worst": []}
        values = self.delta_e[finite]
        names = np.array(self.names, dtype=object)[finite]
        order = np.argsort(-values, kind="stable")[:top]
        return {
            "count": int(values.size),
            "median": float(np.median(values)),
            "max": float(values.max()),
            "worst": [{"name": str(names[i]), "delta_e2000": float(values[i])} for i in order],
        }

    def provenance(self) -> dict:
        """Everything needed to reproduce the palette, JSON-ready."""
        space = self.space
        methods = sorted({m.method for m in self.materials.materials})
        return {
            "generator": {"name": "sharprgb", "version": __version__},
            "method": (
                "spectral prefiltering (Ward & Eydelberg-Vileshin 2002, Eq. 1-2): XYZ under the "
                "dominant illuminant, von Kries to the display white, then the rendering space"
            ),
            "illuminant": {
                "name": self.illuminant.name,
                "description": self.illuminant.description,
                "line_spectrum": bool(self.illuminant.spiky),
                "white_XYZ": _list(white_XYZ(self.illuminant, self.observer)),
            },
            "observer": self.observer,
            "space": {
                "key": space.key,
                "ocio_name": space.ocio_name,
                "description": space.description,
                "white_balanced": bool(space.white_balanced),
                "primaries_xy": None if space.primaries is None else _list(space.primaries),
                "white_xy": _list(space.white_xy),
                "matrix_from_XYZ_D65": _list(space.matrix_from_XYZ_D65),
            },
            "display_white": {
                "name": self.display_white,
                "XYZ": _list(display_white_XYZ(self.display_white, self.observer)),
            },
            "cat": self.cat,
            "grid": list(self.grids),
            "inputs": [i.as_dict() for i in self.materials.inputs],
            "rgb_methods": {m: RGB_METHODS[m] for m in methods if m in RGB_METHODS},
            "edge_tint": (
                "metals: f82_tint = F(cos=1/7) / Schlick(F0, cos=1/7) per channel (OpenPBR "
                "specular_color); edge_color = Gulbrandsen 2014 g fitted so artistic_ior "
                "matches F(cos=1/7) (Standard Surface specular_color); F from the spectral "
                "Fresnel prefiltered at both angles"
            ),
        }


def _list(array: np.ndarray) -> list:
    return np.asarray(array, dtype=np.float64).tolist()


def passthrough_colors(
    rgb: np.ndarray,
    source_space: str,
    space: str | ColorSpace,
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
) -> np.ndarray:
    """RGB-only colors converted into the rendering space, not prefiltered.

    The input's white (D65 for every RGB space here) becomes the white reflector: adapted to
    the display white in white-balanced spaces, and (1, 1, 1) in the ``xyz`` space, where
    prefiltered materials are XYZ divided by the scene white.

    Examples
    --------
    >>> passthrough_colors(np.ones(3), "srgb", "sharp").round(12)
    array([ 1.,  1.,  1.])
    """
    space = space if isinstance(space, ColorSpace) else get_space(space)
    XYZ = get_space(source_space).to_XYZ(rgb)
    if space.key == "xyz":
        return XYZ / XYZ_D65
    white = display_white_XYZ(display_white, observer)
    adaptation = matrix_adaptation(XYZ_D65, white, get_cat(cat, space))
    return space.from_XYZ(XYZ @ adaptation.T)


def compute_palette(
    materials: MaterialSet,
    illuminant: str | Illuminant,
    space: str | ColorSpace = "sharp",
    display_white: str = "D65",
    cat: str = "sharp",
    observer: str = "1931",
    secondary: Sequence[str | Illuminant] = (),
) -> Palette:
    """Prefilter ``materials`` for the dominant ``illuminant`` in rendering ``space``.

    Examples
    --------
    >>> from sharprgb.palette.materials import gather_materials
    >>> palette = compute_palette(gather_materials(["colorchecker"]), "A", "sharp")
    >>> palette.names[18], palette.rgb[18].round(2)
    ('white 9.5 (.05 D)', array([ 0.89,  0.89,  0.88]))
    """
    illuminant = get_illuminant(illuminant)
    secondary = tuple(get_illuminant(s) for s in secondary)
    space = space if isinstance(space, ColorSpace) else get_space(space)
    get_cat(cat, space)
    observer_full = observer_name(observer)
    count = len(materials)
    rgb = np.full((count, 3), np.nan)
    naive = np.full((count, 3), np.nan)
    delta_e = np.full(count, np.nan)
    tint = np.full((count, 3), np.nan)
    edge = np.full((count, 3), np.nan)
    ior = np.full((count, 3), np.nan)
    extinction = np.full((count, 3), np.nan)
    fit_rms = np.full((count, 3), np.nan)
    grazing_rgb = np.full((count, 3), np.nan)
    fresnel_rgb: dict[int, np.ndarray] = {}
    grids = []
    for wavelengths, indices, values in materials.spectral_groups():
        prefilter = Prefilter.build(wavelengths, illuminant, space, display_white, cat, observer)
        rgb[indices] = prefilter.apply(values)
        naive[indices] = naive_reflectance_colors(values, wavelengths, space.key, observer)
        delta_e[indices] = delta_E_naive(
            values, wavelengths, illuminant, space.key, display_white, cat, observer
        )
        grids.append(grid_report(illuminant, wavelengths))
        for i in indices:
            grazing = materials.materials[i].grazing_reflectance
            if grazing is not None:
                grazing_rgb[i] = prefilter.apply(grazing)
                tint[i] = f82_tint(rgb[i], grazing_rgb[i])
                edge[i] = gulbrandsen_edge_color(rgb[i], grazing_rgb[i])
            curve = materials.materials[i].fresnel_reflectance
            if curve is not None:
                fresnel_rgb[i] = prefilter.apply(curve)
                fit = fit_conductor(FIT_COS, fresnel_rgb[i], scale=False)
                ior[i], extinction[i], fit_rms[i] = fit.eta, fit.k, fit.rms
    for i, material in enumerate(materials.materials):
        if not material.spectral:
            rgb[i] = passthrough_colors(
                material.rgb, material.rgb_space, space, display_white, cat, observer
            )
    lights = _lights(illuminant, secondary, space, display_white, cat, observer)
    groups = {
        light.name: _group_colors(illuminant, light, space, display_white, cat, observer, rgb,
                                  grazing_rgb, fresnel_rgb)
        for light in _others(illuminant, secondary) if space.key != "xyz"
    }
    return Palette(
        materials,
        illuminant,
        space,
        display_white,
        cat,
        observer_full,
        rgb,
        naive,
        delta_e,
        gamut_flags(rgb),
        tint,
        edge,
        lights,
        tuple(grids),
        {"cos_theta_edge": COS_82, "secondary": secondary},
        ior,
        extinction,
        fit_rms,
        groups,
    )


def _group_colors(illuminant, dominant, space, display_white, cat, observer, rgb, grazing_rgb,
                  fresnel_rgb) -> GroupColors:
    """The palette's materials for its illuminant's light group under ``dominant``."""
    G, lamp = group_transform(illuminant, dominant, space, display_white, cat, observer)
    group_rgb = to_group(rgb, G, lamp)
    tint = np.full_like(rgb, np.nan)
    metals = np.all(np.isfinite(grazing_rgb), axis=1)
    for i in np.flatnonzero(metals):
        tint[i] = f82_tint(group_rgb[i], to_group(grazing_rgb[i], G, lamp))
    ior = extinction = fit_rms = None
    if fresnel_rgb:
        ior, extinction, fit_rms = (np.full_like(rgb, np.nan) for _ in range(3))
        for i, curve in fresnel_rgb.items():
            fit = fit_conductor(FIT_COS, to_group(curve, G, lamp), scale=False)
            ior[i], extinction[i], fit_rms[i] = fit.eta, fit.k, fit.rms
    return GroupColors(dominant, lamp, group_rgb, tint, ior, extinction, fit_rms)


def _others(illuminant: Illuminant, secondary: Sequence[Illuminant]) -> list[Illuminant]:
    """The secondary illuminants other than ``illuminant``, each once, in order."""
    others: list[Illuminant] = []
    for light in secondary:
        if light.name != illuminant.name and light.name not in [o.name for o in others]:
            others.append(light)
    return others


def _lights(illuminant, secondary, space, display_white, cat, observer) -> tuple[Light, ...]:
    others = _others(illuminant, secondary)
    if not others:
        return ()
    everything = [illuminant, *others]
    colors = light_colors(everything, illuminant, space.key, display_white, cat, observer)
    return tuple(
        Light(
            light.name,
            "dominant" if i == 0 else "secondary",
            colors[i],
            naive_light_color(light, space.key, observer),
        )
        for i, light in enumerate(everything)
    )
