"""The Blender extension: the zip, its plain-Python parts, and its operators in headless Blender.

Expected values come from sharprgb in this venv (the palette computed again, ``light_colors``,
``Palette.recompute`` for another space), never from the add-on.  Blender stores colors as
float32, so values agree within 1e-6.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import tomllib
import zipfile
from pathlib import Path

import numpy as np
import pytest

from bpy_venvs import VERSIONS, blender_datafiles, bpy_python, run_blender
from sharprgb.commands.blender import ADDON_DIR, default_config, package_extension
from sharprgb.ocio.locate import repository_config
from sharprgb.palette import compute_palette, gather_materials
from sharprgb.palette.tabular import palette_document, write_json
from sharprgb.prefilter import light_colors
from sharprgb.spaces import get_space

SCRIPTS = Path(__file__).parent / "blender"
ILLUMINANTS = ("A", "FL2")
TOLERANCE = 1e-6
#: Versions with a per-file working space.
WORKING_SPACE_VERSIONS = tuple(v for v in VERSIONS if int(v.split(".")[0]) >= 5)


def _plain_module(name: str):
    """An add-on module that needs no ``bpy``, loaded from its file."""
    path = ADDON_DIR / f"{name}.py"
    spec = importlib.util.spec_from_file_location(f"sharprgb_addon_{name}", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def materials():
    return gather_materials(["colorchecker", "gold"])


@pytest.fixture(scope="module")
def palettes(materials):
    """The palettes for A and FL2, each with the other as a secondary lamp."""
    return {i: compute_palette(materials, i, "sharp", secondary=list(ILLUMINANTS))
            for i in ILLUMINANTS}


@pytest.fixture(scope="module")
def palette_dir(tmp_path_factory, palettes):
    folder = tmp_path_factory.mktemp("palettes")
    for name, palette in palettes.items():
        write_json(palette, folder / f"{name}_sharp.json")
    (folder / "metamerism.json").write_text('{"not": "a palette"}')  # skipped in a folder
    return folder


@pytest.fixture(scope="module")
def extension_zip(tmp_path_factory):
    return package_extension(tmp_path_factory.mktemp("zip") / "sharprgb-blender.zip",
                             default_config())


#: The config builds the add-on must work with: generic, and the Blender-names one if built.
CONFIGS = tuple(dict.fromkeys([repository_config(), default_config()]))


def _blender(version, script, *args, tmp_path, config=None):
    user = tmp_path / f"user-{version}"
    user.mkdir(exist_ok=True)
    return run_blender(version, SCRIPTS / script, *map(str, args),
                       config=config or default_config(), timeout=300,
                       env={"BLENDER_USER_RESOURCES": str(user)})


def _swatch(palette, name):
    index = palette.names.index(name)
    return palette.rgb[index], palette.f82_tint[index]


# --- the zip and the parts that run without Blender -----------------------------------------

def test_package_is_reproducible_and_complete(tmp_path, extension_zip):
    from sharprgb.cli import main

    again = tmp_path / "again.zip"
    assert main(["blender", "package", "--output", str(again)]) == 0
    assert again.read_bytes() == extension_zip.read_bytes()
    with zipfile.ZipFile(extension_zip) as archive:
        names = archive.namelist()
        manifest = tomllib.loads(archive.read("blender_manifest.toml").decode())
        config = archive.read("config/config.ocio").decode()
        stamps = {info.date_time for info in archive.infolist()}
    assert {"__init__.py", "operators.py", "palette_file.py", "blender_manifest.toml"} <= set(names)
    assert "conftest.py" not in names and not any("__pycache__" in n for n in names)
    assert manifest["schema_version"] == "1.0.0"
    assert manifest["blender_version_min"] == "4.2.0"
    assert manifest["type"] == "add-on" and "network" not in manifest.get("permissions", {})
    assert config == Path(default_config()).read_text()
    assert stamps == {(1980, 1, 1, 0, 0, 0)}


def test_package_bad_config_writes_nothing(tmp_path, capsys):
    from sharprgb.cli import main

    target = tmp_path / "x.zip"
    assert main(["blender", "package", "--output", str(target),
                 "--config", str(tmp_path / "missing.ocio")]) == 2
    assert "missing.ocio" in capsys.readouterr().err
    not_ocio = tmp_path / "n.ocio"
    not_ocio.write_text("hello")
    assert main(["blender", "package", "--output", str(target), "--config", str(not_ocio)]) == 2
    assert not target.exists() and list(tmp_path.iterdir()) == [not_ocio]


def test_palette_reader(palette_dir, palettes, tmp_path):
    reader = _plain_module("palette_file")
    loaded = reader.read_palettes([str(palette_dir)])
    assert loaded.illuminants == list(ILLUMINANTS)
    a = loaded.palette("A")
    np.testing.assert_array_equal(a.swatches["red"]["rgb"], _swatch(palettes["A"], "red")[0])
    np.testing.assert_array_equal(a.lights["FL2"],
                                  light_colors(list(ILLUMINANTS), "A", "sharp")[1])
    assert reader.from_text(reader.to_text(loaded)).illuminants == list(ILLUMINANTS)
    document = json.loads((palette_dir / "A_sharp.json").read_text())
    bad = {
        "schema_version": ({**document, "schema_version": 2}, "schema_version: 2 is not"),
        "no rgb": ({**document, "materials": [{"name": "x", "kind": "measured"}]},
                   "materials[0].rgb: missing"),
        "no space": ({**document, "provenance": {**document["provenance"], "space": {}}},
                     "provenance.space.key: missing"),
        "NaN": ({**document, "materials": [{"name": "x", "kind": "metal", "rgb": [1, 1, 1],
                                            "f82_tint": [1, None, 1]}]},
                "materials[0].f82_tint: must be three finite numbers"),
    }
    for label, (content, message) in bad.items():
        path = tmp_path / f"{label}.json"
        path.write_text(json.dumps(content))
        with pytest.raises(reader.PaletteError, match=message.replace("[", r"\[")):
            reader.read_palette(str(path))
    xyz = tmp_path / "xyz.json"
    write_json(palettes["A"].recompute("xyz"), xyz)
    with pytest.raises(reader.PaletteError, match="space xyz is not a white-balanced RGB space"):
        reader.read_palette(str(xyz))
    other = tmp_path / "D65_srgb.json"
    write_json(palettes["A"].recompute("srgb"), other)
    with pytest.raises(reader.PaletteError, match="load palettes of one batch together"):
        reader.read_palettes([str(palette_dir / "A_sharp.json"), str(other)])


def test_config_check_reads_both_builds():
    check = _plain_module("config_check")
    generic = Path(default_config()).parents[1] / "config.ocio"
    for path in {generic, Path(default_config())}:
        info = check.read_config(str(path))
        assert info.name.startswith("sharprgb") and info.scene_linear == "Linear Sharp RGB"
        display = next(iter(info.display_views))
        assert info.default_view(display) in info.display_views[display]
        assert check.check_config(["Linear Sharp RGB"], {"OCIO": str(path)})[0] is not None
        for key in ("sharp", "srgb", "acescg", "rec2020"):  # exact matrices, by name or alias
            space = get_space(key)
            np.testing.assert_allclose(info.matrix_from_reference(space.ocio_name),
                                       space.matrix_from_XYZ_D65, rtol=0, atol=1e-14)
    info, why = check.check_config(["Linear Rec.709"], {})
    assert info is None and "no $OCIO set" in why and 'OCIO="' in why
    info, why = check.check_config(["Linear Rec.709"], {"OCIO": str(generic)})
    assert info is None and "did not load" in why
    # 5.0 reads $BLENDER_OCIO first, 4.2 only $OCIO: the first one Blender loaded counts.
    both = {"BLENDER_OCIO": "/no/such.ocio", "OCIO": str(generic)}
    assert check.check_config(["Linear Sharp RGB"], both)[0].path == str(generic)
    info, why = check.check_config(["Linear Rec.709"], both)
    assert info is None and why.startswith("cannot read the config $BLENDER_OCIO names")
    commands = check.start_commands("/x/config.ocio")
    assert commands["Linux/macOS"] == 'OCIO="/x/config.ocio" blender'
    assert "set \"OCIO=/x/config.ocio\"" in commands["Windows (cmd)"]


# --- inside Blender --------------------------------------------------------------------------

@pytest.mark.parametrize("version", VERSIONS)
def test_zip_passes_blenders_extension_validator(version, extension_zip):
    tool = blender_datafiles(version).parent / "scripts/addons_core/bl_pkg/cli/blender_ext.py"
    run = subprocess.run([str(bpy_python(version)), str(tool), "validate", str(extension_zip)],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Success" in run.stdout


@pytest.mark.parametrize("version", VERSIONS)
def test_zip_installs_and_enables(version, extension_zip, tmp_path):
    result = _blender(version, "addon_install.py", extension_zip, tmp_path=tmp_path)
    assert result["module"] == "bl_ext.user_default.sharprgb"
    assert str(tmp_path) in result["module_file"]  # installed into the temporary user folder
    assert {"load_palette", "apply_palette", "assign_swatch", "set_lamps", "switch_illuminant",
            "set_working_space", "set_view", "check_config", "preview_swatches"} <= set(
        result["operators"])
    assert result["check"] == {"result": ["FINISHED"], "error": None}
    assert result["shipped_config"] and result["registered"] and result["unregistered"]


@pytest.mark.parametrize("config", CONFIGS, ids=lambda path: path.parent.name)
@pytest.mark.parametrize("version", VERSIONS)
def test_operators_set_palette_values(version, config, extension_zip, palette_dir, palettes,
                                      tmp_path):
    import PyOpenColorIO as ocio

    result = _blender(version, "addon_operators.py", extension_zip, palette_dir,
                      tmp_path=tmp_path, config=config)
    assert all(step["error"] is None for step in result["steps"].values()), result["steps"]
    states = result["states"]
    for illuminant, state in (("A", states["A"]), ("FL2", states["FL2"]),
                              ("A", states["A again"])):
        palette = palettes[illuminant]
        materials = state["materials"]
        for material, swatch in (("red", "red"), ("gold", "gold"), ("plastic", "blue")):
            rgb, _ = _swatch(palette, swatch)
            np.testing.assert_allclose(materials[material]["base_color"][:3], rgb, rtol=0,
                                       atol=TOLERANCE)
            assert materials[material]["swatch"] == swatch
        F0, tint = _swatch(palette, "gold")
        np.testing.assert_allclose(materials["gold"]["specular_tint"][:3], tint, atol=TOLERANCE)
        assert materials["gold"]["metallic"] == 1.0 and materials["red"]["metallic"] == 0.0
        assert materials["other"]["base_color"][:3] == pytest.approx([0.8] * 3)  # untouched
        expected = light_colors(list(ILLUMINANTS), illuminant, "sharp")
        lights = state["lights"]
        np.testing.assert_allclose(lights["key"]["color"], expected[0], atol=TOLERANCE)
        np.testing.assert_allclose(lights["fill"]["color"], expected[1], atol=TOLERANCE)
        assert lights["plain"]["color"] == [1.0, 1.0, 1.0]  # no spectrum: left alone
        assert {light["energy"] for light in lights.values()} == {123.0}
        assert state["dominant"] == illuminant
    assert states["A again"] == states["A"]  # switching round-trips exactly
    display = states["A"]["display"]
    assert states["A"]["view"] == [ocio.Config.CreateFromFile(str(config)).getDefaultView(display),
                                   "None"]
    assert states["FL2"]["materials"]["red"] != states["A"]["materials"]["red"]
    panels = result["panels"]
    sidebar = [entry[1] for entry in panels["sidebar"] if entry[0] == "label"]
    assert sidebar[0].startswith("Config: sharprgb") and "Linear Sharp RGB" in sidebar[0]
    switches = [e for e in panels["sidebar"] if e[:2] == ["operator", "sharprgb.switch_illuminant"]]
    assert [(e[2], e[3]) for e in switches] == [("A", True), ("FL2", False)]
    assert ["label", "Swatch: red"] in panels["material"]
    assert ["label", "Spectrum: FL2"] in panels["light"]
    assert panels["swatch search"] == ["gold"] and panels["spectrum search"] == ["A", "FL2"]
    preview = result["preview"]
    assert preview["colorspace"] == "Linear Sharp RGB"
    expected_row = [_swatch(palettes["A"], s)[0] for s in ("gold", "blue", "red")]
    np.testing.assert_allclose(preview["row"], expected_row, atol=TOLERANCE)


@pytest.mark.parametrize("version", WORKING_SPACE_VERSIONS)
def test_rec709_file_detected_and_converted(version, extension_zip, palette_dir, palettes,
                                            tmp_path):
    result = _blender(version, "addon_rec709.py", extension_zip, palette_dir,
                      tmp_path / "rec709.blend", tmp_path=tmp_path)
    steps = result["steps"]
    assert steps["opened"].startswith("Linear Rec.709")
    assert all(step["error"] is None for step in steps.values() if isinstance(step, dict))
    assert 'sharprgb: warning: this file works in "Linear Rec.709' in result["_log"]
    assert "Warning: this file works in" in result["_log"]  # check_config's report
    sharp, rec709 = palettes["A"], palettes["A"].recompute("srgb")
    to_rec709 = get_space("srgb").matrix_from_XYZ_D65 @ np.linalg.inv(
        get_space("sharp").matrix_from_XYZ_D65)
    lamps = light_colors(list(ILLUMINANTS), "A", "sharp") @ to_rec709.T
    for state, palette, lamp_colors in ((result["rec709"], rec709, lamps),
                                        (result["converted_file"], sharp, lamps @ np.linalg.inv(
                                            to_rec709).T),
                                        (result["sharp"], sharp, None)):
        for name in ("red", "gold"):
            rgb, tint = _swatch(palette, name)
            np.testing.assert_allclose(state["materials"][name]["base_color"][:3], rgb,
                                       atol=TOLERANCE)
        np.testing.assert_allclose(state["materials"]["gold"]["specular_tint"][:3], tint,
                                   atol=TOLERANCE)
        if lamp_colors is not None:
            np.testing.assert_allclose(state["lights"]["key"]["color"], lamp_colors[0],
                                       atol=TOLERANCE)
            np.testing.assert_allclose(state["lights"]["fill"]["color"], lamp_colors[1],
                                       atol=TOLERANCE)
    assert result["converted_file"]["working_space"] == "Linear Sharp RGB"
    cyan = _swatch(rec709, "cyan")[0]
    assert cyan[0] < 0 and result["rec709"]["materials"]["cyan"]["base_color"][0] == 0.0
    np.testing.assert_allclose(result["rec709"]["materials"]["cyan"]["base_color"][1:3],
                               cyan[1:], atol=TOLERANCE)
    assert "stores their negative components as 0: cyan" in result["_log"]
    # gold prefiltered for A has F0 red above 1 in Rec.709, which Cycles clamps: warned
    assert _swatch(rec709, "gold")[0][0] > 1
    assert "metal base colors above 1, which Cycles clamps to 1" in result["_log"]
    assert "Linear Sharp RGB): gold" in result["_log"]
    for state in (result["converted_file"], result["sharp"]):  # in Sharp RGB it fits again
        np.testing.assert_allclose(state["materials"]["cyan"]["base_color"][:3],
                                   _swatch(sharp, "cyan")[0], atol=TOLERANCE)
    # Blender's own conversion alone rounds to 5 decimals and converts the F82 tint as a color.
    blender = result["blender_converted"]["materials"]["gold"]
    assert np.abs(np.subtract(blender["base_color"][:3], _swatch(sharp, "gold")[0])).max() < 1e-4
    assert np.abs(np.subtract(blender["specular_tint"][:3], _swatch(sharp, "gold")[1])).max() > 1e-4


@pytest.mark.parametrize("version", VERSIONS)
def test_bad_input_changes_nothing(version, extension_zip, palette_dir, tmp_path):
    document = json.loads((palette_dir / "A_sharp.json").read_text())
    newer = tmp_path / "newer.json"
    newer.write_text(json.dumps({**document, "schema_version": 99}))
    no_lights = tmp_path / "no_lights.json"
    no_lights.write_text(json.dumps({k: v for k, v in document.items() if k != "lights"}))
    not_json = tmp_path / "broken.json"
    not_json.write_text("{")
    result = _blender(version, "addon_bad_input.py", extension_zip, palette_dir, newer, no_lights,
                      not_json, tmp_path=tmp_path)
    assert all(step["error"] is None for step in result["setup"])
    expected = {
        "newer.json": "newer.json: schema_version: 99 is not one this add-on reads",
        "no_lights.json": "no_lights.json: lights: missing",
        "broken.json": "broken.json: line 1: not JSON",
        "unknown swatch": 'no swatch "no such swatch" in the palette for A',
        "unknown illuminant": 'no palette loaded for illuminant "D50" (loaded: A, FL2)',
        "material asks for a missing swatch": 'material "other" asks for swatch "not in the pal',
        "lamp without a color": 'lamp "key" is D65, but the palette for dominant A',
        "switch with a lamp without a color": "make the palettes with --secondary D65",
    }
    assert set(result["cases"]) == set(expected)
    for label, message in expected.items():
        outcome = result["cases"][label]
        assert outcome["result"] is None and outcome["error"].startswith("Error: "), label
        assert message in outcome["error"], (label, outcome["error"])
        assert outcome["unchanged"], label


@pytest.mark.parametrize("version", VERSIONS)
def test_without_the_config_operators_refuse_and_exit_non_zero(version, extension_zip,
                                                               palette_dir, tmp_path):
    """Blender started without $OCIO: every operator says how to start it; the script fails."""
    user = tmp_path / "user"
    user.mkdir()
    environment = {k: v for k, v in os.environ.items()
                   if k not in ("OCIO", "BLENDER_OCIO")}
    environment["BLENDER_USER_RESOURCES"] = str(user)
    run = subprocess.run([str(bpy_python(version)), str(SCRIPTS / "addon_no_config.py"),
                          str(extension_zip), str(palette_dir)], capture_output=True, text=True,
                         timeout=300, env=environment)
    assert run.returncode != 0
    result = json.loads([line for line in run.stdout.splitlines() if line.startswith("{")][-1])
    assert result["load"]["error"] is None and result["unchanged"]
    for name, outcome in result["results"].items():
        assert outcome["result"] is None, name
        assert "no $OCIO set" in outcome["error"] and 'OCIO="' in outcome["error"], name
        assert "/sharprgb/config/config.ocio\" blender" in outcome["error"], name
    assert "RuntimeError" in run.stderr and "no $OCIO set" in run.stderr



def _layer_pixels(path: Path, layer: str = "Composite.Combined") -> np.ndarray:
    import OpenImageIO as oiio

    image = oiio.ImageBuf(str(path))
    names = image.spec().channelnames
    channels = [names.index(f"{layer}.{c}") for c in "RGB"]
    return image.get_pixels(oiio.FLOAT)[..., channels]


@pytest.mark.parametrize("version", VERSIONS)
def test_light_groups_render_each_lamp_with_its_own_prefiltered_materials(
        version, extension_zip, palette_dir, palettes, tmp_path):
    """Issue 15's light groups in a .blend: one view layer per lamp spectrum, the materials
    switched per layer, the compositor's sum = Σ_L (material prefiltered for L) ⊙ (light of
    L's lamps), the lamps colored for the dominant illuminant."""
    out = tmp_path / "out"
    out.mkdir()
    result = _blender(version, "addon_light_groups.py", extension_zip, palette_dir, out,
                      tmp_path=tmp_path)
    assert all(step["error"] is None for step in result["steps"].values()), result["steps"]
    layers = result["layers"]
    assert layers["ViewLayer"]["use"] is False and result["disabled"] == "ViewLayer"
    assert sorted(layers) == ["ViewLayer", "sharprgb A", "sharprgb FL2"]  # no duplicates
    for illuminant in ILLUMINANTS:
        layer = layers[f"sharprgb {illuminant}"]
        assert layer["use"] and layer["groups"] == [f"sharprgb_{illuminant}"]
        red, _ = _swatch(palettes[illuminant], "red")
        gold, tint = _swatch(palettes[illuminant], "gold")
        np.testing.assert_allclose(layer["values"]["sharprgb_red"], red, atol=TOLERANCE)
        np.testing.assert_allclose(layer["values"]["sharprgb_gold"], gold, atol=TOLERANCE)
        np.testing.assert_allclose(layer["values"]["sharprgb_gold_tint"], tint, atol=TOLERANCE)
    assert result["lightgroups"] == {"key": "sharprgb_A", "fill": "sharprgb_FL2"}
    expected = light_colors(list(ILLUMINANTS), "A", "sharp")  # dominant A: key white
    np.testing.assert_allclose(result["lights"]["key"], expected[0], atol=TOLERANCE)
    np.testing.assert_allclose(result["lights"]["fill"], expected[1], atol=TOLERANCE)
    assert result["links"]["red"] == [["sharprgb_red", "Base Color"]]
    assert result["links"]["gold"] == [["sharprgb_gold", "Base Color"],
                                       ["sharprgb_gold_tint", "Specular Tint"]]
    # The red plane (left half, a pure Lambertian): the compositor's sum against each group
    # alone with white materials times the palette of its illuminant.  Both renders trace
    # the same samples, so they agree to float rounding (measured 1.7e-8).
    composite = _layer_pixels(out / "layers.exr")[:, 1:7]
    total = sum(_swatch(palettes[i], "red")[0] * _layer_pixels(out / f"white-{i}.exr")[:, 1:7]
                for i in ILLUMINANTS)
    assert composite.min() > 1e-3
    np.testing.assert_allclose(composite, total, rtol=1e-5, atol=1e-7)
    # and it is not what one palette would give (the groups matter)
    one = _swatch(palettes["A"], "red")[0] * sum(
        _layer_pixels(out / f"white-{i}.exr")[:, 1:7] for i in ILLUMINANTS)
    assert np.abs(one - composite).max() > 1e-3


