"""Validation scenes as data: a TOML file naming geometry, spectral materials, lights and camera.

Format (every length in metres; y is up; see ``data/scenes/ward2002.toml`` and
``docs/validation.md``)::

    name = "my-scene"
    description = "one sentence"

    [camera]
    position = [0.0, 1.3, 1.9]
    look_at = [0.0, 1.0, -1.0]
    up = [0.0, 1.0, 0.0]          # optional
    fov = 60.0                    # vertical field of view in degrees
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

    [[lights]]                    # isotropic point lights
    name = "lamp"
    spectrum = "A"                # any illuminant name, CCT or spectrum file
    position = [0.0, 2.5, 0.0]
    lumens = 1000.0

    [[lightings]]                 # optional: the lighting conditions to compare
    name = "lamp"
    lights = ["lamp"]

Relative file paths are relative to the scene file.  Loading checks every reference and
raises :class:`~sharprgb.errors.InputError` naming the file and field of a mistake.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

import numpy as np
import trimesh

from sharprgb.errors import InputError, SharpRGBError, UnknownNameError, closest_names
from sharprgb.illuminants import Illuminant, get_illuminant
from sharprgb.metals import Metal, get_metal, read_nk_csv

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

#: Material types and the keys each accepts besides ``type``.
MATERIAL_TYPES: dict[str, tuple[str, ...]] = {
    "diffuse": ("reflectance",),
    "plastic": ("reflectance", "specular"),
    "conductor": ("metal",),
}

#: Box faces by name: (axis, side) with side -1 at ``min`` and +1 at ``max``.
BOX_FACES: dict[str, tuple[int, int]] = {
    "left": (0, -1),
    "right": (0, 1),
    "floor": (1, -1),
    "ceiling": (1, 1),
    "back": (2, -1),
    "front": (2, 1),
}

_SHAPE_KEYS = {
    "box": ("min", "max", "inward", "faces"),
    "sphere": ("center", "radius", "subdivisions"),
    "quad": ("corner", "edge1", "edge2"),
    "mesh": ("file", "scale", "translate"),
}
_OBJECT_KEYS = ("name", "shape", "material")


@dataclass(frozen=True)
class Camera:
    """A pinhole camera.

    Attributes
    ----------
    position, look_at, up
        World-space eye point, target point and up hint.
    fov
        Vertical field of view in degrees.
    aspect
        Width / height.
    znear, zfar
        Clip distances the rasterizer uses.
    """

    position: np.ndarray
    look_at: np.ndarray
    up: np.ndarray
    fov: float
    aspect: float = 1.0
    znear: float = 0.01
    zfar: float = 1000.0

    def pose(self) -> np.ndarray:
        """4x4 camera-to-world matrix (the camera looks down its -z axis, +y up)."""
        forward = self.look_at - self.position
        forward = forward / np.linalg.norm(forward)
        right = np.cross(forward, self.up)
        right = right / np.linalg.norm(right)
        up = np.cross(right, forward)
        pose = np.eye(4)
        pose[:3, 0], pose[:3, 1], pose[:3, 2], pose[:3, 3] = right, up, -forward, self.position
        return pose

    def size(self, resolution: int) -> tuple[int, int]:
        """(width, height) in pixels for an image ``resolution`` pixels wide."""
        return int(resolution), max(1, int(round(resolution / self.aspect)))


@dataclass(frozen=True, eq=False)
class Material:
    """A surface's spectral description.

    Attributes
    ----------
    name
        The key under ``[materials]``.
    kind
        ``diffuse``, ``plastic`` or ``conductor``.
    wavelengths, reflectance
        Diffuse reflectance samples (``None`` for a conductor).
    specular
        Normal-incidence reflectance of a plastic's clear coat (0 otherwise).
    metal
        A conductor's optical constants.
    source
        Where the spectrum came from, for the report.
    """

    name: str
    kind: str
    wavelengths: np.ndarray | None
    reflectance: np.ndarray | None
    specular: float = 0.0
    metal: Metal | None = None
    source: str = ""


@dataclass(frozen=True, eq=False)
class Surface:
    """One material on one piece of geometry: the unit the rasterizer draws and ids.

    ``normals`` are per-vertex shading normals (interpolated across a triangle);
    triangles wind counter-clockwise seen from the side they face.
    """

    name: str
    material: str
    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    object_name: str


@dataclass(frozen=True, eq=False)
class SceneObject:
    """A shape from the scene file and the surfaces it produced.

    ``closed`` objects bound a volume; ``inward`` ones (a room) face into it.
    """

    name: str
    shape: str
    surfaces: tuple[Surface, ...]
    closed: bool
    inward: bool = False


@dataclass(frozen=True, eq=False)
class Light:
    """An isotropic point light: emission spectrum and luminous power (lumens)."""

    name: str
    illuminant: Illuminant
    position: np.ndarray
    lumens: float


@dataclass(frozen=True)
class Lighting:
    """A lighting condition to compare: a name and the lights that are on."""

    name: str
    lights: tuple[str, ...]


@dataclass(frozen=True, eq=False)
class Scene:
    """A loaded, checked validation scene."""

    name: str
    description: str
    path: str
    camera: Camera
    materials: dict[str, Material]
    objects: tuple[SceneObject, ...]
    lights: tuple[Light, ...]
    lightings: tuple[Lighting, ...]
    notes: tuple[str, ...] = field(default_factory=tuple)

    @property
    def surfaces(self) -> tuple[Surface, ...]:
        """Every surface of every object, in file order."""
        return tuple(s for o in self.objects for s in o.surfaces)

    def light(self, name: str) -> Light:
        """The light called ``name``."""
        for light in self.lights:
            if light.name == name:
                return light
        raise UnknownNameError("light", name, closest_names(name, [li.name for li in self.lights]))


def scene_names() -> list[str]:
    """Names of the scenes shipped in ``sharprgb/data/scenes``.

    Examples
    --------
    >>> "ward2002" in scene_names()
    True
    """
    folder = resources.files("sharprgb") / "data" / "scenes"
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def _vector(value, path, where: str, size: int = 3) -> np.ndarray:
    array = None
    try:
        array = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        pass
    if array is None or array.shape != (size,) or not np.all(np.isfinite(array)):
        raise InputError(path, f"expected {size} finite numbers, got {value!r}", field=where)
    return array


def _number(value, path, where: str, low: float | None = None, strict: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
        raise InputError(path, f"expected a number, got {value!r}", field=where)
    if low is not None and (value < low or (strict and value == low)):
        relation = "greater than" if strict else "at least"
        raise InputError(path, f"must be {relation} {low:g}, got {value:g}", field=where)
    return float(value)


def _check_keys(table: dict, allowed: tuple[str, ...], path, where: str) -> None:
    for key in table:
        if key not in allowed:
            hint = closest_names(key, list(allowed), n=1)
            suggestion = f' (did you mean "{hint[0]}"?)' if hint else ""
            raise InputError(path, f'unknown key "{key}"{suggestion}', field=f"{where}.{key}")


def _resolve(path: Path, text: str) -> Path:
    candidate = Path(text).expanduser()
    return candidate if candidate.is_absolute() else path.parent / candidate


def _reflectance(spec, path: Path, where: str) -> tuple[np.ndarray, np.ndarray, str]:
    from sharprgb.datasets import load_materials

    if not isinstance(spec, dict):
        raise InputError(
            path, "expected a table such as { dataset = \"colorchecker\", sample = \"red\" }",
            field=where,
        )
    if "constant" in spec:
        _check_keys(spec, ("constant",), path, where)
        value = _number(spec["constant"], path, f"{where}.constant", low=0.0)
        if value > 1:
            raise InputError(path, f"a reflectance must lie in [0, 1], got {value:g}", field=where)
        wavelengths = np.arange(380.0, 781.0, 5.0)
        return wavelengths, np.full(wavelengths.size, value), f"constant {value:g}"
    _check_keys(spec, ("dataset", "file", "sample"), path, where)
    if ("dataset" in spec) == ("file" in spec):
        raise InputError(path, 'give exactly one of "dataset" or "file"', field=where)
    if "sample" not in spec:
        raise InputError(path, 'missing "sample": which spectrum of the set to use', field=where)
    if "file" in spec:
        source = _resolve(path, str(spec["file"]))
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
    _check_keys(table, ("type", *MATERIAL_TYPES[kind]), path, where)
    if kind == "conductor":
        spec = table.get("metal")
        if isinstance(spec, str):
            try:
                metal = get_metal(spec)
            except UnknownNameError as error:
                raise InputError(path, str(error), field=f"{where}.metal") from None
        elif isinstance(spec, dict) and set(spec) == {"file"}:
            source = _resolve(path, str(spec["file"]))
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
        specular = _number(table.get("specular", 0.04), path, f"{where}.specular", low=0.0)
        if specular >= 1:
            raise InputError(path, f"must be below 1, got {specular:g}", field=f"{where}.specular")
    return Material(name, kind, wavelengths, values, specular=specular, source=source)


def _quad(center: np.ndarray, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rectangle ``center ± u ± v`` facing ``u × v`` (counter-clockwise seen from there)."""
    vertices = np.array([center - u - v, center + u - v, center + u + v, center - u + v])
    return vertices, np.array([[0, 1, 2], [0, 2, 3]])


