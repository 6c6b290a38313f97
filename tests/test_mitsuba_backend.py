"""The Mitsuba 3 backend: cross-validation with pyrender, a furnace, the noise floor, fits.

Small images and sample counts: each render takes well under a second.  Tolerances are
stated where they are used; each comes from what the compared quantities can differ by.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

from sharprgb.conductor_fit import fit_conductor
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import get_illuminant
from sharprgb.metals import fresnel_conductor
from sharprgb.render.backends import PyrenderBackend
from sharprgb.render.geometry import _neighbourhood_uniform
from sharprgb.render.mitsuba.backend import MitsubaBackend, MitsubaSettings
from sharprgb.render.mitsuba.llvm import BackendUnavailableError, find_libllvm
from sharprgb.render.scene import (
    Camera,
    Light,
    Lighting,
    Material,
    Scene,
    SceneObject,
    Surface,
    load_scene,
)
from sharprgb.render.shading import SPECULAR_CONDUCTOR, rgb_tables, schlick
from sharprgb.render.validate import run_validation

RESOLUTION = 24


class _Quiet:
    def start(self, name, total):
        pass

    def advance(self, amount=1):
        pass


def _interior(values: np.ndarray, width: int, height: int) -> np.ndarray:
    """Pixels whose 3×3 neighbourhood has one value (a footprint that holds no edge)."""
    return _neighbourhood_uniform(values.reshape(height, width)).ravel()


@pytest.fixture(scope="module")
def direct_run():
    """ward2002 at depth 2 (direct light only) in Mitsuba, and its pyrender twin."""
    scene = load_scene("ward2002")
    backend = MitsubaBackend(MitsubaSettings(resolution=RESOLUTION, spp_reference=1024,
                                             spp_rgb=256, max_depth=2, pass_spp=256))
    result = run_validation(scene, spaces=["sharp", "srgb"], backend=backend,
                            adapt_in=("sharp", "space"))
    pyrender = PyrenderBackend(RESOLUTION)
    frame = pyrender.prepare(scene, _Quiet())
    references = pyrender.references([(0,), (1,)], _Quiet())
    return scene, backend, result, frame, references, pyrender


def test_direct_light_agrees_with_pyrender_per_surface(direct_run):
    scene, backend, _, frame, references, pyrender = direct_run
    ours = [backend._reference(0, 0), backend._reference(1, 0)]
    assert np.array_equal(backend._pixel_surfaces(backend._rgb_scene("fit", 0)), frame.surface)
    interior = _interior(frame.surface, frame.width, frame.height)
    lit = [_interior(pyrender.view.direct[:, light] > 0, frame.width, frame.height)
           for light in (0, 1)]
    checked = 0
    for index, surface in enumerate(scene.surfaces):
        if scene.materials[surface.material].kind != "diffuse":
            continue  # plastic: Mitsuba's coat model weighs its base differently; gold: depth
        for light in (0, 1):
            pixels = (frame.surface == index) & interior & lit[light]
            if pixels.sum() < 10:
                continue
            ratio = ours[light][pixels].mean(axis=0) / references[light][pixels].mean(axis=0)
            # Mitsuba averages each pixel's footprint (box filter), pyrender shades its centre:
            # away from edges and shadow boundaries the two differ by the irradiance's
            # curvature across a pixel (measured <= 2 % at 24²) and by the noise.
            np.testing.assert_allclose(ratio, 1.0, atol=0.03, err_msg=surface.name)
            checked += 1
    assert checked >= 6


def test_single_light_prefiltered_direct_is_at_the_noise_floor(direct_run):
    _, _, result, _, _, _ = direct_run
    noise = result.noise_floor
    assert noise is not None and noise["de94_p50"] > 0
    for row in result.rows:
        if row.method == "prefiltered" and row.lighting != "both":
            # The RGB render and the reference each carry noise; their ΔE is the floor's
            # (reference vs reference) order, at most its sum with the RGB render's.
            assert row.de94_p50 <= 2 * noise["de94_p50"] + 0.05, row
            assert row.de94_p98 <= 2 * noise["de94_p98"] + 0.1, row
    naive = result.row("tungsten", "naive", None, "srgb")
    assert naive.de94_p98 > 2 * noise["de94_p98"], "naive sRGB must stand out of the noise"


def test_results_document_the_path_tracer(direct_run):
    _, _, result, _, _, _ = direct_run
    document = result.to_json()
    assert document["backend"] == "mitsuba" and document["max_depth"] == 2
    assert document["spp"] == {"reference": 1024, "rgb": 256}
    assert {"de94_p50", "de94_p98", "de2000_p50", "de2000_p98"} <= set(document["noise_floor"])
    assert len(document["timings"]["rows"]) == len(document["rows"])
    assert {r["adapt_in"] for r in document["rows"]} == {"sharp", "space"}
    assert result.exactness["applies"] is False
    fits = document["conductor_fits"]
    assert fits and max(max(f["rms"]) for f in fits) < 0.02


def _furnace_scene(albedo: float, lumens: float) -> tuple[Scene, float]:
    """A closed sphere facing inward with a point light at its centre, and its mesh area."""
    sphere = trimesh.creation.icosphere(subdivisions=4, radius=1.0)
    vertices = np.asarray(sphere.vertices, dtype=np.float64)
    faces = np.asarray(sphere.faces, dtype=np.int64)[:, ::-1]  # wind inward
    normals = -vertices / np.linalg.norm(vertices, axis=1, keepdims=True)
    wavelengths = np.arange(380.0, 781.0, 5.0)
    material = Material("grey", "diffuse", wavelengths, np.full(wavelengths.size, albedo))
    surface = Surface("shell", "grey", vertices, faces, normals, "shell")
    light = Light("lamp", get_illuminant("D65"), np.zeros(3), lumens)
    camera = Camera(np.array([0.0, 0.0, 0.3]), np.array([0.0, 0.0, -1.0]),
                    np.array([0.0, 1.0, 0.0]), 60.0)
    scene = Scene("furnace", "", "<furnace>", camera, {"grey": material},
                  (SceneObject("shell", "sphere", (surface,), closed=True, inward=True),),
                  (light,), (Lighting("lamp", ("lamp",)),))
    return scene, float(sphere.area)


def test_furnace_closed_sphere_matches_the_closed_form():
    albedo, lumens = 0.5, 1000.0
    scene, area = _furnace_scene(albedo, lumens)
    backend = MitsubaBackend(MitsubaSettings(resolution=16, spp_reference=256, spp_rgb=256,
                                             max_depth=24, pass_spp=256))
    backend.prepare(scene, _Quiet())
    # A point light at the centre of a sphere lights it uniformly, E = Φ/A; every bounce
    # sees the same form factor dA/A, so the radiance is ρ Φ / (π A (1 - ρ)) (in cd/m² for
    # Φ in lumens), at every point and angle.
    expected = albedo * lumens / (math.pi * area * (1 - albedo))
    reference = backend.references([(0,)], _Quiet())[0]
    # The polyhedron's form factors are not exactly uniform; 2 % covers it and the noise.
    np.testing.assert_allclose(reference[:, 1].mean(), expected, rtol=0.02)
    tables = rgb_tables(scene, "sharp", "prefiltered", get_illuminant("D65"))
    rgb = backend.render(tables, (0,))
    np.testing.assert_allclose(rgb.mean(axis=0), expected, rtol=0.02)
    direct_only = MitsubaBackend(MitsubaSettings(resolution=16, spp_reference=64, spp_rgb=64,
                                                 max_depth=2, pass_spp=64))
    direct_only.prepare(scene, _Quiet())
    direct = direct_only.references([(0,)], _Quiet())[0][:, 1].mean()
    # Direct light alone is the first term of the series: a (1 - ρ) share of the total.
    np.testing.assert_allclose(direct, expected * (1 - albedo), rtol=0.02)


def test_conductor_fit_follows_gold_better_than_schlick():
    scene = load_scene("ward2002")
    tables = rgb_tables(scene, "srgb", "prefiltered", get_illuminant("A"))
    gold = int(np.flatnonzero(tables.specular_kind == SPECULAR_CONDUCTOR)[0])
    target = tables.fresnel[gold]
    fit = fit_conductor(tables.fresnel_cos, target)
    # The fitted curve against the prefiltered spectral Fresnel curve it was fitted to,
    # weighted by cos θ as the fit is.  (At grazing incidence every spectrum reflects 1, so a
    # white-balanced channel above 1 cannot be met there; that costs no projected area.)
    weights = tables.fresnel_cos[:, None]

    def weighted_rms(curve):
        return np.sqrt(np.sum(weights * (curve - target) ** 2, axis=0) / np.sum(weights))

    fitted = fit.reflectance(tables.fresnel_cos)
    assert weighted_rms(fitted).max() < 0.01
    np.testing.assert_allclose(fitted[-1], target[-1], atol=0.01)
    assert weighted_rms(fitted).max() < weighted_rms(schlick(target[-1], tables.fresnel_cos)).max()
    # A curve that is exactly a conductor is recovered exactly.
    truth = np.stack([0.9 * fresnel_conductor(n, k, tables.fresnel_cos)
                      for n, k in [(0.3, 3.0), (0.6, 2.2), (1.4, 1.7)]], axis=-1)
    assert fit_conductor(tables.fresnel_cos, truth).rms.max() < 1e-6


def test_area_light_scene_renders_and_pyrender_refuses_it():
    scene = load_scene("ward2002-area")
    assert [light.shape for light in scene.lights] == ["rectangle", "rectangle"]
    with pytest.raises(SharpRGBError, match="--backend mitsuba"):
        PyrenderBackend(16).prepare(scene, _Quiet())
    backend = MitsubaBackend(MitsubaSettings(resolution=16, spp_reference=64, spp_rgb=64,
                                             max_depth=3, pass_spp=64))
    backend.prepare(scene, _Quiet())
    reference = backend.references([(0,)], _Quiet())[0]
    assert np.all(np.isfinite(reference)) and reference[:, 1].max() > 0
    # The panel's luminance is lumens / (π · area); seen head-on through a pixel it is exact.
    light = scene.lights[0]
    assert light.area == pytest.approx(0.25)


def test_libllvm_is_found_by_version(tmp_path, monkeypatch):
    monkeypatch.delenv("DRJIT_LIBLLVM_PATH", raising=False)
    old, new = tmp_path / "old", tmp_path / "new"
    old.mkdir()
    new.mkdir()
    (old / "libLLVM.so.15.0").write_bytes(b"")
    with pytest.raises(BackendUnavailableError, match="apt-get install libllvm19"):
        find_libllvm((str(old),))
    (new / "libLLVM.so.19.1").write_bytes(b"")
    (new / "libLLVM-20.so").write_bytes(b"")
    assert find_libllvm((str(old), str(new))).name == "libLLVM-20.so"


def test_cli_names_the_missing_library_in_one_line(tmp_path):
    env = {**os.environ, "DRJIT_LIBLLVM_PATH": str(tmp_path / "libLLVM.so.19.1")}
    completed = subprocess.run(
        [sys.executable, "-m", "sharprgb", "validate", "--backend", "mitsuba", "--resolution",
         "16", "--out", str(tmp_path / "out"), "--quiet"],
        capture_output=True, text=True, env=env, timeout=120,
    )
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and "libllvm19" in lines[0], completed.stderr
    assert not (tmp_path / "out" / "results.json").exists()


def test_cli_refuses_area_lights_on_pyrender(tmp_path):
    scene = Path(__file__).parents[1] / "python/sharprgb/data/scenes/ward2002-area.toml"
    completed = subprocess.run(
        [sys.executable, "-m", "sharprgb", "validate", "--scene", str(scene), "--resolution",
         "16", "--out", str(tmp_path / "out"), "--quiet"],
        capture_output=True, text=True, timeout=120,
    )
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and "ward2002-area.toml" in lines[0] and "mitsuba" in lines[0]
    assert not (tmp_path / "out" / "results.json").exists()


def test_schlick_conductor_plugin_is_schlicks_curve_on_f0():
    """The RGB "before" metal: a delta reflection weighted by F0 + (1 - F0)(1 - cos θ)^5,
    computed here in numpy; values outside [0, 1] pass (white-balanced colors need it)."""
    from sharprgb.render.mitsuba.llvm import import_mitsuba
    from sharprgb.render.mitsuba.scene_dict import constant_texel
    from sharprgb.render.mitsuba.schlick_bsdf import PLUGIN, register_schlick_conductor

    mi = import_mitsuba()
    mi.set_variant("llvm_ad_rgb")
    register_schlick_conductor(mi)
    F0 = np.array([1.07, 0.75, -0.02])
    bsdf = mi.load_dict({"type": PLUGIN, "f0": {
        "type": "bitmap", "bitmap": mi.Bitmap(constant_texel(F0)), "raw": True,
        "filter_type": "nearest"}})
    cos = np.linspace(0.02, 1.0, 25)
    sin = np.sqrt(1 - cos**2)
    si = mi.SurfaceInteraction3f()
    si.wi = mi.Vector3f(sin, 0 * cos, cos)
    si.uv = mi.Point2f(0.5, 0.5)
    context = mi.BSDFContext()
    sample, weight = bsdf.sample(context, si, mi.Float(0.5 + 0 * cos), mi.Point2f(0.5, 0.5))
    # float32 throughout: 1e-6 of values near 1.
    # Dr.Jit arrays convert channel-first: (3, angles).
    np.testing.assert_allclose(np.array(weight).T, schlick(F0, cos), atol=1e-6)
    np.testing.assert_allclose(np.array(sample.wo).T, np.stack([-sin, 0 * cos, cos], -1),
                               atol=1e-6)
    assert np.array(bsdf.eval(context, si, mi.Vector3f(-sin, 0 * cos, cos))).max() == 0.0
    below = mi.SurfaceInteraction3f()
    below.wi = mi.Vector3f(0.0, 0.0, -1.0)
    below.uv = mi.Point2f(0.5, 0.5)
    assert np.array(bsdf.sample(context, below, 0.5, mi.Point2f(0.5, 0.5))[1]).max() == 0.0


def test_schlick_and_fit_renders_share_the_scene_but_not_the_metal():
    """``render(conductor=...)``: the two metal models differ on gold pixels only, and the
    fit's ``conductor_fits`` are recorded; an unknown model is refused."""
    scene = load_scene("ward2002")
    backend = MitsubaBackend(MitsubaSettings(resolution=RESOLUTION, spp_reference=16,
                                             spp_rgb=16, max_depth=3, pass_spp=16))
    frame = backend.prepare(scene, _Quiet())
    tables = rgb_tables(scene, "sharp", "prefiltered", get_illuminant("A"))
    fit = backend.render(tables, (0,))
    before = backend.render(tables, (0,), conductor="schlick")
    conductor = np.array([scene.materials[s.material].kind == "conductor"
                          for s in scene.surfaces] + [False])
    gold = conductor[frame.surface]
    assert gold.sum() > 10
    # Same sample stream: elsewhere only light that reached a wall off the gold differs.
    change = np.abs(before - fit).sum(axis=1)
    assert change[gold].mean() > 1e-3
    assert change[~gold].mean() < 0.1 * change[gold].mean()
    assert backend.conductor_fits and all(
        max(f["rms"]) < 0.005 for f in backend.conductor_fits.values())
    with pytest.raises(SharpRGBError, match="conductor model"):
        MitsubaSettings(conductor="principled")
