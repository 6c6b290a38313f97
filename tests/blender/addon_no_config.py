"""In Blender without the sharprgb config: operators refuse and say how to start Blender.

argv: zip, palette folder.  Prints the JSON line, then runs one operator unguarded, as a
headless script would, so the run must exit non-zero.
"""

import sys

import addon_common as common
import bpy

common.install(sys.argv[1])
common.new_scene()
common.add_material("red")
ops = bpy.ops.sharprgb
load = common.attempt(ops.load_palette, directory=sys.argv[2])
before = common.snapshot()
results = {name: common.attempt(getattr(ops, name)) for name in
           ("check_config", "apply_palette", "set_lamps", "switch_illuminant", "set_view")}
common.done({"load": load, "results": results, "unchanged": common.snapshot() == before})
ops.apply_palette()
