"""The add-on's operators: check the config, set working space and view, load and apply palettes,
set lamps, switch the dominant illuminant, set up per-illuminant light groups, preview
swatches.

Every operator that changes the scene plans all its edits first (:mod:`.scene_edits`); on any
problem it reports one ``ERROR`` line and returns ``{'CANCELLED'}`` with nothing changed (run
from a script, Blender turns that report into a ``RuntimeError``, so a headless run exits
non-zero).
"""

from __future__ import annotations

import os

import bpy
import numpy as np
from bpy.app.handlers import persistent
from bpy.props import BoolProperty, CollectionProperty, StringProperty

from . import config_check
from .colors import Converter
from .light_groups import plan_light_groups
from .palette_file import PaletteError, read_palettes
from .scene_edits import (
    DOMINANT_KEY,
    LIGHT_KEY,
    METAL_MODEL_KEY,
    PALETTES_KEY,
    Edit,
    EditError,
    clamped,
    commit,
    conductor_fallbacks,
    dominant,
    metal_model,
    over_one,
    plan_assign,
    plan_lights,
    plan_materials,
    store_palettes,
    stored_palettes,
    swatch_of,
)

__all__ = ["CLASSES", "blender_spaces", "working_space", "checked_config", "PREVIEW_IMAGE",
           "warn_on_load"]

#: Name of the image :class:`SHARPRGB_OT_preview_swatches` fills.
PREVIEW_IMAGE = "sharprgb swatches"


def blender_spaces() -> list[str]:
    """The color space names of the config Blender loaded."""
    prop = bpy.types.ColorManagedInputColorspaceSettings.bl_rna.properties["name"]
    return [item.identifier for item in prop.enum_items]


def has_working_space() -> bool:
    """Whether this Blender has a per-file working space (5.0 and later)."""
    return hasattr(bpy.data, "colorspace") and hasattr(bpy.data.colorspace, "working_space")


def working_space(info: config_check.ConfigInfo | None) -> str:
    """The file's working space (5.x), else the config's ``scene_linear``."""
    if has_working_space():
        return bpy.data.colorspace.working_space
    return info.scene_linear if info else ""


def checked_config(file_config: bool = True) -> config_check.ConfigInfo:
    """The sharprgb config Blender runs; raise :class:`EditError` saying how to start it.

    ``file_config``: also refuse a 5.x file saved with a config Blender does not have now.
    """
    info, why = config_check.check_config(blender_spaces())
    if info is None:
        raise EditError(why)
    if (file_config and has_working_space()
            and bpy.data.colorspace.is_missing_opencolorio_config):
        raise EditError("this .blend was saved with an OCIO config Blender does not have now; "
                        "set its working space with “Set Working Space” first")
    return info


def working_space_warning(info: config_check.ConfigInfo) -> str:
    """A warning when the file's working space is not the config's scene_linear ('' if it is)."""
    space = working_space(info)
    if space and space != info.scene_linear:
        return (f'this file works in "{space}", not the config\'s scene_linear '
                f'"{info.scene_linear}": palette values are converted; to work in '
                f"{info.scene_linear} use Set Working Space (converts the file's colors)")
    return ""


@persistent
def warn_on_load(_file) -> None:
    """Say in the console when an opened file does not work in the config's scene_linear."""
    info, _why = config_check.check_config(blender_spaces())
    if info is not None:
        warning = working_space_warning(info)
        if warning:
            print(f"sharprgb: warning: {warning}")


class _SceneOperator:
    """Shared execute: plan (may raise EditError), then commit and report."""

    bl_options = {"REGISTER", "UNDO"}

    def execute(self, context):
        try:
            edits, message = self.plan(context)
        except (EditError, PaletteError) as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        commit(edits)
        _report_done(self, message, edits)
        return {"FINISHED"}


