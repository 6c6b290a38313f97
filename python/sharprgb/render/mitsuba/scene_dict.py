"""A validation scene as Mitsuba 3 scene dictionaries: one per light, spectral or RGB.

Geometry is the scene's own triangles (the surfaces every backend shares, with their shading
normals), the camera its pinhole, the film a box-filtered ``hdrfilm``.  Each light gets a
scene of its own: transport is linear in the lights, so a lighting is the sum of its lights'
images, and one render per light serves every lighting that includes it.

* **Spectral** (the reference): reflectances, light spectra and a metal's n, k go in as
  ``irregular`` spectra on the integration grid, the samples the project's colorimetry
  integrates (the measured samples and the CIE 15 interpolation between them; Mitsuba itself
  would interpolate linearly); the film writes CIE XYZ.
* **RGB** (the ordinary renderer): every color is a 1×1 ``raw`` bitmap, so values outside
  [0, 1] pass unclamped and can be updated between renders without recompiling.
"""

from __future__ import annotations

import math

import numpy as np

from sharprgb.colorimetry import (
    get_cmfs,
    illuminant_on_grid,
    integration_wavelengths,
    resampling_matrix,
)
from sharprgb.errors import SharpRGBError
from sharprgb.render.mitsuba.schlick_bsdf import PLUGIN as SCHLICK_PLUGIN
from sharprgb.render.scene import Light, Scene
from sharprgb.render.shading import dielectric_index

__all__ = [
    "SPECTRAL_VARIANT",
    "RGB_VARIANT",
    "constant_texel",
    "surface_id",
    "light_scale",
    "sensor_dict",
    "spectral_scene_dict",
    "rgb_scene_dict",
    "scene_wavelengths",
]

SPECTRAL_VARIANT = "llvm_ad_spectral"
RGB_VARIANT = "llvm_ad_rgb"


def surface_id(index: int) -> str:
    """The Mitsuba object id of surface ``index``."""
    return f"surface_{index:04d}"


def scene_wavelengths(scene: Scene) -> np.ndarray:
    """The integration grid of the scene's spectra (what the prefilter integrates on)."""
    inputs = [m.wavelengths for m in scene.materials.values() if m.wavelengths is not None]
    inputs += [light.illuminant.wavelengths for light in scene.lights]
    return integration_wavelengths(*inputs)


def light_scale(light: Light) -> float:
    """Radiometric scale of a unit-luminance light: intensity (cd) or luminance (cd/m²)."""
    if light.shape == "point":
        return light.lumens / (4 * math.pi)
    return light.lumens / (math.pi * light.area)


def _irregular(wavelengths: np.ndarray, values: np.ndarray) -> dict:
    return {
        "type": "irregular",
        "wavelengths": ",".join(f"{w:.6g}" for w in wavelengths),
        "values": ",".join(f"{v:.9g}" for v in values),
    }


def constant_texel(rgb) -> np.ndarray:
    """A constant color as the 2×2 texture Mitsuba's bitmaps need to be updatable."""
    return np.ascontiguousarray(np.broadcast_to(np.asarray(rgb, dtype=np.float32), (2, 2, 3)))


def _bitmap(mi, rgb) -> dict:
    return {"type": "bitmap", "bitmap": mi.Bitmap(constant_texel(rgb)), "raw": True,
            "filter_type": "nearest"}


def sensor_dict(mi, scene: Scene, width: int, height: int, spp: int, pixel_format: str) -> dict:
    """A perspective camera with the scene's pinhole and a box-filtered film."""
    camera = scene.camera
    return {
        "type": "perspective",
        "fov": camera.fov_y,
        "fov_axis": "y",
        "near_clip": camera.znear,
        "far_clip": camera.zfar,
        "to_world": mi.ScalarTransform4f().look_at(
            origin=camera.position.tolist(), target=camera.look_at.tolist(),
            up=camera.up.tolist(),
        ),
        "film": {"type": "hdrfilm", "width": width, "height": height,
                 "pixel_format": pixel_format, "component_format": "float32",
                 "rfilter": {"type": "box"}},
        "sampler": {"type": "multijitter", "sample_count": spp},
    }


def _meshes(mi, scene: Scene, bsdfs: list) -> dict:
    shapes = {}
    for index, (surface, bsdf) in enumerate(zip(scene.surfaces, bsdfs, strict=True)):
        props = mi.Properties()
        props["bsdf"] = mi.load_dict(bsdf) if isinstance(bsdf, dict) else bsdf
        mesh = mi.Mesh(surface_id(index), len(surface.vertices), len(surface.faces),
                       props=props, has_vertex_normals=True)
        params = mi.traverse(mesh)
        params["vertex_positions"] = mi.Float(surface.vertices.astype(np.float32).ravel())
        params["faces"] = mi.UInt32(surface.faces.astype(np.uint32).ravel())
        params["vertex_normals"] = mi.Float(surface.normals.astype(np.float32).ravel())
        params.update()
        shapes[surface_id(index)] = mesh
    return shapes