# --- metals as a Physical Conductor (issue 15, colored specular) ------------------------------

def test_palette_carries_a_conductor_fit_that_follows_the_prefiltered_fresnel(palettes):
    """The palette's n, k for gold against the metal's spectral Fresnel curve prefiltered per
    angle, computed here independently (Prefilter.apply of Metal.reflectance at each angle)."""
    from sharprgb.metals import fresnel_conductor, get_metal
    from sharprgb.prefilter import Prefilter

    palette = palettes["A"]
    index = palette.names.index("gold")
    ior, extinction = palette.conductor_ior[index], palette.conductor_extinction[index]
    material = palette.materials.materials[index]
    prefilter = Prefilter.build(material.wavelengths, "A", "sharp", palette.display_white,
                                palette.cat, palette.observer)
    cos = np.linspace(0.0, 1.0, 31)
    target = prefilter.apply(get_metal("gold").reflectance(material.wavelengths, cos))
    curve = fresnel_conductor(ior, extinction, cos[:, None])
    weights = cos[:, None]
    rms = np.sqrt(np.sum(weights * (curve - target) ** 2, axis=0) / np.sum(weights))
    # Measured 3e-4-5e-4 per channel in Sharp under A; Schlick on F0 is 1.3e-3-8e-3.
    assert rms.max() < 2e-3
    np.testing.assert_allclose(curve[-1], palette.rgb[index], atol=3e-3)
    assert np.all(np.isnan(palette.conductor_ior[palette.names.index("red")]))
    reader = _plain_module("palette_file")
    document = json.loads(json.dumps(palette_document(palette)))
    swatch = reader.Palette(document, "A.json").swatches["gold"]
    np.testing.assert_array_equal(swatch["conductor"]["ior"], ior)
    np.testing.assert_array_equal(swatch["conductor"]["extinction"], extinction)
    assert reader.Palette(document, "A.json").swatches["red"]["conductor"] is None
    gold = next(m for m in document["materials"] if m["name"] == "gold")
    for value, message in (({"ior": [1, 1]}, "conductor.ior: must be three finite numbers"),
                           ({"ior": [1, 1, 1], "extinction": [1, -1, 1]},
                            "conductor.extinction: must be three numbers of at least 0"),
                           ({"ior": [0, 1, 1], "extinction": [1, 1, 1]},
                            "conductor.ior: must be three positive numbers")):
        gold["conductor"] = value
        with pytest.raises(reader.PaletteError, match=message.replace("[", r"\[")):
            reader.Palette(document, "A.json")