def _report_done(operator, message: str, edits) -> None:
    """INFO ``message``, or a WARNING naming the colors Blender or Cycles will clamp."""
    negative = clamped(edits)
    bright = over_one(edits)
    warnings = []
    if negative:
        warnings.append("outside the working space's gamut, Blender stores their negative "
                        f"components as 0: {', '.join(negative)}")
    if bright:
        warnings.append("metal base colors above 1, which Cycles clamps to 1 (render in a "
                        f"wider working space, e.g. Linear Sharp RGB): {', '.join(bright)}")
    fallbacks = conductor_fallbacks(edits)
    if fallbacks:
        warnings.append(f"metals built with the F82 tint, not as a Physical Conductor: "
                        f"{', '.join(fallbacks)}")
    if warnings:
        operator.report({"WARNING"}, f"{message}; " + "; ".join(warnings))
    else:
        operator.report({"INFO"}, message)


def has_conductor_node() -> bool:
    """Whether this Blender has the Metallic BSDF node (4.3 and later)."""
    return hasattr(bpy.types, "ShaderNodeBsdfMetallic")


def _converter(info, palette) -> tuple[Converter, str]:
    converter = Converter(palette.matrix_from_XYZ_D65,
                          info.matrix_from_reference(working_space(info)))
    note = ""
    if not converter.same_space:
        note = f' (converted from {palette.space_name} to "{working_space(info)}")'
    return converter, note


class SHARPRGB_OT_check_config(bpy.types.Operator):
    """Check that Blender runs the sharprgb OCIO config (and the file its scene_linear)"""

    bl_idname = "sharprgb.check_config"
    bl_label = "Check Color Config"

    def execute(self, context):
        try:
            info = checked_config()
        except EditError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        warning = working_space_warning(info)
        if warning:
            self.report({"WARNING"}, warning)
        else:
            self.report({"INFO"}, f"Blender runs the sharprgb config {info.path} "
                        f"(scene_linear: {info.scene_linear})")
        return {"FINISHED"}


class SHARPRGB_OT_set_working_space(bpy.types.Operator):
    """Set the file's working space to the config's scene_linear (Blender 5.0+)"""

    bl_idname = "sharprgb.set_working_space"
    bl_label = "Set Working Space"
    bl_options = {"REGISTER", "UNDO"}

    working_space: StringProperty(name="Working Space", default="",
                                  description="Color space to work in (empty: scene_linear)")
    convert_colors: BoolProperty(name="Convert Colors", default=True,
                                 description="Convert material and light colors to it")

    def execute(self, context):
        try:
            info = checked_config(file_config=False)
        except EditError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        target = self.working_space or info.scene_linear
        if not has_working_space():
            self.report({"INFO"}, f"Blender {bpy.app.version_string} works in the config's "
                        f"scene_linear ({info.scene_linear}); nothing to set")
            return {"CANCELLED"}
        try:
            bpy.ops.wm.set_working_color_space(working_space=target,
                                               convert_colors=self.convert_colors)
        except (TypeError, RuntimeError) as error:
            self.report({"ERROR"}, f'cannot set the working space to "{target}": {error}')
            return {"CANCELLED"}
        message = (f"working space: {bpy.data.colorspace.working_space}"
                   f"{' (colors converted)' if self.convert_colors else ''}")
        if context.scene.get(PALETTES_KEY):
            # Blender's conversion rounds colors to 5 decimals and treats Specular Tint as a
            # color: give the swatches and lamps their exact palette values again.
            try:
                edits, summary = _switch_edits(context, info, "")
            except (EditError, PaletteError) as error:
                self.report({"WARNING"}, f"{message}; palette not re-applied: {error}")
                return {"FINISHED"}
            commit(edits)
            message += f"; palette re-applied ({summary})"
            _report_done(self, message, edits)
            return {"FINISHED"}
        self.report({"INFO"}, message)
        return {"FINISHED"}


