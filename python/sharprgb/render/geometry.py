"""What each pixel sees, in float64: pyrender's visibility buffer refined by exact ray casts.

pyrender (headless EGL) rasterizes a *visibility buffer*: per pixel, the surface id and the
triangle id (``gl_PrimitiveID``), nothing else, with multisampling off.  Every number the
shading uses is then computed in float64 from the pixel-centre ray: the ray is intersected
with the triangle the rasterizer chose (Möller–Trumbore), and wherever that cannot be trusted
(the triangle misses the ray, or the 3×3 neighbourhood holds another surface: silhouettes and
edges, where llvmpipe's sub-pixel snapping hands a pixel to a neighbour) the ray is cast
against the whole scene by :class:`~sharprgb.render.raycast.Raycaster`.  Shadow rays toward
each point light and the one mirror bounce off specular surfaces are exact casts too.

The result, :class:`ViewGeometry`, is computed once per view and shared by every shading.
"""

from __future__ import annotations

import collections
import collections.abc
import fractions
import math
import os
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.memory import TRIANGLE_BYTES, require
from sharprgb.render.raycast import Raycaster, TriangleBVH, intersect_triangles
from sharprgb.render.scene import Scene

__all__ = [
    "SceneMesh",
    "SurfacePoints",
    "ViewGeometry",
    "scene_mesh",
    "camera_rays",
    "VisibilityRasterizer",
    "surface_points",
    "direct_factors",
    "compute_view",
    "import_pyrender",
    "RAY_EPSILON",
]

#: Shadow and bounce rays start this far (in ray-parameter units) from their surface.
RAY_EPSILON = 1e-9

# Writes the surface id (R, from pyrender's segmentation color) and the triangle id packed
# into G, B, A; read back as 8-bit RGBA, which is exact for integers.
_ID_FRAGMENT_SHADER = """#version 330 core
uniform vec3 color;
out vec4 frag_color;
void main()
{
    int p = gl_PrimitiveID;
    frag_color = vec4(color.r, float((p >> 16) & 255) / 255.0,
                      float((p >> 8) & 255) / 255.0, float(p & 255) / 255.0);
}
"""


def import_pyrender():
    """Import pyrender on headless EGL, with the shims its pinned dependencies need.

    ``PYOPENGL_PLATFORM`` defaults to ``egl`` (it must be set before OpenGL is imported).
    pyrender 0.1.45 pins networkx 2.2, which imports names that Python 3.10 and numpy 2
    removed, and its own ``mesh.py`` uses ``np.infty``: the missing names are lent for the
    import only (networkx binds them at import time), except ``np.infty``, which pyrender
    looks up at run time.  (A networkx release that supports Python 3.11 would need none of
    this; pyrender only uses ``DiGraph`` and ``shortest_path``.)
    """
    os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    lent: list[tuple[object, str]] = []

    def lend(module, name, value):
        if name not in vars(module):
            setattr(module, name, value)
            lent.append((module, name))

    for name in ("Mapping", "MutableMapping", "Set", "Iterable", "Sequence", "MutableSet",
                 "Callable"):
        lend(collections, name, getattr(collections.abc, name))
    lend(fractions, "gcd", math.gcd)
    for name, value in (("float_", np.float64), ("complex_", np.complex128), ("int", int),
                        ("float", float), ("complex", complex), ("object", object),
                        ("str", str), ("unicode", str)):
        lend(np, name, value)
    if "infty" not in vars(np):
        np.infty = np.inf
    if "networkx" not in sys.modules:
        # trimesh tries networkx at import and leaves half-imported submodules when it fails.
        for name in [m for m in sys.modules if m.startswith("networkx.")]:
            del sys.modules[name]
    try:
        import pyrender
    except Exception as error:  # OpenGL reports a missing libGL/libEGL in several types
        raise SharpRGBError(
            f"cannot import pyrender on EGL: {error}; on Debian install libegl1 libgl1 "
            "libgl1-mesa-dri"
        ) from None
    finally:
        for module, name in lent:
            delattr(module, name)
    return pyrender


@dataclass(frozen=True, eq=False)
class SceneMesh:
    """Every surface's triangles in one float64 soup, with an exact ray caster over them.

    Attributes
    ----------
    vertices, faces, normals
        Concatenated vertices, triangles (global vertex indices) and shading normals.
    face_surface
        Surface index of each triangle.
    surface_offsets
        First global triangle of each surface (length surfaces + 1).
    v0, edge1, edge2
        Each triangle's first vertex and edges, exactly as every intersection uses them.
    face_normals
        Unit geometric normals (counter-clockwise side).
    raycaster
        One hierarchy per surface.
    """

    vertices: np.ndarray
    faces: np.ndarray
    normals: np.ndarray
    face_surface: np.ndarray
    surface_offsets: np.ndarray
    v0: np.ndarray
    edge1: np.ndarray
    edge2: np.ndarray
    face_normals: np.ndarray
    raycaster: Raycaster


