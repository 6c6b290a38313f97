"""Paths weighted by a scene's geometry (`sharprgb.basis.scene_weights`), on ward2002."""

from __future__ import annotations

import numpy as np
import pytest

from sharprgb.basis.paths import materials_on_grid
from sharprgb.basis.scene_weights import sample_scene_paths, scene_transport
from sharprgb.commands.basis import _scene_materials
from sharprgb.render.scene import load_scene


@pytest.fixture(scope="module")
def scene():
    return load_scene("ward2002")


@pytest.fixture(scope="module")
def model(scene):
    names, spectra, lights, _ = _scene_materials(scene)
    materials = materials_on_grid(names, spectra)
    return materials, tuple(lights), scene_transport(scene, names, rays=4096, seed=1)


def _areas(scene, names) -> np.ndarray:
    from sharprgb.render.geometry import scene_mesh

    mesh = scene_mesh(scene)
    area = 0.5 * np.linalg.norm(np.cross(mesh.edge1, mesh.edge2), axis=1)
    material = np.array([names.index(s.material) if s.material in names else -1
                         for s in scene.surfaces])[mesh.face_surface]
    return np.array([area[material == i].sum() for i in range(len(names))])


def test_form_factors_obey_closure_reciprocity_and_flatness(scene, model) -> None:
    """Closed-form facts of radiosity, independent of the sampler: in the closed room every
    row sums to 1; A_i F_ij = A_j F_ji; a flat wall and a convex sphere see none of
    themselves."""
    materials, _, transport = model
    names = list(materials.names)
    rows = transport.transfer.sum(axis=1)
    np.testing.assert_allclose(rows, 1.0, atol=0.02)  # a few rays slip through seams
    areas = _areas(scene, names)
    flux = areas[:, None] * transport.transfer
    walls = [names.index(n) for n in ("neutral8", "red", "blue", "blue_flower")]
    for i in walls:
        for j in walls:
            if i < j:
                # 4096 rays per surface: a few percent of Monte Carlo error
                assert flux[i, j] == pytest.approx(flux[j, i], rel=0.1), (names[i], names[j])
    for flat_or_convex in ("red", "blue", "blue_flower", "gold", "green_plastic"):
        assert transport.transfer[names.index(flat_or_convex), names.index(flat_or_convex)] == 0
    assert (transport.emission.sum(axis=1) <= 1 + 1e-12).all()
    assert transport.visibility.sum() == pytest.approx(1.0)  # the camera is inside the room


def test_scene_paths_follow_the_geometry(model) -> None:
    materials, lights, transport = model
    names = list(materials.names)
    paths = sample_scene_paths(materials, lights, transport, 4, 3000, seed=5)
    again = sample_scene_paths(materials, lights, transport, 4, 3000, seed=5)
    np.testing.assert_array_equal(paths.indices, again.indices)  # the seed fixes them
    np.testing.assert_array_equal(paths.reference_XYZ, again.reference_XYZ)
    indices = paths.indices
    last = indices[np.arange(len(paths)), paths.bounces - 1]
    invisible = np.flatnonzero(transport.visibility == 0)
    assert not np.isin(last, invisible).any()  # the eye never sees them last
    for flat in ("red", "blue"):
        k = names.index(flat)
        consecutive = (indices[:, :-1] == k) & (indices[:, 1:] == k)
        assert not consecutive.any(), flat  # a wall cannot light itself
    # equal-power lamps: about half the paths each (binomial, 3000 paths: 5 sigma = 0.046)
    assert abs(np.mean(paths.light_index == 0) - 0.5) < 0.05
    # the most common first bounce is where most of the dominant lamp's flux lands
    first = indices[paths.light_index == 0, 0]
    assert np.bincount(first, minlength=len(names)).argmax() == transport.emission[0].argmax()