class SHARPRGB_OT_set_view(bpy.types.Operator):
    """Show the scene through the config's default view of the display (colorimetric)"""

    bl_idname = "sharprgb.set_view"
    bl_label = "Set View"
    bl_options = {"REGISTER", "UNDO"}

    view: StringProperty(name="View", default="",
                         description="View transform (empty: the display's default view)")
    look: StringProperty(name="Look", default="None", description="Look ('None': none)")

    def execute(self, context):
        try:
            info = checked_config()
        except EditError as error:
            self.report({"ERROR"}, str(error))
            return {"CANCELLED"}
        scene = context.scene
        display = scene.display_settings.display_device
        view = self.view or info.default_view(display)
        settings = scene.view_settings
        before = (settings.view_transform, settings.look)
        try:
            settings.view_transform = view
            settings.look = self.look
        except TypeError as error:
            settings.view_transform, settings.look = before
            self.report({"ERROR"}, f'display "{display}" has no view "{view}" or look '
                        f'"{self.look}": {error}')
            return {"CANCELLED"}
        self.report({"INFO"}, f"{display} / {view} / look {self.look}")
        return {"FINISHED"}


class SHARPRGB_OT_load_palette(_SceneOperator, bpy.types.Operator):
    """Load sharprgb palette JSON files (one per dominant illuminant) into this file"""

    bl_idname = "sharprgb.load_palette"
    bl_label = "Load Palette"

    filepath: StringProperty(subtype="FILE_PATH", default="")
    directory: StringProperty(subtype="DIR_PATH", default="")
    files: CollectionProperty(type=bpy.types.OperatorFileListElement)
    filter_glob: StringProperty(default="*.json", options={"HIDDEN"})

    def invoke(self, context, event):
        context.window_manager.fileselect_add(self)
        return {"RUNNING_MODAL"}

    def plan(self, context):
        paths = [os.path.join(self.directory, f.name) for f in self.files if f.name]
        if not paths:
            paths = [self.filepath or self.directory]
        if not paths[0]:
            raise EditError("choose a palette JSON file (or a folder of them)")
        palettes = read_palettes(paths)
        edits = store_palettes(context.scene, palettes)
        count = len(next(iter(palettes.palettes.values())).swatches)
        return edits, (f"loaded {count} swatches for {', '.join(palettes.illuminants)} "
                       f"in {palettes.space_name}")


class SHARPRGB_OT_apply_palette(_SceneOperator, bpy.types.Operator):
    """Give every material named like a swatch (or assigned one) its palette color"""

    bl_idname = "sharprgb.apply_palette"
    bl_label = "Apply Palette to Materials"

    illuminant: StringProperty(name="Illuminant", default="",
                               description="Dominant illuminant (empty: the scene's)")
    metal_model: StringProperty(
        name="Metal Model", default="",
        description="How metals are built: F82 (Principled BSDF, Specular Tint) or "
                    "PHYSICAL_CONDUCTOR (Metallic BSDF with the palette's fitted per-channel "
                    "IOR and Extinction); empty: the scene's, else F82")

    def plan(self, context):
        info = checked_config()
        palettes = stored_palettes(context.scene)
        palette = dominant(context.scene, palettes, self.illuminant)
        model = metal_model(context.scene, self.metal_model)
        converter, note = _converter(info, palette)
        edits, names = plan_materials(bpy.data.materials, palette, converter, model=model,
                                      conductor_node=has_conductor_node())
        edits.append(Edit(context.scene, f"[{DOMINANT_KEY}]", palette.illuminant))
        edits.append(Edit(context.scene, f"[{METAL_MODEL_KEY}]", model))
        return edits, f"{len(names)} materials set for {palette.illuminant}{note}"


def _selected_materials(context) -> list:
    objects = list(context.selected_objects or ())
    if not objects and context.object is not None:
        objects = [context.object]
    found = []
    for obj in objects:
        material = obj.active_material
        if material is not None and material not in found:
            found.append(material)
    material = getattr(context, "material", None)
    if not found and material is not None:
        found.append(material)
    return found