@pytest.mark.parametrize("version", VERSIONS)
def test_physical_conductor_built_switched_and_undone(version, extension_zip, palette_dir,
                                                      palettes, tmp_path):
    other_space = tmp_path / "A_srgb.json"  # Linear Rec.709; the working space is Sharp
    rec709 = palettes["A"].recompute("srgb")
    write_json(rec709, other_space)
    result = _blender(version, "addon_conductor.py", extension_zip, palette_dir, other_space,
                      tmp_path=tmp_path)
    steps, states = result["steps"], result["states"]
    for name in ("load", "apply_physical", "switch_FL2", "apply_f82", "apply_chosen",
                 "load_other_space", "apply_other_space"):
        assert steps[name]["error"] is None, steps
    _check_metal_model_choice(version, result, palettes)
    # The other-space palette: F0 and tint converted into Sharp, the metal left F82, warned.
    other = states["other space A"]
    assert other["surface_from"] == "ShaderNodeBsdfPrincipled"
    to_sharp = get_space("sharp").matrix_from_XYZ_D65 @ np.linalg.inv(
        get_space("srgb").matrix_from_XYZ_D65)
    np.testing.assert_allclose(other["principled"]["base_color"][:3],
                               to_sharp @ _swatch(rec709, "gold")[0], atol=TOLERANCE)
    reason = ("the palette's space is not the working space; n and k do not convert"
              if result["has_metallic_node"] else "this Blender has no Metallic BSDF node")
    assert f"metals built with the F82 tint, not as a Physical Conductor: gold ({reason}" in \
        result["_log"]
    assert "SCHLICK" in steps["bad_model"]["error"] and states["after bad"] == states["f82 A"]
    for label in ("physical A", "physical FL2", "f82 A"):  # Principled kept in every case
        illuminant = "FL2" if "FL2" in label else "A"
        F0, tint = _swatch(palettes[illuminant], "gold")
        principled = states[label]["principled"]
        np.testing.assert_allclose(principled["base_color"][:3], F0, atol=TOLERANCE)
        np.testing.assert_allclose(principled["specular_tint"][:3], tint, atol=TOLERANCE)
    f82 = states["f82 A"]
    assert f82["surface_from"] == "ShaderNodeBsdfPrincipled" and f82["scene_model"] == "F82"
    if not result["has_metallic_node"]:  # 4.2: no Metallic BSDF, metals stay F82
        assert int(version.split(".")[0]) == 4 and int(version.split(".")[1]) < 3
        for label in ("physical A", "physical FL2"):
            assert states[label]["conductor"] is None
            assert states[label]["surface_from"] == "ShaderNodeBsdfPrincipled"
        return
    for label, illuminant in (("physical A", "A"), ("physical FL2", "FL2")):
        state = states[label]
        palette = palettes[illuminant]
        index = palette.names.index("gold")
        assert state["surface_from"] == "ShaderNodeBsdfMetallic"
        assert state["scene_model"] == "PHYSICAL_CONDUCTOR"  # the switch kept the model
        conductor = state["conductor"]
        assert conductor["fresnel_type"] == "PHYSICAL_CONDUCTOR"
        np.testing.assert_allclose(conductor["ior"], palette.conductor_ior[index], rtol=1e-6)
        np.testing.assert_allclose(conductor["extinction"], palette.conductor_extinction[index],
                                   rtol=1e-6)
        assert conductor["roughness"] == pytest.approx(0.25)  # taken from the Principled BSDF
    assert states["physical A"]["conductor"] != states["physical FL2"]["conductor"]
    assert states["chosen A"] == states["physical A"]  # the sidebar's choice, applied


