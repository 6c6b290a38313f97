"""In Blender: every operator on a small scene (argv: zip, palette folder); values as JSON.

Scene: materials "red" and "gold" (named like swatches), "plastic" (a swatch assigned while
selected), "other" (no swatch); lamps "key" (A), "fill" (FL2) and "plain" (no spectrum).
"""

import sys

import addon_common as common
import bpy

module = common.install(sys.argv[1])
common.new_scene()
for name in ("red", "gold", "plastic", "other"):
    common.add_material(name)
for name, illuminant in (("key", "A"), ("fill", "FL2"), ("plain", None)):
    common.add_light(name, illuminant)
ops = bpy.ops.sharprgb
steps = {}
steps["load"] = common.attempt(ops.load_palette, directory=sys.argv[2])
steps["view"] = common.attempt(ops.set_view)
steps["apply"] = common.attempt(ops.apply_palette, illuminant="A")
plastic = bpy.data.objects["plastic"]
for obj in bpy.context.scene.objects:
    obj.select_set(obj is plastic)
bpy.context.view_layer.objects.active = plastic
steps["assign"] = common.attempt(ops.assign_swatch, swatch="blue")
steps["lamps"] = common.attempt(ops.set_lamps, illuminant="A")
states = {"A": common.snapshot()}
steps["switch_FL2"] = common.attempt(ops.switch_illuminant, illuminant="FL2")
states["FL2"] = common.snapshot()
steps["switch_A"] = common.attempt(ops.switch_illuminant, illuminant="A")
states["A again"] = common.snapshot()
steps["preview"] = common.attempt(ops.preview_swatches, size=4)
panels = module.panels
shown = {
    "sidebar": common.draw(panels.SHARPRGB_PT_sidebar),
    "material": common.draw(panels.SHARPRGB_PT_material, material=bpy.data.materials["red"]),
    "light": common.draw(panels.SHARPRGB_PT_light, light=bpy.data.lights["fill"]),
    "swatch search": panels._swatch_names(None, bpy.context, "gol"),
    "spectrum search": panels._illuminant_names(None, bpy.context, ""),
}
image = bpy.data.images["sharprgb swatches"]
pixels = list(image.pixels)
common.done({
    "steps": steps,
    "states": states,
    "panels": shown,
    "preview": {"size": list(image.size), "colorspace": image.colorspace_settings.name,
                "row": [pixels[4 * 4 * i:4 * 4 * i + 3] for i in range(image.size[0] // 4)]},
})
