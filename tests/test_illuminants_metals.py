"""Illuminants by name and metals by n, k, against colour-science and closed forms."""

from __future__ import annotations

import colour
import numpy as np
import pytest

from sharprgb.errors import UnknownNameError
from sharprgb.illuminants import get_illuminant, shipped_illuminant_names
from sharprgb.metals import fresnel_conductor, get_metal, normal_incidence_reflectance


@pytest.mark.parametrize(
    ("alias", "name"),
    [
        ("F2", "FL2"),
        ("tungsten", "A"),
        ("cool-white", "FL2"),
        ("cool white", "FL2"),
        ("fl11", "FL11"),
        ("F3.4", "FL3.4"),
        ("led-b1", "LED-B1"),
        ("d65", "D65"),
    ],
)
def test_aliases(alias, name):
    assert get_illuminant(alias).name == name


def test_every_shipped_illuminant_loads():
    names = shipped_illuminant_names()
    assert {
        "A",
        "B",
        "C",
        "D50",
        "D55",
        "D65",
        "D75",
        "E",
        "FL1",
        "FL12",
        "FL3.15",
        "HP5",
        "LED-B5",
        "LED-V2",
    } <= set(names)
    for name in names:
        ill = get_illuminant(name)
        np.testing.assert_array_equal(ill.power, colour.SDS_ILLUMINANTS[name].values)


def test_unknown_name_lists_closest():
    with pytest.raises(UnknownNameError) as info:
        get_illuminant("FL22")
    assert "FL2" in info.value.closest


def test_blackbody_and_daylight_by_cct():
    bb = get_illuminant("blackbody-2856K")
    np.testing.assert_allclose(
        bb.power, colour.sd_blackbody(2856, colour.SpectralShape(360, 830, 1)).values
    )
    assert get_illuminant("3200K").name == "blackbody-3200K"
    from sharprgb.colorimetry import white_XYZ

    xy = colour.XYZ_to_xy(white_XYZ("daylight-6504K"))
    np.testing.assert_allclose(xy, colour.XYZ_to_xy(white_XYZ("D65")), atol=2e-4)
    with pytest.raises(UnknownNameError):
        get_illuminant("daylight-900K")


def test_fresnel_normal_incidence_closed_form():
    n, k = np.array([0.18, 1.5, 2.0]), np.array([3.0, 0.0, 1.0])
    np.testing.assert_allclose(
        fresnel_conductor(n, k, 1.0), normal_incidence_reflectance(n, k), rtol=1e-14
    )
    np.testing.assert_allclose(fresnel_conductor(n, k, 0.0), 1.0, atol=1e-12)


def test_fresnel_against_pbrt_v3_conductor_form():
    # An independent algebraic route: pbrt-v3's FrConductor (a², b² form).
    rng = np.random.default_rng(3)
    n, k, c = rng.uniform(0.1, 3, 200), rng.uniform(0, 5, 200), rng.uniform(0.01, 1, 200)
    s2 = 1 - c**2
    t0 = n**2 - k**2 - s2
    a2b2 = np.sqrt(t0**2 + 4 * n**2 * k**2)
    a = np.sqrt(0.5 * (a2b2 + t0))
    t1 = a2b2 + c**2
    t2 = 2 * c * a
    rs = (t1 - t2) / (t1 + t2)
    t3 = c**2 * a2b2 + s2**2
    t4 = t2 * s2
    rp = rs * (t3 - t4) / (t3 + t4)
    np.testing.assert_allclose(fresnel_conductor(n, k, c), 0.5 * (rp + rs), rtol=1e-10)


def test_gold_is_gold():
    gold = get_metal("Au")
    R = gold.reflectance(np.array([450.0, 550.0, 650.0]))
    assert R[0] < 0.45 < 0.75 < R[2]
    assert "Johnson" in gold.source
    with pytest.raises(UnknownNameError):
        get_metal("unobtainium")