def _flat(vertices, faces) -> np.ndarray:
    normal = np.cross(vertices[faces[0, 1]] - vertices[faces[0, 0]],
                      vertices[faces[0, 2]] - vertices[faces[0, 0]])
    return np.repeat((normal / np.linalg.norm(normal))[None], len(vertices), axis=0)


def _material_name(value, materials: dict, path: Path, where: str) -> str:
    if not isinstance(value, str) or value not in materials:
        closest = closest_names(str(value), list(materials))
        hint = f"; closest: {', '.join(closest)}" if closest else ""
        raise InputError(path, f'unknown material "{value}"{hint}', field=where)
    return value


def _object(index: int, table, materials: dict, path: Path) -> SceneObject:
    where = f"objects[{index}]"
    if not isinstance(table, dict):
        raise InputError(path, "expected a table", field=where)
    shape = table.get("shape")
    if shape not in _SHAPE_KEYS:
        raise InputError(
            path, f"shape must be one of {', '.join(_SHAPE_KEYS)}, got {shape!r}",
            field=f"{where}.shape",
        )
    _check_keys(table, (*_OBJECT_KEYS, *_SHAPE_KEYS[shape]), path, where)
    name = str(table.get("name", f"{shape} {index}"))
    where = f"objects[{index}] ({name})"
    material = _material_name(table.get("material"), materials, path, f"{where}.material")
    if shape == "box":
        low = _vector(table.get("min"), path, f"{where}.min")
        high = _vector(table.get("max"), path, f"{where}.max")
        if np.any(high <= low):
            raise InputError(path, "max must exceed min on every axis", field=f"{where}.max")
        inward = bool(table.get("inward", False))
        overrides = table.get("faces", {})
        if not isinstance(overrides, dict):
            raise InputError(path, "expected a table of face = material", field=f"{where}.faces")
        _check_keys(overrides, tuple(BOX_FACES), path, f"{where}.faces")
        center, half = (low + high) / 2, (high - low) / 2
        surfaces = []
        for face, (axis, side) in BOX_FACES.items():
            a, b = (axis + 1) % 3, (axis + 2) % 3
            u = np.zeros(3)
            v = np.zeros(3)
            u[a], v[b] = half[a], half[b]
            # u × v points along +axis; flip one edge where the face must point the other way.
            facing = side * (-1 if inward else 1)
            if facing < 0:
                u = -u
            offset = np.zeros(3)
            offset[axis] = side * half[axis]
            vertices, faces = _quad(center + offset, u, v)
            face_material = _material_name(
                overrides.get(face, material), materials, path, f"{where}.faces.{face}"
            )
            surfaces.append(Surface(f"{name}.{face}", face_material, vertices, faces,
                                    _flat(vertices, faces), name))
        return SceneObject(name, shape, tuple(surfaces), closed=True, inward=inward)
    if shape == "sphere":
        center = _vector(table.get("center"), path, f"{where}.center")
        radius = _number(table.get("radius"), path, f"{where}.radius", low=0.0, strict=True)
        subdivisions = table.get("subdivisions", 5)
        if not isinstance(subdivisions, int) or not 1 <= subdivisions <= 7:
            raise InputError(path, "subdivisions must be an integer 1-7",
                             field=f"{where}.subdivisions")
        sphere = trimesh.creation.icosphere(subdivisions=subdivisions, radius=1.0)
        unit = np.asarray(sphere.vertices, dtype=np.float64)
        unit = unit / np.linalg.norm(unit, axis=1, keepdims=True)
        surface = Surface(name, material, center + radius * unit,
                          np.asarray(sphere.faces, dtype=np.int64), unit, name)
        return SceneObject(name, shape, (surface,), closed=True)
    if shape == "quad":
        corner = _vector(table.get("corner"), path, f"{where}.corner")
        edge1 = _vector(table.get("edge1"), path, f"{where}.edge1")
        edge2 = _vector(table.get("edge2"), path, f"{where}.edge2")
        if np.linalg.norm(np.cross(edge1, edge2)) == 0:
            raise InputError(path, "edge1 and edge2 must not be parallel", field=f"{where}.edge2")
        vertices = np.array([corner, corner + edge1, corner + edge1 + edge2, corner + edge2])
        faces = np.array([[0, 1, 2], [0, 2, 3]])
        surface = Surface(name, material, vertices, faces, _flat(vertices, faces), name)
        return SceneObject(name, shape, (surface,), closed=False)
    source = _resolve(path, str(table.get("file", "")))
    if not source.is_file():
        raise InputError(path, f"mesh file not found: {source}", field=f"{where}.file")
    try:
        mesh = trimesh.load(source, force="mesh", process=True)
    except Exception as error:  # trimesh raises many types for unreadable files
        raise InputError(source, f"cannot read mesh: {error}") from None
    if len(mesh.faces) == 0:
        raise InputError(source, "mesh has no triangles")
    scale = _number(table.get("scale", 1.0), path, f"{where}.scale", low=0.0, strict=True)
    translate = _vector(table.get("translate", [0.0, 0.0, 0.0]), path, f"{where}.translate")
    vertices = np.asarray(mesh.vertices, dtype=np.float64) * scale + translate
    surface = Surface(name, material, vertices, np.asarray(mesh.faces, dtype=np.int64),
                      np.asarray(mesh.vertex_normals, dtype=np.float64), name)
    return SceneObject(name, shape, (surface,), closed=bool(mesh.is_watertight))