def scene_mesh(scene: Scene) -> SceneMesh:
    """Gather the scene's surfaces into one :class:`SceneMesh`."""
    triangles = sum(len(surface.faces) for surface in scene.surfaces)
    require(triangles * TRIANGLE_BYTES, f"the scene's {triangles:,} triangles", scene.path,
            "use fewer sphere subdivisions or smaller meshes")
    vertices, faces, normals, face_surface, hierarchies = [], [], [], [], []
    vertex_offset = 0
    for index, surface in enumerate(scene.surfaces):
        vertices.append(surface.vertices)
        faces.append(surface.faces + vertex_offset)
        normals.append(surface.normals)
        face_surface.append(np.full(len(surface.faces), index, dtype=np.int64))
        hierarchies.append(TriangleBVH.build(surface.vertices, surface.faces))
        vertex_offset += len(surface.vertices)
    vertices = np.concatenate(vertices).astype(np.float64)
    faces = np.concatenate(faces).astype(np.int64)
    normals = np.concatenate(normals).astype(np.float64)
    face_surface = np.concatenate(face_surface)
    sizes = [len(s.faces) for s in scene.surfaces]
    corners = vertices[faces]
    v0 = corners[:, 0]
    edge1 = corners[:, 1] - v0
    edge2 = corners[:, 2] - v0
    cross = np.cross(edge1, edge2)
    face_normals = cross / np.linalg.norm(cross, axis=1, keepdims=True)
    return SceneMesh(
        vertices, faces, normals, face_surface,
        np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64),
        v0, edge1, edge2, face_normals, Raycaster(hierarchies),
    )


def camera_rays(scene: Scene, width: int, height: int) -> tuple[np.ndarray, np.ndarray]:
    """Origin (3,) and unit directions (height*width, 3) of the pixel-centre rays, row-major.

    Row 0 is the top of the image, as pyrender reads it back.
    """
    camera = scene.camera
    pose = camera.pose()
    tan_half = math.tan(math.radians(camera.fov_y) / 2)
    columns = (2 * (np.arange(width) + 0.5) / width - 1) * tan_half * (width / height)
    rows = (1 - 2 * (np.arange(height) + 0.5) / height) * tan_half
    x, y = np.meshgrid(columns, rows)
    local = np.stack([x, y, -np.ones_like(x)], axis=-1).reshape(-1, 3)
    directions = local @ pose[:3, :3].T
    directions /= np.linalg.norm(directions, axis=1, keepdims=True)
    return pose[:3, 3].copy(), directions


class VisibilityRasterizer:
    """One pyrender ``OffscreenRenderer`` drawing surface and triangle ids.

    A mesh can live in one GL context only, so one instance serves every render of a view.
    ``SEG`` mode disables multisampling and culls back faces (rooms must face inward).
    """

    def __init__(self, scene: Scene, width: int, height: int) -> None:
        pyrender = import_pyrender()
        from pyrender.shader_program import ShaderProgramCache

        self._pyrender = pyrender
        self._shader_dir = tempfile.TemporaryDirectory(prefix="sharprgb-shaders-")
        folder = Path(self._shader_dir.name)
        stock = Path(pyrender.__file__).parent / "shaders" / "segmentation.vert"
        (folder / "segmentation.vert").write_text(stock.read_text())
        (folder / "segmentation.frag").write_text(_ID_FRAGMENT_SHADER)
        camera = scene.camera
        self.scene = pyrender.Scene(bg_color=[0, 0, 0, 0])
        self.seg_node_map = {}
        for index, surface in enumerate(scene.surfaces):
            primitive = pyrender.Primitive(
                positions=surface.vertices.astype(np.float32),
                indices=surface.faces.astype(np.uint32),
                mode=pyrender.constants.GLTF.TRIANGLES,
            )
            node = self.scene.add(pyrender.Mesh([primitive]))
            self.seg_node_map[node] = (index + 1, 0, 0)
        self.camera = pyrender.PerspectiveCamera(
            yfov=math.radians(camera.fov_y), aspectRatio=width / height,
            znear=camera.znear, zfar=camera.zfar,
        )
        self.camera_node = self.scene.add(self.camera, pose=camera.pose())
        try:
            self.renderer = pyrender.OffscreenRenderer(width, height)
        except Exception as error:  # EGL reports failures as assorted exception types
            self._shader_dir.cleanup()
            raise SharpRGBError(
                f"cannot open a headless OpenGL context (EGL): {error}; on Debian install "
                "libegl1 libgl1 libgl1-mesa-dri"
            ) from None
        self.renderer._renderer._program_cache = ShaderProgramCache(shader_dir=str(folder))

    def render(self) -> tuple[np.ndarray, np.ndarray]:
        """Surface index (-1 for background) and triangle index within it, each (H, W)."""
        flags = self._pyrender.RenderFlags.SEG | self._pyrender.RenderFlags.RGBA
        color, _ = self.renderer.render(self.scene, flags=flags, seg_node_map=self.seg_node_map)
        color = np.asarray(color).astype(np.int64)
        surface = color[..., 0] - 1
        triangle = (color[..., 1] << 16) | (color[..., 2] << 8) | color[..., 3]
        return surface, triangle

    def close(self) -> None:
        """Release the GL context and the shader folder."""
        self.renderer.delete()
        self._shader_dir.cleanup()

    def __enter__(self) -> VisibilityRasterizer:
        return self

    def __exit__(self, *exc) -> None:
        self.close()