class SHARPRGB_OT_assign_swatch(_SceneOperator, bpy.types.Operator):
    """Assign a palette swatch to the active material of each selected object"""

    bl_idname = "sharprgb.assign_swatch"
    bl_label = "Assign Swatch"

    swatch: StringProperty(name="Swatch", default="", description="Swatch name in the palette")

    def plan(self, context):
        info = checked_config()
        palette = dominant(context.scene, stored_palettes(context.scene))
        swatch = self.swatch or context.scene.sharprgb.swatch
        converter, note = _converter(info, palette)
        materials = _selected_materials(context)
        edits = plan_assign(materials, swatch, palette, converter,
                            metal_model(context.scene), has_conductor_node())
        return edits, f'"{swatch}" on {len(materials)} materials{note}'


def _lamp_edits(context, info, palette):
    converter, note = _converter(info, palette)
    edits, names = plan_lights(bpy.data.lights, palette, converter)
    return edits, names, note


class SHARPRGB_OT_set_lamps(_SceneOperator, bpy.types.Operator):
    """Color every lamp with a sharprgb_illuminant for a dominant illuminant: the dominant
    white, the others relative to it"""

    bl_idname = "sharprgb.set_lamps"
    bl_label = "Set Lamp Colors"

    illuminant: StringProperty(name="Illuminant", default="",
                               description="Dominant illuminant (empty: the scene's)")

    def plan(self, context):
        info = checked_config()
        palette = dominant(context.scene, stored_palettes(context.scene), self.illuminant)
        edits, names, note = _lamp_edits(context, info, palette)
        if not names:
            raise EditError(f'no lamp has a "{LIGHT_KEY}" property: give each lamp its '
                            "spectrum (Light properties → sharprgb)")
        edits.append(Edit(context.scene, f"[{DOMINANT_KEY}]", palette.illuminant))
        return edits, f"{len(names)} lamps set for dominant {palette.illuminant}{note}"


def _switch_edits(context, info, illuminant: str):
    """Edits setting every swatched material and spectrum-tagged lamp for ``illuminant``."""
    palette = dominant(context.scene, stored_palettes(context.scene), illuminant)
    converter, note = _converter(info, palette)
    edits, materials = plan_materials(bpy.data.materials, palette, converter, required=False,
                                      model=metal_model(context.scene),
                                      conductor_node=has_conductor_node())
    lamp_edits, lamps, _ = _lamp_edits(context, info, palette)
    if not materials and not lamps:
        raise EditError("no material shows a swatch and no lamp has a "
                        f'"{LIGHT_KEY}" property: nothing to switch')
    edits += lamp_edits
    edits.append(Edit(context.scene, f"[{DOMINANT_KEY}]", palette.illuminant))
    return edits, (f"scene set for {palette.illuminant}: {len(materials)} materials, "
                   f"{len(lamps)} lamps{note}")


class SHARPRGB_OT_switch_illuminant(_SceneOperator, bpy.types.Operator):
    """Switch the whole scene (materials and lamps) to another dominant illuminant"""

    bl_idname = "sharprgb.switch_illuminant"
    bl_label = "Switch Dominant Illuminant"

    illuminant: StringProperty(name="Illuminant", default="")

    def plan(self, context):
        return _switch_edits(context, checked_config(), self.illuminant)


class SHARPRGB_OT_setup_light_groups(_SceneOperator, bpy.types.Operator):
    """Render each lamp spectrum with the materials prefiltered for it, summed (Cycles light
    groups and one view layer per spectrum): direct light exact under every lamp"""

    bl_idname = "sharprgb.setup_light_groups"
    bl_label = "Set Up Light Groups"

    def plan(self, context):
        info = checked_config()
        palettes = stored_palettes(context.scene)
        return plan_light_groups(bpy, context.scene, palettes, dominant(context.scene, palettes),
                                 lambda palette: _converter(info, palette)[0])


