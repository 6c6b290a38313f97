"""In Blender: bad palettes, names and lamps are reported and change nothing.

argv: zip, good palette folder, then bad palette files.  For each case the error Blender
raised from the operator's report and whether the scene stayed as it was.
"""

import sys

import addon_common as common
import bpy

zip_path, good, *bad_files = sys.argv[1:]
common.install(zip_path)
common.new_scene()
for name in ("red", "other"):
    common.add_material(name)
common.add_light("key", "A")
ops = bpy.ops.sharprgb
setup = [common.attempt(ops.load_palette, directory=good),
         common.attempt(ops.switch_illuminant, illuminant="A")]
cases = {}


def case(label, operator, **kwargs):
    before = common.snapshot()
    outcome = common.attempt(operator, **kwargs)
    outcome["unchanged"] = common.snapshot() == before
    cases[label] = outcome


for path in bad_files:
    case(path.rsplit("/", 1)[-1], ops.load_palette, filepath=path)
bpy.data.objects["other"].select_set(True)
bpy.context.view_layer.objects.active = bpy.data.objects["other"]
case("unknown swatch", ops.assign_swatch, swatch="no such swatch")
case("unknown illuminant", ops.switch_illuminant, illuminant="D50")
bpy.data.materials["other"]["sharprgb_swatch"] = "not in the palette"
case("material asks for a missing swatch", ops.switch_illuminant, illuminant="A")
del bpy.data.materials["other"]["sharprgb_swatch"]
bpy.data.lights["key"]["sharprgb_illuminant"] = "D65"
case("lamp without a color", ops.set_lamps, illuminant="A")
case("switch with a lamp without a color", ops.switch_illuminant, illuminant="A")
common.done({"setup": setup, "cases": cases})
