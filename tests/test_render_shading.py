"""Spectral shading against colour-science's integration, and the RGB reflection model."""

from __future__ import annotations

from pathlib import Path

import colour
import numpy as np
import pytest

from sharprgb.metals import fresnel_conductor, get_metal
from sharprgb.prefilter import Prefilter, light_colors
from sharprgb.render.geometry import compute_view
from sharprgb.render.shading import (
    dielectric_index,
    render_rgb,
    render_spectral,
    rgb_tables,
    schlick,
    spectral_grid,
    spectral_tables,
)

WARD = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"
SHAPE_1NM = colour.SpectralShape(360, 830, 1)
CMFS = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
OHTA = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]


@pytest.fixture(scope="module")
def scene(coarse_scene):
    return coarse_scene


@pytest.fixture(scope="module")
def view(scene):
    return compute_view(scene, 40)


def colour_xyz(sd: colour.SpectralDistribution, illuminant: str) -> np.ndarray:
    """colour-science's XYZ of ``sd`` under ``illuminant`` with the white at Y = 1."""
    return colour.sd_to_XYZ(sd, CMFS, colour.SDS_ILLUMINANTS[illuminant],
                            method="Integration", shape=SHAPE_1NM) / 100


def surface_index(scene, name):
    return [s.name for s in scene.surfaces].index(name)


def test_diffuse_pixels_integrate_like_colour_science(scene, view):
    tables = spectral_tables(scene)
    fluorescent, both = render_spectral(view, tables, [(1,), (0, 1)], chunk=333)
    names = {"room.left": "red", "room.right": "blue", "room.floor": "neutral 8 (.23 D)",
             "room.back": "neutral 8 (.23 D)"}
    checked = 0
    for surface, patch in names.items():
        pixels = np.flatnonzero(view.primary.surface == surface_index(scene, surface))
        lit = pixels[view.direct[pixels, 1] > 0][:3]
        for pixel in lit:
            expected = view.direct[pixel, 1] / np.pi * colour_xyz(OHTA[patch], "FL2")
            np.testing.assert_allclose(fluorescent[pixel], expected, rtol=1e-11)
            expected_both = expected + view.direct[pixel, 0] / np.pi * colour_xyz(OHTA[patch], "A")
            np.testing.assert_allclose(both[pixel], expected_both, rtol=1e-11)
            checked += 1
    assert checked == 12


def test_gold_pixels_use_the_spectral_fresnel_per_wavelength(scene, view):
    tables = spectral_tables(scene)
    (fluorescent,) = render_spectral(view, tables, [(1,)])
    gold = surface_index(scene, "gold sphere")
    slots = np.flatnonzero(view.primary.surface[view.mirror] == gold)
    red_wall = surface_index(scene, "room.left")
    chosen = [s for s in slots if view.reflected.surface[s] == red_wall
              and view.reflected_direct[s, 1] > 0][:3]
    assert len(chosen) == 3
    metal = get_metal("gold")
    grid = SHAPE_1NM.wavelengths
    n, k = metal.nk_at(grid)
    red = OHTA["red"].copy().align(SHAPE_1NM)
    for slot in chosen:
        pixel = view.mirror[slot]
        fresnel = fresnel_conductor(n, k, view.cos_view[pixel])
        product = colour.SpectralDistribution(fresnel * red.values, grid)
        expected = view.reflected_direct[slot, 1] / np.pi * colour_xyz(product, "FL2")
        np.testing.assert_allclose(fluorescent[pixel], expected, rtol=1e-11)
        # Grazing pixels of a metal are more reflective than its normal incidence.
        assert 0.0 < view.cos_view[pixel] <= 1.0


def test_prefiltered_rgb_pixel_is_the_prefiltered_product(scene, view):
    tables = rgb_tables(scene, "sharp", "prefiltered", scene.lights[0].illuminant)
    rgb = render_rgb(view, tables, (0, 1))
    pixel = np.flatnonzero((view.primary.surface == surface_index(scene, "room.left"))
                           & (view.direct[:, 0] > 0) & (view.direct[:, 1] > 0))[0]
    red = scene.materials["red"]
    color = Prefilter.build(red.wavelengths, "A", "sharp").apply(red.reflectance)
    lights = light_colors(["A", "FL2"], "A", "sharp")
    np.testing.assert_allclose(lights[0], [1.0, 1.0, 1.0], rtol=1e-15)
    expected = color * (view.direct[pixel] @ lights) / np.pi
    np.testing.assert_allclose(rgb[pixel], expected, rtol=1e-13)


def test_paper_bands_average_the_lights_over_each_band(scene):
    fine, box, width = spectral_grid(scene, 69)
    assert width == 5.0 and box.shape == (69, fine.size)
    np.testing.assert_allclose(box.sum(axis=1), 1.0, rtol=1e-15)
    tables = spectral_tables(scene, 69)
    np.testing.assert_allclose(tables.wavelengths, np.arange(380.0, 721.0, 5.0))
    # FL2's energy inside 377.5-722.5 nm is kept: no line is lost between samples.
    fl2 = colour.SDS_ILLUMINANTS["FL2"].copy().align(
        SHAPE_1NM, interpolator=colour.LinearInterpolator
    )
    ybar = CMFS.copy().align(SHAPE_1NM).values[:, 1]
    unit = fl2.values / (fl2.values @ ybar)
    inside = (fine >= 377.5) & (fine < 722.5)
    assert tables.light_spectra[1].sum() * width == pytest.approx(unit[inside].sum(), rel=1e-12)
    with pytest.raises(Exception, match="narrower than"):
        spectral_grid(scene, 1000)


def test_reflection_model_pieces():
    assert dielectric_index(0.05) == pytest.approx(1.5760, abs=1e-4)
    # The coat's index reproduces its normal-incidence reflectance and rises to 1 at grazing.
    assert fresnel_conductor(dielectric_index(0.05), 0.0, 1.0) == pytest.approx(0.05, rel=1e-12)
    assert fresnel_conductor(dielectric_index(0.05), 0.0, 0.0) == pytest.approx(1.0)
    f0 = np.array([[0.9, 0.6, 0.3]])
    np.testing.assert_allclose(schlick(f0, np.array([1.0])), f0)
    np.testing.assert_allclose(schlick(f0, np.array([0.0])), [[1.0, 1.0, 1.0]])
    np.testing.assert_allclose(schlick(f0, np.array([0.5])), f0 + (1 - f0) / 32)
