"""The rendering-basis study: path objective, fit, guard, lamp warning, fitted space."""

from __future__ import annotations

import json
import warnings

import colour
import numpy as np
import pytest
from numpy.testing import assert_allclose

from sharprgb.basis.constraints import normalise_rows, violations
from sharprgb.basis.fit import FitSettings, fit_basis
from sharprgb.basis.guard import cross_validate, guard_verdict, held_out_pool
from sharprgb.basis.lamps import CHANNEL_WARNING, channel_fraction, channel_study, lamp_warning
from sharprgb.basis.objective import path_errors
from sharprgb.basis.paths import GRID, materials_on_grid, sample_paths
from sharprgb.basis.sharpening import fdf_sharpening
from sharprgb.cli import main
from sharprgb.errors import InputError
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.spaces import MATRIX_XYZ_D65_TO_SHARP, XYZ_D65, get_space

CHECKER = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]


def checker(*names: str):
    sds = [CHECKER[n] for n in names]
    return materials_on_grid(names, [(sd.wavelengths, sd.values) for sd in sds])


def lights(*names: str) -> tuple[Illuminant, ...]:
    return tuple(get_illuminant(n) for n in names)


def fit_small(seed: int = 3):
    paths = sample_paths(checker("red", "green", "blue flower", "yellow"), lights("A", "FL2"),
                         max_bounces=3, count=150, seed=seed)
    return paths, fit_basis(paths)


def test_fit_is_reproducible_with_a_fixed_seed():
    paths, first = fit_small()
    again_paths, again = fit_small()
    assert np.array_equal(paths.indices, again_paths.indices)
    assert_allclose(again.matrix, first.matrix, rtol=0, atol=1e-6)
    assert abs(again.objective - first.objective) < 1e-6
    # A fit that cannot tell seeds apart would pass the line above trivially.
    other_paths, _ = fit_small(seed=4)
    assert not np.array_equal(other_paths.indices, paths.indices)


def test_fit_beats_sharp_in_sample_and_keeps_the_constraints():
    paths, result = fit_small()
    sharp = float(np.mean(path_errors(MATRIX_XYZ_D65_TO_SHARP, paths)))
    assert result.mean_delta_e < sharp
    assert violations(result.matrix, paths.light_XYZ) == []
    assert_allclose(result.matrix @ XYZ_D65, 1.0, atol=1e-12)


def _aligned(sd: colour.SpectralDistribution, linear: bool = False):
    shape = colour.SpectralShape(360, 830, 1)
    if linear:
        return sd.copy().interpolate(shape, interpolator=colour.LinearInterpolator).extrapolate(
            shape)
    return sd.copy().align(shape)


def test_objective_matches_colour_science_on_a_few_paths():
    names = ("red", "blue", "yellow green", "neutral 5 (.70 D)")
    paths = sample_paths(checker(*names), lights("A", "FL2"), count=12, seed=11)
    basis = get_space("acescg").matrix_from_XYZ_D65
    ours = path_errors(basis, paths)

    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    lamps = [_aligned(colour.SDS_ILLUMINANTS[n], linear=True) for n in ("A", "FL2")]
    reflect = [_aligned(CHECKER[n]) for n in names]

    def xyz(sd, lamp):
        return colour.sd_to_XYZ(sd, cmfs, lamp) / 100.0

    white = [xyz(_aligned(colour.sd_ones()), lamp) for lamp in lamps]
    B = basis / (basis @ XYZ_D65)[:, None]
    rgb_white = B @ white[0]
    color = [B @ xyz(r, lamps[0]) / rgb_white for r in reflect]
    expected = []
    for materials, light in zip(paths.indices, paths.light_index, strict=True):
        product = _aligned(colour.sd_ones())
        rgb = B @ white[light] / rgb_white
        for m in materials[materials >= 0]:
            product = product * reflect[m]
            rgb = rgb * color[m]
        reference = xyz(product, lamps[light])
        estimate = np.linalg.inv(B) @ (rgb * rgb_white)
        adapt = [colour.chromatic_adaptation(v, white[0], XYZ_D65, method="Von Kries",
                                             transform="Sharp") for v in (reference, estimate)]
        gain = 0.18 / adapt[0][1]
        lab = [colour.XYZ_to_Lab(v * gain, colour.XYZ_to_xy(XYZ_D65)) for v in adapt]
        expected.append(colour.delta_E(lab[0], lab[1], method="CIE 2000"))
    # colour-science integrates the same spectra independently: agreement to 0.02 ΔE2000.
    assert_allclose(ours, expected, atol=0.02)
    assert np.max(expected) > 0.5  # the paths do carry errors worth checking


