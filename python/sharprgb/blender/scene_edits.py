"""What the operators change in a scene, planned in full before anything is written.

Each ``plan_*`` function checks everything and returns a list of :class:`Edit` (or raises
:class:`EditError` naming what is wrong); :func:`commit` then writes them.  So a bad palette, a
missing swatch or a lamp without a color leaves the scene as it was.

Custom properties the add-on reads and writes (they survive without the add-on):

* ``material["sharprgb_swatch"]``: the palette swatch a material shows (set on apply/assign;
  without it a material named like a swatch gets that swatch);
* ``light["sharprgb_illuminant"]``: the illuminant (spectrum) of a lamp, on the light data;
* ``scene["sharprgb_palettes"]``: the loaded palettes (JSON text);
* ``scene["sharprgb_dominant"]``: the dominant illuminant the scene is set for;
* ``scene["sharprgb_metal_model"]``: how metals are built (:data:`METAL_MODELS`; absent:
  ``F82``).

Metals: ``F82`` sets the Principled BSDF (Metallic 1, Base Color F0, Specular Tint the F82
tint); ``PHYSICAL_CONDUCTOR`` builds a Metallic BSDF node (``ShaderNodeBsdfMetallic``,
Blender 4.3+) named :data:`CONDUCTOR_NODE` with the swatch's fitted per-channel IOR and
Extinction and routes the material output through it, the Principled BSDF still set as for
``F82`` (so switching back, or opening the file in an older Blender, keeps a metal).  A metal
falls back to ``F82`` where the palette has no fit for it, the Blender has no Metallic BSDF,
or the palette's space is not the working space (n and k do not convert between spaces);
:func:`conductor_fallbacks` names those.
"""

from __future__ import annotations

from .colors import Converter
from .palette_file import Palette, PaletteError, PaletteSet, from_text, to_text

__all__ = ["MATERIAL_KEY", "LIGHT_KEY", "PALETTES_KEY", "DOMINANT_KEY", "METAL_MODEL_KEY",
           "METAL_MODELS", "CONDUCTOR_NODE", "EditError", "Edit",
           "commit", "clamped", "over_one", "conductor_fallbacks", "stored_palettes",
           "store_palettes", "principled", "swatch_of", "metal_model",
           "plan_materials", "plan_assign", "plan_lights", "dominant"]

MATERIAL_KEY = "sharprgb_swatch"
LIGHT_KEY = "sharprgb_illuminant"
PALETTES_KEY = "sharprgb_palettes"
DOMINANT_KEY = "sharprgb_dominant"
METAL_MODEL_KEY = "sharprgb_metal_model"
#: How metals are built: Principled BSDF F82 tint, or a Metallic BSDF Physical Conductor.
METAL_MODELS = ("F82", "PHYSICAL_CONDUCTOR")
#: Name of the Metallic BSDF node the add-on builds and owns.
CONDUCTOR_NODE = "sharprgb conductor"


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


class _ConductorEdit(Edit):
    """Build or update the material's Physical Conductor node and route the output through it
    (``ior`` ``None``: route the output back through the Principled BSDF)."""

    def __init__(self, material, node, ior=None, extinction=None):
        super().__init__(material, "", None)
        self.node = node
        self.ior = ior
        self.extinction = extinction

    def apply(self) -> None:
        tree = self.target.node_tree
        outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
        output = next((n for n in outputs if n.is_active_output), outputs[0] if outputs else None)
        conductor = tree.nodes.get(CONDUCTOR_NODE)
        if self.ior is None:
            if conductor is not None and output is not None and any(
                    link.from_node == conductor for link in output.inputs["Surface"].links):
                tree.links.new(self.node.outputs["BSDF"], output.inputs["Surface"])
            return
        if conductor is None:
            conductor = tree.nodes.new("ShaderNodeBsdfMetallic")
            conductor.name = conductor.label = CONDUCTOR_NODE
            conductor.location = (self.node.location[0], self.node.location[1] + 300)
        conductor.fresnel_type = "PHYSICAL_CONDUCTOR"
        if self.node.distribution in ("GGX", "MULTI_GGX"):
            conductor.distribution = self.node.distribution
        conductor.inputs["IOR"].default_value = self.ior
        conductor.inputs["Extinction"].default_value = self.extinction
        for name in ("Roughness", "Normal"):
            source = self.node.inputs[name]
            if source.links:
                tree.links.new(source.links[0].from_socket, conductor.inputs[name])
            elif name == "Roughness":
                conductor.inputs[name].default_value = source.default_value
        if output is None:
            output = tree.nodes.new("ShaderNodeOutputMaterial")
        tree.links.new(conductor.outputs["BSDF"], output.inputs["Surface"])


