"""In Blender: the add-on's Set Up Light Groups on a validation scene, its compositor rendered.

Runs as ``<bpy venv>/bin/python groups_job.py addon.zip job.json`` (``bpy`` and ``numpy`` only,
as :mod:`blender_job`, whose install, scene build and ready report it reuses).  Blender was
started with ``$OCIO`` set to the sharprgb config.  The job (``job.json``) names the
``scene.json`` to build, a palette folder (one palette JSON per lamp spectrum), the working
space's names (OCIO name, aliases: the first a 5.x Blender offers is set; 4.x has none), the
dominant illuminant, the metal model and the renders
(``[seed, samples, output EXR]``).  What an artist does, in order: Set Working Space, Load Palette
(the folder), Apply Palette (the dominant, the metal model), Set Lamp Colors (the dominant),
Set View (Standard), Set Up Light Groups; then each render writes the compositor's output
(the sum of the groups' light-group passes) to an EXR.

Prints one ``SHARPRGB {...}`` line: the ready report, the view layers, the lamps' light groups,
the node each material's output renders through, and per render its seconds; or
``{"error": ...}``.
"""

import json
import sys
import time

import blender_job
import bpy


def _surfaces() -> dict:
    """Per material: the node type its active output renders through."""
    found = {}
    for material in bpy.data.materials:
        outputs = [n for n in material.node_tree.nodes
                   if n.bl_idname == "ShaderNodeOutputMaterial"]
        output = next((n for n in outputs if n.is_active_output), None)
        links = output.inputs["Surface"].links if output is not None else ()
        found[material.name] = links[0].from_node.bl_idname if links else ""
    return found


def working_space(candidates: list, offered: list) -> str:
    """The first of the space's names (OCIO name, aliases) this Blender offers; ``""`` on 4.x."""
    if not offered:
        return ""
    for name in candidates:
        if name in offered:
            return name
    raise ValueError(f"no working space of {candidates} in this Blender ({', '.join(offered)})")


def set_up(job: dict, info: dict) -> None:
    """The add-on's operators, as an artist runs them, up to Set Up Light Groups."""
    ops = bpy.ops.sharprgb
    space = working_space(job["working_space"], info["working_spaces"])
    if space:
        ops.set_working_space(working_space=space, convert_colors=False)
    ops.load_palette(directory=job["palettes"])
    ops.apply_palette(illuminant=job["dominant"], metal_model=job["metal_model"])
    ops.set_lamps(illuminant=job["dominant"])
    ops.set_view(view="Standard", look="None")
    ops.setup_light_groups()


def render(seed: int, samples: int, output: str) -> float:
    """The compositor's output with Cycles ``seed`` and ``samples`` to ``output``; seconds."""
    scene = bpy.context.scene
    scene.cycles.seed = seed
    scene.cycles.samples = samples
    scene.render.filepath = output
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    return time.perf_counter() - start


def run(job: dict, info: dict) -> dict:
    """Build, set up, render; what was built and how long each render took."""
    with open(job["scene"], encoding="utf-8") as handle:
        blender_job.build(json.load(handle))
    set_up(job, info)
    scene = bpy.context.scene
    seconds = [render(seed, samples, output) for seed, samples, output in job["renders"]]
    working = getattr(getattr(bpy.data, "colorspace", None), "working_space", "")
    return {**info, "working_space": working, "seconds": seconds,
            "view_layers": {layer.name: layer.use for layer in scene.view_layers},
            "lightgroups": {o.name: o.lightgroup for o in scene.objects if o.type == "LIGHT"},
            "lamp_colors": {light.name: list(light.color) for light in bpy.data.lights},
            "surfaces": _surfaces(), "metal_model": scene.get("sharprgb_metal_model")}


def main() -> None:
    module = blender_job.install(sys.argv[1])
    info = blender_job.ready(module)
    try:
        with open(sys.argv[2], encoding="utf-8") as handle:
            job = json.load(handle)
        blender_job.reply(run(job, info))
    except (RuntimeError, TypeError, KeyError, ValueError, OSError) as error:
        blender_job.reply({"error": str(error).strip()})


if __name__ == "__main__":
    main()
