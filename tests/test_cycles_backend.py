"""The Cycles backend: headless Blender renders, colors set by the add-on, against pyrender.

One ``sharprgb validate --backend cycles`` run (bpy 5.0.1, the coarse ward2002 at 48², 16
samples, Sharp and sRGB) is compared with the pyrender backend on the same scene; a 4.2 LTS
smoke test renders one image; a 24² run with interreflections is compared with the Mitsuba
backend's spectral reference.  Tolerances are stated where they are used, from what was
measured: the noise floor of that run is ΔE94 p98 0.44-0.65 per lighting, the diffuse walls
(deterministic: one point lamp, every sample through the pixel centre) within 0.009 of the
reference.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from bpy_venvs import bpy_python as make_bpy_venv
from sharprgb.commands.blender import default_config, package_extension
from sharprgb.errors import SharpRGBError
from sharprgb.render.backends import PyrenderBackend
from sharprgb.render.cycles import backend as cycles_backend
from sharprgb.render.cycles.backend import CyclesBackend, CyclesSettings
from sharprgb.render.cycles.scene_job import palette_document
from sharprgb.render.geometry import _neighbourhood_uniform
from sharprgb.render.shading import SPECULAR_CONDUCTOR, rgb_tables
from sharprgb.render.validate import _Silent, run_validation

ADDON = Path(__file__).parents[1] / "python" / "sharprgb" / "blender"
RESOLUTION = 48
SPP = 16
SPACES = ("sharp", "srgb")
SINGLE_LIGHT = (("fluorescent", "FL2"), ("tungsten", "A"))
#: Largest ΔE94 p98 of a diffuse wall lit by the dominant lamp (measured at most 0.0085: float32
#: colors and EXR; a wrong camera, lamp power or color moves it by whole units).
WALL_TOLERANCE = 0.02
GI_RESOLUTION = 24
GI_SPP = 64
#: Cycles' ΔE94 p50 against Mitsuba over Mitsuba's noise floor p50 (measured 0.74-0.86 at 24²,
#: 64 spp; 1.1 at 64², 256 spp; a lamp power off by 2× would move L* by about 13 at mid grey).
GI_NOISE_FACTOR = 2.0


def _addon_module(name: str):
    import importlib.util

    spec = importlib.util.spec_from_file_location(f"cycles_test_{name}", ADDON / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def cycles_run(coarse_scene, tmp_path_factory):
    """results.json of the CLI run on bpy 5.0.1."""
    make_bpy_venv("5.0.1")
    out = tmp_path_factory.mktemp("cycles")
    completed = subprocess.run(
        [sys.executable, "-m", "sharprgb", "validate", "--backend", "cycles",
         "--blender-version", "5.0.1", "--scene", str(coarse_scene.path), "--resolution",
         str(RESOLUTION), "--spp", str(SPP), "--spaces", ",".join(SPACES), "--out", str(out),
         "--quiet"],
        capture_output=True, text=True, timeout=300,
    )
    assert completed.returncode == 0, completed.stderr[-3000:]
    return json.loads((out / "results.json").read_text())


@pytest.fixture(scope="module")
def pyrender_run(coarse_scene):
    return run_validation(coarse_scene, RESOLUTION, spaces=SPACES).to_json()


def _by_surface(results: dict, lighting: str, method: str, space: str) -> dict:
    return next(b["surfaces"] for b in results["by_surface"]
                if (b["lighting"], b["method"], b["space"]) == (lighting, method, space))


def _row(results: dict, lighting: str, method: str, dominant, space: str) -> dict:
    return next(r for r in results["rows"] if (r["lighting"], r["method"], r["dominant"],
                                               r["space"]) == (lighting, method, dominant, space))


def _noise(results: dict, lighting: str) -> float:
    return max(c["de94_p98"] for c in results["noise_floor"]["cases"]
               if c["lighting"] == lighting)


def test_results_have_the_schema_and_the_noise_floor(cycles_run, pyrender_run):
    assert set(pyrender_run) <= set(cycles_run)
    assert (cycles_run["backend"], cycles_run["spp"], cycles_run["blender"]) == (
        "cycles", SPP, "5.0.1")
    assert set(cycles_run["working_spaces"]) >= set(SPACES)
    assert len(cycles_run["rows"]) == len(pyrender_run["rows"])
    noise = cycles_run["noise_floor"]
    assert {c["lighting"] for c in noise["cases"]} == {"fluorescent", "tungsten", "both"}
    # Two seeds differ (the floor is not zero) but little at 16 samples (measured 0.44-0.65).
    assert 0.05 < noise["de94_p98"] < 1.5
    assert cycles_run["exactness"]["applies"] is False  # noisy renders: no 1e-3 bound


@pytest.mark.parametrize("space", SPACES)
@pytest.mark.parametrize("lighting, dominant", SINGLE_LIGHT)
def test_single_light_prefiltered_matches_pyrender_within_noise(cycles_run, pyrender_run,
                                                                coarse_scene, lighting,
                                                                dominant, space):
    cycles = _by_surface(cycles_run, lighting, "prefiltered", space)
    reference = _by_surface(pyrender_run, lighting, "prefiltered", space)
    for name, stats in cycles.items():
        if name.startswith("room."):
            assert stats["de94_p98"] < WALL_TOLERANCE, (name, stats)
    # Gold: base color F0 and the add-on's F82 tint against pyrender's Schlick on F0: the same
    # error against the spectral reference within the noise, where F0 stays within [0, 1].
    conductors = [s.name for s in coarse_scene.surfaces
                  if coarse_scene.materials[s.material].kind == "conductor"]
    assert conductors
    for name in conductors:
        if space == "sharp":  # sRGB's gold F0 has red > 1, which Cycles clamps (measured)
            assert abs(cycles[name]["de94_p98"] - reference[name]["de94_p98"]) < \
                _noise(cycles_run, lighting), name
    row = _row(cycles_run, lighting, "prefiltered", dominant, space)
    assert row["de94_p50"] < 0.05  # measured 0.0: the median pixel is exact


@pytest.mark.parametrize("space", SPACES)
@pytest.mark.parametrize("lighting, dominant", SINGLE_LIGHT)
def test_naive_is_visibly_worse_than_prefiltered(cycles_run, lighting, dominant, space):
    naive = _row(cycles_run, lighting, "naive", None, space)
    prefiltered = _row(cycles_run, lighting, "prefiltered", dominant, space)
    assert naive["de94_p98"] > prefiltered["de94_p98"] + _noise(cycles_run, lighting)
    assert naive["de94_p50"] > prefiltered["de94_p50"] + 0.05


def test_palette_documents_read_by_the_addon(coarse_scene):
    """Every color reaches Blender as a palette the add-on's own reader accepts, unchanged."""
    palette_file = _addon_module("palette_file")
    dominant = coarse_scene.lights[0].illuminant
    for method in ("naive", "prefiltered"):
        tables = rgb_tables(coarse_scene, "sharp", method,
                            None if method == "naive" else dominant)
        palette = palette_file.Palette(palette_document(coarse_scene, tables), "test")
        assert palette.illuminant == ("naive" if method == "naive" else dominant.name)
        for index, surface in enumerate(coarse_scene.surfaces):
            swatch = palette.swatches[surface.material]
            if tables.specular_kind[index] == SPECULAR_CONDUCTOR:
                np.testing.assert_allclose(swatch["rgb"], tables.f0[index], rtol=0, atol=1e-12)
                assert swatch["kind"] == "metal" and swatch["f82_tint"] is not None
            else:
                np.testing.assert_allclose(swatch["rgb"], tables.reflectance[index], rtol=0,
                                           atol=1e-12)
        for light, rgb in zip(coarse_scene.lights, tables.light_colors, strict=True):
            np.testing.assert_allclose(palette.lights[light.illuminant.name], rgb, rtol=0,
                                       atol=1e-12)


