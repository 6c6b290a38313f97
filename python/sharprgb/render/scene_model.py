"""The validation scene as objects: camera, materials, surfaces, lights and lightings.

:mod:`sharprgb.render.scene` reads them from a TOML file; every backend renders from them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from sharprgb.errors import UnknownNameError, closest_names
from sharprgb.illuminants import Illuminant
from sharprgb.metals import Metal

__all__ = [
    "Camera",
    "Material",
    "Surface",
    "SceneObject",
    "Light",
    "Lighting",
    "Scene",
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



@dataclass(frozen=True)
class Camera:
    """A pinhole camera.

    Attributes
    ----------
    position, look_at, up
        World-space eye point, target point and up hint.
    fov
        Field of view in degrees along ``fov_axis``.
    aspect
        Width / height.
    znear, zfar
        Clip distances the rasterizer uses.
    fov_axis
        ``"y"`` (vertical, the default) or ``"x"`` (horizontal).
    """

    position: np.ndarray
    look_at: np.ndarray
    up: np.ndarray
    fov: float
    aspect: float = 1.0
    znear: float = 0.01
    zfar: float = 1000.0
    fov_axis: str = "y"

    @property
    def fov_y(self) -> float:
        """Vertical field of view in degrees."""
        if self.fov_axis == "y":
            return self.fov
        half = math.atan(math.tan(math.radians(self.fov) / 2) / self.aspect)
        return math.degrees(2 * half)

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
    """A light: emission spectrum and luminous power (lumens), a point or a rectangle.

    A ``point`` light is isotropic.  A ``rectangle`` is a one-sided Lambertian emitter of
    ``size`` (width, height) centred at ``position``, emitting toward ``normal``, its height
    along ``up``; its luminance is ``lumens / (π · area)``.
    """

    name: str
    illuminant: Illuminant
    position: np.ndarray
    lumens: float
    shape: str = "point"
    size: tuple[float, float] | None = None
    normal: np.ndarray | None = None
    up: np.ndarray | None = None

    @property
    def area(self) -> float:
        """Emitting area in m² (0 for a point light)."""
        return 0.0 if self.size is None else float(self.size[0] * self.size[1])

    def frame(self) -> np.ndarray:
        """A rectangle's 4x4 local-to-world matrix: [-1, 1]² in x, y to its area, +z to normal."""
        normal = self.normal / np.linalg.norm(self.normal)
        up = self.up - (self.up @ normal) * normal
        up = up / np.linalg.norm(up)
        right = np.cross(up, normal)
        matrix = np.eye(4)
        matrix[:3, 0] = right * self.size[0] / 2
        matrix[:3, 1] = up * self.size[1] / 2
        matrix[:3, 2] = normal
        matrix[:3, 3] = self.position
        return matrix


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
