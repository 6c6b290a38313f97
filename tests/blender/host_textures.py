"""In Blender: textures tagged by color space name, saved in a .blend and rendered in Cycles.

``host_textures.py make FOLDER``: with whatever config Blender runs, write three 8-bit PNGs
of one orange code value and a .blend whose three emission materials use them tagged ``sRGB``,
``Non-Color`` and ``Linear Rec.709``; ``host_textures.py render FOLDER TAG``: open that
.blend, render each material on a camera-filling plane (Cycles, 4 x 4 pixels, 1 sample) to
``FOLDER/TAG-<material>.exr`` and print what the images' color spaces read now.
"""

import json
import os
import sys

import bpy

TAGS = {"srgb": "sRGB", "data": "Non-Color", "linear": "Linear Rec.709"}
CODE = (200, 63, 30)  # an orange: not neutral, so Sharp and Rec.709 values differ


def make(folder: str) -> dict:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=2.0)
    plane = bpy.context.active_object
    for key, space in TAGS.items():
        image = bpy.data.images.new(f"tex_{key}", 2, 2, alpha=False)
        image.pixels = [*(c / 255 for c in CODE), 1.0] * 4
        image.filepath_raw = os.path.join(folder, f"tex_{key}.png")
        image.file_format = "PNG"
        image.save()
        image = bpy.data.images.load(image.filepath_raw)
        image.colorspace_settings.name = space
        material = bpy.data.materials.new(f"mat_{key}")
        material.use_nodes = True
        nodes = material.node_tree.nodes
        nodes.clear()
        texture = nodes.new("ShaderNodeTexImage")
        texture.image = image
        texture.interpolation = "Closest"
        emission = nodes.new("ShaderNodeEmission")
        output = nodes.new("ShaderNodeOutputMaterial")
        material.node_tree.links.new(texture.outputs["Color"], emission.inputs["Color"])
        material.node_tree.links.new(emission.outputs["Emission"], output.inputs["Surface"])
        plane.data.materials.append(material)
    camera_data = bpy.data.cameras.new("camera")
    camera_data.type = "ORTHO"
    camera_data.ortho_scale = 1.0
    camera = bpy.data.objects.new("camera", camera_data)
    camera.location = (0.0, 0.0, 2.0)
    scene.collection.objects.link(camera)
    scene.camera = camera
    path = os.path.join(folder, "textures.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return {"blend": path}


def render(folder: str, tag: str) -> dict:
    bpy.ops.wm.open_mainfile(filepath=os.path.join(folder, "textures.blend"))
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 1
    scene.cycles.use_denoising = False
    scene.cycles.filter_width = 0.01
    scene.render.resolution_x = scene.render.resolution_y = 4
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    if scene.world is not None:
        scene.world.use_nodes = False
        scene.world.color = (0.0, 0.0, 0.0)
    plane = next(o for o in scene.objects if o.type == "MESH")
    found = {}
    for key in TAGS:
        material = bpy.data.materials[f"mat_{key}"]
        for polygon in plane.data.polygons:
            polygon.material_index = list(plane.data.materials).index(material)
        scene.render.filepath = os.path.join(folder, f"{tag}-{key}.exr")
        bpy.ops.render.render(write_still=True)
        found[key] = bpy.data.images[f"tex_{key}.png"].colorspace_settings.name
    colorspace = getattr(bpy.data, "colorspace", None)
    return {"colorspaces": found, "view": scene.view_settings.view_transform,
            "working_space": getattr(colorspace, "working_space", None)}


if __name__ == "__main__":
    action, *rest = sys.argv[1:]
    print(json.dumps(make(*rest) if action == "make" else render(*rest)))