def test_blender_42_renders_in_sharp_only(coarse_scene, tmp_path):
    """4.2 LTS has no per-file working space: Sharp only; one image equals pyrender's walls."""
    make_bpy_venv("4.2.23")
    zip_path = package_extension(tmp_path / "sharprgb-blender.zip", default_config())
    reference = PyrenderBackend(16)
    backend = CyclesBackend(CyclesSettings(resolution=16, spp=4, blender_version="4.2.23"),
                            reference, zip_path, default_config())
    try:
        assert backend.spaces == ("sharp",)
        with pytest.raises(SharpRGBError, match="renders in sharp only"):
            backend.check_spaces(["srgb"])
        backend.prepare(coarse_scene, _Silent())
        tables = rgb_tables(coarse_scene, "sharp", "prefiltered",
                            coarse_scene.lights[0].illuminant)
        image = backend.render(tables, (0,))
        expected = reference.render(tables, (0,))
        surfaces = reference.view.primary.surface
        walls = np.isin(surfaces, [i for i, s in enumerate(coarse_scene.surfaces)
                                   if s.name.startswith("room.")])
        # Away from edges and shadow boundaries (a pixel there samples another footprint).
        interior = (_neighbourhood_uniform(surfaces.reshape(16, 16))
                    & _neighbourhood_uniform((reference.view.direct[:, 0] > 0).reshape(16, 16)))
        lit = walls & interior.ravel() & (expected.sum(axis=1) > 1e-3)
        assert lit.sum() > 50
        # Float32 colors and EXR: relative 1e-3.
        np.testing.assert_allclose(image[lit], expected[lit], rtol=1e-3, atol=1e-5)
        # No Metallic BSDF before 4.3: the Physical Conductor is refused in one line.
        assert not backend.has_conductor_node()
        with pytest.raises(SharpRGBError, match="has no Metallic BSDF"):
            backend.render(tables, (0,), "PHYSICAL_CONDUCTOR")
    finally:
        backend.close()


def test_no_bpy_venv_is_one_line_naming_the_fix(monkeypatch, tmp_path):
    monkeypatch.setattr(cycles_backend, "_venv_roots", lambda: [tmp_path / "none"])
    with pytest.raises(SharpRGBError, match="make bpy-venvs"):
        cycles_backend.bpy_python()


