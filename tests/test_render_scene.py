"""The scene format: the shipped ward2002 scene, and clear errors for every mistake in a file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh

from sharprgb.errors import InputError, SharpRGBError, UnknownNameError
from sharprgb.render.scene import BOX_FACES, load_scene, scene_names, winding_number

WARD = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"


def variant(tmp_path: Path, old: str, new: str, name: str = "scene.toml") -> Path:
    """ward2002.toml with one piece of text replaced (which must be there)."""
    text = WARD.read_text()
    assert old in text, old
    path = tmp_path / name
    path.write_text(text.replace(old, new, 1))
    return path


def test_ward2002_is_the_papers_scene():
    scene = load_scene("ward2002")
    assert "ward2002" in scene_names()
    materials = {s.name: s.material for s in scene.surfaces}
    # The paper's assignment: neutral 8 ceiling, floor, far wall; red left; blue right;
    # blue flower near wall; green plastic and gold spheres.
    assert materials == {
        "room.left": "red", "room.right": "blue", "room.floor": "neutral8",
        "room.ceiling": "neutral8", "room.back": "neutral8", "room.front": "blue_flower",
        "plastic sphere": "green_plastic", "gold sphere": "gold",
    }
    assert scene.materials["green_plastic"].specular == 0.05
    assert "neutral 8 (.23 D)" in scene.materials["neutral8"].source
    assert scene.materials["gold"].metal.name == "gold"
    lights = {light.name: light for light in scene.lights}
    assert lights["tungsten"].illuminant.name == "A"
    assert lights["fluorescent"].illuminant.name == "FL2"
    assert lights["tungsten"].lumens == lights["fluorescent"].lumens
    assert [(x.name, x.lights) for x in scene.lightings] == [
        ("fluorescent", ("fluorescent",)), ("tungsten", ("tungsten",)),
        ("both", ("tungsten", "fluorescent")),
    ]


def test_room_faces_point_inward_and_cover_the_box():
    scene = load_scene("ward2002")
    room = scene.objects[0]
    centre = np.array([0.0, 1.5, 0.0])
    assert [s.name.split(".")[1] for s in room.surfaces] == list(BOX_FACES)
    for surface in room.surfaces:
        v = surface.vertices
        for a, b, c in surface.faces:
            normal = np.cross(v[b] - v[a], v[c] - v[a])
            assert np.dot(normal, centre - v[a]) > 0, surface.name
    # Six quads of a closed box: the winding number is -1 inside (inward), 0 outside.
    vertices = np.concatenate([s.vertices for s in room.surfaces])
    faces = np.concatenate([s.faces + 4 * i for i, s in enumerate(room.surfaces)])
    assert winding_number(centre, vertices, faces) == pytest.approx(-1, abs=1e-12)
    assert winding_number(np.array([5.0, 1, 0]), vertices, faces) == pytest.approx(0, abs=1e-12)


def test_sphere_is_on_its_radius_with_radial_normals():
    scene = load_scene("ward2002")
    sphere = scene.objects[1].surfaces[0]
    centre = np.array([-0.65, 0.45, -0.45])
    radii = np.linalg.norm(sphere.vertices - centre, axis=1)
    np.testing.assert_allclose(radii, 0.45, rtol=1e-14)
    np.testing.assert_allclose(sphere.normals, (sphere.vertices - centre) / 0.45, atol=1e-14)
    assert len(sphere.faces) == 20 * 4**5


def test_winding_number_of_a_sphere():
    s = trimesh.creation.icosphere(subdivisions=2)
    v, f = np.asarray(s.vertices), np.asarray(s.faces)
    assert winding_number(np.array([0.1, 0.2, 0.0]), v, f) == pytest.approx(1, abs=1e-12)
    assert winding_number(np.array([2.0, 0, 0]), v, f) == pytest.approx(0, abs=1e-12)
    assert winding_number(np.zeros(3), v, f[:, ::-1]) == pytest.approx(-1, abs=1e-12)


@pytest.mark.parametrize(
    "old, new, message, field",
    [
        ('material = "green_plastic"', 'material = "gren_plastic"',
         'unknown material "gren_plastic"; closest: green_plastic',
         "objects[1] (plastic sphere).material"),
        ('sample = "red" }', 'sample = "redd" }', 'no sample "redd"',
         "materials.red.reflectance.sample"),
        ('reflectance = { dataset = "colorchecker", sample = "blue" }',
         'reflectance = { file = "missing.csv", sample = "blue" }', "spectrum file not found",
         "materials.blue.reflectance.file"),
        ('spectrum = "FL2"', 'spectrum = "lamps/cwf.csv"', "spectrum file not found",
         "lights[1] (fluorescent).spectrum"),
        ('spectrum = "FL2"', 'spectrum = "FL22"', 'unknown illuminant "FL22"',
         "lights[1] (fluorescent).spectrum"),
        ("lumens = 1000.0\n\n[[lights]]", "lumens = 0.0\n\n[[lights]]",
         "positive luminous power, got 0 lm", "lights[0] (tungsten).lumens"),
        ("position = [0.0, 1.5, 1.45]", "position = [0.65, 0.45, -0.45]",
         'the camera at [0.65, 0.45, -0.45] is inside sphere "gold sphere"', "camera.position"),
        ("position = [0.0, 1.5, 1.45]", "position = [0.0, 1.5, 4.0]",
         'is outside box "room"', "camera.position"),
        ("position = [-0.9, 2.4, 0.5]", "position = [-0.65, 0.45, -0.45]",
         'light "tungsten" at [-0.65, 0.45, -0.45] is inside sphere "plastic sphere"',
         "lights[0] (tungsten).position"),
        ('type = "conductor"', 'type = "metal"', "type must be one of", "materials.gold.type"),
        ('metal = "gold"', 'metal = "unobtainium"', 'unknown metal "unobtainium"',
         "materials.gold.metal"),
        ("radius = 0.45", "radius = -0.45", "must be greater than 0",
         "objects[1] (plastic sphere).radius"),
        ("fov = 70.0", "fov = 70.0\nzoom = 2", 'unknown key "zoom"', "camera.zoom"),
        ('lights = ["fluorescent"]', 'lights = ["flourescent"]',
         'unknown light "flourescent"; closest: fluorescent', "lightings[0].lights"),
        ('faces = { left = "red"', 'faces = { lft = "red"', 'unknown key "lft"',
         "objects[0] (room).faces.lft"),
    ],
)
def test_scene_mistakes_name_file_and_field(tmp_path, old, new, message, field):
    path = variant(tmp_path, old, new)
    with pytest.raises(InputError) as error:
        load_scene(path)
    assert message in error.value.message
    assert error.value.field == field
    assert error.value.path == str(path)


def test_toml_syntax_error_gives_the_line(tmp_path):
    path = variant(tmp_path, "fov = 70.0", "fov = = 70.0")
    with pytest.raises(InputError) as error:
        load_scene(path)
    assert "not valid TOML" in error.value.message
    text = path.read_text().splitlines()
    assert "fov = = 70.0" in text[error.value.line - 1]


def test_unknown_scene_name_and_missing_file():
    with pytest.raises(UnknownNameError) as error:
        load_scene("ward2020")
    assert "ward2002" in error.value.closest
    with pytest.raises(SharpRGBError, match="scene file not found"):
        load_scene("no/such/scene.toml")


def test_files_relative_to_the_scene(tmp_path):
    # A reflectance CSV and an OBJ mesh next to the scene file, referred to by relative paths.
    (tmp_path / "patch.csv").write_text(
        "wavelength,grey\n" + "".join(f"{w},0.4\n" for w in range(380, 781, 10))
    )
    box = trimesh.creation.box(extents=[0.4, 0.4, 0.4])
    box.apply_translation([0.0, 0.2, -0.8])
    box.export(tmp_path / "block.obj")
    path = variant(
        tmp_path,
        'reflectance = { dataset = "colorchecker", sample = "blue flower" }',
        'reflectance = { file = "patch.csv", sample = "grey" }',
    )
    text = path.read_text() + (
        '\n[[objects]]\nname = "block"\nshape = "mesh"\nfile = "block.obj"\n'
        'material = "neutral8"\n'
    )
    path.write_text(text)
    scene = load_scene(path)
    np.testing.assert_allclose(scene.materials["blue_flower"].reflectance, 0.4)
    block = scene.objects[-1]
    assert block.closed and len(block.surfaces[0].faces) == 12
    # The camera inside the mesh is caught like inside a sphere.
    path.write_text(text.replace("position = [0.0, 1.5, 1.45]", "position = [0.0, 0.2, -0.8]"))
    with pytest.raises(InputError, match='inside mesh "block"'):
        load_scene(path)


def test_horizontal_field_of_view(tmp_path):
    import math

    from sharprgb.render.geometry import camera_rays

    path = variant(tmp_path, "fov = 70.0\naspect = 1.0", 'fov = 70.0\nfov_axis = "x"\naspect = 2.0')
    scene = load_scene(path)
    assert scene.camera.fov_axis == "x"
    expected = 2 * math.degrees(math.atan(math.tan(math.radians(35.0)) / 2.0))
    assert scene.camera.fov_y == pytest.approx(expected, rel=1e-12)
    # The outermost pixel-centre rays of a row span the horizontal field of view.
    _, directions = camera_rays(scene, 200, 100)
    row = directions[50 * 200: 51 * 200]
    angle = math.degrees(math.acos(np.clip(row[0] @ row[-1], -1, 1)))
    half_pixel = 2 * math.degrees(math.atan(math.tan(math.radians(35.0)) / 200))
    assert angle == pytest.approx(70.0 - half_pixel, abs=0.5)


AREA = '''[[lights]]
name = "tungsten"
spectrum = "A"
position = [-0.9, 2.4, 0.5]
lumens = 1000.0'''


@pytest.mark.parametrize(("new", "message", "field"), [
    (AREA.replace('spectrum = "A"', 'shape = "disk"\nspectrum = "A"'), "shape must be",
     "lights[0] (tungsten).shape"),
    (AREA.replace('lumens', 'shape = "rectangle"\nnormal = [0.0, -1.0, 0.0]\nlumens'),
     "expected 2 finite numbers", "lights[0] (tungsten).size"),
    (AREA.replace('lumens', 'shape = "rectangle"\nsize = [0.5, -1.0]\nnormal = [0.0, -1.0, 0.0]'
                  '\nlumens'), "must be positive", "lights[0] (tungsten).size"),
    (AREA.replace('lumens', 'shape = "rectangle"\nsize = [0.5, 0.5]\nnormal = [0.0, 0.0, 0.0]'
                  '\nlumens'), "must not be zero", "lights[0] (tungsten).normal"),
    (AREA.replace('lumens', 'size = [0.5, 0.5]\nlumens'), "rectangle", "lights[0] (tungsten).size"),
])
def test_area_light_mistakes(tmp_path, new, message, field):
    with pytest.raises(InputError) as raised:
        load_scene(variant(tmp_path, AREA, new))
    assert message in raised.value.message and raised.value.field == field


def test_area_light_frame_spans_its_rectangle():
    scene = load_scene("ward2002-area")
    light = scene.lights[0]
    frame = light.frame()
    corners = np.array([[-1, -1, 0, 1], [1, -1, 0, 1], [1, 1, 0, 1], [-1, 1, 0, 1]]) @ frame.T
    edges = np.linalg.norm(np.diff(corners[:, :3], axis=0, append=corners[:1, :3]), axis=1)
    np.testing.assert_allclose(edges, 0.5, rtol=1e-12)
    np.testing.assert_allclose(frame[:3, 2], light.normal, atol=1e-15)
    # x × y is the emitting normal (one-sided rectangle).
    np.testing.assert_allclose(np.cross(frame[:3, 0], frame[:3, 1]) / 0.0625, light.normal,
                               atol=1e-12)
    assert light.area == pytest.approx(0.25)


def test_scene_files_that_are_not_utf8_text(tmp_path):
    latin1 = tmp_path / "latin1.toml"
    latin1.write_bytes(WARD.read_bytes().replace(b"# The test scene", b"# Sc\xe8ne de test", 1))
    with pytest.raises(InputError) as raised:
        load_scene(latin1)
    assert "not UTF-8" in raised.value.message and raised.value.line == 1
    garbage = tmp_path / "garbage.toml"
    garbage.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(InputError, match="not a text file"):
        load_scene(garbage)


@pytest.mark.parametrize(("old", "new", "field"), [
    ("aspect = 1.0", "aspect = 1e-7", "camera.aspect"),
    ("aspect = 1.0", "aspect = 1e7", "camera.aspect"),
    ("aspect = 1.0", "aspect = 1.0\nznear = 5000.0", "camera.znear"),
])
def test_absurd_camera_values(tmp_path, old, new, field):
    with pytest.raises(InputError) as raised:
        load_scene(variant(tmp_path, old, new))
    assert raised.value.field == field


def test_validate_refuses_more_pixels_than_the_machine_holds(tmp_path):
    import subprocess
    import sys

    completed = subprocess.run(
        [sys.executable, "-m", "sharprgb", "validate", "--resolution", "8192", "--out",
         str(tmp_path / "out"), "--quiet"], capture_output=True, text=True, timeout=120)
    assert completed.returncode == 2
    lines = completed.stderr.strip().splitlines()
    assert len(lines) == 1 and "8192x8192" in lines[0] and "limited to" in lines[0]
    assert not (tmp_path / "out").exists()