def _check_metal_model_choice(version, result, palettes) -> None:
    """The sidebar's metal-model enum: one store with scene["sharprgb_metal_model"], default
    F82, Physical Conductor greyed with the reason where Blender has no Metallic BSDF."""
    chosen = result["chosen"]
    assert chosen == {"property": "PHYSICAL_CONDUCTOR", "enum": "PHYSICAL_CONDUCTOR",
                      "after_property": "F82"}
    available = result["has_metallic_node"]
    for label, selected in (("f82", "F82"), ("physical", "PHYSICAL_CONDUCTOR")):
        shown = result["panels"][label]
        choices = [entry[2:] for entry in shown if entry[:2] == ["prop_enum", "metal_model"]]
        assert choices == [["F82", True, selected == "F82"],
                           ["PHYSICAL_CONDUCTOR", available, selected != "F82"]], (version, shown)
        reason = ["label", "Physical Conductor needs Blender 4.3+ (Metallic BSDF): metals use "
                  "the F82 tint"]
        assert (reason in shown) is not available
    if not available:  # the sidebar's choice on 4.2 still builds F82 (with the warning)
        assert result["states"]["chosen A"]["surface_from"] == "ShaderNodeBsdfPrincipled"
        F0, _ = _swatch(palettes["A"], "gold")
        np.testing.assert_allclose(result["states"]["chosen A"]["principled"]["base_color"][:3],
                                   F0, atol=TOLERANCE)


