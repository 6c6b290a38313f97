"""Scene-file shapes (box, sphere, quad, mesh) turned into triangle surfaces, and placement checks.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from sharprgb.errors import InputError, closest_names
from sharprgb.memory import TRIANGLE_BYTES, require
from sharprgb.render.scene_fields import check_keys, number, resolve, vector
from sharprgb.render.scene_model import BOX_FACES, SceneObject, Surface

__all__ = ["SHAPE_KEYS", "build_object", "check_placement", "objects_bytes", "winding_number"]

SHAPE_KEYS = {
    "box": ("min", "max", "inward", "faces"),
    "sphere": ("center", "radius", "subdivisions"),
    "quad": ("corner", "edge1", "edge2"),
    "mesh": ("file", "scale", "translate"),
}
_OBJECT_KEYS = ("name", "shape", "material")
#: Peak bytes of ``trimesh.load`` per byte of mesh file (tracemalloc, a 327 680-triangle
#: sphere): OBJ 6.3, binary PLY 10.6, binary STL 11.3.
MESH_FILE_FACTOR = 12
#: Bytes per triangle of a built sphere surface (vertices, normals, faces; tracemalloc: 72 held,
#: 118 peak while trimesh subdivides).
SPHERE_TRIANGLE_BYTES = 120


def objects_bytes(entries, path: Path) -> int:
    """Estimated peak bytes of building and gathering the scene file's ``[[objects]]`` tables,
    from their shapes alone (spheres: 20·4^subdivisions triangles; meshes: the file size), so a
    scene too large for memory is refused before any surface exists.

    Examples
    --------
    >>> objects_bytes([{"shape": "sphere", "subdivisions": 7}, {"shape": "box"}], Path("."))
    249044480
    """
    total = 0
    for table in entries if isinstance(entries, list) else []:
        if not isinstance(table, dict):
            continue
        shape = table.get("shape")
        if shape == "sphere":
            subdivisions = table.get("subdivisions", 5)
            if isinstance(subdivisions, int) and 1 <= subdivisions <= 7:
                total += 20 * 4**subdivisions * (SPHERE_TRIANGLE_BYTES + TRIANGLE_BYTES)
        elif shape == "mesh":
            source = resolve(path, str(table.get("file", "")))
            if source.is_file():
                total += MESH_FILE_FACTOR * source.stat().st_size
        else:
            total += 12 * TRIANGLE_BYTES
    return total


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


def build_object(index: int, table, materials: dict, path: Path) -> SceneObject:
    where = f"objects[{index}]"
    if not isinstance(table, dict):
        raise InputError(path, "expected a table", field=where)
    shape = table.get("shape")
    if shape not in SHAPE_KEYS:
        raise InputError(
            path, f"shape must be one of {', '.join(SHAPE_KEYS)}, got {shape!r}",
            field=f"{where}.shape",
        )
    check_keys(table, (*_OBJECT_KEYS, *SHAPE_KEYS[shape]), path, where)
    name = str(table.get("name", f"{shape} {index}"))
    where = f"objects[{index}] ({name})"
    material = _material_name(table.get("material"), materials, path, f"{where}.material")
    if shape == "box":
        low = vector(table.get("min"), path, f"{where}.min")
        high = vector(table.get("max"), path, f"{where}.max")
        if np.any(high <= low):
            raise InputError(path, "max must exceed min on every axis", field=f"{where}.max")
        inward = bool(table.get("inward", False))
        overrides = table.get("faces", {})
        if not isinstance(overrides, dict):
            raise InputError(path, "expected a table of face = material", field=f"{where}.faces")
        check_keys(overrides, tuple(BOX_FACES), path, f"{where}.faces")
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
        center = vector(table.get("center"), path, f"{where}.center")
        radius = number(table.get("radius"), path, f"{where}.radius", low=0.0, strict=True)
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
        corner = vector(table.get("corner"), path, f"{where}.corner")
        edge1 = vector(table.get("edge1"), path, f"{where}.edge1")
        edge2 = vector(table.get("edge2"), path, f"{where}.edge2")
        if np.linalg.norm(np.cross(edge1, edge2)) == 0:
            raise InputError(path, "edge1 and edge2 must not be parallel", field=f"{where}.edge2")
        vertices = np.array([corner, corner + edge1, corner + edge1 + edge2, corner + edge2])
        faces = np.array([[0, 1, 2], [0, 2, 3]])
        surface = Surface(name, material, vertices, faces, _flat(vertices, faces), name)
        return SceneObject(name, shape, (surface,), closed=False)
    source = resolve(path, str(table.get("file", "")))
    if not source.is_file():
        raise InputError(path, f"mesh file not found: {source}", field=f"{where}.file")
    require(MESH_FILE_FACTOR * source.stat().st_size, "reading the mesh", source,
            "decimate the mesh")
    try:
        mesh = trimesh.load(source, force="mesh", process=True)
    except Exception as error:  # trimesh raises many types for unreadable files
        raise InputError(source, f"cannot read mesh: {error}") from None
    if len(mesh.faces) == 0:
        raise InputError(source, "mesh has no triangles")
    scale = number(table.get("scale", 1.0), path, f"{where}.scale", low=0.0, strict=True)
    translate = vector(table.get("translate", [0.0, 0.0, 0.0]), path, f"{where}.translate")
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


def check_placement(point: np.ndarray, what: str, objects, path: Path, where: str) -> None:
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
