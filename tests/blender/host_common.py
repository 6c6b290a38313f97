"""In Blender: shared helpers of the host scripts (enum choices, textured emitters, camera).

Imported by ``tests/blender/host_*.py``, which run as ``<bpy venv>/bin/python script.py``
(the script's folder is on ``sys.path``).
"""

import ast
import os
import re

import bpy


def choices(owner, prop: str) -> list[str]:
    """The names a dynamic enum accepts now (RNA lists them only in its TypeError)."""
    try:
        setattr(owner, prop, "\x01 no such name")
    except TypeError as error:
        found = re.search(r"not found in (\(.*\))", str(error))
        return list(ast.literal_eval(found.group(1))) if found else []
    raise AssertionError(f"{prop} accepted a bogus name")


def saved_image(folder: str, name: str, size: int, pixels: list[float], colorspace: str):
    """An 8-bit PNG ``name`` of ``size``² RGBA ``pixels`` written to ``folder`` and loaded
    back from the file (so Blender decodes it), tagged ``colorspace``."""
    image = bpy.data.images.new(name, size, size, alpha=False)
    image.pixels = pixels
    image.filepath_raw = os.path.join(folder, f"{name}.png")
    image.file_format = "PNG"
    image.save()
    image = bpy.data.images.load(image.filepath_raw)
    image.colorspace_settings.name = colorspace
    return image


def emission_material(name: str, image, strength: float = 1.0):
    """A material that emits ``image`` (nearest texel) at ``strength``."""
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    texture = nodes.new("ShaderNodeTexImage")
    texture.image = image
    texture.interpolation = "Closest"
    emission = nodes.new("ShaderNodeEmission")
    emission.inputs["Strength"].default_value = strength
    output = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(texture.outputs["Color"], emission.inputs["Color"])
    material.node_tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
    return material


def ortho_camera(scene, scale: float, height: float = 2.0):
    """An orthographic camera looking down -z from ``height``, ``scale`` wide; made active."""
    data = bpy.data.cameras.new("camera")
    data.type = "ORTHO"
    data.ortho_scale = scale
    camera = bpy.data.objects.new("camera", data)
    camera.location = (0.0, 0.0, height)
    scene.collection.objects.link(camera)
    scene.camera = camera
    return camera


def cycles_pixel_centres(scene, size: int, samples: int = 1) -> None:
    """Cycles on the CPU, ``size``² pixels, no denoising, samples at the pixel centres."""
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.filter_width = 0.01
    scene.render.resolution_x = scene.render.resolution_y = size
    scene.render.resolution_percentage = 100