class _Fallback(Edit):
    """A metal built as F82 although the Physical Conductor was asked for, and why."""

    def __init__(self, label: str, why: str):
        super().__init__(None, "", None, label)
        self.why = why

    def apply(self) -> None:
        pass


def conductor_fallbacks(edits: list[Edit]) -> list[str]:
    """``"material (why)"`` for each metal built as F82 instead of a Physical Conductor."""
    return [f"{edit.label} ({edit.why})" for edit in edits if isinstance(edit, _Fallback)]


def metal_model(scene, asked: str = "") -> str:
    """The metal model to build: ``asked`` if given, else the scene's, else ``F82``."""
    model = asked or str(scene.get(METAL_MODEL_KEY, "")) or METAL_MODELS[0]
    if model not in METAL_MODELS:
        raise EditError(f'metal model "{model}" is not one of {", ".join(METAL_MODELS)}')
    return model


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


def _material_edits(material, swatch: str, palette: Palette, converter: Converter,
                    model: str = "F82", conductor_node: bool = False) -> list[Edit]:
    if swatch not in palette.swatches:
        raise EditError(f'material "{material.name}" asks for swatch "{swatch}", which the '
                        f"palette for {palette.illuminant} ({palette.where}) does not have")
    node = principled(material)
    if node is None:
        raise EditError(f'material "{material.name}" has no Principled BSDF node: add one '
                        "(or use nodes) before applying the palette")
    entry = palette.swatches[swatch]
    base = converter.color(entry["rgb"])
    physical = None
    if entry["kind"] == "metal":
        physical, why = _physical(entry, model, conductor_node, converter)
    edits = [Edit(node.inputs["Base Color"], "default_value", (*base, 1.0), material.name,
                  metal=entry["kind"] == "metal" and physical is None),
             Edit(material, "diffuse_color", (*base, 1.0)),
             Edit(material, f"[{MATERIAL_KEY}]", swatch)]
    if entry["kind"] == "metal":
        tint = converter.f82_tint(entry["rgb"], entry["f82_tint"])
        edits += [Edit(node.inputs["Metallic"], "default_value", 1.0),
                  Edit(node.inputs["Specular Tint"], "default_value", (*tint, 1.0)),
                  Edit(material, "metallic", 1.0)]
        if physical is not None:
            edits.append(_ConductorEdit(material, node, physical["ior"],
                                        physical["extinction"]))
        else:
            if why:
                edits.append(_Fallback(material.name, why))
            if conductor_node:
                edits.append(_ConductorEdit(material, node))
    return edits


def _physical(entry: dict, model: str, conductor_node: bool, converter: Converter):
    """(the swatch's conductor fit, '') for a Physical Conductor, else (None, why not)."""
    if model != "PHYSICAL_CONDUCTOR":
        return None, ""
    if not conductor_node:
        return None, "this Blender has no Metallic BSDF node (4.3 and later have it)"
    if entry.get("conductor") is None:
        return None, "the palette has no ior/extinction fit for it"
    if not converter.same_space:
        return None, ("the palette's space is not the working space; n and k do not convert: "
                      "load the palette of the working space")
    return entry["conductor"], ""


def plan_materials(materials, palette: Palette, converter: Converter,
                   required: bool = True, model: str = "F82",
                   conductor_node: bool = False) -> tuple[list[Edit], list[str]]:
    """Edits giving every material that shows a swatch its value; and their names.

    ``required``: raise when no material shows a swatch.  ``model``: how metals are built
    (:data:`METAL_MODELS`); ``conductor_node``: whether this Blender has the Metallic BSDF.
    """
    edits: list[Edit] = []
    names: list[str] = []
    for material in materials:
        swatch = swatch_of(material, palette)
        if swatch:
            edits += _material_edits(material, swatch, palette, converter, model,
                                     conductor_node)
            names.append(material.name)
    if required and not names:
        some = ", ".join(list(palette.swatches)[:5])
        raise EditError(f"no material is named like a swatch of the palette ({some}, ...) or "
                        f'has a "{MATERIAL_KEY}" property: rename one or assign a swatch')
    return edits, names


def plan_assign(materials, swatch: str, palette: Palette, converter: Converter,
                model: str = "F82", conductor_node: bool = False) -> list[Edit]:
    """Edits assigning ``swatch`` to each of ``materials``."""
    if not materials:
        raise EditError("no material selected: select objects with a material")
    if swatch not in palette.swatches:
        raise EditError(f'no swatch "{swatch}" in the palette for {palette.illuminant} '
                        f"({palette.where}); it has: {', '.join(list(palette.swatches)[:8])}"
                        f"{', ...' if len(palette.swatches) > 8 else ''}")
    edits: list[Edit] = []
    for material in materials:
        edits += _material_edits(material, swatch, palette, converter, model, conductor_node)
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
