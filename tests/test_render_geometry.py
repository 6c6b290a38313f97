"""The visibility buffer, shadows and mirror bounce against an independent brute-force ray cast.

The reference intersects every ray with every triangle of the same meshes by a different
formulation (ray/plane distance, then three edge-side tests) in float64, with no hierarchy
and no rasterizer.  The scene is ward2002 with coarser spheres, at 48×48, to stay fast.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from sharprgb.render.geometry import RAY_EPSILON, camera_rays, compute_view, scene_mesh
from sharprgb.render.raycast import Raycaster, TriangleBVH
from sharprgb.render.scene import load_scene

WARD = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"
SIZE = 48


@pytest.fixture(scope="module")
def view(coarse_scene):
    return compute_view(coarse_scene, SIZE)


def brute_force(mesh, origins, directions, t_min, t_max, front_only):
    """Nearest hit per ray over all triangles: (t, face); t = inf, face = -1 for a miss."""
    a = mesh.vertices[mesh.faces[:, 0]]
    b = mesh.vertices[mesh.faces[:, 1]]
    c = mesh.vertices[mesh.faces[:, 2]]
    normal = np.cross(b - a, c - a)
    best_t = np.full(len(origins), np.inf)
    best_face = np.full(len(origins), -1)
    for i, (o, d) in enumerate(zip(origins, directions, strict=True)):
        denominator = normal @ d
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.einsum("ij,ij->i", normal, a - o) / denominator
        p = o + t[:, None] * d
        inside = (
            (np.einsum("ij,ij->i", np.cross(b - a, p - a), normal) >= 0)
            & (np.einsum("ij,ij->i", np.cross(c - b, p - b), normal) >= 0)
            & (np.einsum("ij,ij->i", np.cross(a - c, p - c), normal) >= 0)
        )
        facing = denominator < 0 if front_only else denominator != 0
        ok = facing & inside & (t > t_min) & (t < t_max)
        if np.any(ok):
            j = np.flatnonzero(ok)[np.argmin(t[ok])]
            best_t[i], best_face[i] = t[j], j
    return best_t, best_face


def test_primary_hits_match_a_brute_force_cast(coarse_scene, view):
    mesh = scene_mesh(coarse_scene)
    origin, directions = camera_rays(coarse_scene, SIZE, SIZE)
    origins = np.broadcast_to(origin, directions.shape)
    t, face = brute_force(mesh, origins, directions, 0.0, np.inf, front_only=True)
    assert np.all(face >= 0)
    # Same surface at every pixel; same hit point to float64 rounding (different formulas).
    np.testing.assert_array_equal(view.primary.surface, mesh.face_surface[face])
    np.testing.assert_allclose(view.primary.distance, t, rtol=1e-12)
    np.testing.assert_allclose(view.primary.position, origins + t[:, None] * directions,
                               atol=1e-12)
    # The rasterizer settles most pixels (at 48² a fifth lie next to an edge); exact casts
    # only the hard ones.
    stats = view.stats
    assert stats["pixels_rasterized"] + stats["pixels_cast"] == SIZE * SIZE
    assert stats["pixels_rasterized"] > 0.75 * SIZE * SIZE
    assert stats["pixels_missed"] == 0


def test_shadows_match_a_brute_force_segment_test(coarse_scene, view):
    mesh = scene_mesh(coarse_scene)
    points = view.primary
    for index, light in enumerate(coarse_scene.lights):
        to_light = light.position - points.position
        facing = (np.einsum("ij,ij->i", points.normal, to_light) > 0) & (
            np.einsum("ij,ij->i", points.geometric_normal, to_light) > 0
        )
        candidates = np.flatnonzero(facing)
        _, blocker = brute_force(mesh, points.position[candidates], to_light[candidates],
                                 RAY_EPSILON, 1 - RAY_EPSILON, front_only=False)
        expected = np.zeros(len(points), dtype=bool)
        expected[candidates[blocker < 0]] = True
        np.testing.assert_array_equal(view.direct[:, index] > 0, expected)
        # Both spheres cast a shadow on the floor in view.
        assert 0 < np.sum(facing & ~expected) < np.sum(facing)
        lit = expected
        distance2 = np.einsum("ij,ij->i", to_light, to_light)[lit]
        cosine = np.einsum("ij,ij->i", points.normal[lit], to_light[lit]) / np.sqrt(distance2)
        np.testing.assert_allclose(
            view.direct[lit, index], cosine / distance2 * light.lumens / (4 * np.pi), rtol=1e-13
        )


def test_mirror_bounce_matches_a_brute_force_cast(coarse_scene, view):
    mesh = scene_mesh(coarse_scene)
    mirror = view.mirror
    kinds = {s.name: coarse_scene.materials[s.material].kind for s in coarse_scene.surfaces}
    names = [s.name for s in coarse_scene.surfaces]
    specular = {i for i, n in enumerate(names) if kinds[n] != "diffuse"}
    np.testing.assert_array_equal(
        np.sort(mirror), np.flatnonzero(np.isin(view.primary.surface, list(specular)))
    )
    d = view.directions[mirror]
    n = view.primary.normal[mirror]
    bounce = d - 2 * np.einsum("ij,ij->i", d, n)[:, None] * n
    bounce /= np.linalg.norm(bounce, axis=1, keepdims=True)
    t, face = brute_force(mesh, view.primary.position[mirror], bounce, RAY_EPSILON, np.inf,
                          front_only=True)
    np.testing.assert_array_equal(view.reflected.surface, np.where(face >= 0,
                                  mesh.face_surface[np.maximum(face, 0)], -1))
    hit = face >= 0
    np.testing.assert_allclose(view.reflected.distance[hit], t[hit], rtol=1e-11)
    # The gold sphere mirrors the room, including the near wall behind the camera.
    gold = names.index("gold sphere")
    seen = set(view.reflected.surface[view.primary.surface[mirror] == gold].tolist())
    assert names.index("room.front") in seen and names.index("room.left") in seen


def test_camera_centre_ray_looks_at_the_target(coarse_scene):
    origin, directions = camera_rays(coarse_scene, 2, 2)
    camera = coarse_scene.camera
    target = (camera.look_at - camera.position) / np.linalg.norm(camera.look_at - camera.position)
    centre = directions.sum(axis=0)
    np.testing.assert_allclose(centre / np.linalg.norm(centre), target, atol=1e-15)
    np.testing.assert_array_equal(origin, camera.position)
    # Row 0 is the top of the image: its rays point further up than the last row's.
    assert directions[0, 1] > directions[-1, 1]


def test_raycaster_on_random_rays():
    rng = np.random.default_rng(7)
    import trimesh

    parts = [trimesh.creation.icosphere(subdivisions=2, radius=r) for r in (0.5, 0.3)]
    parts[1].apply_translation([0.6, 0.1, 0.0])
    vertices = [np.asarray(p.vertices) for p in parts]
    faces = [np.asarray(p.faces) for p in parts]
    caster = Raycaster([TriangleBVH.build(v, f) for v, f in zip(vertices, faces, strict=True)])

    class Soup:
        pass

    soup = Soup()
    soup.vertices = np.concatenate(vertices)
    soup.faces = np.concatenate([faces[0], faces[1] + len(vertices[0])])
    origins = rng.uniform(-2, 2, (300, 3))
    directions = rng.uniform(-0.6, 0.9, (300, 3)) - origins
    t, face, _, _ = caster.closest_hit(origins, directions, 0.0, np.inf, front_only=False)
    t_ref, face_ref = brute_force(soup, origins, directions, 0.0, np.inf, front_only=False)
    assert np.sum(face_ref >= 0) > 30
    np.testing.assert_array_equal(face >= 0, face_ref >= 0)
    np.testing.assert_allclose(t[face >= 0], t_ref[face_ref >= 0], rtol=1e-12)
    blocked = caster.occluded(origins, directions, 0.0, 1.0)
    _, face_segment = brute_force(soup, origins, directions, 0.0, 1.0, front_only=False)
    np.testing.assert_array_equal(blocked, face_segment >= 0)


def test_wide_image_matches_brute_force(tmp_path):
    # A 3:2 camera: the rasterizer's aspect and the float64 rays must agree off-centre too.
    path = tmp_path / "wide.toml"
    path.write_text(WARD.read_text().replace("subdivisions = 5", "subdivisions = 2")
                    .replace("aspect = 1.0", "aspect = 1.5"))
    scene = load_scene(path)
    view = compute_view(scene, 36)
    assert (view.width, view.height) == (36, 24)
    mesh = scene_mesh(scene)
    origin, directions = camera_rays(scene, 36, 24)
    t, face = brute_force(mesh, np.broadcast_to(origin, directions.shape), directions, 0.0,
                          np.inf, front_only=True)
    np.testing.assert_array_equal(view.primary.surface, mesh.face_surface[face])
    np.testing.assert_allclose(view.primary.distance, t, rtol=1e-12)
    assert view.stats["pixels_rasterized"] > 0.7 * 36 * 24