class SHARPRGB_OT_tag_lamp(_SceneOperator, bpy.types.Operator):
    """Say which spectrum the selected lamps emit (sets their sharprgb_illuminant)"""

    bl_idname = "sharprgb.tag_lamp"
    bl_label = "Set Lamp Spectrum"

    illuminant: StringProperty(name="Illuminant", default="")

    def plan(self, context):
        name = self.illuminant or context.scene.sharprgb.lamp_illuminant
        if not name:
            raise EditError("name the lamp's illuminant (e.g. A, FL2)")
        lights = [obj.data for obj in (context.selected_objects or ()) if obj.type == "LIGHT"]
        light = getattr(context, "light", None)
        if not lights and light is not None:
            lights = [light]
        if not lights:
            raise EditError("no lamp selected")
        return ([Edit(light, f"[{LIGHT_KEY}]", name) for light in lights],
                f"{len(lights)} lamps emit {name}")


class SHARPRGB_OT_preview_swatches(_SceneOperator, bpy.types.Operator):
    """Fill the image “sharprgb swatches” with each swatched material's palette color (shown
    in the Image Editor through the scene's view and look)"""

    bl_idname = "sharprgb.preview_swatches"
    bl_label = "Preview Swatches"

    size: bpy.props.IntProperty(name="Size", default=32, min=4, max=256)

    def plan(self, context):
        info = checked_config()
        palette = dominant(context.scene, stored_palettes(context.scene))
        shown = [(m.name, swatch_of(m, palette)) for m in bpy.data.materials]
        shown = [(name, swatch) for name, swatch in shown if swatch in palette.swatches]
        if not shown:
            raise EditError("no material shows a swatch: apply the palette first")
        spaces = blender_spaces()
        if palette.space_name in spaces:  # Blender converts from the palette's own values
            space, values = palette.space_name, [palette.swatches[s]["rgb"] for _, s in shown]
        else:
            space = working_space(info)
            converter = Converter(palette.matrix_from_XYZ_D65, info.matrix_from_reference(space))
            values = [converter.color(palette.swatches[s]["rgb"]) for _, s in shown]
        return [_PreviewEdit(values, space, self.size)], (
            f"{PREVIEW_IMAGE}: {len(shown)} swatches ({', '.join(n for n, _ in shown[:4])}"
            f"{', ...' if len(shown) > 4 else ''}) in {space}")


class _PreviewEdit(Edit):
    def __init__(self, values, space, size):
        super().__init__(None, "", None)
        self.values, self.space, self.size = values, space, size

    def apply(self) -> None:
        width = self.size * len(self.values)
        image = bpy.data.images.get(PREVIEW_IMAGE)
        if image is not None and (image.size[0] != width or image.size[1] != self.size):
            bpy.data.images.remove(image)
            image = None
        if image is None:
            image = bpy.data.images.new(PREVIEW_IMAGE, width, self.size, alpha=False,
                                        float_buffer=True)
        image.colorspace_settings.name = self.space
        row = np.repeat(np.array([[*v, 1.0] for v in self.values], dtype=np.float32),
                        self.size, axis=0)
        image.pixels.foreach_set(np.tile(row, (self.size, 1)).ravel())
        image.update()


CLASSES = (
    SHARPRGB_OT_check_config,
    SHARPRGB_OT_set_working_space,
    SHARPRGB_OT_set_view,
    SHARPRGB_OT_load_palette,
    SHARPRGB_OT_apply_palette,
    SHARPRGB_OT_assign_swatch,
    SHARPRGB_OT_set_lamps,
    SHARPRGB_OT_switch_illuminant,
    SHARPRGB_OT_setup_light_groups,
    SHARPRGB_OT_tag_lamp,
    SHARPRGB_OT_preview_swatches,
)