def test_cli_unknown_blender_version_is_one_line(tmp_path):
    completed = subprocess.run(
        [sys.executable, "-m", "sharprgb", "validate", "--backend", "cycles",
         "--blender-version", "0.0.1", "--resolution", "16", "--out", str(tmp_path / "out"),
         "--quiet"],
        capture_output=True, text=True, timeout=120, env={**os.environ},
    )
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and "make bpy-venvs" in lines[0] and "0.0.1" in lines[0], lines
    assert not (tmp_path / "out" / "results.json").exists()


def test_interreflections_agree_with_mitsuba_within_its_noise(coarse_scene, tmp_path):
    """--max-depth 16: Cycles against Mitsuba's spectral path tracing of the same depth."""
    mitsuba = pytest.importorskip("sharprgb.render.mitsuba.backend")
    make_bpy_venv("5.0.1")
    zip_path = package_extension(tmp_path / "sharprgb-blender.zip", default_config())
    reference = mitsuba.MitsubaBackend(mitsuba.MitsubaSettings(
        resolution=GI_RESOLUTION, spp_reference=GI_SPP, spp_rgb=1, max_depth=16,
        pass_spp=GI_SPP))
    backend = CyclesBackend(CyclesSettings(resolution=GI_RESOLUTION, spp=GI_SPP,
                                           blender_version="5.0.1", max_depth=16),
                            reference, zip_path, default_config())
    try:
        result = run_validation(coarse_scene, spaces=["sharp"], backend=backend).to_json()
    finally:
        backend.close()
    assert (result["reference"], result["max_bounces"]) == ("mitsuba", 15)
    noise = result["noise_floor"]
    for lighting, dominant in SINGLE_LIGHT:
        row = _row(result, lighting, "prefiltered", dominant, "sharp")
        # Noise-limited at this size: the median error is the reference's own noise.
        assert row["de94_p50"] < GI_NOISE_FACTOR * noise["de94_p50"], (row, noise)


def test_palette_conductor_fit_without_scale_follows_the_prefiltered_curve(coarse_scene):
    """The Physical Conductor's n, k (no scale: Cycles takes none) against the tabulated
    prefiltered Fresnel curve, recomputed here with the conductor Fresnel formula."""
    from sharprgb.metals import fresnel_conductor

    dominant = next(light.illuminant for light in coarse_scene.lights
                    if light.illuminant.name == "A")
    palette_file = _addon_module("palette_file")
    for space, worst in (("sharp", 2e-3), ("srgb", None)):
        tables = rgb_tables(coarse_scene, space, "prefiltered", dominant)
        fits = {}
        document = palette_document(coarse_scene, tables, conductor=True, fits=fits)
        gold = int(np.flatnonzero(tables.specular_kind == SPECULAR_CONDUCTOR)[0])
        name = coarse_scene.surfaces[gold].material
        swatch = palette_file.Palette(document, "test").swatches[name]
        cos = tables.fresnel_cos
        curve = fresnel_conductor(np.array(swatch["conductor"]["ior"]),
                                  np.array(swatch["conductor"]["extinction"]), cos[:, None])
        target = tables.fresnel[gold]
        rms = np.sqrt(np.sum(cos[:, None] * (curve - target) ** 2, axis=0) / np.sum(cos))
        np.testing.assert_allclose(fits[name].scale, 1.0)
        if worst is not None:
            # Measured 5e-4 in Sharp under A; Schlick on F0 is 1.3e-3-8e-3.
            assert rms.max() < worst
        else:
            # sRGB under A: gold's red F0 is 1.08, and a Fresnel curve never exceeds 1.
            assert target[-1, 0] > 1.0 and curve.max() <= 1.0 and rms[0] > 0.03
            assert rms[1:].max() < 2e-3
    assert "conductor" not in palette_document(coarse_scene, tables)["materials"][0]


def test_physical_conductor_beats_f82_on_gold(coarse_scene):
    """Cycles 5.0's Physical Conductor with the fitted n, k against the add-on's F82 metal:
    gold pixels against pyrender's exact reference, Sharp, both single lamps."""
    from sharprgb.render.specular_study import cycles_renderer, gold_study

    make_bpy_venv("5.0.1")
    with pytest.raises(SharpRGBError, match="metal model"):
        CyclesSettings(metal_model="SCHLICK")
    renderer = cycles_renderer(RESOLUTION, SPP, "5.0.1")
    try:
        study = gold_study(coarse_scene, [renderer], spaces=["sharp"])
    finally:
        renderer.backend.close()
    entry = study["renderers"][0]
    assert entry["gold_pixels"] > 100 and len(entry["cells"]) == 2
    noise = max(n["de94_p50"] for n in entry["noise_floor"])
    for cell in entry["cells"]:
        # Measured at 64², 32 spp: p50 0.52 → 0.07 (A) and 0.57 → 0.14 (FL2); noise p50 ~0.
        assert cell["after"]["de94_p50"] < 0.5 * cell["before"]["de94_p50"]
        assert cell["after"]["de94_p50"] < 0.25 + noise
        assert max(cell["fit"]["rms"]) < 2e-3
