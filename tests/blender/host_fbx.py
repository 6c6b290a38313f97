"""In Blender: FBX round trip of a material with color and data textures.

``host_fbx.py export FOLDER``: a cube whose Principled BSDF takes base color (sRGB),
roughness and metallic (Non-Color) from image textures, exported to ``FOLDER/asset.fbx``
with the textures copied beside it.  ``host_fbx.py import FOLDER``: a fresh scene imports
it with Blender's own FBX importer, which tags the roughness / metallic textures
``"Non-Color"`` by name; prints each imported image's color space, or the error.
"""

import json
import os
import sys
import traceback

import bpy


def _image(folder: str, name: str, value: float) -> bpy.types.Image:
    image = bpy.data.images.new(name, 4, 4, alpha=False)
    image.pixels = [value, value, value, 1.0] * 16
    image.filepath_raw = os.path.join(folder, f"{name}.png")
    image.file_format = "PNG"
    image.save()
    return bpy.data.images.load(image.filepath_raw)


def export(folder: str) -> dict:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.mesh.primitive_cube_add()
    cube = bpy.context.active_object
    material = bpy.data.materials.new("painted")
    material.use_nodes = True
    tree = material.node_tree
    bsdf = tree.nodes["Principled BSDF"]
    for socket, name, value, space in (("Base Color", "albedo", 0.6, "sRGB"),
                                       ("Roughness", "roughness", 0.4, "Non-Color"),
                                       ("Metallic", "metallic", 1.0, "Non-Color")):
        image = _image(folder, name, value)
        image.colorspace_settings.name = space
        node = tree.nodes.new("ShaderNodeTexImage")
        node.image = image
        tree.links.new(node.outputs["Color"], bsdf.inputs[socket])
    cube.data.materials.append(material)
    path = os.path.join(folder, "asset.fbx")
    bpy.ops.export_scene.fbx(filepath=path, path_mode="COPY", embed_textures=False)
    return {"fbx": path}


def import_(folder: str) -> dict:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    try:
        bpy.ops.import_scene.fbx(filepath=os.path.join(folder, "asset.fbx"))
    except Exception as error:  # what a user sees: the importer's own exception
        return {"ok": False, "error": f"{type(error).__name__}: {error}",
                "trace": traceback.format_exc()[-1500:]}
    spaces = {image.name: image.colorspace_settings.name for image in bpy.data.images}
    return {"ok": True, "colorspaces": spaces, "objects": [o.name for o in bpy.data.objects]}


if __name__ == "__main__":
    import addon_utils  # Blender's own module, importable once bpy is

    addon_utils.enable("io_scene_fbx", default_set=True)
    action, folder = sys.argv[1:]
    print(json.dumps(export(folder) if action == "export" else import_(folder)))
