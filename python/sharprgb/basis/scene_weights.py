"""Interreflection paths weighted as a scene weighs them: light flux, form factors, the eye.

Uniform paths (:func:`sharprgb.basis.paths.sample_paths`) treat every sequence of materials
as equally likely.  In a scene, light of lamp ``L`` first lands on a material in proportion
to the flux it sends there, moves from material ``m`` to ``m'`` in proportion to the form
factor between them, and reaches the eye from a material in proportion to how much of the
image it covers.  :func:`scene_transport` measures those three by Monte Carlo ray casting
on the scene's own triangles (the exact float64 caster the validation uses);
:func:`sample_scene_paths` then draws paths with probability

    P(L, m1, ..., mk) ∝ power(L) · E[L, m1] · F[m1, m2] ⋯ F[m(k-1), mk] · V[mk]

for ``k`` uniform in the bounce range, by importance resampling from uniform candidates
(with a seed: the same seed gives the same paths).  Every surface counts as diffuse here,
metals included: their mirror bounce is a geometric detail this weighting does not follow.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from sharprgb.basis.paths import (
    MaterialSpectra,
    PathSet,
    checked_request,
    draw_uniform,
    material_indices,
    path_set,
)
from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant

__all__ = ["SceneTransport", "scene_transport", "sample_scene_paths", "OVERSAMPLE"]

#: Uniform candidates drawn per kept path by :func:`sample_scene_paths`.
OVERSAMPLE = 16


@dataclass(frozen=True, eq=False)
class SceneTransport:
    """How a scene moves light between its materials (all fractions of rays).

    Attributes
    ----------
    materials
        Material names, in the path model's order.
    lights
        Illuminant names (a scene's lamps of one spectrum pooled).
    power
        (lights,) luminous power of each illuminant's lamps, lumens.
    emission
        (lights, materials): the share of each illuminant's flux that first lands on each
        material (rows sum to at most 1: the rest escapes or hits nothing of the model).
    transfer
        (materials, materials): form factors, the share of light leaving ``m`` (cosine-
        weighted from its surface) that lands next on ``m'``.
    visibility
        (materials,): the share of the image each material covers.
    rays
        Rays per estimate.
    """

    materials: tuple[str, ...]
    lights: tuple[str, ...]
    power: np.ndarray
    emission: np.ndarray
    transfer: np.ndarray
    visibility: np.ndarray
    rays: int


def _uniform_sphere(rng: np.random.Generator, count: int) -> np.ndarray:
    z = rng.uniform(-1.0, 1.0, count)
    phi = rng.uniform(0.0, 2 * np.pi, count)
    r = np.sqrt(1 - z * z)
    return np.stack([r * np.cos(phi), r * np.sin(phi), z], axis=1)


def _cosine_about(rng: np.random.Generator, normals: np.ndarray) -> np.ndarray:
    """Cosine-weighted directions about each unit normal."""
    count = len(normals)
    u1, u2 = rng.uniform(size=count), rng.uniform(size=count)
    r, phi = np.sqrt(u1), 2 * np.pi * u2
    local = np.stack([r * np.cos(phi), r * np.sin(phi), np.sqrt(1 - u1)], axis=1)
    helper = np.where(np.abs(normals[:, :1]) < 0.9, [[1.0, 0, 0]], [[0, 1.0, 0]])
    tangent = np.cross(normals, helper)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    bitangent = np.cross(normals, tangent)
    return (local[:, :1] * tangent + local[:, 1:2] * bitangent + local[:, 2:] * normals)


def _hit_materials(mesh, material_of_surface, origins, directions) -> np.ndarray:
    _, face, _, _ = mesh.raycaster.closest_hit(origins, directions, t_min=1e-6,
                                               front_only=False)
    hit = np.full(len(face), -1, dtype=np.int64)
    found = face >= 0
    hit[found] = material_of_surface[mesh.face_surface[face[found]]]
    return hit


def _shares(hit: np.ndarray, count: int, materials: int) -> np.ndarray:
    return np.bincount(hit[hit >= 0], minlength=materials)[:materials] / count


def scene_transport(scene, materials: Sequence[str], rays: int = 4096,
                    seed: int = 0) -> SceneTransport:
    """Measure :class:`SceneTransport` of a loaded validation ``scene``.

    Parameters
    ----------
    scene
        A :class:`sharprgb.render.scene_model.Scene`.
    materials
        The path model's materials (scene material names); surfaces of other materials
        (e.g. an emitter's) absorb.
    rays
        Rays per light, per material and for the eye.
    seed
        Seed of the ray directions.
    """
    from sharprgb.render.geometry import camera_rays, scene_mesh

    rng = np.random.default_rng(seed)
    mesh = scene_mesh(scene)
    index = {name: i for i, name in enumerate(materials)}
    material_of_surface = np.array([index.get(s.material, -1) for s in scene.surfaces])
    count = len(materials)
    names = list(dict.fromkeys(light.illuminant.name for light in scene.lights))
    power = np.zeros(len(names))
    emission = np.zeros((len(names), count))
    for light in scene.lights:
        row = names.index(light.illuminant.name)
        if light.shape == "rectangle":
            frame = light.frame()
            corners = rng.uniform(-1, 1, (rays, 2))
            origins = (np.column_stack([corners, np.zeros(rays), np.ones(rays)])
                       @ frame.T)[:, :3]
            normal = light.normal / np.linalg.norm(light.normal)
            directions = _cosine_about(rng, np.tile(normal, (rays, 1)))
        else:
            origins = np.tile(light.position, (rays, 1))
            directions = _uniform_sphere(rng, rays)
        shares = _shares(_hit_materials(mesh, material_of_surface, origins, directions), rays,
                         count)
        emission[row] += light.lumens * shares
        power[row] += light.lumens
    emission /= np.maximum(power[:, None], 1e-300)
    transfer = np.zeros((count, count))
    areas = 0.5 * np.linalg.norm(np.cross(mesh.edge1, mesh.edge2), axis=1)
    face_material = material_of_surface[mesh.face_surface]
    for m in range(count):
        faces = np.flatnonzero(face_material == m)
        if not len(faces):
            continue
        chosen = rng.choice(faces, size=rays, p=areas[faces] / areas[faces].sum())
        a, b = rng.uniform(size=(2, rays))
        flip = a + b > 1
        a, b = np.where(flip, 1 - a, a), np.where(flip, 1 - b, b)
        points = mesh.v0[chosen] + a[:, None] * mesh.edge1[chosen] + b[:, None] * mesh.edge2[
            chosen]
        directions = _cosine_about(rng, mesh.face_normals[chosen])
        transfer[m] = _shares(_hit_materials(mesh, material_of_surface,
                                             points + 1e-7 * mesh.face_normals[chosen],
                                             directions), rays, count)
    side = max(int(np.sqrt(rays)), 8)
    origin, directions = camera_rays(scene, side, side)
    visibility = _shares(_hit_materials(mesh, material_of_surface,
                                        np.tile(origin, (len(directions), 1)), directions),
                         len(directions), count)
    return SceneTransport(tuple(materials), tuple(names), power, emission, transfer, visibility,
                          rays)


def sample_scene_paths(
    materials: MaterialSpectra,
    lights: Sequence[Illuminant],
    transport: SceneTransport,
    max_bounces: int = 4,
    count: int = 2000,
    seed: int = 0,
    min_bounces: int = 1,
) -> PathSet:
    """Draw ``count`` paths weighted by ``transport`` (see the module docstring).

    ``lights`` is the path model's list (dominant first); a light the scene lacks gets no
    paths.  Raises :class:`SharpRGBError` when the scene gives no path any weight.
    """
    lights = checked_request(lights, min_bounces, max_bounces, count)
    if tuple(materials.names) != transport.materials:
        raise SharpRGBError("the scene's transport was measured for other materials")
    rng = np.random.default_rng(seed)
    candidates = count * OVERSAMPLE
    light_index, bounces, drawn = draw_uniform(rng, len(lights), len(materials), candidates,
                                               min_bounces, max_bounces)
    power = np.array([transport.power[transport.lights.index(light.name)]
                      if light.name in transport.lights else 0.0 for light in lights])
    emission = np.array([transport.emission[transport.lights.index(light.name)]
                         if light.name in transport.lights else np.zeros(len(materials))
                         for light in lights])
    weight = power[light_index] / max(power.sum(), 1e-300)
    weight = weight * emission[light_index, drawn[:, 0]]
    for step in range(1, max_bounces):
        active = step < bounces
        factor = transport.transfer[drawn[:, step - 1], drawn[:, step]]
        weight = np.where(active, weight * factor, weight)
    last = drawn[np.arange(candidates), bounces - 1]
    # target / proposal: the proposal draws each material uniformly at every bounce
    weight = weight * transport.visibility[last] * float(len(materials)) ** bounces
    if not np.any(weight > 0):
        raise SharpRGBError("the scene's geometry gives no path between its lights, "
                            "materials and camera any weight")
    kept = rng.choice(candidates, size=count, replace=True, p=weight / weight.sum())
    return path_set(materials, lights, material_indices(drawn, bounces)[kept],
                    light_index[kept], seed)
