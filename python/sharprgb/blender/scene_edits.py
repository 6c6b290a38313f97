"""What the operators change in a scene, planned in full before anything is written.

Each ``plan_*`` function checks everything and returns a list of :class:`Edit` (or raises
:class:`EditError` naming what is wrong); :func:`commit` then writes them.  So a bad palette, a
missing swatch or a lamp without a color leaves the scene as it was.

Custom properties the add-on reads and writes (they survive without the add-on):

* ``material["sharprgb_swatch"]``: the palette swatch a material shows (set on apply/assign;
  without it a material named like a swatch gets that swatch);
* ``light["sharprgb_illuminant"]``: the illuminant (spectrum) of a lamp, on the light data;
* ``scene["sharprgb_palettes"]``: the loaded palettes (JSON text);
* ``scene["sharprgb_dominant"]``: the dominant illuminant the scene is set for.
"""

from __future__ import annotations

from .colors import Converter
from .palette_file import Palette, PaletteError, PaletteSet, from_text, to_text

__all__ = ["MATERIAL_KEY", "LIGHT_KEY", "PALETTES_KEY", "DOMINANT_KEY", "EditError", "Edit",
           "commit", "clamped", "over_one", "stored_palettes", "store_palettes", "principled",
           "swatch_of",
           "plan_materials", "plan_assign", "plan_lights", "dominant"]

MATERIAL_KEY = "sharprgb_swatch"
LIGHT_KEY = "sharprgb_illuminant"
PALETTES_KEY = "sharprgb_palettes"
DOMINANT_KEY = "sharprgb_dominant"


class EditError(ValueError):
    """Why an operator cannot change the scene (it changed nothing)."""


class Edit:
    """One value to write: ``target.attribute = value`` or, for ``[key]``, an ID property.

    ``label`` names a color's owner (material, lamp) for :func:`clamped`.
    """

    def __init__(self, target, attribute: str, value, label: str = "", metal: bool = False):
        self.target = target
        self.attribute = attribute
        self.value = value
        self.label = label
        self.metal = metal  # a metal's base color (F0), which Cycles clamps to 1

    def apply(self) -> None:
        """Write the value."""
        if self.attribute.startswith("["):
            self.target[self.attribute[1:-1]] = self.value
        else:
            setattr(self.target, self.attribute, self.value)


def commit(edits: list[Edit]) -> None:
    """Write every planned edit."""
    for edit in edits:
        edit.apply()


def clamped(edits: list[Edit]) -> list[str]:
    """Owners of colors with a negative component, which Blender stores as 0 (measured in 4.2
    and 5.0: sockets, lamp and viewport colors): swatches outside the working space's gamut."""
    found = []
    for edit in edits:
        if (edit.label and isinstance(edit.value, tuple) and min(edit.value) < 0
                and edit.label not in found):
            found.append(edit.label)
    return found


def over_one(edits: list[Edit]) -> list[str]:
    """Metals whose base color (F0) has a component above 1, which Cycles' Principled BSDF
    clamps to 1 (measured: gold under A in Linear Rec.709, red 1.079, renders 0.927 of the
    reference): render them in a wider space (Sharp, ACEScg)."""
    found = []
    for edit in edits:
        if (edit.metal and isinstance(edit.value, tuple) and max(edit.value[:3]) > 1
                and edit.label not in found):
            found.append(edit.label)
    return found


def stored_palettes(scene) -> PaletteSet:
    """The palettes loaded into ``scene`` (raise :class:`EditError` if none)."""
    text = scene.get(PALETTES_KEY)
    if not text:
        raise EditError("no palette loaded: load a sharprgb palette JSON first "
                        "(sharprgb palette --format json)")
    try:
        return from_text(str(text))
    except PaletteError as error:
        raise EditError(str(error)) from None


def store_palettes(scene, palettes: PaletteSet) -> list[Edit]:
    """Edits that keep ``palettes`` in ``scene`` (dominant: kept if loaded, else the first)."""
    current = scene.get(DOMINANT_KEY)
    chosen = current if current in palettes.palettes else palettes.illuminants[0]
    return [Edit(scene, f"[{PALETTES_KEY}]", to_text(palettes)),
            Edit(scene, f"[{DOMINANT_KEY}]", chosen)]


