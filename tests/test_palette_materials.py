"""Palette materials and colors, each checked against an independent computation.

Independent means: colour-science's own integration and von Kries adaptation, closed-form
Fresnel written out here, and the published F82-tint / artistic-IOR formulas.
"""

from __future__ import annotations

import json

import colour
import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.interpolate import CubicSpline

from sharprgb.errors import InputError, SharpRGBError, UnknownNameError
from sharprgb.palette.compute import compute_palette, passthrough_colors
from sharprgb.palette.materials import GRAZING_COS, gather_materials
from sharprgb.palette.metal_tints import artistic_ior, f82_tint, gulbrandsen_edge_color, schlick
from sharprgb.spaces import get_space


def _colour_prefiltered(sd: colour.SpectralDistribution, illuminant: str, space: str) -> np.ndarray:
    """colour-science's own Eq. 1 + Eq. 2: sd_to_XYZ, von Kries in Sharp, then the space."""
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    light = colour.SDS_ILLUMINANTS[illuminant]
    XYZ = (
        colour.sd_to_XYZ(
            sd, cmfs, light, method="Integration", shape=colour.SpectralShape(360, 830, 1)
        )
        / 100
    )
    XYZ_w = (
        colour.sd_to_XYZ(
            colour.sd_ones(colour.SpectralShape(360, 830, 1)), cmfs, light, method="Integration"
        )
        / 100
    )
    XYZ_w = XYZ_w / XYZ_w[1]
    XYZ_d65 = colour.xy_to_XYZ([0.3127, 0.3290])
    adapted = colour.adaptation.chromatic_adaptation_VonKries(XYZ, XYZ_w, XYZ_d65, "Sharp")
    return get_space(space).from_XYZ(adapted)


def test_colorchecker_matches_colour_science_under_A_and_FL2(colorchecker):
    materials = gather_materials(["colorchecker"])
    for illuminant in ("A", "FL2"):
        palette = compute_palette(materials, illuminant, "srgb")
        for i in (0, 5, 14, 18):
            sd = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"][colorchecker.names[i]]
            expected = _colour_prefiltered(sd.copy(), illuminant, "srgb")
            # colour-science's sd_to_XYZ interpolates reflectances the same way (Sprague) but
            # computes on its own; agreement to 2e-4 is far below ΔE 0.1.
            assert_allclose(palette.rgb[i], expected, atol=2e-4)


def test_white_reflector_and_white_rgb_are_one_in_every_white_balanced_space(tmp_path):
    path = tmp_path / "white.csv"
    wl = np.arange(380, 781, 5)
    path.write_text("wavelength_nm,perfect white\n" + "\n".join(f"{w},1" for w in wl))
    rgb = tmp_path / "white.json"
    rgb.write_text(json.dumps({"paper": "#ffffff"}))
    materials = gather_materials([str(path), str(rgb)], rgb_method="passthrough")
    for space in ("sharp", "srgb", "acescg", "rec2020", "xyz"):
        for illuminant in ("A", "FL2", "LED-B3"):
            palette = compute_palette(materials, illuminant, space)
            assert_allclose(palette.rgb, 1.0, atol=1e-12)


def _gold_table():
    from importlib import resources

    path = resources.files("sharprgb") / "data" / "metals" / "gold_johnson_christy_1972.csv"
    rows = [line.split(",") for line in path.read_text().splitlines()[2:] if line.strip()]
    return np.array(rows, dtype=float)


def _fresnel_unpolarised(n, k, cos_i):
    """Textbook conductor Fresnel (Born & Wolf): s and p amplitudes from the complex index."""
    eta = n + 1j * k
    sin_i = np.sqrt(1 - cos_i**2)
    cos_t = np.sqrt(1 - (sin_i / eta) ** 2)
    rs = (cos_i - eta * cos_t) / (cos_i + eta * cos_t)
    rp = (eta * cos_i - cos_t) / (eta * cos_i + cos_t)
    return (abs(rs) ** 2 + abs(rp) ** 2) / 2


