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
from host_common import cycles_pixel_centres, emission_material, ortho_camera, saved_image

TAGS = {"srgb": "sRGB", "data": "Non-Color", "linear": "Linear Rec.709"}
CODE = (200, 63, 30)  # an orange: not neutral, so Sharp and Rec.709 values differ


def make(folder: str) -> dict:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    bpy.ops.mesh.primitive_plane_add(size=2.0)
    plane = bpy.context.active_object
    for key, space in TAGS.items():
        image = saved_image(folder, f"tex_{key}", 2, [*(c / 255 for c in CODE), 1.0] * 4, space)
        plane.data.materials.append(emission_material(f"mat_{key}", image))
    ortho_camera(scene, 1.0)
    path = os.path.join(folder, "textures.blend")
    bpy.ops.wm.save_as_mainfile(filepath=path)
    return {"blend": path}


def render(folder: str, tag: str) -> dict:
    bpy.ops.wm.open_mainfile(filepath=os.path.join(folder, "textures.blend"))
    scene = bpy.context.scene
    cycles_pixel_centres(scene, 4)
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