def dominant(scene, palettes: PaletteSet, illuminant: str = "") -> Palette:
    """The palette of ``illuminant``, or of the scene's dominant one when ``illuminant`` is ''."""
    name = illuminant or str(scene.get(DOMINANT_KEY, "")) or palettes.illuminants[0]
    try:
        return palettes.palette(name)
    except PaletteError as error:
        raise EditError(str(error)) from None


def principled(material):
    """The material's Principled BSDF node (the output's, else the first), or ``None``."""
    tree = material.node_tree
    if tree is None:
        return None
    nodes = [node for node in tree.nodes if node.bl_idname == "ShaderNodeBsdfPrincipled"]
    return nodes[0] if nodes else None


def swatch_of(material, palette: Palette) -> str:
    """The swatch ``material`` shows: its ``sharprgb_swatch`` property, else its name if the
    palette has it, else ''."""
    tagged = material.get(MATERIAL_KEY)
    if tagged:
        return str(tagged)
    return material.name if material.name in palette.swatches else ""


def _material_edits(material, swatch: str, palette: Palette, converter: Converter) -> list[Edit]:
    if swatch not in palette.swatches:
        raise EditError(f'material "{material.name}" asks for swatch "{swatch}", which the '
                        f"palette for {palette.illuminant} ({palette.where}) does not have")
    node = principled(material)
    if node is None:
        raise EditError(f'material "{material.name}" has no Principled BSDF node: add one '
                        "(or use nodes) before applying the palette")
    entry = palette.swatches[swatch]
    base = converter.color(entry["rgb"])
    edits = [Edit(node.inputs["Base Color"], "default_value", (*base, 1.0), material.name,
                  metal=entry["kind"] == "metal"),
             Edit(material, "diffuse_color", (*base, 1.0)),
             Edit(material, f"[{MATERIAL_KEY}]", swatch)]
    if entry["kind"] == "metal":
        tint = converter.f82_tint(entry["rgb"], entry["f82_tint"])
        edits += [Edit(node.inputs["Metallic"], "default_value", 1.0),
                  Edit(node.inputs["Specular Tint"], "default_value", (*tint, 1.0)),
                  Edit(material, "metallic", 1.0)]
    return edits


def plan_materials(materials, palette: Palette, converter: Converter,
                   required: bool = True) -> tuple[list[Edit], list[str]]:
    """Edits giving every material that shows a swatch its value; and their names.

    ``required``: raise when no material shows a swatch.
    """
    edits: list[Edit] = []
    names: list[str] = []
    for material in materials:
        swatch = swatch_of(material, palette)
        if swatch:
            edits += _material_edits(material, swatch, palette, converter)
            names.append(material.name)
    if required and not names:
        some = ", ".join(list(palette.swatches)[:5])
        raise EditError(f"no material is named like a swatch of the palette ({some}, ...) or "
                        f'has a "{MATERIAL_KEY}" property: rename one or assign a swatch')
    return edits, names


def plan_assign(materials, swatch: str, palette: Palette, converter: Converter) -> list[Edit]:
    """Edits assigning ``swatch`` to each of ``materials``."""
    if not materials:
        raise EditError("no material selected: select objects with a material")
    if swatch not in palette.swatches:
        raise EditError(f'no swatch "{swatch}" in the palette for {palette.illuminant} '
                        f"({palette.where}); it has: {', '.join(list(palette.swatches)[:8])}"
                        f"{', ...' if len(palette.swatches) > 8 else ''}")
    edits: list[Edit] = []
    for material in materials:
        edits += _material_edits(material, swatch, palette, converter)
    return edits


def plan_lights(lights, palette: Palette, converter: Converter) -> tuple[list[Edit], list[str]]:
    """Edits giving each lamp with a ``sharprgb_illuminant`` its color for the palette's
    dominant illuminant (the dominant white, the others relative); and their names."""
    edits: list[Edit] = []
    names: list[str] = []
    for light in lights:
        spectrum = light.get(LIGHT_KEY)
        if not spectrum:
            continue
        spectrum = str(spectrum)
        if spectrum not in palette.lights:
            raise EditError(
                f'lamp "{light.name}" is {spectrum}, but the palette for dominant '
                f"{palette.illuminant} ({palette.where}) has no color for it: make the "
                f"palettes with --secondary {spectrum}")
        edits.append(Edit(light, "color", converter.color(palette.lights[spectrum]), light.name))
        names.append(light.name)
    return edits, names