def _light_dict(mi, light: Light, emission: dict) -> dict:
    if light.shape == "point":
        return {"type": "point", "position": light.position.tolist(), "intensity": emission}
    if light.shape == "rectangle":
        return {
            "type": "rectangle",
            "to_world": mi.ScalarTransform4f(light.frame().tolist()),
            "emitter": {"type": "area", "radiance": emission},
            "bsdf": {"type": "diffuse", "reflectance": {"type": "rgb", "value": [0.0, 0.0, 0.0]}}
            if mi.variant().endswith("rgb") else
            {"type": "diffuse", "reflectance": {"type": "uniform", "value": 0.0}},
        }
    raise SharpRGBError(f'light "{light.name}": shape "{light.shape}" is not supported')


def _integrator(max_depth: int) -> dict:
    return {"type": "path", "max_depth": int(max_depth), "rr_depth": 5, "hide_emitters": False}


def spectral_scene_dict(mi, scene: Scene, light_index: int, width: int, height: int,
                        spp: int, max_depth: int) -> dict:
    """The reference scene with light ``light_index`` alone (``mi`` set to the spectral variant).

    A light's spectrum is scaled to unit luminance times :func:`light_scale` and by Mitsuba's
    ``∫ȳ dλ`` (its film divides by it), so the film's Y is in cd/m², as the pyrender
    backend's.
    """
    fine = scene_wavelengths(scene)
    ybar = get_cmfs("1931", fine)[:, 1]
    step = float(fine[1] - fine[0])
    bsdfs = []
    for surface in scene.surfaces:
        material = scene.materials[surface.material]
        if material.kind == "conductor":
            n, k = material.metal.nk_at(fine)
            bsdfs.append({"type": "conductor", "eta": _irregular(fine, n),
                          "k": _irregular(fine, k)})
            continue
        rho = resampling_matrix(material.wavelengths, fine) @ material.reflectance
        if material.kind == "plastic":
            bsdfs.append({"type": "plastic", "diffuse_reflectance": _irregular(fine, rho),
                          "int_ior": dielectric_index(material.specular), "ext_ior": 1.0,
                          "nonlinear": False})
        else:
            bsdfs.append({"type": "diffuse", "reflectance": _irregular(fine, rho)})
    light = scene.lights[light_index]
    power = illuminant_on_grid(light.illuminant, fine)
    unit = power / (power @ ybar * step)
    emission = _irregular(fine, unit * light_scale(light) / mi.MI_CIE_Y_NORMALIZATION)
    return {
        "type": "scene",
        "integrator": _integrator(max_depth),
        "sensor": sensor_dict(mi, scene, width, height, spp, "xyz"),
        "light": _light_dict(mi, light, emission),
        **_meshes(mi, scene, bsdfs),
    }


def rgb_scene_dict(mi, scene: Scene, light_index: int, width: int, height: int, spp: int,
                   max_depth: int, conductor: str = "fit") -> dict:
    """The RGB scene with light ``light_index`` alone, white, at :func:`light_scale`.

    Material colors are placeholders (updated per render through ``mi.traverse``); a
    conductor is an RGB ``conductor`` with per-channel ``eta``, ``k`` and
    ``specular_reflectance`` (``conductor="fit"``) or Schlick's curve on an ``f0``
    (``"schlick"``, :mod:`~sharprgb.render.mitsuba.schlick_bsdf`, registered by the caller),
    a plastic Mitsuba's ``plastic`` with a linear diffuse term.
    """
    bsdfs = []
    for surface in scene.surfaces:
        material = scene.materials[surface.material]
        if material.kind == "conductor" and conductor == "schlick":
            bsdfs.append({"type": SCHLICK_PLUGIN, "f0": _bitmap(mi, [1.0] * 3)})
        elif material.kind == "conductor":
            bsdfs.append({"type": "conductor", "eta": _bitmap(mi, [1.0] * 3),
                          "k": _bitmap(mi, [1.0] * 3),
                          "specular_reflectance": _bitmap(mi, [1.0] * 3)})
        elif material.kind == "plastic":
            bsdfs.append({"type": "plastic", "diffuse_reflectance": _bitmap(mi, [0.5] * 3),
                          "int_ior": dielectric_index(material.specular), "ext_ior": 1.0,
                          "nonlinear": False})
        else:
            bsdfs.append({"type": "diffuse", "reflectance": _bitmap(mi, [0.5] * 3)})
    light = scene.lights[light_index]
    emission = {"type": "rgb", "value": [light_scale(light)] * 3}
    return {
        "type": "scene",
        "integrator": _integrator(max_depth),
        "sensor": sensor_dict(mi, scene, width, height, spp, "rgb"),
        "light": _light_dict(mi, light, emission),
        **_meshes(mi, scene, bsdfs),
    }