def test_single_bounces_under_the_dominant_light_are_exact_in_any_basis():
    paths = sample_paths(checker("red", "cyan", "orange"), lights("FL2"), max_bounces=1,
                         count=20, seed=2)
    for key in ("srgb", "sharp", "xyz"):
        assert path_errors(get_space(key).matrix_from_XYZ_D65, paths).max() < 1e-6


def test_guard_flags_a_fit_that_is_worse_out_of_sample():
    # Three greens under a triphosphor lamp, no regulariser: a basis bent to one hue.
    scene = checker("green", "yellow green", "foliage")
    scene_lights = lights("FL11", "A")
    paths = sample_paths(scene, scene_lights, max_bounces=3, count=200, seed=5)
    result = fit_basis(paths, FitSettings(regularisation=0.0))
    assert np.mean(path_errors(result.matrix, paths)) < np.mean(
        path_errors(MATRIX_XYZ_D65_TO_SHARP, paths))
    bases = {"fit": result.matrix, "sharp": MATRIX_XYZ_D65_TO_SHARP,
             "acescg": get_space("acescg").matrix_from_XYZ_D65}
    held = cross_validate(bases, held_out_pool(scene), scene_lights, folds=2,
                          paths_per_fold=300, max_bounces=3, seed=5)
    verdict = guard_verdict(held)
    assert held.pooled["fit"].mean > min(held.pooled["sharp"].mean, held.pooled["acescg"].mean)
    assert not verdict.passed
    assert verdict.recommended != "fit"
    assert "WORSE out of sample" in verdict.message


def test_held_out_pool_leaves_out_the_fit_materials():
    scene = checker("red", "green")
    pool = held_out_pool(scene)
    assert "colorchecker:red" not in pool.names and "colorchecker:green" not in pool.names
    assert "mgf:beige_paint" in pool.names


def _two_line_lamp(blue_share: float) -> Illuminant:
    """Flat power above 500 nm plus a 450 nm line, mixed so sRGB blue is ``blue_share`` of red."""
    srgb = normalise_rows(get_space("srgb").matrix_from_XYZ_D65)
    cmfs = np.array(colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].values)
    flat = (GRID >= 500).astype(float)
    base, line = srgb @ (flat @ cmfs), srgb @ cmfs[450 - 360]
    # Solve blue(base + b·line) = share · red(base + b·line) for the line's power b.
    b = (blue_share * base[0] - base[2]) / (line[2] - blue_share * line[0])
    power = flat + b * np.isclose(GRID, 450)
    return Illuminant(f"two-part-{blue_share:g}", GRID, power, "constructed", spiky=True)


def test_lamp_warning_triggers_on_a_near_zero_channel():
    dead = _two_line_lamp(0.002)
    fraction, channel = channel_fraction(dead, get_space("srgb"))
    assert abs(fraction - 0.002) < 1e-3 and channel == 2
    warning = lamp_warning(dead, get_space("srgb"))
    assert warning is not None and warning.channel == "blue"
    assert lamp_warning(_two_line_lamp(0.3), get_space("srgb")) is None
    # And the danger is real: two-bounce paths in that channel go wrong by tens of ΔE.
    materials = checker("red", "green", "blue", "yellow", "magenta", "cyan")
    rows = channel_study([dead, _two_line_lamp(0.3)],
                         {"srgb": get_space("srgb").matrix_from_XYZ_D65}, materials, count=300)
    assert rows[0]["p98"] > 20 and rows[0]["p98"] > 3 * rows[1]["p98"]
    assert CHANNEL_WARNING > 0.002


