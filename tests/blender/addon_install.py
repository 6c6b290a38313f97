"""In Blender: install the extension zip (argv[1]), enable it, check the config, disable it."""

import os
import sys

import addon_common as common
import addon_utils
import bpy

module = common.install(sys.argv[1])
operators = sorted(name for name in dir(bpy.ops.sharprgb) if not name.startswith("_"))
check = common.attempt(bpy.ops.sharprgb.check_config)
shipped = os.path.join(os.path.dirname(module.__file__), "config", "config.ocio")
registered = hasattr(bpy.types.Scene, "sharprgb")
addon_utils.disable(module.__name__)
common.done({
    "module": module.__name__,
    "module_file": module.__file__,
    "operators": operators,
    "check": check,
    "shipped_config": os.path.isfile(shipped),
    "registered": registered,
    "unregistered": not hasattr(bpy.types.Scene, "sharprgb"),
})
