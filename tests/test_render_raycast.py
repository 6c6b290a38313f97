"""The level-by-level hierarchy build gives the tree the one-node-at-a-time build gives."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from sharprgb.render.raycast import LEAF_SIZE, TriangleBVH


def depth_first_build(vertices: np.ndarray, faces: np.ndarray, leaf_size: int = LEAF_SIZE):
    """The straightforward build (an explicit stack, one node per step): the reference."""
    corners = vertices[faces]
    tri_min, tri_max, centroids = corners.min(axis=1), corners.max(axis=1), corners.mean(axis=1)
    order = np.arange(len(faces))
    box_min, box_max, left, right, start, count = [None], [None], [-1], [-1], [0], [0]
    stack = [(0, 0, len(faces))]
    while stack:
        node, first, last = stack.pop()
        index = order[first:last]
        box_min[node], box_max[node] = tri_min[index].min(axis=0), tri_max[index].max(axis=0)
        if last - first <= leaf_size:
            start[node], count[node] = first, last - first
            continue
        spread = centroids[index].max(axis=0) - centroids[index].min(axis=0)
        axis = int(np.argmax(spread))
        middle = (last - first) // 2
        order[first:last] = index[np.argsort(centroids[index, axis], kind="stable")]
        children = []
        for bounds in ((first, first + middle), (first + middle, last)):
            children.append(len(box_min))
            box_min.append(None), box_max.append(None), left.append(-1), right.append(-1)
            start.append(0), count.append(0)
            stack.append((children[-1], *bounds))
        left[node], right[node] = children
    return {"box_min": np.array(box_min), "box_max": np.array(box_max), "left": left,
            "right": right, "start": start, "count": count, "order": order}


def meshes():
    sphere = trimesh.creation.icosphere(subdivisions=3)
    yield "icosphere", np.asarray(sphere.vertices), np.asarray(sphere.faces)
    box = trimesh.creation.box()
    yield "box", np.asarray(box.vertices), np.asarray(box.faces)
    rng = np.random.default_rng(7)
    # Ties everywhere: centroids on a coarse grid, so the stable order decides the splits.
    vertices = np.round(rng.uniform(-1, 1, (300, 3)), 1)
    yield "grid soup", vertices, rng.integers(0, 300, (257, 3))
    yield "one triangle", np.eye(3), np.array([[0, 1, 2]])


@pytest.mark.parametrize("leaf_size", [1, LEAF_SIZE, 5])
@pytest.mark.parametrize("name, vertices, faces", list(meshes()))
def test_build_matches_the_depth_first_build(name, vertices, faces, leaf_size):
    built = TriangleBVH.build(vertices, faces, leaf_size)
    reference = depth_first_build(vertices.astype(np.float64), faces, leaf_size)
    pad = 1e-9 * max(1.0, float(np.abs(vertices).max()))
    np.testing.assert_array_equal(built.order, reference["order"])
    for field in ("left", "right", "start", "count"):
        np.testing.assert_array_equal(getattr(built, field), reference[field], err_msg=field)
    np.testing.assert_array_equal(built.box_min, reference["box_min"] - pad)
    np.testing.assert_array_equal(built.box_max, reference["box_max"] + pad)
