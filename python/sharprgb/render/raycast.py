"""Exact float64 ray casting against triangles: Möller–Trumbore and a bounding-volume hierarchy.

The rasterizer decides which triangle covers a pixel; everything a rasterizer cannot answer at
float64 precision (the hard pixels at triangle edges, shadow rays, the mirror bounce) is cast
here.  The hierarchy is traversed breadth-first over *all* rays at once (a "wavefront"), so
the loop runs once per tree level, not once per ray, and numpy does the work.

Results are deterministic: among hits at the same distance the lowest triangle index wins.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["TriangleBVH", "Raycaster", "intersect_triangles", "LEAF_SIZE"]

#: Most triangles in a leaf of the hierarchy.
LEAF_SIZE = 2


def intersect_triangles(
    origins: np.ndarray,
    directions: np.ndarray,
    v0: np.ndarray,
    edge1: np.ndarray,
    edge2: np.ndarray,
    front_only: bool,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Möller–Trumbore ray/triangle intersection, one ray per triangle (all shape (n, 3)).

    Parameters
    ----------
    origins, directions
        The rays; directions need not be unit length (``t`` is then in their units).
    v0, edge1, edge2
        Each triangle's first vertex and its edges ``v1 - v0``, ``v2 - v0``.
    front_only
        Count only triangles whose counter-clockwise side faces the ray (as OpenGL culls).

    Returns
    -------
    t, u, v
        Ray parameter and barycentrics of the hit; ``t`` is ``inf`` where there is none.

    Examples
    --------
    >>> o = np.array([[0.2, 0.2, 1.0]]); d = np.array([[0.0, 0.0, -1.0]])
    >>> tri = np.array([[0.0, 0.0, 0.0]]), np.array([[1.0, 0, 0]]), np.array([[0.0, 1, 0]])
    >>> float(intersect_triangles(o, d, *tri, front_only=True)[0][0])
    1.0
    """
    dx, dy, dz = directions[:, 0], directions[:, 1], directions[:, 2]
    ax, ay, az = edge1[:, 0], edge1[:, 1], edge1[:, 2]
    bx, by, bz = edge2[:, 0], edge2[:, 1], edge2[:, 2]
    px, py, pz = dy * bz - dz * by, dz * bx - dx * bz, dx * by - dy * bx
    det = ax * px + ay * py + az * pz
    sx, sy, sz = (origins[:, i] - v0[:, i] for i in range(3))
    qx, qy, qz = sy * az - sz * ay, sz * ax - sx * az, sx * ay - sy * ax
    with np.errstate(divide="ignore", invalid="ignore"):
        inv_det = 1.0 / det
        u = (sx * px + sy * py + sz * pz) * inv_det
        v = (dx * qx + dy * qy + dz * qz) * inv_det
        t = (bx * qx + by * qy + bz * qz) * inv_det
    facing = det > 0 if front_only else det != 0
    hit = facing & (u >= 0) & (v >= 0) & (u + v <= 1) & np.isfinite(t)
    return np.where(hit, t, np.inf), u, v