def winding_number(point: np.ndarray, vertices: np.ndarray, faces: np.ndarray) -> float:
    """Generalised winding number of a closed triangle mesh around ``point``.

    +1 inside a mesh whose triangles face outward, -1 inside one that faces inward (a room),
    0 outside either (Van Oosterom & Strackee's solid angle, summed over triangles).

    Examples
    --------
    >>> s = trimesh.creation.icosphere(subdivisions=2)
    >>> round(winding_number(np.zeros(3), np.asarray(s.vertices), np.asarray(s.faces)), 6)
    1.0
    """
    a, b, c = (vertices[faces[:, i]] - point for i in range(3))
    la, lb, lc = (np.linalg.norm(x, axis=1) for x in (a, b, c))
    numerator = np.einsum("ij,ij->i", a, np.cross(b, c))
    denominator = (
        la * lb * lc
        + np.einsum("ij,ij->i", a, b) * lc
        + np.einsum("ij,ij->i", a, c) * lb
        + np.einsum("ij,ij->i", b, c) * la
    )
    return float(np.sum(2 * np.arctan2(numerator, denominator)) / (4 * np.pi))


def _object_winding(obj: SceneObject, point: np.ndarray) -> float:
    offset = 0
    vertices, faces = [], []
    for surface in obj.surfaces:
        vertices.append(surface.vertices)
        faces.append(surface.faces + offset)
        offset += len(surface.vertices)
    return winding_number(point, np.concatenate(vertices), np.concatenate(faces))


