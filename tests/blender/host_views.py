"""In Blender: one small render shown through every display, view and AgX look, as PNGs.

``host_views.py FOLDER``: a fresh scene whose camera-filling emission plane shows an 8-bit
sRGB texture of 16 x 16 test colors (greys, primaries, a random set) at emission strength
4 (so the tone maps have highlights to map), rendered once in Cycles (1 sample, 16 x 16
pixels); then ``image.save_render`` writes it through each display / view (and each look
of the AgX and False Color views) to ``FOLDER/<display>__<view>__<look>.png``.  Prints the
files written and any view that could not be set.
"""

import json
import os
import sys

import bpy
from host_common import (
    choices,
    cycles_pixel_centres,
    emission_material,
    ortho_camera,
    saved_image,
)

SIZE = 16
STRENGTH = 4.0


def chart() -> list[float]:
    """SIZE x SIZE RGBA values in [0, 1]: greys, ramps of each primary, then a fixed LCG."""
    values, seed = [], 12345
    for index in range(SIZE * SIZE):
        row = index // SIZE
        t = (index % SIZE) / (SIZE - 1)
        if row == 0:
            rgb = (t, t, t)
        elif row == 1:
            rgb = (t, 0.0, 0.0)
        elif row == 2:
            rgb = (0.0, t, 0.0)
        elif row == 3:
            rgb = (0.0, 0.0, t)
        else:
            rgb = []
            for _ in range(3):
                seed = (1103515245 * seed + 12345) % 2**31
                rgb.append((seed % 256) / 255)
        values += [*rgb, 1.0]
    return values


def build(folder: str) -> None:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    image = saved_image(folder, "chart", SIZE, chart(), "sRGB")
    bpy.ops.mesh.primitive_plane_add(size=2.0)
    bpy.context.active_object.data.materials.append(
        emission_material("chart", image, STRENGTH))
    ortho_camera(scene, 2.0)
    cycles_pixel_centres(scene, SIZE)


def main(folder: str) -> dict:
    build(folder)
    scene = bpy.context.scene
    bpy.ops.render.render()
    result = bpy.data.images["Render Result"]
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_depth = "8"
    written, failed = [], []
    for display in choices(scene.display_settings, "display_device"):
        scene.display_settings.display_device = display
        for view in choices(scene.view_settings, "view_transform"):
            try:
                scene.view_settings.view_transform = view
            except TypeError as error:
                failed.append(f"{display} / {view}: {error}")
                continue
            looks = ["None"]
            if view in ("AgX", "False Color"):
                looks += [look for look in choices(scene.view_settings, "look")
                          if look.startswith(f"{view} - ")]
            for look in looks:
                scene.view_settings.look = look
                name = f"{display}__{view}__{look}.png".replace("/", "_")
                result.save_render(filepath=os.path.join(folder, name), scene=scene)
                written.append(name)
    return {"written": written, "failed": failed}


if __name__ == "__main__":
    print(json.dumps(main(sys.argv[1])))