@dataclass(frozen=True, eq=False)
class TriangleBVH:
    """A bounding-volume hierarchy over triangles, for exact closest-hit and any-hit queries.

    Build it with :meth:`build`.  Node ``i`` is a leaf when ``left[i] < 0``; its triangles are
    ``order[start[i]:start[i] + count[i]]``.

    Examples
    --------
    >>> import trimesh
    >>> sphere = trimesh.creation.icosphere(subdivisions=2)
    >>> bvh = TriangleBVH.build(np.asarray(sphere.vertices), np.asarray(sphere.faces))
    >>> origin, direction = np.array([[0.0, 0, 3]]), np.array([[0.0, 0, -1]])
    >>> t, face, u, v = Raycaster([bvh]).closest_hit(origin, direction)
    >>> bool(2.0 <= t[0] < 2.1)  # the flat facets lie inside the unit sphere
    True
    """

    v0: np.ndarray
    edge1: np.ndarray
    edge2: np.ndarray
    box_min: np.ndarray
    box_max: np.ndarray
    left: np.ndarray
    right: np.ndarray
    start: np.ndarray
    count: np.ndarray
    order: np.ndarray

    @classmethod
    def build(
        cls, vertices: np.ndarray, faces: np.ndarray, leaf_size: int = LEAF_SIZE
    ) -> TriangleBVH:
        """Build the hierarchy by median splits along the widest axis of the centroids.

        Each node's triangles are stably sorted along that axis and halved.  The nodes of one
        depth are split together (one segmented sort per level, not one per node); nodes are
        then numbered as a depth-first build that pushes both children would number them.
        """
        vertices = np.asarray(vertices, dtype=np.float64)
        faces = np.asarray(faces, dtype=np.int64)
        corners = vertices[faces]
        tri_min = corners.min(axis=1)
        tri_max = corners.max(axis=1)
        centroids = corners.mean(axis=1)
        order = np.arange(len(faces))
        # Structural nodes in level order: their range of ``order``, box and children.
        firsts, lasts, lows, highs, kids = [], [], [], [], []
        level = (np.array([0]), np.array([len(faces)]))
        nodes = 0
        while level[0].size:
            first, last = level
            nodes += first.size  # the next level's first node
            sizes = last - first
            segment = np.repeat(np.arange(first.size), sizes)
            positions = np.arange(sizes.sum()) - np.repeat(np.cumsum(sizes) - sizes, sizes) \
                + np.repeat(first, sizes)
            index = order[positions]
            offsets = np.cumsum(sizes) - sizes
            firsts.append(first), lasts.append(last)
            lows.append(np.minimum.reduceat(tri_min[index], offsets))
            highs.append(np.maximum.reduceat(tri_max[index], offsets))
            split = sizes > leaf_size
            children = np.full((first.size, 2), -1, dtype=np.int64)
            if split.any():
                spread = (np.maximum.reduceat(centroids[index], offsets)
                          - np.minimum.reduceat(centroids[index], offsets))
                axis = np.argmax(spread, axis=1)
                inner = split[segment]
                key = centroids[index[inner], axis[segment[inner]]]
                ranked = np.lexsort((key, segment[inner]))  # stable within each node
                order[positions[inner]] = index[inner][ranked]
                middle = first[split] + sizes[split] // 2
                count = int(split.sum())
                children[split, 0] = nodes + 2 * np.arange(count)
                children[split, 1] = nodes + 2 * np.arange(count) + 1
                level = (np.stack([first[split], middle], axis=1).reshape(-1),
                         np.stack([middle, last[split]], axis=1).reshape(-1))
            else:
                level = (np.array([], dtype=np.int64), np.array([], dtype=np.int64))
            kids.append(children)
        first, last = np.concatenate(firsts), np.concatenate(lasts)
        low, high, kids = np.concatenate(lows), np.concatenate(highs), np.concatenate(kids)
        # Number the nodes as the depth-first build does: a node's two children get the next
        # two numbers when it is split; the right one (pushed last) is split first.
        number = np.zeros(len(first), dtype=np.int64)
        stack, counter = [0], 1
        kid_list = kids.tolist()
        while stack:
            left_kid, right_kid = kid_list[stack.pop()]
            if left_kid < 0:
                continue
            number[left_kid], number[right_kid] = counter, counter + 1
            counter += 2
            stack += (left_kid, right_kid)
        leaf = kids[:, 0] < 0
        box_min, box_max = np.empty_like(low), np.empty_like(high)
        box_min[number], box_max[number] = low, high
        left = np.full(len(first), -1, dtype=np.int64)
        right = np.full(len(first), -1, dtype=np.int64)
        left[number[~leaf]] = number[kids[~leaf, 0]]
        right[number[~leaf]] = number[kids[~leaf, 1]]
        start = np.zeros(len(first), dtype=np.int64)
        count = np.zeros(len(first), dtype=np.int64)
        start[number[leaf]] = first[leaf]
        count[number[leaf]] = (last - first)[leaf]
        v0 = corners[:, 0]
        pad = 1e-9 * max(1.0, float(np.abs(vertices).max()))
        return cls(
            v0=v0,
            edge1=corners[:, 1] - v0,
            edge2=corners[:, 2] - v0,
            box_min=box_min - pad,
            box_max=box_max + pad,
            left=left,
            right=right,
            start=start,
            count=count,
            order=order,
        )

    def _boxes_hit(self, origins, inverse, node, ray, limit):
        t_near = np.zeros(ray.size)
        t_far = limit[ray].copy()
        for axis in range(3):
            o = origins[ray, axis]
            inv = inverse[ray, axis]
            a = (self.box_min[node, axis] - o) * inv
            b = (self.box_max[node, axis] - o) * inv
            np.maximum(t_near, np.minimum(a, b), out=t_near)
            np.minimum(t_far, np.maximum(a, b), out=t_far)
        return t_near <= t_far

    def traverse(
        self,
        origins: np.ndarray,
        inverse: np.ndarray,
        directions: np.ndarray,
        ray: np.ndarray,
        t_min: np.ndarray,
        best_t: np.ndarray,
        best_face: np.ndarray,
        best_u: np.ndarray,
        best_v: np.ndarray,
        front_only: bool,
        any_hit: bool,
        face_offset: int = 0,
    ) -> None:
        """Update the running best hit (``best_*``, indexed by ray) of rays ``ray`` in place.

        ``inverse`` is ``1 / directions`` with zero components replaced by a huge finite
        number, so slab tests never produce NaN.
        """
        node = np.zeros(ray.size, dtype=np.int64)
        while ray.size:
            keep = self._boxes_hit(origins, inverse, node, ray, best_t)
            if any_hit:
                keep &= best_face[ray] < 0
            ray, node = ray[keep], node[keep]
            leaf = self.left[node] < 0
            leaf_ray, leaf_node = ray[leaf], node[leaf]
            if leaf_ray.size:
                counts = self.count[leaf_node]
                pair_ray = np.repeat(leaf_ray, counts)
                offsets = np.arange(pair_ray.size) - np.repeat(np.cumsum(counts) - counts, counts)
                face = self.order[np.repeat(self.start[leaf_node], counts) + offsets]
                t, u, v = intersect_triangles(
                    origins[pair_ray], directions[pair_ray],
                    self.v0[face], self.edge1[face], self.edge2[face], front_only,
                )
                face = face + face_offset
                valid = (t > t_min[pair_ray]) & (t < best_t[pair_ray])
                if np.any(valid):
                    _keep_best(
                        pair_ray[valid], face[valid], t[valid], u[valid], v[valid],
                        best_t, best_face, best_u, best_v,
                    )
            inner = ~leaf
            ray = np.concatenate([ray[inner], ray[inner]])
            node = np.concatenate([self.left[node[inner]], self.right[node[inner]]])