def test_gold_base_color_and_f82_tint_from_independent_fresnel():
    table = _gold_table()
    wl = np.arange(360.0, 831.0)
    n = CubicSpline(table[:, 0], table[:, 1])(wl)
    k = CubicSpline(table[:, 0], table[:, 2])(wl)
    F0 = ((n - 1) ** 2 + k**2) / ((n + 1) ** 2 + k**2)
    F82 = _fresnel_unpolarised(n, k, 1 / 7)
    palette = compute_palette(gather_materials(["gold"]), "A", "srgb")
    base = _colour_prefiltered(colour.SpectralDistribution(F0, wl), "A", "srgb")
    grazing = _colour_prefiltered(colour.SpectralDistribution(F82, wl), "A", "srgb")
    assert_allclose(palette.rgb[0], base, atol=2e-4)
    # OpenPBR / Hoffman: tint × Schlick(F0, 1/7) reproduces the prefiltered Fresnel at 1/7.
    tint = palette.f82_tint[0]
    assert_allclose(tint * (base + (1 - base) * (6 / 7) ** 5), grazing, atol=3e-4)
    assert palette.gamut[0] == "above-1"  # gold's red channel exceeds 1 in linear sRGB
    assert GRAZING_COS == pytest.approx(1 / 7)


def test_gulbrandsen_edge_color_reproduces_grazing_fresnel():
    # MaterialX's artistic_ior written out from Gulbrandsen (2014), eq. 6-8.
    r = np.array([0.95, 0.75, 0.45])
    F82 = np.array([0.90, 0.68, 0.55])
    g = gulbrandsen_edge_color(r, F82)
    assert np.all((g > 0) & (g < 1))
    n_min = (1 - r) / (1 + r)
    n_max = (1 + np.sqrt(r)) / (1 - np.sqrt(r))
    n = n_min * g + (1 - g) * n_max
    k = np.sqrt(((n + 1) ** 2 * r - (n - 1) ** 2) / (1 - r))
    assert_allclose(artistic_ior(r, g)[0], n, rtol=1e-12)
    assert_allclose(_fresnel_unpolarised(n, k, 1 / 7), F82, atol=1e-9)
    # At normal incidence the same n, k give back the reflectivity (Gulbrandsen's constraint).
    assert_allclose(((n - 1) ** 2 + k**2) / ((n + 1) ** 2 + k**2), r, atol=1e-12)
    # A grazing value no edge color reaches gets the nearer end, not a wild extrapolation.
    assert gulbrandsen_edge_color(np.array([0.45]), np.array([0.30]))[0] == 0.0


def test_f82_tint_is_one_when_fresnel_follows_schlick():
    F0 = np.array([0.2, 0.5, 0.9])
    assert_allclose(f82_tint(F0, schlick(F0, 1 / 7)), 1.0)


def test_rgb_passthrough_keeps_white_and_converts_spaces(tmp_path):
    path = tmp_path / "picked.json"
    path.write_text(
        json.dumps(
            {
                "materials": [
                    {"name": "paper", "hex": "#ffffff"},
                    {"name": "brand red", "rgb": [200, 30, 40]},
                    {
                        "name": "linear teal",
                        "rgb": [0.02, 0.3, 0.25],
                        "encoding": "linear",
                        "space": "acescg",
                    },
                ]
            }
        )
    )
    materials = gather_materials([str(path)], rgb_method="passthrough")
    palette = compute_palette(materials, "A", "srgb")
    assert_allclose(palette.rgb[0], 1.0, atol=1e-12)
    red = colour.cctf_decoding(np.array([200, 30, 40]) / 255, "sRGB")
    assert_allclose(palette.rgb[1], red, atol=1e-12)
    teal = colour.RGB_to_RGB(
        [0.02, 0.3, 0.25],
        colour.RGB_COLOURSPACES["ACEScg"],
        colour.RGB_COLOURSPACES["sRGB"],
        "Bradford",
    )
    assert_allclose(palette.rgb[2], teal, atol=2e-4)
    assert np.all(np.isnan(palette.delta_e)) and np.all(np.isnan(palette.naive))
    assert_allclose(passthrough_colors(np.ones(3), "srgb", "xyz"), 1.0)