@pytest.mark.parametrize("version", VERSIONS)
def test_light_groups_switch_the_physical_conductor_per_layer(version, extension_zip,
                                                              palette_dir, palettes, tmp_path):
    """With metals as a Physical Conductor, each group's view layer holds the IOR and
    Extinction fitted for its own spectrum (4.2: the F82 fallback, switched as before); each
    group's pass equals the render with that illuminant's palette applied directly."""
    out = tmp_path / "out"
    out.mkdir()
    unfitted = tmp_path / "unfitted"  # gold's FL2 palette without its n, k fit
    unfitted.mkdir()
    for name in ILLUMINANTS:
        document = json.loads((palette_dir / f"{name}_sharp.json").read_text())
        if name == "FL2":
            for entry in document["materials"]:
                if entry["name"] == "gold":
                    entry["conductor"] = None
                    for group in entry.get("groups", {}).values():  # its light-group values
                        group["conductor"] = None
        (unfitted / f"{name}_sharp.json").write_text(json.dumps(document))
    result = _blender(version, "addon_conductor_light_groups.py", extension_zip, palette_dir,
                      out, unfitted, tmp_path=tmp_path)
    steps = dict(result["steps"])
    refused = steps.pop("groups_unfitted")
    assert all(step["error"] is None for step in steps.values()), steps
    conductor = result["has_metallic_node"]
    if conductor:  # a conductor it cannot switch for FL2: refused, the layers unchanged
        assert 'material "gold" is a Physical Conductor, but the palette for FL2' in \
            refused["error"] and "has no ior/extinction fit" in refused["error"]
        assert result["unfitted_unchanged"]
    else:  # 4.2: gold is F82 anyway, nothing to refuse
        assert refused["error"] is None
    assert result["metal_model"] == "PHYSICAL_CONDUCTOR"
    principled = "ShaderNodeBsdfPrincipled"
    expected_links = [["sharprgb_gold", "Base Color", principled],
                      ["sharprgb_gold_tint", "Specular Tint", principled]]
    if conductor:
        expected_links += [["sharprgb_gold_extinction", "Extinction", "ShaderNodeBsdfMetallic"],
                           ["sharprgb_gold_ior", "IOR", "ShaderNodeBsdfMetallic"]]
    assert result["links"]["gold"] == sorted(expected_links)
    assert result["links"]["red"] == [["sharprgb_red", "Base Color", principled]]
    assert result["surface"] == ("ShaderNodeBsdfMetallic" if conductor else principled)
    if not conductor:
        assert "metals built with the F82 tint, not as a Physical Conductor: gold" in \
            result["_log"]
    for illuminant in ILLUMINANTS:
        values = result["layers"][f"sharprgb {illuminant}"]["values"]
        palette = palettes[illuminant]
        index = palette.names.index("gold")
        np.testing.assert_allclose(values["sharprgb_gold"], palette.rgb[index], atol=TOLERANCE)
        if conductor:
            np.testing.assert_allclose(values["sharprgb_gold_ior"],
                                       palette.conductor_ior[index], rtol=1e-6)
            np.testing.assert_allclose(values["sharprgb_gold_extinction"],
                                       palette.conductor_extinction[index], rtol=1e-6)
        else:
            assert "sharprgb_gold_ior" not in values
    # The gold plane (right half): group L alone against the same layer rendered with L's
    # palette applied directly (socket values, no attributes).  Same groups, same samples:
    # float rounding apart (measured: equal).
    for illuminant, other in (("A", "FL2"), ("FL2", "A")):
        mine = _layer_pixels(out / f"groups-{illuminant}.exr")[:, 9:15]
        direct = _layer_pixels(out / f"{illuminant}-{illuminant}.exr")[:, 9:15]
        assert mine.max() > 1e-2
        np.testing.assert_allclose(mine, direct, rtol=1e-5, atol=1e-7)
        # and it is not what the other spectrum's fit gives (the switch matters)
        wrong = _layer_pixels(out / f"{other}-{illuminant}.exr")[:, 9:15]
        assert np.abs(wrong - mine).max() > 1e-2 * mine.max()


