"""In Blender: metals as a Physical Conductor and back (argv: zip, palette folder, a palette
in another space than the working space); JSON out.

Scene: material "gold" (named like the palette's metal swatch) and "red".  The palette is
applied for A with the Physical Conductor, read, switched to FL2, read, applied again with
F82, read.  Blender without the Metallic BSDF (4.2) falls back to F82 with a warning.  Then
the sidebar's metal-model choice (``scene.sharprgb.metal_model``) is drawn, set and used by
Apply Palette; last the other-space palette is applied as a Physical Conductor (falls back).
"""

import sys

import addon_common as common
import bpy

module = common.install(sys.argv[1])
common.new_scene()
for name in ("gold", "red"):
    common.add_material(name)
ops = bpy.ops.sharprgb
steps = {}


def state() -> dict:
    """The gold material's output node, conductor node inputs and Principled values."""
    material = bpy.data.materials["gold"]
    tree = material.node_tree
    output = next(n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"
                  and n.is_active_output)
    links = output.inputs["Surface"].links
    conductor = tree.nodes.get("sharprgb conductor")
    found = {"surface_from": links[0].from_node.bl_idname if links else None,
             "conductor": None, "principled": common.snapshot()["materials"]["gold"],
             "scene_model": bpy.context.scene.get("sharprgb_metal_model")}
    if conductor is not None:
        found["conductor"] = {"fresnel_type": conductor.fresnel_type,
                              "ior": list(conductor.inputs["IOR"].default_value),
                              "extinction": list(conductor.inputs["Extinction"].default_value),
                              "roughness": conductor.inputs["Roughness"].default_value}
    return found


steps["load"] = common.attempt(ops.load_palette, directory=sys.argv[2])
bpy.data.materials["gold"].node_tree.nodes["Principled BSDF"].inputs["Roughness"]\
    .default_value = 0.25
steps["apply_physical"] = common.attempt(ops.apply_palette, illuminant="A",
                                         metal_model="PHYSICAL_CONDUCTOR")
states = {"physical A": state()}
steps["switch_FL2"] = common.attempt(ops.switch_illuminant, illuminant="FL2")
states["physical FL2"] = state()
steps["apply_f82"] = common.attempt(ops.apply_palette, illuminant="A", metal_model="F82")
states["f82 A"] = state()
steps["bad_model"] = common.attempt(ops.apply_palette, illuminant="A", metal_model="SCHLICK")
states["after bad"] = state()
scene = bpy.context.scene
sidebar = module.panels.SHARPRGB_PT_sidebar
panels = {"f82": common.draw(sidebar)}
scene.sharprgb.metal_model = "PHYSICAL_CONDUCTOR"  # the sidebar's choice
chosen = {"property": scene.get("sharprgb_metal_model"), "enum": scene.sharprgb.metal_model}
panels["physical"] = common.draw(sidebar)
steps["apply_chosen"] = common.attempt(ops.apply_palette, illuminant="A")  # no metal_model
states["chosen A"] = state()
scene["sharprgb_metal_model"] = "F82"
chosen["after_property"] = scene.sharprgb.metal_model  # one store: the scene property
# A palette in another space than the working space: n and k do not convert, so F82.
steps["load_other_space"] = common.attempt(ops.load_palette, filepath=sys.argv[3])
print("sharprgb-test: other space")
steps["apply_other_space"] = common.attempt(ops.apply_palette, illuminant="A",
                                            metal_model="PHYSICAL_CONDUCTOR")
states["other space A"] = state()
common.done({"steps": steps, "states": states, "panels": panels, "chosen": chosen,
             "has_metallic_node": hasattr(bpy.types, "ShaderNodeBsdfMetallic")})
