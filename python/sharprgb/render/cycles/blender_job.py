"""In Blender: build a validation scene headless and render it in Cycles, one job per stdin line.

Runs as ``<bpy venv>/bin/python blender_job.py addon.zip`` (``bpy`` and ``numpy`` only, nothing
of sharprgb: this is what an artist's Blender does).  Blender was started with ``$OCIO`` set
to the sharprgb config; the sharprgb extension zip is installed and enabled, and every color
is set by the add-on's own operators from a palette JSON (set working space, load, apply,
set lamps, set view), so the renders cover what artists run.  The scene (meshes, camera,
lamps and Cycles settings) comes from ``scene.json`` and its ``.npz``; colors never do.

Protocol: after installing the add-on the script prints ``SHARPRGB {"ready": ...}`` (Blender
version, config check, working spaces); then each stdin line is a job, answered by one
``SHARPRGB {...}`` line (``{"error"}`` if it failed): ``{"scene": path}`` builds the scene,
``{"palette", "illuminant", "working_space", "lights", "seed", "output", "metal_model"}``
renders one EXR (``metal_model``: how the add-on builds metals, ``F82`` or
``PHYSICAL_CONDUCTOR``).
"""

import importlib
import json
import math
import sys
import time

import bpy
import numpy as np
from mathutils import Matrix

PREFIX = "SHARPRGB "


def reply(payload: dict) -> None:
    """One protocol line on stdout (Blender's own output goes to the same stream)."""
    sys.stdout.write(PREFIX + json.dumps(payload) + "\n")
    sys.stdout.flush()


def install(zip_path: str):
    """Install and enable the sharprgb extension zip (no network); return its module."""
    result = bpy.ops.extensions.package_install_files(
        filepath=zip_path, repo="user_default", enable_on_install=True)
    name = "bl_ext.user_default.sharprgb"
    if result != {"FINISHED"} or name not in bpy.context.preferences.addons:
        raise SystemExit(f"the sharprgb extension did not install from {zip_path}: {result}")
    return importlib.import_module(name)


def clear() -> None:
    """No objects, materials, lamps or meshes: the scene is built from scene.json alone."""
    for collection in (bpy.data.objects, bpy.data.materials, bpy.data.lights,
                       bpy.data.meshes, bpy.data.cameras):
        for item in list(collection):
            collection.remove(item)


def principled_material(name: str, kind: str, ior: float):
    """A Principled BSDF material as a user would model it; its colors come from the add-on.

    Smooth (roughness 0) so a coat or metal mirrors like the other backends' surfaces;
    a diffuse material has no specular layer (Specular IOR Level 0).
    """
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    node = next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")
    node.inputs["Roughness"].default_value = 0.0
    if kind == "diffuse":
        node.inputs["Specular IOR Level"].default_value = 0.0
    elif kind == "plastic":
        node.inputs["IOR"].default_value = ior
    return material


def add_mesh(surface: dict, arrays, material) -> None:
    """A mesh with the surface's triangles and per-vertex shading normals."""
    index = surface["index"]
    vertices = arrays[f"vertices_{index}"]
    faces = arrays[f"faces_{index}"]
    normals = arrays[f"normals_{index}"]
    mesh = bpy.data.meshes.new(surface["name"])
    mesh.from_pydata(vertices.tolist(), [], faces.tolist())
    mesh.update()
    mesh.polygons.foreach_set("use_smooth", [True] * len(mesh.polygons))
    if hasattr(mesh, "use_auto_smooth"):  # Blender < 4.1 needs it for custom normals
        mesh.use_auto_smooth = True
    mesh.normals_split_custom_set_from_vertices(normals.tolist())
    mesh.materials.append(material)
    obj = bpy.data.objects.new(surface["name"], mesh)
    # No shadow-terminator offsets: the other backends shadow the true triangles.
    for owner in (obj, getattr(obj, "cycles", None)):
        for name in ("shadow_terminator_offset", "shadow_terminator_geometry_offset",
                     "shadow_terminator_shading_offset", "shadow_terminator_normal_offset"):
            if owner is not None and hasattr(owner, name):
                setattr(owner, name, 0.0)
    bpy.context.scene.collection.objects.link(obj)


def add_light(light: dict):
    """A point lamp tagged with its spectrum (``sharprgb_illuminant``), power from the scene."""
    data = bpy.data.lights.new(light["name"], "POINT")
    data.shadow_soft_size = 0.0
    if hasattr(data, "use_soft_falloff"):  # 4.0+: would dim a point lamp near surfaces
        data.use_soft_falloff = False
    data.energy = light["power"]
    data["sharprgb_illuminant"] = light["illuminant"]
    obj = bpy.data.objects.new(light["name"], data)
    obj.location = light["position"]
    bpy.context.scene.collection.objects.link(obj)
    return obj