@dataclass(frozen=True, eq=False)
class SurfacePoints:
    """Ray hits: where, on which triangle and surface, with which normals.

    ``surface`` is -1 (and the other fields zero) where the ray escaped.
    """

    position: np.ndarray
    normal: np.ndarray
    geometric_normal: np.ndarray
    face: np.ndarray
    surface: np.ndarray
    distance: np.ndarray

    def __len__(self) -> int:
        return len(self.surface)


def surface_points(
    mesh: SceneMesh, origins: np.ndarray, directions: np.ndarray,
    t: np.ndarray, face: np.ndarray, u: np.ndarray, v: np.ndarray,
) -> SurfacePoints:
    """Hit records from ray parameters and barycentrics (``face`` -1 for a miss)."""
    hit = face >= 0
    safe = np.where(hit, face, 0)
    distance = np.where(hit, t, 0.0)
    position = origins + distance[:, None] * directions
    corners = mesh.faces[safe]
    w = np.stack([1 - u - v, u, v], axis=1) * hit[:, None]
    normal = np.einsum("pk,pkc->pc", w, mesh.normals[corners])
    length = np.linalg.norm(normal, axis=1, keepdims=True)
    normal = np.divide(normal, length, out=np.zeros_like(normal), where=length > 0)
    geometric = mesh.face_normals[safe] * hit[:, None]
    position = np.where(hit[:, None], position, 0.0)
    return SurfacePoints(
        position, normal, geometric, np.where(hit, face, -1),
        np.where(hit, mesh.face_surface[safe], -1), distance,
    )


def direct_factors(mesh: SceneMesh, points: SurfacePoints, scene: Scene) -> np.ndarray:
    """Per point and light: visibility · cos θ / r² · (lumens / 4π), shape (points, lights).

    Multiplied by a light's unit-luminance spectrum (or color) and ρ/π this is the diffusely
    reflected radiance.  A point is lit where both the shading and the geometric normal face
    the light and the segment to it is clear (either side of a triangle blocks light).
    """
    factors = np.zeros((len(points), len(scene.lights)))
    hit = points.surface >= 0
    for index, light in enumerate(scene.lights):
        to_light = light.position - points.position
        distance2 = np.einsum("ij,ij->i", to_light, to_light)
        distance = np.sqrt(distance2)
        cos_shading = np.einsum("ij,ij->i", points.normal, to_light) / np.where(hit, distance, 1)
        cos_geometric = np.einsum("ij,ij->i", points.geometric_normal, to_light)
        candidate = np.flatnonzero(hit & (cos_shading > 0) & (cos_geometric > 0))
        blocked = mesh.raycaster.occluded(
            points.position[candidate], to_light[candidate], RAY_EPSILON, 1 - RAY_EPSILON
        )
        lit = candidate[~blocked]
        intensity = light.lumens / (4 * math.pi)
        factors[lit, index] = cos_shading[lit] / distance2[lit] * intensity
    return factors


@dataclass(frozen=True, eq=False)
class ViewGeometry:
    """Everything the shadings need about one view, in float64, in row-major pixel order.

    Attributes
    ----------
    width, height
        Image size.
    directions
        Unit pixel-centre ray directions (P, 3).
    primary
        What each pixel sees.
    direct
        (P, lights) direct factors at the primary points (:func:`direct_factors`).
    cos_view
        (P,) cosine between the shading normal and the direction to the camera.
    mirror
        Indices of the pixels whose surface is specular (plastic, conductor).
    reflected
        What the mirror ray of each of those pixels hits.
    reflected_direct
        (len(mirror), lights) direct factors there.
    stats
        Counts and timings: pixels settled by the rasterizer, by exact casts, misses.
    """

    width: int
    height: int
    directions: np.ndarray
    primary: SurfacePoints
    direct: np.ndarray
    cos_view: np.ndarray
    mirror: np.ndarray
    reflected: SurfacePoints
    reflected_direct: np.ndarray
    stats: dict = field(default_factory=dict)

    @property
    def pixels(self) -> int:
        """Number of pixels."""
        return self.width * self.height


