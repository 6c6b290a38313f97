"""In Blender: what the running config offers, as JSON (run with $OCIO set, or without).

Prints the OCIO version Blender links, the scene's display and view after start-up, every
display with its views, every input color space name, the looks, and in 5.x whether the
file's config is missing.
"""

import json

import bpy
from host_common import choices

scene = bpy.context.scene
displays = choices(scene.display_settings, "display_device")
views, hdr = {}, {}
for display in displays:
    scene.display_settings.display_device = display
    views[display] = choices(scene.view_settings, "view_transform")
    hdr[display] = getattr(scene.view_settings, "is_hdr", None)  # 5.x only
scene.display_settings.display_device = displays[0]
image = bpy.data.images.new("probe", 4, 4)
spaces = choices(image.colorspace_settings, "name")
looks = choices(scene.view_settings, "look")
colorspace = getattr(bpy.data, "colorspace", None)
print(json.dumps({
    "blender": bpy.app.version_string,
    "ocio": list(bpy.app.ocio.version),
    "displays": displays,
    "views": views,
    "is_hdr": hdr,
    "colorspaces": spaces,
    "looks": looks,
    "missing_config": getattr(colorspace, "is_missing_opencolorio_config", None),
    "working_space": getattr(colorspace, "working_space", None),
}))
