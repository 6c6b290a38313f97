"""The add-on's panels: 3D View sidebar (tab “sharprgb”), Material and Light properties."""

from __future__ import annotations

import bpy

from . import config_check
from .operators import blender_spaces, has_conductor_node, working_space_warning
from .palette_file import PaletteError
from .scene_edits import (
    DOMINANT_KEY,
    LIGHT_KEY,
    MATERIAL_KEY,
    METAL_MODEL_KEY,
    METAL_MODELS,
    EditError,
    metal_model,
    principled,
)
from .scene_edits import stored_palettes as _stored

__all__ = ["CLASSES", "SharpRGBSettings"]

_CONFIG_CACHE: dict = {}


def _config_status():
    """(info, why) of :func:`config_check.check_config`, read once per config path."""
    key = tuple(config_check.config_in_use())
    if key not in _CONFIG_CACHE:
        _CONFIG_CACHE[key] = config_check.check_config(blender_spaces())
    return _CONFIG_CACHE[key]


def _palettes(scene):
    try:
        return _stored(scene)
    except (EditError, PaletteError):
        return None


def _swatch_names(self, context, edit_text):
    palettes = _palettes(context.scene)
    if palettes is None:
        return []
    names = next(iter(palettes.palettes.values())).swatches
    return [n for n in names if edit_text.lower() in n.lower()]


def _illuminant_names(self, context, edit_text):
    palettes = _palettes(context.scene)
    if palettes is None:
        return []
    names = []
    for palette in palettes.palettes.values():
        names += [n for n in palette.lights if n not in names]
    return [n for n in names if edit_text.lower() in n.lower()]


#: Why a Blender without the Metallic BSDF cannot build a Physical Conductor.
NO_CONDUCTOR = "needs Blender 4.3+ (Metallic BSDF): metals use the F82 tint"


def _get_metal_model(self) -> int:
    # One store for the choice: the scene's sharprgb_metal_model, which the operators read.
    try:
        return METAL_MODELS.index(metal_model(self.id_data))
    except EditError:
        return 0


def _set_metal_model(self, value: int) -> None:
    self.id_data[METAL_MODEL_KEY] = METAL_MODELS[value]


def _metal_items() -> list[tuple[str, str, str, int]]:
    conductor = ("Metallic BSDF with the palette's per-channel IOR and Extinction, fitted to "
                 "the prefiltered Fresnel curve")
    if not has_conductor_node():
        conductor += f" ({NO_CONDUCTOR})"
    return [("F82", "F82 Tint", "Principled BSDF: Base Color F0, Specular Tint the F82 tint", 0),
            ("PHYSICAL_CONDUCTOR", "Physical Conductor", conductor, 1)]


class SharpRGBSettings(bpy.types.PropertyGroup):
    """Choices the panels offer (``scene.sharprgb``)."""

    metal_model: bpy.props.EnumProperty(
        name="Metals", items=_metal_items(), get=_get_metal_model, set=_set_metal_model,
        description="How Apply Palette builds metals (kept in scene[\"sharprgb_metal_model\"])")

    swatch: bpy.props.StringProperty(name="Swatch", search=_swatch_names,
                                     description="Palette swatch to assign")
    lamp_illuminant: bpy.props.StringProperty(name="Spectrum", search=_illuminant_names,
                                              description="Illuminant the lamp emits")


def _draw_config(layout, scene) -> bool:
    info, why = _config_status()
    box = layout.box()
    if info is None:
        box.label(text="Not the sharprgb color config", icon="ERROR")
        for system, command in config_check.start_commands().items():
            box.label(text=f"{system}: {command}")
        box.operator("sharprgb.check_config")
        return False
    box.label(text=f"Config: {info.name} (scene_linear {info.scene_linear})", icon="CHECKMARK")
    warning = working_space_warning(info)
    if warning:
        box.label(text=f"Working space is {bpy.data.colorspace.working_space}", icon="ERROR")
        box.operator("sharprgb.set_working_space",
                     text=f"Convert File to {info.scene_linear}").convert_colors = True
    row = box.row(align=True)
    row.operator("sharprgb.set_view", text="Colorimetric View")
    row.prop(scene.view_settings, "look", text="")
    return True


