"""In Blender: light groups with a metal built as a Physical Conductor (argv: zip, palettes, out,
a palette folder whose FL2 palette has no n, k fit for gold).

Scene: a plane "gold" (the palette's metal, roughness 0.5) and a plane "red", lit by a point
lamp "key" (A) and "fill" (FL2), seen from above; Cycles, direct light only.  The palette is
applied for A with ``metal_model="PHYSICAL_CONDUCTOR"`` (4.2 has no Metallic BSDF: F82), then
``setup_light_groups``; each group's view layer alone renders (through the add-on's
compositor) to ``groups-<group>.exr``.  Then the View Layer attribute links are cut and, per
illuminant ``P``, the palette of ``P`` applied directly (socket values) and each group's layer
rendered again to ``<P>-<group>.exr``: the same groups and samples, so ``groups-L`` must
agree with ``L-L``.  Last, the palettes without gold's FL2 fit: Set Up Light Groups refuses
a conductor it cannot switch (nothing changes).  Prints the layers' values, the attribute
links and each step's error.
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
    obj.data.from_pydata([(x - 1, -1, 0), (x + 1, -1, 0), (x + 1, 1, 0), (x - 1, 1, 0)], [],
                         [(0, 1, 2, 3)])
    node = common.bsdf(bpy.data.materials[name])
    node.inputs["Roughness"].default_value = 0.5 if name == "gold" else 1.0
for name, illuminant, location in (("key", "A", (0.5, -0.5, 2)), ("fill", "FL2", (1.8, 0.6, 2))):
    common.add_light(name, illuminant).location = location
common.top_down_cycles_view(scene)
settings = scene.render.image_settings
if hasattr(settings, "media_type"):  # 5.x: multilayer is a media type
    settings.media_type = "MULTI_LAYER_IMAGE"
settings.file_format = "OPEN_EXR_MULTILAYER"
settings.color_depth = "32"
out = sys.argv[3]
ops = bpy.ops.sharprgb
steps = {
    "load": common.attempt(ops.load_palette, directory=sys.argv[2]),
    "apply": common.attempt(ops.apply_palette, illuminant="A", metal_model="PHYSICAL_CONDUCTOR"),
    "groups": common.attempt(ops.setup_light_groups),
}


def attribute_links() -> dict:
    """Per material: [attribute, the socket it feeds, the node type fed]."""
    found = {}
    for material in bpy.data.materials:
        found[material.name] = sorted(
            [link.from_node.attribute_name, link.to_socket.name, link.to_node.bl_idname]
            for link in material.node_tree.links
            if link.from_node.bl_idname == "ShaderNodeAttribute")
    return found


links = attribute_links()
layers = {layer.name: {"use": layer.use,
                       "values": {k: list(layer[k]) for k in layer.keys()
                                  if k.startswith("sharprgb_")}}
          for layer in scene.view_layers}
gold = bpy.data.materials["gold"].node_tree
output = next(n for n in gold.nodes if n.bl_idname == "ShaderNodeOutputMaterial"
              and n.is_active_output)
surface = output.inputs["Surface"].links[0].from_node.bl_idname
groups = [layer for layer in scene.view_layers if layer.name.startswith("sharprgb ")]


def render_each_group(label: str) -> None:
    """Each group's layer alone: the compositor's sum is then that group's pass."""
    for layer in groups:
        for other in groups:
            other.use = other is layer
        name = layer.name[len("sharprgb "):]
        scene.render.filepath = os.path.join(out, f"{label}-{name}.exr")
        bpy.ops.render.render(write_still=True)
    for layer in groups:
        layer.use = True


render_each_group("groups")
for material in bpy.data.materials:  # cut the per-layer values: sockets hold the palette's
    tree = material.node_tree
    for link in list(tree.links):
        if link.from_node.bl_idname == "ShaderNodeAttribute":
            tree.links.remove(link)
for illuminant in ("A", "FL2"):
    steps[f"direct {illuminant}"] = common.attempt(ops.apply_palette, illuminant=illuminant)
    render_each_group(illuminant)
steps["load_unfitted"] = common.attempt(ops.load_palette, directory=sys.argv[4])
steps["apply_unfitted"] = common.attempt(ops.apply_palette, illuminant="A",
                                         metal_model="PHYSICAL_CONDUCTOR")


def layer_values() -> dict:
    return {layer.name: [layer.use, {k: list(layer[k]) for k in layer.keys()
                                     if k.startswith("sharprgb_")}]
            for layer in scene.view_layers}


before = layer_values()
steps["groups_unfitted"] = common.attempt(ops.setup_light_groups)
unchanged = before == layer_values() and not attribute_links()["gold"]
common.done({
    "steps": steps,
    "unfitted_unchanged": unchanged,
    "layers": layers,
    "links": links,
    "surface": surface,
    "metal_model": scene.get("sharprgb_metal_model"),
    "has_metallic_node": hasattr(bpy.types, "ShaderNodeBsdfMetallic"),
})
