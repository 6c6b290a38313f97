"""What the Blender side of the Cycles backend is given: scene as JSON + arrays, colors as palettes.

The scene description carries geometry, camera, lamps (position, power, spectrum name) and
Cycles settings, never a color; every color reaches Blender as a palette JSON document of the
schema the add-on reads (``sharprgb-palette`` 1), written from the same
:class:`~sharprgb.render.shading.RGBTables` the other backends render, and set by the
add-on's operators.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np

from sharprgb.conductor_fit import ConductorFit, fit_conductor
from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path, atomic_write
from sharprgb.palette.metal_tints import COS_82, f82_tint
from sharprgb.render.mitsuba.scene_dict import light_scale
from sharprgb.render.scene import Scene
from sharprgb.render.shading import SPECULAR_CONDUCTOR, RGBTables, dielectric_index
from sharprgb.spaces import get_space

__all__ = ["PALETTE_SCHEMA", "check_renderable", "scene_description", "palette_document",
           "palette_label"]

#: The palette schema and version the add-on reads.
PALETTE_SCHEMA = ("sharprgb-palette", 1)


def check_renderable(scene: Scene) -> None:
    """Raise :class:`SharpRGBError` for what the Cycles backend does not build."""
    for name, material in scene.materials.items():
        if material.kind not in ("diffuse", "plastic", "conductor"):
            raise SharpRGBError(f"{scene.path}: materials.{name}: the Cycles backend cannot "
                                f'render a "{material.kind}" material')
    for light in scene.lights:
        if light.shape != "point":
            raise SharpRGBError(f'{scene.path}: light "{light.name}": the Cycles backend '
                                f'renders point lights only, not "{light.shape}"')


def scene_description(scene: Scene, width: int, height: int, cycles: dict, folder: Path
                      ) -> Path:
    """Write ``scene.json`` and ``scene.npz`` into ``folder``; return the JSON's path.

    A point lamp's Blender power is ``4π`` times its intensity (cd for a unit-luminance
    spectrum, :func:`~sharprgb.render.mitsuba.scene_dict.light_scale`): Cycles' point lamp
    radiates ``power / 4π`` per steradian, so the RGB image is in cd/m² as the references.
    """
    arrays = {}
    surfaces = []
    for index, surface in enumerate(scene.surfaces):
        arrays[f"vertices_{index}"] = np.asarray(surface.vertices, dtype=np.float64)
        arrays[f"faces_{index}"] = np.asarray(surface.faces, dtype=np.int64)
        arrays[f"normals_{index}"] = np.asarray(surface.normals, dtype=np.float64)
        surfaces.append({"index": index, "name": f"{index:04d} {surface.name}",
                         "material": surface.material})
    materials = {
        name: {"kind": material.kind,
               "ior": dielectric_index(material.specular) if material.kind == "plastic"
               else 1.5}
        for name, material in scene.materials.items()
    }
    lights = [{"name": light.name, "illuminant": light.illuminant.name,
               "position": [float(v) for v in light.position],
               "power": 4 * math.pi * light_scale(light)} for light in scene.lights]
    camera = scene.camera
    description = {
        "scene": scene.name,
        "arrays": str(folder / "scene.npz"),
        "width": width,
        "height": height,
        "camera": {"matrix": camera.pose().tolist(), "fov_y": camera.fov_y,
                   "znear": camera.znear, "zfar": camera.zfar},
        "materials": materials,
        "surfaces": surfaces,
        "lights": lights,
        "cycles": cycles,
    }
    with atomic_path(folder / "scene.npz", suffix=".npz") as temp:
        np.savez(temp, **arrays)
    path = folder / "scene.json"
    with atomic_write(path) as handle:
        json.dump(description, handle, indent=1)
    return path


def palette_label(tables: RGBTables) -> str:
    """The palette's "illuminant" name: the dominant one, or ``naive``."""
    return tables.dominant or "naive"


def palette_document(scene: Scene, tables: RGBTables, display_white: str = "D65",
                     observer: str = "1931", conductor: bool = False,
                     fits: dict[str, ConductorFit] | None = None) -> dict:
    """The colors of ``tables`` as a palette JSON document the add-on loads.

    One swatch per scene material (its first surface's colors): a renderer's own plastic
    takes the reflectance without the coat's weight; a metal (``kind`` ``metal``) its
    normal-incidence color and the F82 tint of its tabulated prefiltered Fresnel curve at
    cos θ = 1/7 (:func:`~sharprgb.palette.metal_tints.f82_tint`, the palettes' own).  Every
    lamp's spectrum gets its color from ``tables.light_colors``.

    ``conductor``: a metal also gets ``conductor`` ``{"ior", "extinction", "rms",
    "max_abs"}``, the per-channel n, k fitted *without* scale to the same tabulated curve
    (:func:`~sharprgb.conductor_fit.fit_conductor`; Cycles' Physical Conductor takes no
    factor); each fit is also put in ``fits`` (material name → fit) when given.
    """
    space = get_space(tables.space)
    if not space.white_balanced or space.primaries is None:
        raise SharpRGBError(f"the Cycles backend renders in RGB working spaces; {space.key} "
                            "is not one")
    materials = []
    for name, material in scene.materials.items():
        index = next((i for i, s in enumerate(scene.surfaces) if s.material == name), None)
        if index is None:
            continue
        if tables.specular_kind[index] == SPECULAR_CONDUCTOR:
            F0 = tables.f0[index]
            F82 = np.array([np.interp(COS_82, tables.fresnel_cos, tables.fresnel[index, :, c])
                            for c in range(3)])
            entry = {"name": name, "kind": "metal", "rgb": F0.tolist(),
                     "f82_tint": f82_tint(F0, F82).tolist()}
            if conductor:
                fit = fit_conductor(tables.fresnel_cos, tables.fresnel[index], scale=False)
                entry["conductor"] = {"ior": fit.eta.tolist(), "extinction": fit.k.tolist(),
                                      "rms": fit.rms.tolist(), "max_abs": fit.max_abs.tolist()}
                if fits is not None:
                    fits[name] = fit
            materials.append(entry)
        else:
            materials.append({"name": name, "kind": material.kind,
                              "rgb": tables.reflectance[index].tolist(), "f82_tint": None})
    lights = {}
    for light, rgb in zip(scene.lights, tables.light_colors, strict=True):
        lights.setdefault(light.illuminant.name, [float(v) for v in rgb])
    return {
        "schema": PALETTE_SCHEMA[0],
        "schema_version": PALETTE_SCHEMA[1],
        "provenance": {
            "generator": {"name": "sharprgb validate --backend cycles"},
            "method": tables.method,
            "illuminant": {"name": palette_label(tables)},
            "observer": observer,
            "space": {"key": space.key, "ocio_name": space.ocio_name,
                      "white_balanced": True,
                      "primaries_xy": np.asarray(space.primaries).tolist(),
                      "matrix_from_XYZ_D65": np.asarray(space.matrix_from_XYZ_D65).tolist()},
            "display_white": {"name": display_white},
            "cat": tables.cat,
        },
        "materials": materials,
        "lights": [{"name": name, "rgb": rgb} for name, rgb in lights.items()],
    }