def _neighbourhood_uniform(surface: np.ndarray) -> np.ndarray:
    padded = np.pad(surface, 1, mode="edge")
    height, width = surface.shape
    uniform = np.ones(surface.shape, dtype=bool)
    for dy in (0, 1, 2):
        for dx in (0, 1, 2):
            uniform &= padded[dy:dy + height, dx:dx + width] == surface
    return uniform


def _primary_hits(scene, mesh, width, height, origin, directions, stats):
    start = time.perf_counter()
    with VisibilityRasterizer(scene, width, height) as rasterizer:
        surface, triangle = rasterizer.render()
    stats["raster_s"] = time.perf_counter() - start
    start = time.perf_counter()
    surface_flat = surface.reshape(-1)
    drawn = surface_flat >= 0
    first_face = mesh.surface_offsets[np.maximum(surface_flat, 0)]
    face = np.where(drawn, first_face + triangle.reshape(-1), 0)
    face = np.minimum(face, len(mesh.faces) - 1)
    origins = np.broadcast_to(origin, directions.shape)
    t, u, v = intersect_triangles(
        origins, directions, mesh.v0[face], mesh.edge1[face], mesh.edge2[face], front_only=True
    )
    trusted = drawn & np.isfinite(t) & (t > 0) & _neighbourhood_uniform(surface).reshape(-1)
    face = np.where(trusted, face, -1)
    hard = np.flatnonzero(~trusted)
    if hard.size:
        t_hard, f_hard, u_hard, v_hard = mesh.raycaster.closest_hit(
            origins[hard], directions[hard], 0.0, np.inf, front_only=True
        )
        t[hard], face[hard], u[hard], v[hard] = t_hard, f_hard, u_hard, v_hard
    points = surface_points(mesh, origins, directions, t, face, u, v)
    stats.update(
        pixels_rasterized=int(trusted.sum()),
        pixels_cast=int(hard.size),
        pixels_missed=int((face < 0).sum()),
        raster_disagreements=int(np.sum(drawn & (surface_flat != points.surface))),
        refine_s=time.perf_counter() - start,
    )
    return points


def compute_view(scene: Scene, resolution: int, progress=None) -> ViewGeometry:
    """Rasterize, refine and shadow one view of ``scene``; ``resolution`` is the width in pixels.

    ``progress`` is an optional callable ``progress(step_name)`` called after each step.
    """
    width, height = scene.camera.size(resolution)
    stats: dict = {}
    mesh = scene_mesh(scene)
    origin, directions = camera_rays(scene, width, height)
    primary = _primary_hits(scene, mesh, width, height, origin, directions, stats)
    _tick(progress, "visibility")
    start = time.perf_counter()
    direct = direct_factors(mesh, primary, scene)
    stats["shadows_s"] = time.perf_counter() - start
    _tick(progress, "shadows")
    start = time.perf_counter()
    specular_surfaces = np.array(
        [scene.materials[s.material].kind != "diffuse" for s in scene.surfaces] + [False]
    )
    cos_view = np.clip(-np.einsum("ij,ij->i", primary.normal, directions), 0.0, 1.0)
    mirror = np.flatnonzero(specular_surfaces[primary.surface])
    d = directions[mirror]
    n = primary.normal[mirror]
    bounce = d - 2 * np.einsum("ij,ij->i", d, n)[:, None] * n
    bounce /= np.linalg.norm(bounce, axis=1, keepdims=True)
    origins = primary.position[mirror]
    t, face, u, v = mesh.raycaster.closest_hit(origins, bounce, RAY_EPSILON, np.inf, True)
    reflected = surface_points(mesh, origins, bounce, t, face, u, v)
    reflected_direct = direct_factors(mesh, reflected, scene)
    stats["mirror_s"] = time.perf_counter() - start
    stats["mirror_pixels"] = int(mirror.size)
    _tick(progress, "mirror bounce")
    return ViewGeometry(
        width, height, directions, primary, direct, cos_view, mirror, reflected,
        reflected_direct, stats,
    )


def _tick(progress, name: str) -> None:
    if progress is not None:
        progress(name)