# --- sharprgb validate --backend cycles --metal-model ----------------------------------------

def test_validate_metal_model_flag(tmp_path, capsys, monkeypatch):
    """--metal-model reaches CyclesSettings; refused in one line (exit 2, nothing written) with
    another backend or a Blender without the Metallic BSDF."""
    from sharprgb.cli import main
    from sharprgb.errors import SharpRGBError
    from sharprgb.render.cycles import backend as cycles

    out = tmp_path / "out"
    base = ["validate", "--resolution", "8", "--quiet", "--out", str(out)]
    refusals = {
        ("--backend", "pyrender", "--metal-model", "f82"):
            "--metal-model applies to --backend cycles only",
        ("--backend", "mitsuba", "--metal-model", "physical-conductor"):
            "--metal-model applies to --backend cycles only",
    }
    if "4.2.23" in VERSIONS:
        refusals[("--backend", "cycles", "--blender-version", "4.2.23", "--metal-model",
                  "physical-conductor")] = ("--metal-model physical-conductor: Blender 4.2.23 has "
                                            "no Metallic BSDF (4.3 and later)")
    for options, message in refusals.items():
        assert main([*base, *options]) == 2, options
        error = capsys.readouterr().err
        assert error.count("\n") == 1 and message in error, (options, error)
    with pytest.raises(SystemExit) as exit_info:  # argparse: not a choice
        main([*base, "--backend", "cycles", "--metal-model", "schlick"])
    assert exit_info.value.code == 2 and "invalid choice: 'schlick'" in capsys.readouterr().err
    assert not out.exists()

    def stub(settings, *args):  # stands in for Blender: say what it was asked to build
        raise SharpRGBError(f"stub backend: metal model {settings.metal_model}")

    monkeypatch.setattr(cycles, "CyclesBackend", stub)
    monkeypatch.setattr("sharprgb.commands.blender.package_extension",
                        lambda path, config: path)  # the zip is the stub's to ignore
    newest = VERSIONS[-1]
    for flag, model in ((None, "F82"), ("physical-conductor", "PHYSICAL_CONDUCTOR")):
        options = ["--backend", "cycles", "--blender-version", newest]
        if flag:
            options += ["--metal-model", flag]
        assert main([*base, *options]) == 2
        assert f"stub backend: metal model {model}" in capsys.readouterr().err