def _keep_best(ray, face, t, u, v, best_t, best_face, best_u, best_v) -> None:
    """Fold candidate hits into the running best: closest first, then lowest triangle index."""
    ranked = np.lexsort((face, t, ray))
    first = ranked[np.r_[True, np.diff(ray[ranked]) != 0]]
    winners = ray[first]
    tie = t[first] == best_t[winners]
    better = (t[first] < best_t[winners]) | (
        tie & ((best_face[winners] < 0) | (face[first] < best_face[winners]))
    )
    first, winners = first[better], winners[better]
    best_t[winners] = t[first]
    best_face[winners] = face[first]
    best_u[winners] = u[first]
    best_v[winners] = v[first]


class Raycaster:
    """Rays against several hierarchies (one per object), with global triangle indices.

    Object ``i``'s triangles are numbered from the total count of the objects before it, so
    ``face`` indexes the concatenation of all objects' triangles.  One hierarchy per object
    keeps a huge wall's box from swallowing the small triangles of a sphere.
    """

    def __init__(self, hierarchies: list[TriangleBVH]) -> None:
        self.hierarchies = list(hierarchies)
        sizes = [len(h.order) for h in self.hierarchies]
        self.offsets = np.concatenate([[0], np.cumsum(sizes)[:-1]]).astype(np.int64)

    def _cast(self, origins, directions, t_min, t_max, front_only, any_hit):
        origins = np.ascontiguousarray(origins, dtype=np.float64)
        directions = np.ascontiguousarray(directions, dtype=np.float64)
        rays = len(origins)
        best_t = np.array(np.broadcast_to(np.asarray(t_max, dtype=np.float64), (rays,)))
        t_min = np.broadcast_to(np.asarray(t_min, dtype=np.float64), (rays,))
        best_face = np.full(rays, -1, dtype=np.int64)
        best_u = np.zeros(rays)
        best_v = np.zeros(rays)
        tiny = np.where(directions < 0, -1e-300, 1e-300)
        inverse = 1.0 / np.where(np.abs(directions) < 1e-300, tiny, directions)
        everyone = np.arange(rays)
        for hierarchy, offset in zip(self.hierarchies, self.offsets, strict=True):
            ray = everyone if not any_hit else everyone[best_face < 0]
            hierarchy.traverse(
                origins, inverse, directions, ray, t_min, best_t, best_face, best_u, best_v,
                front_only, any_hit, int(offset),
            )
        return best_t, best_face, best_u, best_v

    def closest_hit(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        t_min: float | np.ndarray = 0.0,
        t_max: float | np.ndarray = np.inf,
        front_only: bool = True,
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Nearest hit of each ray within ``(t_min, t_max)``.

        Returns
        -------
        t, face, u, v
            Distance (``inf`` for a miss), global triangle index (-1 for a miss), barycentrics.
        """
        t, face, u, v = self._cast(origins, directions, t_min, t_max, front_only, False)
        t[face < 0] = np.inf
        return t, face, u, v

    def occluded(
        self,
        origins: np.ndarray,
        directions: np.ndarray,
        t_min: float | np.ndarray = 0.0,
        t_max: float | np.ndarray = 1.0,
    ) -> np.ndarray:
        """Whether any triangle (either side) lies on each ray within ``(t_min, t_max)``."""
        return self._cast(origins, directions, t_min, t_max, False, True)[1] >= 0
