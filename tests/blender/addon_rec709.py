"""In Blender 5.x: a .blend saved in Linear Rec.709 is detected, palettes convert to it, and
the file converts to the config's scene_linear (Blender's own conversion, then the add-on's).

argv: zip, palette folder, a .blend path to write.  Values of every step as JSON.
"""

import sys

import addon_common as common
import bpy

zip_path, palettes, blend = sys.argv[1:4]
common.install(zip_path)
common.new_scene()
for name in ("red", "gold", "cyan"):  # cyan under A is outside Rec.709 (a negative red)
    common.add_material(name)
common.add_light("key", "A")
common.add_light("fill", "FL2")
choices = bpy.data.colorspace.bl_rna.properties["working_space"].enum_items
rec709 = next(item.identifier for item in choices if item.identifier.startswith("Linear Rec.709"))
bpy.ops.wm.set_working_color_space(working_space=rec709, convert_colors=False)
bpy.ops.wm.save_as_mainfile(filepath=blend)
bpy.ops.wm.open_mainfile(filepath=blend)
ops = bpy.ops.sharprgb
steps = {"opened": common.working_space()}
steps["check"] = common.attempt(ops.check_config)
steps["load"] = common.attempt(ops.load_palette, filepath=palettes)
steps["switch"] = common.attempt(ops.switch_illuminant, illuminant="A")
converted = common.snapshot()
bpy.ops.wm.set_working_color_space(working_space="Linear Sharp RGB", convert_colors=True)
blender_converted = common.snapshot()
bpy.ops.wm.set_working_color_space(working_space=rec709, convert_colors=True)
steps["set_working_space"] = common.attempt(ops.set_working_space)
after_file_conversion = common.snapshot()
steps["check_after"] = common.attempt(ops.check_config)
steps["switch_again"] = common.attempt(ops.switch_illuminant, illuminant="A")
common.done({"steps": steps, "rec709": converted, "blender_converted": blender_converted,
             "converted_file": after_file_conversion,
             "sharp": common.snapshot()})
