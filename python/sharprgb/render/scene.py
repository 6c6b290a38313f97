"""Validation scenes as data: a TOML file naming geometry, spectral materials, lights and camera.

Format (every length in metres; y is up; see ``data/scenes/ward2002.toml`` and
``docs/validation.md``)::

    name = "my-scene"
    description = "one sentence"

    [camera]
    position = [0.0, 1.3, 1.9]
    look_at = [0.0, 1.0, -1.0]
    up = [0.0, 1.0, 0.0]          # optional
    fov = 60.0                    # field of view in degrees, vertical by default
    fov_axis = "y"                # optional: "x" for a horizontal field of view
    aspect = 1.0                  # width / height (optional)

    [materials.wall]              # Lambertian
    type = "diffuse"
    reflectance = { dataset = "colorchecker", sample = "neutral 8 (.23 D)" }
    # or { file = "patches.csv", sample = "A1" }, or { constant = 0.18 }

    [materials.shiny]             # Lambertian base under a clear coat (dielectric Fresnel)
    type = "plastic"
    reflectance = { dataset = "colorchecker", sample = "green" }
    specular = 0.05               # the coat's reflectance at normal incidence

    [materials.gold]              # polished metal, Fresnel from its complex index n + ik
    type = "conductor"
    metal = "gold"                # or { file = "Au.csv" } with wavelength_nm,n,k columns

    [[objects]]
    name = "room"
    shape = "box"                 # box | sphere | quad | mesh
    min = [-2.0, 0.0, -2.0]
    max = [2.0, 3.0, 2.0]
    inward = true                 # faces point inside: a room
    material = "wall"
    faces = { left = "red" }      # per face: left right floor ceiling back front

    [[lights]]                    # an isotropic point light
    name = "lamp"
    spectrum = "A"                # any illuminant name, CCT or spectrum file
    position = [0.0, 2.5, 0.0]
    lumens = 1000.0

    [[lights]]                    # a one-sided Lambertian rectangle (path-traced backends)
    name = "panel"
    shape = "rectangle"
    spectrum = "FL2"
    position = [0.0, 2.99, 0.0]   # its centre
    size = [0.6, 0.6]             # width and height in metres
    normal = [0.0, -1.0, 0.0]     # the side it emits from
    up = [0.0, 0.0, -1.0]         # optional: where its height runs
    lumens = 1000.0

    [[lightings]]                 # optional: the lighting conditions to compare
    name = "lamp"
    lights = ["lamp"]

Relative file paths are relative to the scene file.  Loading checks every reference and
raises :class:`~sharprgb.errors.InputError` naming the file and field of a mistake.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import numpy as np

from sharprgb.errors import InputError, SharpRGBError, UnknownNameError, closest_names
from sharprgb.illuminants import get_illuminant
from sharprgb.metals import get_metal, read_nk_csv
from sharprgb.render.scene_fields import check_keys, number, resolve, vector
from sharprgb.render.scene_model import (
    BOX_FACES,
    MATERIAL_TYPES,
    Camera,
    Light,
    Lighting,
    Material,
    Scene,
    SceneObject,
    Surface,
)
from sharprgb.render.scene_shapes import build_object, check_placement, winding_number

try:  # Python 3.11+
    import tomllib
except ModuleNotFoundError:  # pragma: no cover - Python 3.10 with the tomli backport
    try:
        import tomli as tomllib
    except ModuleNotFoundError:
        tomllib = None

__all__ = [
    "Camera",
    "Material",
    "Surface",
    "SceneObject",
    "Light",
    "Lighting",
    "Scene",
    "load_scene",
    "scene_names",
    "winding_number",
    "MATERIAL_TYPES",
    "BOX_FACES",
]

def scene_names() -> list[str]:
    """Names of the scenes shipped in ``sharprgb/data/scenes``.

    Examples
    --------
    >>> "ward2002" in scene_names()
    True
    """
    folder = resources.files("sharprgb") / "data" / "scenes"
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def _reflectance(spec, path: Path, where: str) -> tuple[np.ndarray, np.ndarray, str]:
    from sharprgb.datasets import load_materials

    if not isinstance(spec, dict):
        raise InputError(
            path, "expected a table such as { dataset = \"colorchecker\", sample = \"red\" }",
            field=where,
        )
    if "constant" in spec:
        check_keys(spec, ("constant",), path, where)
        value = number(spec["constant"], path, f"{where}.constant", low=0.0)
        if value > 1:
            raise InputError(path, f"a reflectance must lie in [0, 1], got {value:g}", field=where)
        wavelengths = np.arange(380.0, 781.0, 5.0)
        return wavelengths, np.full(wavelengths.size, value), f"constant {value:g}"
    check_keys(spec, ("dataset", "file", "sample"), path, where)
    if ("dataset" in spec) == ("file" in spec):
        raise InputError(path, 'give exactly one of "dataset" or "file"', field=where)
    if "sample" not in spec:
        raise InputError(path, 'missing "sample": which spectrum of the set to use', field=where)
    if "file" in spec:
        source = resolve(path, str(spec["file"]))
        if not source.is_file():
            raise InputError(path, f"spectrum file not found: {source}", field=f"{where}.file")
        spectra = load_materials(source)
    else:
        try:
            spectra = load_materials(str(spec["dataset"]))
        except UnknownNameError as error:
            raise InputError(path, str(error), field=f"{where}.dataset") from None
    sample = str(spec["sample"])
    if sample not in spectra.names:
        closest = closest_names(sample, list(spectra.names))
        hint = f"; closest: {', '.join(closest)}" if closest else ""
        raise InputError(
            path, f'no sample "{sample}" in {spectra.source}{hint}', field=f"{where}.sample"
        )
    return spectra.wavelengths, spectra.get(sample).copy(), f"{spectra.source}: {sample}"


def _material(name: str, table, path: Path) -> Material:
    where = f"materials.{name}"
    if not isinstance(table, dict):
        raise InputError(path, "expected a table", field=where)
    kind = table.get("type")
    if kind not in MATERIAL_TYPES:
        raise InputError(
            path, f"type must be one of {', '.join(MATERIAL_TYPES)}, got {kind!r}",
            field=f"{where}.type",
        )
    check_keys(table, ("type", *MATERIAL_TYPES[kind]), path, where)
    if kind == "conductor":
        spec = table.get("metal")
        if isinstance(spec, str):
            try:
                metal = get_metal(spec)
            except UnknownNameError as error:
                raise InputError(path, str(error), field=f"{where}.metal") from None
        elif isinstance(spec, dict) and set(spec) == {"file"}:
            source = resolve(path, str(spec["file"]))
            if not source.is_file():
                raise InputError(path, f"n,k file not found: {source}", field=f"{where}.metal.file")
            metal = read_nk_csv(source, source.stem)
        else:
            raise InputError(
                path, 'expected metal = "gold" or metal = { file = "nk.csv" }',
                field=f"{where}.metal",
            )
        return Material(name, kind, None, None, metal=metal, source=metal.source)
    if "reflectance" not in table:
        raise InputError(path, 'missing "reflectance"', field=where)
    wavelengths, values, source = _reflectance(table["reflectance"], path, f"{where}.reflectance")
    specular = 0.0
    if kind == "plastic":
        specular = number(table.get("specular", 0.04), path, f"{where}.specular", low=0.0)
        if specular >= 1:
            raise InputError(path, f"must be below 1, got {specular:g}", field=f"{where}.specular")
    return Material(name, kind, wavelengths, values, specular=specular, source=source)


def _camera(table, path: Path) -> Camera:
    if not isinstance(table, dict):
        raise InputError(path, "missing [camera] table", field="camera")
    check_keys(table, ("position", "look_at", "up", "fov", "fov_axis", "aspect", "znear"),
                path, "camera")
    position = vector(table.get("position"), path, "camera.position")
    look_at = vector(table.get("look_at"), path, "camera.look_at")
    up = vector(table.get("up", [0.0, 1.0, 0.0]), path, "camera.up")
    forward = look_at - position
    if np.linalg.norm(forward) == 0:
        raise InputError(path, "look_at must differ from position", field="camera.look_at")
    if np.linalg.norm(np.cross(forward, up)) < 1e-9 * np.linalg.norm(forward) * np.linalg.norm(up):
        raise InputError(path, "up must not be parallel to the view direction", field="camera.up")
    fov = number(table.get("fov", 60.0), path, "camera.fov", low=0.0, strict=True)
    if fov >= 170:
        raise InputError(path, f"fov must be below 170 degrees, got {fov:g}", field="camera.fov")
    aspect = number(table.get("aspect", 1.0), path, "camera.aspect", low=0.0, strict=True)
    if not MIN_ASPECT <= aspect <= MAX_ASPECT:
        raise InputError(path, f"aspect (width / height) must lie in {MIN_ASPECT:g}-"
                         f"{MAX_ASPECT:g}, got {aspect:g}", field="camera.aspect")
    znear = number(table.get("znear", 0.01), path, "camera.znear", low=0.0, strict=True)
    if znear >= Camera.zfar:
        raise InputError(path, f"znear {znear:g} must be nearer than the far plane "
                         f"({Camera.zfar:g})", field="camera.znear")
    fov_axis = table.get("fov_axis", "y")
    if fov_axis not in ("x", "y"):
        raise InputError(path, f'fov_axis must be "x" or "y", got {fov_axis!r}',
                         field="camera.fov_axis")
    camera = Camera(position, look_at, up, fov, aspect, znear, fov_axis=fov_axis)
    if camera.fov_y >= 170:
        raise InputError(path, f"the vertical field of view would be {camera.fov_y:.0f} "
                         "degrees; it must be below 170", field="camera.fov")
    return camera


def _light(index: int, table, path: Path) -> Light:
    where = f"lights[{index}]"
    if not isinstance(table, dict):
        raise InputError(path, "expected a table", field=where)
    check_keys(table, ("name", "shape", "spectrum", "position", "lumens", "size", "normal",
                        "up"), path, where)
    name = str(table.get("name", f"light {index}"))
    where = f"lights[{index}] ({name})"
    spectrum = table.get("spectrum")
    if not isinstance(spectrum, str):
        raise InputError(path, 'expected spectrum = "A" (an illuminant name or file)',
                         field=f"{where}.spectrum")
    candidate = resolve(path, spectrum)
    looks_like_file = Path(spectrum).suffix.lower() in {
        ".csv", ".txt", ".sp", ".cgats", ".ti3", ".cie", ".tsv", ".spd"
    } or "/" in spectrum
    try:
        if looks_like_file:
            if not candidate.is_file():
                raise InputError(path, f"spectrum file not found: {candidate}",
                                 field=f"{where}.spectrum")
            illuminant = get_illuminant(str(candidate))
        else:
            illuminant = get_illuminant(spectrum)
    except UnknownNameError as error:
        raise InputError(path, str(error), field=f"{where}.spectrum") from None
    position = vector(table.get("position"), path, f"{where}.position")
    if "lumens" not in table:
        raise InputError(path, 'missing "lumens" (luminous power)', field=f"{where}.lumens")
    lumens = number(table["lumens"], path, f"{where}.lumens")
    if lumens <= 0:
        raise InputError(
            path, f"a light needs positive luminous power, got {lumens:g} lm",
            field=f"{where}.lumens",
        )
    shape = table.get("shape", "point")
    if shape == "point":
        for key in ("size", "normal", "up"):
            if key in table:
                raise InputError(path, f'"{key}" applies to shape = "rectangle" lights only',
                                 field=f"{where}.{key}")
        return Light(name, illuminant, position, lumens)
    if shape != "rectangle":
        raise InputError(path, f'shape must be "point" or "rectangle", got {shape!r}',
                         field=f"{where}.shape")
    size = vector(table.get("size"), path, f"{where}.size", size=2)
    if np.any(size <= 0):
        raise InputError(path, "width and height must be positive", field=f"{where}.size")
    normal = vector(table.get("normal"), path, f"{where}.normal")
    if np.linalg.norm(normal) == 0:
        raise InputError(path, "normal must not be zero", field=f"{where}.normal")
    normal = normal / np.linalg.norm(normal)
    default_up = [0.0, 0.0, -1.0] if abs(normal[1]) > 0.9 else [0.0, 1.0, 0.0]
    up = vector(table.get("up", default_up), path, f"{where}.up")
    if np.linalg.norm(np.cross(up, normal)) < 1e-9 * max(np.linalg.norm(up), 1e-300):
        raise InputError(path, "up must not be parallel to normal", field=f"{where}.up")
    return Light(name, illuminant, position, lumens, "rectangle",
                 (float(size[0]), float(size[1])), normal, up)


def _lightings(entries, lights: tuple[Light, ...], path: Path) -> tuple[Lighting, ...]:
    names = [light.name for light in lights]
    if entries is None:
        lightings = [Lighting(name, (name,)) for name in names]
        if len(names) > 1:
            lightings.append(Lighting("both" if len(names) == 2 else "all", tuple(names)))
        return tuple(lightings)
    if not isinstance(entries, list) or not entries:
        raise InputError(path, "expected one or more [[lightings]] tables", field="lightings")
    result = []
    for index, table in enumerate(entries):
        where = f"lightings[{index}]"
        if not isinstance(table, dict):
            raise InputError(path, "expected a table", field=where)
        check_keys(table, ("name", "lights"), path, where)
        chosen = table.get("lights")
        if not isinstance(chosen, list) or not chosen:
            raise InputError(path, "expected a non-empty list of light names",
                             field=f"{where}.lights")
        for light in chosen:
            if light not in names:
                closest = closest_names(str(light), names)
                hint = f"; closest: {', '.join(closest)}" if closest else ""
                raise InputError(path, f'unknown light "{light}"{hint}', field=f"{where}.lights")
        name = str(table.get("name", "+".join(chosen)))
        if name in (li.name for li in result):
            raise InputError(path, f'duplicate lighting name "{name}"', field=f"{where}.name")
        result.append(Lighting(name, tuple(dict.fromkeys(chosen))))
    return tuple(result)


#: Camera aspect ratios accepted (width / height): a 20:1 panorama either way.
MIN_ASPECT, MAX_ASPECT = 0.05, 20.0


def _read_toml(path: Path) -> dict:
    if tomllib is None:  # pragma: no cover
        raise SharpRGBError("reading TOML scenes needs Python 3.11+ (or the tomli package)")
    try:
        data = path.read_bytes()
    except OSError as error:
        raise InputError(path, f"cannot read scene file: {error.strerror}") from None
    if b"\x00" in data[:4096]:
        raise InputError(path, "not a text file (it holds NUL bytes): a scene is a TOML file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[:error.start].count(b"\n") + 1
        raise InputError(path, f"not UTF-8 (byte 0x{data[error.start]:02x}); TOML files are "
                         "UTF-8: save it as UTF-8", line=line) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as error:
        found = re.search(r"\(at line (\d+)", str(error))
        line = int(found.group(1)) if found else None
        message = str(error).split(" (at line")[0]
        raise InputError(path, f"not valid TOML: {message}", line=line) from None


def load_scene(name_or_path: str | Path = "ward2002") -> Scene:
    """Load and check a validation scene: a shipped name (``ward2002``) or a TOML file.

    Raises
    ------
    InputError
        For a mistake in the file (an unknown material, a missing spectrum file, a light with
        no power, a camera inside geometry...), naming the field.

    Examples
    --------
    >>> scene = load_scene("ward2002")
    >>> [lighting.name for lighting in scene.lightings]
    ['fluorescent', 'tungsten', 'both']
    """
    text = str(name_or_path)
    if text in scene_names():
        path = Path(str(resources.files("sharprgb") / "data" / "scenes" / f"{text}.toml"))
    else:
        path = Path(text)
        if not path.is_file():
            if path.suffix.lower() != ".toml":
                raise UnknownNameError("scene", text, closest_names(text, scene_names()))
            raise SharpRGBError(f"scene file not found: {path}")
    data = _read_toml(path)
    check_keys(data, ("name", "description", "camera", "materials", "objects", "lights",
                       "lightings"), path, "scene")
    materials_table = data.get("materials")
    if not isinstance(materials_table, dict) or not materials_table:
        raise InputError(path, "no [materials.NAME] tables", field="materials")
    materials = {name: _material(name, table, path) for name, table in materials_table.items()}
    entries = data.get("objects")
    if not isinstance(entries, list) or not entries:
        raise InputError(path, "no [[objects]]", field="objects")
    from sharprgb.memory import require
    from sharprgb.render.scene_shapes import objects_bytes

    require(objects_bytes(entries, path), f"building {len(entries)} objects", path,
            "use fewer sphere subdivisions or smaller meshes")
    objects = tuple(build_object(i, table, materials, path) for i, table in enumerate(entries))
    surfaces = [s for o in objects for s in o.surfaces]
    if len(surfaces) > 254:
        raise InputError(path, f"{len(surfaces)} surfaces; at most 254 are supported",
                         field="objects")
    names = [o.name for o in objects]
    for i, name in enumerate(names):
        if name in names[:i]:
            raise InputError(path, f'duplicate object name "{name}"', field=f"objects[{i}].name")
    light_entries = data.get("lights")
    if not isinstance(light_entries, list) or not light_entries:
        raise InputError(path, "no [[lights]]", field="lights")
    lights = tuple(_light(i, table, path) for i, table in enumerate(light_entries))
    light_names = [light.name for light in lights]
    for i, name in enumerate(light_names):
        if name in light_names[:i]:
            raise InputError(path, f'duplicate light name "{name}"', field=f"lights[{i}].name")
    camera = _camera(data.get("camera"), path)
    check_placement(camera.position, "the camera", objects, path, "camera.position")
    for i, light in enumerate(lights):
        check_placement(light.position, f'light "{light.name}"', objects, path,
                         f"lights[{i}] ({light.name}).position")
    return Scene(
        name=str(data.get("name", path.stem)),
        description=str(data.get("description", "")),
        path=str(path),
        camera=camera,
        materials=materials,
        objects=objects,
        lights=lights,
        lightings=_lightings(data.get("lightings"), lights, path),
    )