def _draw_metal_model(layout, scene) -> None:
    """The metal-model choice; Physical Conductor greyed, with the reason, where it cannot be."""
    row = layout.row(align=True)
    row.label(text="Metals:")
    row.prop_enum(scene.sharprgb, "metal_model", "F82")
    conductor = row.row(align=True)
    conductor.enabled = has_conductor_node()
    conductor.prop_enum(scene.sharprgb, "metal_model", "PHYSICAL_CONDUCTOR")
    if not conductor.enabled:
        layout.label(text=f"Physical Conductor {NO_CONDUCTOR}", icon="INFO")


class SHARPRGB_PT_sidebar(bpy.types.Panel):
    """Palettes, lamps and the dominant illuminant of the scene."""

    bl_label = "sharprgb"
    bl_idname = "SHARPRGB_PT_sidebar"
    bl_space_type = "VIEW_3D"
    bl_region_type = "UI"
    bl_category = "sharprgb"

    def draw(self, context):
        layout = self.layout
        scene = context.scene
        if not _draw_config(layout, scene):
            return
        layout.operator("sharprgb.load_palette", icon="FILEBROWSER")
        palettes = _palettes(scene)
        if palettes is None:
            layout.label(text="No palette loaded")
            return
        current = str(scene.get(DOMINANT_KEY, ""))
        layout.label(text=f"Dominant illuminant ({palettes.space_name}):")
        grid = layout.grid_flow(columns=3, align=True)
        for name in palettes.illuminants:
            grid.operator("sharprgb.switch_illuminant", text=name,
                          depress=(name == current)).illuminant = name
        _draw_metal_model(layout, scene)
        row = layout.row(align=True)
        row.operator("sharprgb.apply_palette", text="Materials")
        row.operator("sharprgb.set_lamps", text="Lamps")
        row = layout.row(align=True)
        row.prop(scene.sharprgb, "swatch", text="")
        row.operator("sharprgb.assign_swatch", text="Assign")
        layout.operator("sharprgb.preview_swatches", icon="IMAGE_DATA")
        layout.operator("sharprgb.setup_light_groups", icon="LIGHT")


class SHARPRGB_PT_material(bpy.types.Panel):
    """The active material's swatch and its color."""

    bl_label = "sharprgb swatch"
    bl_idname = "SHARPRGB_PT_material"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "material"

    @classmethod
    def poll(cls, context):
        return getattr(context, "material", None) is not None

    def draw(self, context):
        layout = self.layout
        material = context.material
        swatch = material.get(MATERIAL_KEY, "")
        node = principled(material)
        row = layout.row()
        row.label(text=f"Swatch: {swatch or '(none)'}")
        if node is not None:  # Blender draws the socket color through its display transform
            row.prop(node.inputs["Base Color"], "default_value", text="")
        row = layout.row(align=True)
        row.prop(context.scene.sharprgb, "swatch", text="")
        row.operator("sharprgb.assign_swatch", text="Assign")


class SHARPRGB_PT_light(bpy.types.Panel):
    """Which spectrum a lamp emits."""

    bl_label = "sharprgb lamp"
    bl_idname = "SHARPRGB_PT_light"
    bl_space_type = "PROPERTIES"
    bl_region_type = "WINDOW"
    bl_context = "data"

    @classmethod
    def poll(cls, context):
        return getattr(context, "light", None) is not None

    def draw(self, context):
        layout = self.layout
        layout.label(text=f"Spectrum: {context.light.get(LIGHT_KEY, '(none)')}")
        row = layout.row(align=True)
        row.prop(context.scene.sharprgb, "lamp_illuminant", text="")
        row.operator("sharprgb.tag_lamp", text="Set")


CLASSES = (SharpRGBSettings, SHARPRGB_PT_sidebar, SHARPRGB_PT_material, SHARPRGB_PT_light)