def test_palette_prints_one_warning_line_for_a_dead_channel(tmp_path, capsys):
    status = main(["palette", "-q", "--materials", "mgf", "--illuminant", "HP1", "--space",
                   "srgb", "--output", str(tmp_path / "p.csv")])
    assert status == 0
    lines = [line for line in capsys.readouterr().err.splitlines() if "near zero" in line]
    assert len(lines) == 1 and "HP1" in lines[0] and "blue" in lines[0]
    assert "render in sharp instead" in lines[0]


def test_validate_warns_about_a_lamp_that_leaves_a_channel_near_zero():
    """validate's command layer warns before rendering (no render here: seconds)."""
    from sharprgb.commands.validate import _warn_about_lamps
    from sharprgb.errors import SharpRGBWarning
    from sharprgb.render.scene import load_scene

    # Independently of sharprgb's colorimetry: HP1's blue in sRGB, by colour-science alone.
    xyz = colour.sd_to_XYZ(colour.SDS_ILLUMINANTS["HP1"], method="Integration")
    srgb = colour.RGB_COLOURSPACES["sRGB"]
    rgb = srgb.matrix_XYZ_to_RGB @ (xyz / xyz[1])
    rgb = rgb / (srgb.matrix_XYZ_to_RGB @ colour.xy_to_XYZ(srgb.whitepoint))
    assert rgb[2] / rgb.max() < CHANNEL_WARNING
    scene = load_scene("sodium-street")  # HP1 street lamp and an FL11 shop window
    with pytest.warns(SharpRGBWarning) as caught:
        _warn_about_lamps(scene, ["srgb", "sharp"])
    lines = [str(w.message) for w in caught if issubclass(w.category, SharpRGBWarning)]
    assert len(lines) == 1, lines
    assert "HP1" in lines[0] and "blue channel of srgb near zero" in lines[0]
    assert "render in sharp instead" in lines[0]
    with warnings.catch_warnings():
        warnings.simplefilter("error", SharpRGBWarning)
        _warn_about_lamps(scene, ["sharp", "acescg"])  # no lamp trips these: no warning


def test_fdf_sensors_are_the_most_concentrated_in_their_intervals():
    matrix, (low, high) = fdf_sharpening()
    assert 400 < low < high < 650
    cmfs = np.array(colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"].values)
    wl = np.arange(360, 831)
    inside = [wl >= high, (wl >= low) & (wl < high), wl < low]
    rng = np.random.default_rng(0)
    for row, band in zip(matrix, inside, strict=True):
        sensor = cmfs @ row
        share = np.sum(sensor[band] ** 2) / np.sum(sensor**2)
        others = cmfs @ (row[:, None] + 0.05 * rng.standard_normal((3, 200)))
        shares = np.sum(others[band] ** 2, axis=0) / np.sum(others**2, axis=0)
        assert share >= shares.max() - 1e-9


def _write_fit(path, matrix, name="demo"):
    path.write_text(json.dumps({"format": "sharprgb-basis-fit", "name": name,
                                "matrix_from_XYZ_D65": np.asarray(matrix).tolist()}))
    return path


def test_fitted_space_round_trips_and_resolves_everywhere(tmp_path):
    _, result = fit_small()
    path = _write_fit(tmp_path / "fit.json", result.matrix)
    space = get_space(f"fit:{path}")
    XYZ = np.random.default_rng(1).uniform(0, 1, (5, 4, 3))
    assert_allclose(space.to_XYZ(space.from_XYZ(XYZ)), XYZ, atol=1e-12)
    assert_allclose(space.from_XYZ(XYZ_D65), 1.0, atol=1e-9)
    assert get_space(space.key) is not None and get_space("fit:demo").key == space.key
    # Palette renders in it.
    out = tmp_path / "p.csv"
    assert main(["palette", "-q", "-m", "mgf", "-i", "A", "--adapt-in", "space",
                 "--space", f"fit:{path}", "-o", str(out)]) == 0
    assert out.read_text().count("\n") == 6


def test_bad_fit_files_name_the_field(tmp_path):
    with pytest.raises(InputError, match="not found"):
        get_space(f"fit:{tmp_path / 'missing.json'}")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"format": "sharprgb-basis-fit", "matrix_from_XYZ_D65": [[1, 2]]}))
    with pytest.raises(InputError, match="matrix_from_XYZ_D65"):
        get_space(f"fit:{bad}")


