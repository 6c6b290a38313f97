"""In Blender: shared helpers of the add-on scripts (install the zip, build and read a scene).

The scripts run as ``<bpy venv>/bin/python tests/blender/addon_*.py ...`` with
``$BLENDER_USER_RESOURCES`` pointing at a temporary folder, so installing the extension
touches nothing of the user's.
"""

import hashlib
import importlib
import json
import sys

import bpy


def install(zip_path: str):
    """Install and enable the extension zip (no network); return its module."""
    result = bpy.ops.extensions.package_install_files(
        filepath=zip_path, repo="user_default", enable_on_install=True)
    if result != {"FINISHED"}:
        raise SystemExit(f"install returned {result}")
    name = "bl_ext.user_default.sharprgb"
    if name not in bpy.context.preferences.addons:
        raise SystemExit(f"{name} is not enabled after install")
    return importlib.import_module(name)


def new_scene():
    """An empty scene: no objects, materials or lights."""
    for collection in (bpy.data.objects, bpy.data.materials, bpy.data.lights,
                       bpy.data.meshes, bpy.data.images):
        for item in list(collection):
            collection.remove(item)


def add_material(name: str):
    """A cube with a new Principled BSDF material ``name``; returns the object."""
    mesh = bpy.data.meshes.new(name)
    obj = bpy.data.objects.new(name, mesh)
    bpy.context.scene.collection.objects.link(obj)
    material = bpy.data.materials.new(name)
    material.use_nodes = True
    obj.data.materials.append(material)
    return obj


def add_light(name: str, illuminant: str | None, kind: str = "POINT"):
    """A lamp ``name`` (its data tagged with ``sharprgb_illuminant`` when given)."""
    light = bpy.data.lights.new(name, kind)
    light.energy = 123.0
    if illuminant:
        light["sharprgb_illuminant"] = illuminant
    obj = bpy.data.objects.new(name, light)
    bpy.context.scene.collection.objects.link(obj)
    return obj


def top_down_cycles_view(scene, samples: int = 4, size: tuple[int, int] = (16, 8)):
    """An orthographic camera looking down on the planes and a direct-light-only CPU Cycles."""
    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.data.type = "ORTHO"
    camera.data.ortho_scale = 4.4
    camera.location = (0, 0, 5)
    scene.collection.objects.link(camera)
    scene.camera = camera
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.cycles.max_bounces = 0
    scene.render.resolution_x, scene.render.resolution_y = size
    scene.render.resolution_percentage = 100


def bsdf(material):
    """The Principled BSDF node of ``material``."""
    return next(n for n in material.node_tree.nodes if n.bl_idname == "ShaderNodeBsdfPrincipled")


def snapshot() -> dict:
    """Everything the add-on may change, as plain values."""
    scene = bpy.context.scene
    materials = {}
    for material in bpy.data.materials:
        node = bsdf(material)
        materials[material.name] = {
            "base_color": list(node.inputs["Base Color"].default_value),
            "metallic": node.inputs["Metallic"].default_value,
            "specular_tint": list(node.inputs["Specular Tint"].default_value),
            "diffuse_color": list(material.diffuse_color),
            "swatch": material.get("sharprgb_swatch"),
        }
    lights = {light.name: {"color": list(light.color), "energy": light.energy,
                           "illuminant": light.get("sharprgb_illuminant")}
              for light in bpy.data.lights}
    return {
        "materials": materials,
        "lights": lights,
        "dominant": scene.get("sharprgb_dominant"),
        "palettes": hashlib.sha256(str(scene.get("sharprgb_palettes")).encode()).hexdigest(),
        "view": [scene.view_settings.view_transform, scene.view_settings.look],
        "display": scene.display_settings.display_device,
        "working_space": working_space(),
        "images": sorted(image.name for image in bpy.data.images),
    }


def working_space():
    """The file's working space in 5.x, else ``None``."""
    colorspace = getattr(bpy.data, "colorspace", None)
    return getattr(colorspace, "working_space", None)


def attempt(operator, **kwargs) -> dict:
    """Run ``operator``; return its result or the error Blender raised from its report."""
    try:
        return {"result": sorted(operator(**kwargs)), "error": None}
    except RuntimeError as error:
        return {"result": None, "error": str(error)}


class FakeLayout:
    """Stands in for ``UILayout`` so a panel's ``draw`` runs headless; records what it shows."""

    def __init__(self, shown=None, enabled=True):
        self.shown = [] if shown is None else shown
        self.enabled = enabled  # a panel greys a part by setting it False

    def _child(self, *args, **kwargs):
        return FakeLayout(self.shown, self.enabled)

    box = row = column = split = _child

    def grid_flow(self, columns=0, align=False):
        return FakeLayout(self.shown)

    def label(self, text="", icon="NONE"):
        self.shown.append(["label", text])

    def prop(self, owner, name, text=None, **kwargs):
        getattr(owner, name)  # the property must exist
        self.shown.append(["prop", name])

    def prop_enum(self, owner, name, value, text=None, icon="NONE"):
        items = owner.bl_rna.properties[name].enum_items
        assert value in items.keys(), (name, value)  # the enum must offer the value
        self.shown.append(["prop_enum", name, value, self.enabled, getattr(owner, name) == value])

    def operator(self, idname, text=None, icon="NONE", depress=False):
        category, name = idname.split(".")
        getattr(getattr(bpy.ops, category), name).get_rna_type()  # the operator must exist
        self.shown.append(["operator", idname, text, depress])
        return _Properties()


class _Properties:
    """Operator properties a panel sets on a button."""


def draw(panel_class, **context) -> list:
    """What ``panel_class.draw`` shows for a context of ``scene`` plus ``context``."""
    panel = type("Panel", (), {"layout": FakeLayout()})()  # a bpy Panel cannot be made here
    namespace = type("Context", (), {"scene": bpy.context.scene, **context})()
    if hasattr(panel_class, "poll") and not panel_class.poll(namespace):
        return []
    panel_class.draw(panel, namespace)
    return panel.layout.shown


def done(payload: dict) -> None:
    """Print the JSON result line the test reads."""
    sys.stdout.flush()
    print(json.dumps(payload))
