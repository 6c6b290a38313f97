"""The color inconstancy report against colour-science computed directly, and its outputs."""

from __future__ import annotations

import csv
import json

import colour
import numpy as np
import pytest

from sharprgb.cli import main
from sharprgb.errors import SharpRGBError
from sharprgb.palette.inconstancy import compute_inconstancy
from sharprgb.palette.materials import gather_materials

CMFS = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
D65_xy = colour.CCS_ILLUMINANTS["CIE 1931 2 Degree Standard Observer"]["D65"]
CHECKER = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
LAMPS = ("A", "FL2", "LED-B3")


def adapted_lab(sd: colour.SpectralDistribution, lamp: str) -> np.ndarray:
    """CIELAB (D65 white) of ``sd`` under ``lamp`` for a viewer adapted to ``lamp``: colour only."""
    shape = colour.SpectralShape(360, 830, 1)
    # sharprgb's stated grid policy, done by colour: reflectance Sprague-interpolated to 1 nm,
    # lamps linearly (CIE 15:2004 §7.2.1.1), then both held constant beyond their ends.
    sd = sd.copy().interpolate(shape).extrapolate(shape)
    illuminant = colour.SDS_ILLUMINANTS[lamp].copy().interpolate(
        shape, interpolator=colour.LinearInterpolator
    ).extrapolate(shape)
    XYZ = colour.sd_to_XYZ(sd, CMFS, illuminant, shape=shape) / 100
    white = colour.sd_to_XYZ(colour.sd_ones(shape), CMFS, illuminant, shape=shape) / 100
    adapted = colour.chromatic_adaptation(
        XYZ, white, colour.xy_to_XYZ(D65_xy), method="Von Kries", transform="Sharp"
    )
    return colour.XYZ_to_Lab(adapted, D65_xy)


@pytest.fixture(scope="module")
def report():
    return compute_inconstancy(
        gather_materials(["colorchecker"]), list(LAMPS), pairs=[("dark skin", "orange")]
    )


def test_delta_e_matches_colour_science_directly(report):
    for i, name in enumerate(report.names):
        reference = adapted_lab(CHECKER[name], "A")
        for k, lamp in enumerate(LAMPS[1:]):
            expected = colour.delta_E(adapted_lab(CHECKER[name], lamp), reference, "CIE 2000")
            # Same grid, interpolation and integration; what is left (XYZ within 3e-5
            # relative) is where colour's interpolation windows differ: < 2e-3 ΔE2000.
            assert abs(report.delta_e[i, k] - expected) < 2e-3, (name, lamp)


def test_sorted_worst_first_and_greys_barely_move(report):
    rows = report.rows()
    worst = [row["max_delta_e2000"] for row in rows]
    assert worst == sorted(worst, reverse=True)
    assert rows[0]["name"] == "orange" and rows[0]["worst_lamp"] == "FL2"
    greys = [row for row in rows if row["name"].startswith(("neutral", "white", "black"))]
    assert max(row["max_delta_e2000"] for row in greys) < 1.0 < rows[0]["max_delta_e2000"]


def test_special_metamerism_index_follows_the_additive_definition(report):
    (pair,) = report.pairs
    std, spl = CHECKER["dark skin"], CHECKER["orange"]
    lab_std_r, lab_spl_r = adapted_lab(std, "A"), adapted_lab(spl, "A")
    for k, lamp in enumerate(LAMPS[1:]):
        corrected = adapted_lab(spl, lamp) - (lab_spl_r - lab_std_r)
        expected = colour.delta_E(adapted_lab(std, lamp), corrected, "CIE 2000")
        assert abs(pair.index[k] - expected) < 2e-3
    assert abs(pair.reference_delta_e - colour.delta_E(lab_std_r, lab_spl_r, "CIE 2000")) < 2e-3


def test_a_swatch_is_its_own_perfect_metamer():
    result = compute_inconstancy(gather_materials(["colorchecker"]), ["D65", "FL11"],
                                 pairs=[("red", "red")])
    np.testing.assert_allclose(result.pairs[0].index, 0.0, atol=1e-9)


def test_reference_option_and_rgb_only_swatches(tmp_path):
    rgb = tmp_path / "brand.json"
    rgb.write_text('{"brand red": [200, 30, 40]}')
    materials = gather_materials(["colorchecker", str(rgb)], rgb_method="passthrough")
    result = compute_inconstancy(materials, ["FL2", "LED-B3"], reference="D65")
    assert result.reference.name == "D65" and [lamp.name for lamp in result.lamps] == [
        "FL2", "LED-B3"]
    assert np.all(np.isnan(result.delta_e[-1]))
    assert result.names[result.order()[-1]] == "brand red"
    with pytest.raises(SharpRGBError, match="no spectrum"):
        compute_inconstancy(materials, ["A", "FL2"], pairs=[("red", "brand red")])


def test_command_writes_csv_json_png_and_prints_the_table(tmp_path, capsys):
    out = tmp_path / "inc"
    status = main(["palette", "--inconstancy", "-m", "colorchecker", "-i", "A", "-i", "FL2",
                   "-i", "LED-B3", "--pair", "dark skin,orange", "--out-dir", str(out)])
    printed = capsys.readouterr().out
    assert status == 0
    assert "color inconstancy vs A" in printed and "orange" in printed
    assert sorted(p.name for p in out.iterdir()) == [
        "inconstancy.csv", "inconstancy.json", "inconstancy.png"]
    rows = list(csv.DictReader((out / "inconstancy.csv").open()))
    assert rows[0]["name"] == "orange" and rows[-1]["kind"] == "pair"
    assert list(rows[0])[-2:] == ["delta_e2000_FL2", "delta_e2000_LED-B3"]
    document = json.loads((out / "inconstancy.json").read_text())
    assert document["reference"] == "A" and document["lamps"] == ["FL2", "LED-B3"]
    assert len(document["swatches"]) == 24
    assert document["inputs"][0]["argument"] == "colorchecker"
    assert set(document["pairs"][0]["metamerism_index"]) == {"FL2", "LED-B3"}
    assert (out / "inconstancy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    ("arguments", "message"),
    [
        (["--inconstancy", "-i", "A"], "at least one other --illuminant"),
        (["--inconstancy", "-i", "A", "-i", "FL2", "--pair", "red,rde"], 'unknown swatch "rde"'),
        (["--inconstancy", "-i", "A", "-i", "FL2", "--pair", "red"], "two swatch names"),
        (["-i", "A", "-i", "FL2", "--pair", "red,blue"], "add --inconstancy"),
        (["--inconstancy", "-i", "A", "-i", "FL2", "-o", "x.csv"], "give --out-dir"),
    ],
)
def test_command_mistakes_are_one_line(tmp_path, capsys, arguments, message):
    status = main(["palette", "-m", "colorchecker", *arguments])
    err = capsys.readouterr().err
    assert status == 2 and err.count("\n") == 1 and message in err, err
