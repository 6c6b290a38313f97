"""In Blender: the light-groups operator on a small scene, rendered (argv: zip, palettes, out).

Scene: a plane with the swatch "red" (a matte Principled BSDF) and one with "gold", lit by a
point lamp "key" (A) and a point lamp "fill" (FL2) from different places, seen by an
orthographic camera; Cycles, direct light only.  After ``setup_light_groups`` the script
renders the view layers with their passes and the compositor's sum (layer ``Composite``) to
one multilayer EXR, ``layers.exr``; then, per group alone with its materials white,
``white-<illuminant>.exr`` (the light its lamps put on each pixel).  Prints the view layers,
their properties, the lamps' light groups, the node links and each step's error.
"""

import os
import sys

import addon_common as common
import bpy

common.install(sys.argv[1])
common.new_scene()
scene = bpy.context.scene
for name, x in (("red", -1.05), ("gold", 1.05)):
    obj = common.add_material(name)
    bpy.context.view_layer.objects.active = None
    mesh = obj.data
    mesh.from_pydata([(x - 1, -1, 0), (x + 1, -1, 0), (x + 1, 1, 0), (x - 1, 1, 0)], [],
                     [(0, 1, 2, 3)])
    node = common.bsdf(bpy.data.materials[name])
    node.inputs["Roughness"].default_value = 1.0
    if name == "red":  # a pure Lambertian: no white specular layer on top
        node.inputs["Specular IOR Level"].default_value = 0.0
for name, illuminant, location in (("key", "A", (-2, 0, 3)), ("fill", "FL2", (2.5, 1, 2))):
    common.add_light(name, illuminant).location = location
common.top_down_cycles_view(scene)
ops = bpy.ops.sharprgb
steps = {
    "load": common.attempt(ops.load_palette, directory=sys.argv[2]),
    "apply": common.attempt(ops.apply_palette, illuminant="A"),
    "groups": common.attempt(ops.setup_light_groups),
    "again": common.attempt(ops.setup_light_groups),  # a second run rebuilds, no duplicates
}
out = sys.argv[3]
settings = scene.render.image_settings
if hasattr(settings, "media_type"):  # 5.x: multilayer is a media type
    settings.media_type = "MULTI_LAYER_IMAGE"
settings.file_format = "OPEN_EXR_MULTILAYER"
settings.color_depth = "32"
scene.render.filepath = os.path.join(out, "layers.exr")
bpy.ops.render.render(write_still=True)
# Each group alone with white materials: its lamps' light on the plane, for the test's sum.
groups = [layer for layer in scene.view_layers if layer.name.startswith("sharprgb ")]
saved = {layer.name: {k: tuple(layer[k]) for k in layer.keys() if k.startswith("sharprgb_")}
         for layer in groups}
for layer in groups:
    for other in groups:
        other.use = other is layer
    for key in saved[layer.name]:
        layer[key] = (1.0, 1.0, 1.0)
    scene.render.filepath = os.path.join(out, f"white-{layer.name[len('sharprgb '):]}.exr")
    bpy.ops.render.render(write_still=True)
    for key, value in saved[layer.name].items():
        layer[key] = value
for layer in groups:
    layer.use = True
layers = {layer.name: {"use": layer.use, "groups": [g.name for g in layer.lightgroups],
                       "values": {k: list(layer[k]) for k in layer.keys()
                                  if k.startswith("sharprgb_")}}
          for layer in scene.view_layers}
links = {}
for material in bpy.data.materials:
    tree = material.node_tree
    links[material.name] = sorted(
        [link.from_node.attribute_name, link.to_socket.name] for link in tree.links
        if link.from_node.bl_idname == "ShaderNodeAttribute")
common.done({
    "steps": steps,
    "layers": layers,
    "lightgroups": {o.name: o.lightgroup for o in scene.objects if o.type == "LIGHT"},
    "lights": {light.name: list(light.color) for light in bpy.data.lights},
    "links": links,
    "disabled": scene.get("sharprgb_disabled_layers"),
})