def add_camera(camera: dict, width: int, height: int) -> None:
    """The scene's pinhole (``matrix``: camera to world, looking down -Z with +Y up)."""
    data = bpy.data.cameras.new("camera")
    data.sensor_fit = "VERTICAL"
    data.angle_y = math.radians(camera["fov_y"])
    data.clip_start, data.clip_end = camera["znear"], camera["zfar"]
    obj = bpy.data.objects.new("camera", data)
    obj.matrix_world = Matrix(camera["matrix"])  # rows
    bpy.context.scene.collection.objects.link(obj)
    scene = bpy.context.scene
    scene.camera = obj
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.render.resolution_percentage = 100
    scene.render.pixel_aspect_x = scene.render.pixel_aspect_y = 1.0


def set_cycles(settings: dict) -> None:
    """Cycles on the CPU, fixed sample count, no denoising, no adaptive sampling, no clamping."""
    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    cycles = scene.cycles
    cycles.device = "CPU"
    cycles.samples = settings["spp"]
    cycles.use_adaptive_sampling = False
    cycles.use_denoising = False
    cycles.sample_clamp_direct = cycles.sample_clamp_indirect = 0.0
    cycles.pixel_filter_type = settings["filter"]
    cycles.filter_width = settings["filter_width"]
    cycles.max_bounces = settings["max_bounces"]
    cycles.diffuse_bounces = settings["diffuse_bounces"]
    cycles.glossy_bounces = settings["glossy_bounces"]
    cycles.transmission_bounces = cycles.volume_bounces = 0
    cycles.transparent_max_bounces = 0
    cycles.caustics_reflective = cycles.caustics_refractive = True
    cycles.blur_glossy = 0.0
    cycles.use_light_tree = settings.get("light_tree", True)
    cycles.use_animated_seed = False
    scene.render.film_transparent = False
    scene.render.threads_mode = "FIXED" if settings.get("threads") else "AUTO"
    if settings.get("threads"):
        scene.render.threads = settings["threads"]
    world = bpy.data.worlds.new("black") if scene.world is None else scene.world
    world.use_nodes = True
    background = world.node_tree.nodes.get("Background")
    if background is not None:
        background.inputs["Strength"].default_value = 0.0
    world.color = (0.0, 0.0, 0.0)
    scene.world = world
    image = scene.render.image_settings
    image.file_format = "OPEN_EXR"
    image.color_depth = "32"
    image.exr_codec = "ZIP"
    image.color_mode = "RGB"


def run_job(job: dict, lamps: dict) -> dict:
    """Colors through the add-on's operators for one palette, then one Cycles render."""
    ops = bpy.ops.sharprgb
    scene = bpy.context.scene
    if job.get("working_space"):
        ops.set_working_space(working_space=job["working_space"], convert_colors=False)
    ops.load_palette(filepath=job["palette"])
    ops.apply_palette(illuminant=job["illuminant"], metal_model=job.get("metal_model", "F82"))
    ops.set_lamps(illuminant=job["illuminant"])
    ops.set_view(view="Standard", look="None")
    for name, obj in lamps.items():
        obj.hide_render = name not in job["lights"]
    scene.cycles.seed = job["seed"]
    scene.render.filepath = job["output"]
    start = time.perf_counter()
    bpy.ops.render.render(write_still=True)
    seconds = time.perf_counter() - start
    working = getattr(getattr(bpy.data, "colorspace", None), "working_space", "")
    return {"output": job["output"], "seconds": seconds, "working_space": working}


def build(description: dict) -> dict:
    """The scene of ``scene.json``: meshes, Principled materials, lamps, camera, Cycles."""
    clear()
    arrays = np.load(description["arrays"])
    materials = {name: principled_material(name, entry["kind"], entry["ior"])
                 for name, entry in description["materials"].items()}
    for surface in description["surfaces"]:
        add_mesh(surface, arrays, materials[surface["material"]])
    lamps = {light["name"]: add_light(light) for light in description["lights"]}
    add_camera(description["camera"], description["width"], description["height"])
    set_cycles(description["cycles"])
    return lamps


def ready(module) -> dict:
    """What this Blender offers: version, config check, working spaces (5.x)."""
    prop = bpy.types.ColorManagedInputColorspaceSettings.bl_rna.properties["name"]
    spaces = [item.identifier for item in prop.enum_items]
    config_check = importlib.import_module(module.__name__ + ".config_check")
    info, why = config_check.check_config(spaces)
    colorspace = getattr(bpy.data, "colorspace", None)
    working = []
    if colorspace is not None and hasattr(colorspace, "working_space"):
        working = [i.identifier for i in
                   colorspace.bl_rna.properties["working_space"].enum_items]
    return {"ready": True, "blender": bpy.app.version_string,
            "ocio": bpy.app.ocio.version_string, "config_error": why if info is None else "",
            "scene_linear": info.scene_linear if info else "", "working_spaces": working}


def main() -> None:
    module = install(sys.argv[1])
    reply(ready(module))
    lamps = {}
    for line in sys.stdin:
        if not line.strip():
            continue
        try:
            job = json.loads(line)
            if "scene" in job:
                with open(job["scene"], encoding="utf-8") as handle:
                    lamps = build(json.load(handle))
                reply({"built": job["scene"]})
            else:
                reply(run_job(job, lamps))
        except (RuntimeError, TypeError, KeyError, ValueError, OSError) as error:
            reply({"error": str(error).strip()})


if __name__ == "__main__":
    main()