def _check_placement(point: np.ndarray, what: str, objects, path: Path, where: str) -> None:
    for obj in objects:
        if not obj.closed:
            continue
        winding = _object_winding(obj, point)
        if obj.inward and abs(winding) < 0.5:
            raise InputError(
                path, f"{what} at {point.tolist()} is outside {obj.shape} \"{obj.name}\", whose "
                "faces point inward: move it inside", field=where,
            )
        if not obj.inward and abs(winding) > 0.5:
            raise InputError(
                path, f"{what} at {point.tolist()} is inside {obj.shape} \"{obj.name}\": "
                "move it out of the geometry", field=where,
            )


def _camera(table, path: Path) -> Camera:
    if not isinstance(table, dict):
        raise InputError(path, "missing [camera] table", field="camera")
    _check_keys(table, ("position", "look_at", "up", "fov", "aspect", "znear"), path, "camera")
    position = _vector(table.get("position"), path, "camera.position")
    look_at = _vector(table.get("look_at"), path, "camera.look_at")
    up = _vector(table.get("up", [0.0, 1.0, 0.0]), path, "camera.up")
    forward = look_at - position
    if np.linalg.norm(forward) == 0:
        raise InputError(path, "look_at must differ from position", field="camera.look_at")
    if np.linalg.norm(np.cross(forward, up)) < 1e-9 * np.linalg.norm(forward) * np.linalg.norm(up):
        raise InputError(path, "up must not be parallel to the view direction", field="camera.up")
    fov = _number(table.get("fov", 60.0), path, "camera.fov", low=0.0, strict=True)
    if fov >= 170:
        raise InputError(path, f"fov must be below 170 degrees, got {fov:g}", field="camera.fov")
    aspect = _number(table.get("aspect", 1.0), path, "camera.aspect", low=0.0, strict=True)
    znear = _number(table.get("znear", 0.01), path, "camera.znear", low=0.0, strict=True)
    return Camera(position, look_at, up, fov, aspect, znear)