def test_fitted_basis_goes_into_an_ocio_config_and_round_trips(tmp_path):
    import PyOpenColorIO as ocio

    from sharprgb.basis.ocio_config import config_with_basis

    _, result = fit_small()
    space = get_space(f"fit:{_write_fit(tmp_path / 'fit.json', result.matrix, 'small')}")
    raw = ocio.Config.CreateRaw()
    raw.addColorSpace(ocio.ColorSpace(ocio.REFERENCE_SPACE_SCENE, "XYZ-D65"))  # the reference
    config = config_with_basis(raw, space, scene_linear=True)
    config = ocio.Config.CreateFromStream(config.serialize())  # what a host reads back
    assert config.getRoleColorSpace(ocio.ROLE_SCENE_LINEAR) == space.ocio_name
    forward = config.getProcessor("XYZ-D65", space.ocio_name).getDefaultCPUProcessor()
    backward = config.getProcessor(space.ocio_name, "XYZ-D65").getDefaultCPUProcessor()
    XYZ = np.random.default_rng(2).uniform(0, 1, (6, 3)).astype(np.float32)
    rgb = np.array([forward.applyRGB(list(map(float, v))) for v in XYZ])
    assert_allclose(rgb, space.from_XYZ(XYZ), atol=1e-5)  # float32 processing
    back = np.array([backward.applyRGB(list(map(float, v))) for v in rgb])
    assert_allclose(back, XYZ, atol=1e-5)


def test_basis_commands_fit_write_and_recommend(tmp_path, capsys):
    out = tmp_path / "fit.json"
    assert main(["basis", "fit", "-m", "mgf", "-i", "A", "--secondary", "FL2", "--paths", "1-3",
                 "--count", "120", "--folds", "2", "--output", str(out)]) == 0
    document = json.loads(out.read_text())
    assert set(document["in_sample"]) == {"xyz", "srgb", "sharp", "acescg", "rec2020", "fdf",
                                          "fit"}
    assert document["held_out"]["materials"] > 50 and document["guard"]["message"]
    assert document["fit"]["condition_max"] == 10.0
    assert get_space(f"fit:{out}").key == f"fit:{out}"
    capsys.readouterr()
    assert main(["basis", "recommend", "-m", "mgf", "-i", "HP1", "--fit", str(out),
                 "--count", "120", "--no-held-out", "--markdown"]) == 0
    captured = capsys.readouterr()
    assert "| fitted basis |" in captured.out
    assert captured.out.strip().splitlines()[-1].startswith("recommendation: render in ")
    assert "blue channel of sRGB near zero" in captured.err
    assert "recommendation: render in sRGB" not in captured.out


def test_basis_command_errors_are_one_line(tmp_path, capsys):
    assert main(["basis", "fit", "-m", "mgf", "--output", str(tmp_path / "f.json")]) == 2
    assert main(["basis", "fit", "-m", "mgf", "-i", "A", "--paths", "5-3",
                 "--output", str(tmp_path / "f.json")]) == 2
    assert not (tmp_path / "f.json").exists()
    lines = capsys.readouterr().err.strip().splitlines()
    assert len(lines) == 2 and all(line.startswith("sharprgb: error: ") for line in lines)