# Mallett's basis was fitted at 5 nm; sharprgb integrates at 1 nm after Sprague interpolation,
# which moves its colors by < 1e-4 (ΔE2000 < 0.02).  Jakob's fit stops at its optimiser's
# tolerance.
@pytest.mark.parametrize("method, tolerance", [("mallett2019", 1e-4), ("jakob2019", 2e-3)])
def test_upsampled_rgb_under_d65_gives_back_the_picked_color(tmp_path, method, tolerance):
    path = tmp_path / "picked.csv"
    path.write_text("name,r,g,b\nbrand red,0.78,0.12,0.16\nsage,0.55,0.62,0.5\n")
    materials = gather_materials([str(path)], rgb_method=method)
    assert [m.method for m in materials.materials] == [method, method]
    under_d65 = compute_palette(materials, "D65", "srgb")
    picked = colour.cctf_decoding(np.array([[0.78, 0.12, 0.16], [0.55, 0.62, 0.5]]), "sRGB")
    # Under A the upsampled spectra then behave like reflectances, not like von Kries.
    assert_allclose(under_d65.rgb, picked, atol=tolerance)
    under_a = compute_palette(materials, "A", "srgb")
    assert np.all(np.isfinite(under_a.delta_e))
    assert not np.allclose(under_a.rgb, picked, atol=1e-3)


def test_mallett_refuses_colors_outside_srgb(tmp_path):
    path = tmp_path / "wide.json"
    path.write_text(
        json.dumps(
            {
                "encoding": "linear",
                "space": "rec2020",
                "materials": [{"name": "laser green", "rgb": [0, 1, 0]}],
            }
        )
    )
    with pytest.raises(InputError, match="laser green.*Mallett 2019"):
        gather_materials([str(path)], rgb_method="mallett2019")


def test_name_clash_names_both_inputs(tmp_path):
    path = tmp_path / "mine.csv"
    path.write_text("name,r,g,b\ncyan,0,0.5,0.6\n")
    with pytest.raises(SharpRGBError) as error:
        gather_materials(["colorchecker", str(path)])
    assert '"cyan"' in str(error.value) and "colorchecker" in str(error.value)
    assert str(path) in str(error.value)
    with pytest.raises(SharpRGBError, match='both in "gold"'):
        gather_materials(["gold", "gold"])


def test_metal_table_without_k_is_an_input_error(tmp_path):
    path = tmp_path / "mystery.csv"
    path.write_text("wavelength_nm,n\n400,1.5\n500,1.4\n600,1.3\n700,1.2\n")
    with pytest.raises(InputError, match="no k column"):
        gather_materials([f"metal:{path}"])
    with pytest.raises(InputError, match="no k column"):
        gather_materials([str(path)])


def test_metal_table_from_file_matches_shipped_metal(tmp_path):
    table = _gold_table()
    path = tmp_path / "my_gold.csv"
    path.write_text("wavelength_nm,n,k\n" + "\n".join(",".join(map(str, r)) for r in table))
    mine = compute_palette(gather_materials([str(path)]), "D65", "sharp")
    shipped = compute_palette(gather_materials(["gold"]), "D65", "sharp")
    assert mine.names == ("my_gold",)
    assert_allclose(mine.rgb, shipped.rgb, rtol=1e-12)


def test_unknown_names_suggest_close_ones():
    with pytest.raises(UnknownNameError) as error:
        gather_materials(["colourchecker"])
    assert "colorchecker" in str(error.value)
    with pytest.raises(UnknownNameError, match="silver"):
        gather_materials(["metal:silvr"])


def test_mixed_grids_are_prefiltered_each_on_their_own(tmp_path):
    path = tmp_path / "coarse.csv"
    wl = np.arange(400, 701, 10)
    path.write_text("wavelength_nm,flat grey\n" + "\n".join(f"{w},0.5" for w in wl))
    materials = gather_materials(["colorchecker", str(path), "copper"])
    assert len(materials.spectral_groups()) == 3
    palette = compute_palette(materials, "FL2", "sharp")
    assert_allclose(palette.rgb[24], 0.5, atol=1e-12)
    assert len(palette.grids) == 3 and "Sprague" in palette.grids[0]