def _light(index: int, table, path: Path) -> Light:
    where = f"lights[{index}]"
    if not isinstance(table, dict):
        raise InputError(path, "expected a table", field=where)
    _check_keys(table, ("name", "spectrum", "position", "lumens"), path, where)
    name = str(table.get("name", f"light {index}"))
    where = f"lights[{index}] ({name})"
    spectrum = table.get("spectrum")
    if not isinstance(spectrum, str):
        raise InputError(path, 'expected spectrum = "A" (an illuminant name or file)',
                         field=f"{where}.spectrum")
    candidate = _resolve(path, spectrum)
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
    position = _vector(table.get("position"), path, f"{where}.position")
    if "lumens" not in table:
        raise InputError(path, 'missing "lumens" (luminous power)', field=f"{where}.lumens")
    lumens = _number(table["lumens"], path, f"{where}.lumens")
    if lumens <= 0:
        raise InputError(
            path, f"a light needs positive luminous power, got {lumens:g} lm",
            field=f"{where}.lumens",
        )
    return Light(name, illuminant, position, lumens)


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
        _check_keys(table, ("name", "lights"), path, where)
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


def _read_toml(path: Path) -> dict:
    if tomllib is None:  # pragma: no cover
        raise SharpRGBError("reading TOML scenes needs Python 3.11+ (or the tomli package)")
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as error:
        raise InputError(path, f"cannot read scene file: {error.strerror}") from None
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
    _check_keys(data, ("name", "description", "camera", "materials", "objects", "lights",
                       "lightings"), path, "scene")
    materials_table = data.get("materials")
    if not isinstance(materials_table, dict) or not materials_table:
        raise InputError(path, "no [materials.NAME] tables", field="materials")
    materials = {name: _material(name, table, path) for name, table in materials_table.items()}
    entries = data.get("objects")
    if not isinstance(entries, list) or not entries:
        raise InputError(path, "no [[objects]]", field="objects")
    objects = tuple(_object(i, table, materials, path) for i, table in enumerate(entries))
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
    _check_placement(camera.position, "the camera", objects, path, "camera.position")
    for i, light in enumerate(lights):
        _check_placement(light.position, f'light "{light.name}"', objects, path,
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
