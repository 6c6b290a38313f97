"""Per-illuminant light groups in a .blend: direct light exact under every lamp.

Direct light is linear in the lamps, so a scene lit by lamps of N spectra renders as N
passes, each with only one spectrum's lamps and the materials prefiltered for *that*
spectrum, summed.  In Blender this is, per illuminant ``L`` of the tagged lamps:

* a view layer ``sharprgb <L>`` with a light group ``sharprgb_<L>`` holding the lamps that
  emit ``L`` (``object.lightgroup``), so its light-group pass is their contribution alone;
* every swatched material's Base Color (and a metal's Specular Tint) read from a *View Layer*
  Attribute node ``sharprgb_<material>`` (``sharprgb_<material>_tint``), whose value each
  group's view layer holds as a custom property: the swatch prefiltered for ``L``;
* a metal built as a Physical Conductor (the scene's metal model ``PHYSICAL_CONDUCTOR`` and
  the material's output routed through the add-on's Metallic BSDF) reading its IOR and
  Extinction the same way (``sharprgb_<material>_ior``, ``sharprgb_<material>_extinction``):
  the per-channel n, k fitted to the Fresnel curve prefiltered for ``L``;
* the lamps colored for the scene's dominant illuminant ``D`` (the dominant white, the others
  relative), and each group's materials taken from the palette's light-group values for
  ``D`` (``groups.D`` of each swatch, written by ``sharprgb palette --secondary D``:
  ``(T_D · T_L⁻¹ · rgb) / lamp`` per channel, :mod:`sharprgb.palette.groups`), so that a
  group color times lamp ``L``'s color is the material under ``L`` balanced for ``D`` — every
  group is white-balanced to the same display white, in any working space.  (In Linear
  Sharp RGB von Kries is diagonal and the group values equal the plain ones; palettes without
  them are used as they are, exact there only, and the operator says so.)
* the compositor summing the groups' light-group passes into the output (4.x: the scene's
  node tree and Composite; 5.x: a compositing node group).

Other view layers are switched off for rendering (their names are kept in
``scene["sharprgb_disabled_layers"]``).  Everything is checked before the scene changes.
"""

from __future__ import annotations

import re

from .colors import Converter
from .palette_file import Palette, PaletteSet
from .scene_edits import (
    CONDUCTOR_NODE,
    LIGHT_KEY,
    Edit,
    EditError,
    metal_model,
    plan_lights,
    principled,
    swatch_of,
)

__all__ = ["LAYER_PREFIX", "GROUP_PREFIX", "DISABLED_KEY", "group_name", "layer_name",
           "attribute_name", "plan_light_groups"]

LAYER_PREFIX = "sharprgb "
GROUP_PREFIX = "sharprgb_"
DISABLED_KEY = "sharprgb_disabled_layers"
TREE_NAME = "sharprgb light groups"


def _slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9]+", "_", text).strip("_") or "x"


def group_name(illuminant: str) -> str:
    """The light group of ``illuminant`` (pass names take letters, digits and ``_``).

    Examples
    --------
    >>> group_name("LED-B3")
    'sharprgb_LED_B3'
    """
    return GROUP_PREFIX + _slug(illuminant)


def layer_name(illuminant: str) -> str:
    """The view layer of ``illuminant``'s group."""
    return LAYER_PREFIX + illuminant


def attribute_name(material_name: str, tint: bool = False, part: str = "") -> str:
    """The View Layer attribute a material's Base Color (tint, or conductor ``part``) reads.

    ``part``: ``"ior"`` or ``"extinction"`` of a Physical Conductor.

    Examples
    --------
    >>> attribute_name("Red paint.001"), attribute_name("Gold", tint=True)
    ('sharprgb_Red_paint_001', 'sharprgb_Gold_tint')
    >>> attribute_name("Gold", part="ior")
    'sharprgb_Gold_ior'
    """
    suffix = "_tint" if tint else (f"_{part}" if part else "")
    return GROUP_PREFIX + _slug(material_name) + suffix


def _conductor(material):
    """The add-on's Metallic BSDF node if the material's output renders through it, else None."""
    tree = material.node_tree
    node = tree.nodes.get(CONDUCTOR_NODE)
    if node is None:
        return None
    outputs = [n for n in tree.nodes if n.bl_idname == "ShaderNodeOutputMaterial"]
    output = next((n for n in outputs if n.is_active_output), outputs[0] if outputs else None)
    if output is None or not any(link.from_node == node
                                 for link in output.inputs["Surface"].links):
        return None
    return node


class _Build(Edit):
    """The structural part (view layers, groups, attribute nodes, compositor), written last."""

    def __init__(self, scene, lamps_by_group, materials, values, bpy):
        super().__init__(scene, "", None)
        self.lamps_by_group = lamps_by_group  # {illuminant: [objects]}
        self.materials = materials  # [(material, swatch, metal, conductor node or None)]
        self.values = values  # {illuminant: {attribute: (r, g, b)}}
        self.bpy = bpy

    def apply(self) -> None:
        scene = self.target
        earlier = [n for n in str(scene.get(DISABLED_KEY, "")).split(", ") if n]
        disabled = [layer.name for layer in scene.view_layers
                    if (layer.use or layer.name in earlier)
                    and not layer.name.startswith(LAYER_PREFIX)]
        layers = []
        for illuminant, objects in self.lamps_by_group.items():
            layer = scene.view_layers.get(layer_name(illuminant))
            if layer is None:
                layer = scene.view_layers.new(layer_name(illuminant))
            layer.use = True
            if group_name(illuminant) not in layer.lightgroups:
                layer.lightgroups.add(name=group_name(illuminant))
            for attribute, rgb in self.values[illuminant].items():
                layer[attribute] = tuple(rgb)
            for obj in objects:
                obj.lightgroup = group_name(illuminant)
            layers.append((illuminant, layer))
        for layer in scene.view_layers:
            if layer.name in disabled:
                layer.use = False
        scene[DISABLED_KEY] = ", ".join(disabled)
        for material, _, metal, conductor in self.materials:
            node = principled(material)
            _attribute_input(material, node, "Base Color", attribute_name(material.name))
            if metal:
                _attribute_input(material, node, "Specular Tint",
                                 attribute_name(material.name, tint=True))
            if conductor is not None:
                for socket, part in (("IOR", "ior"), ("Extinction", "extinction")):
                    _attribute_input(material, conductor, socket,
                                     attribute_name(material.name, part=part), "Vector")
        _compositor(self.bpy, scene, layers)


def _attribute_input(material, node, socket: str, name: str, output: str = "Color") -> None:
    """Feed ``socket`` of ``node`` from View Layer attribute ``name`` (its ``output``)."""
    tree = material.node_tree
    attribute = next((n for n in tree.nodes if n.bl_idname == "ShaderNodeAttribute"
                      and n.attribute_name == name), None)
    if attribute is None:
        attribute = tree.nodes.new("ShaderNodeAttribute")
        attribute.attribute_type = "VIEW_LAYER"
        attribute.attribute_name = name
        attribute.label = f"sharprgb: {socket}"
        row = [s.name for s in node.inputs].index(socket)
        attribute.location = (node.location.x - 260, node.location.y - 40 - 30 * row)
    tree.links.new(attribute.outputs[output], node.inputs[socket])


def _compositor(bpy, scene, layers) -> None:
    """Sum the groups' light-group passes into the compositor's output."""
    if hasattr(scene, "compositing_node_group"):  # Blender 5.x: a compositing node group
        tree = bpy.data.node_groups.get(TREE_NAME) or bpy.data.node_groups.new(
            TREE_NAME, "CompositorNodeTree")
        tree.nodes.clear()
        if not any(item.name == "Image" for item in tree.interface.items_tree):
            tree.interface.new_socket("Image", in_out="OUTPUT", socket_type="NodeSocketColor")
        output = tree.nodes.new("NodeGroupOutput")
        scene.compositing_node_group = tree
        adder = ("ShaderNodeMix", "A", "B", "Result")
    else:  # Blender 4.x: the scene's node tree and a Composite node
        scene.use_nodes = True
        tree = scene.node_tree
        tree.nodes.clear()
        output = tree.nodes.new("CompositorNodeComposite")
        adder = ("CompositorNodeMixRGB", 1, 2, "Image")
    total = None
    for index, (illuminant, layer) in enumerate(layers):
        render = tree.nodes.new("CompositorNodeRLayers")
        render.scene = scene
        render.layer = layer.name
        render.location = (0, -300 * index)
        socket = render.outputs.get(f"Combined_{group_name(illuminant)}")
        if socket is None:
            raise EditError(f'view layer "{layer.name}" has no light-group pass '
                            f'"Combined_{group_name(illuminant)}" (Cycles only): set the '
                            "render engine to Cycles")
        if total is None:
            total = socket
            continue
        mix = tree.nodes.new(adder[0])
        if adder[0] == "ShaderNodeMix":
            mix.data_type = "RGBA"
        mix.blend_type = "ADD"
        mix.location = (300, -300 * index)
        factor = mix.inputs[0]
        factor.default_value = 1.0
        tree.links.new(total, mix.inputs[adder[1]])
        tree.links.new(socket, mix.inputs[adder[2]])
        total = mix.outputs[adder[3]]
    tree.links.new(total, output.inputs[0])


def plan_light_groups(bpy, scene, palettes: PaletteSet, dominant: Palette,
                      converter_for) -> tuple[list[Edit], str]:
    """Check everything and plan the light groups; nothing is changed here.

    Parameters
    ----------
    bpy
        The ``bpy`` module (passed in so this module imports without Blender).
    scene
        The scene to set up (its render engine must be Cycles: light groups are Cycles').
    palettes
        Every loaded palette; one per illuminant of the tagged lamps is needed.
    dominant
        The palette of the scene's dominant illuminant (lamp colors).
    converter_for
        ``palette -> Converter`` into the file's working space.

    Returns
    -------
    (edits, message)
    """
    if scene.render.engine != "CYCLES":
        raise EditError("light groups are a Cycles feature: set Render Engine to Cycles")
    lamps_by_group: dict[str, list] = {}
    for obj in scene.objects:
        if obj.type == "LIGHT" and obj.data.get(LIGHT_KEY):
            lamps_by_group.setdefault(str(obj.data[LIGHT_KEY]), []).append(obj)
    if not lamps_by_group:
        raise EditError(f'no lamp has a "{LIGHT_KEY}" property: give each lamp its spectrum '
                        "(Light properties → sharprgb)")
    group_palettes: dict[str, Palette] = {}
    for illuminant in lamps_by_group:
        if illuminant not in palettes.palettes:
            raise EditError(f"lamps emit {illuminant}, but no palette prefiltered for it is "
                            f"loaded: load the palette of the batch made with --illuminant "
                            f"{illuminant}")
        group_palettes[illuminant] = palettes.palette(illuminant)
    physical = metal_model(scene) == "PHYSICAL_CONDUCTOR"
    materials = []
    for material in bpy.data.materials:
        swatch = swatch_of(material, dominant)
        if not swatch:
            continue
        if principled(material) is None:
            raise EditError(f'material "{material.name}" has no Principled BSDF node')
        metal = swatch in dominant.swatches and dominant.swatches[swatch]["kind"] == "metal"
        # Only a metal that apply_palette built as a conductor (the output through it) is
        # switched as one; a fallback to F82 stays F82 under the groups too.
        conductor = _conductor(material) if physical and metal else None
        materials.append((material, swatch, metal, conductor))
    if not materials:
        raise EditError("no material shows a swatch: apply the palette first")
    values: dict[str, dict[str, tuple]] = {}
    approximate: set[str] = set()  # palettes without group values for this dominant
    for illuminant, palette in group_palettes.items():
        converter: Converter = converter_for(palette)
        values[illuminant] = {}
        for material, swatch, metal, conductor in materials:
            if swatch not in palette.swatches:
                raise EditError(f'the palette for {illuminant} ({palette.where}) has no '
                                f'swatch "{swatch}" (material "{material.name}")')
            entry = palette.swatches[swatch]
            if illuminant != dominant.illuminant:
                if dominant.illuminant in entry["groups"]:
                    entry = {**entry, **entry["groups"][dominant.illuminant]}
                else:
                    approximate.add(palette.where)
            values[illuminant][attribute_name(material.name)] = converter.color(entry["rgb"])
            if metal:
                values[illuminant][attribute_name(material.name, tint=True)] = (
                    converter.f82_tint(entry["rgb"], entry["f82_tint"]))
            if conductor is not None:
                fit = entry.get("conductor")
                if fit is None or not converter.same_space:
                    why = ("has no ior/extinction fit for it" if fit is None else
                           "is not in the working space (n and k do not convert)")
                    raise EditError(
                        f'material "{material.name}" is a Physical Conductor, but the palette '
                        f"for {illuminant} ({palette.where}) {why}: load palettes with fits "
                        "in the working space, or apply the palette with metal model F82")
                values[illuminant][attribute_name(material.name, part="ior")] = fit["ior"]
                values[illuminant][attribute_name(material.name, part="extinction")] = (
                    fit["extinction"])
    lamp_edits, _ = plan_lights(bpy.data.lights, dominant, converter_for(dominant))
    edits = [*lamp_edits, _Build(scene, lamps_by_group, materials, values, bpy)]
    groups = ", ".join(f"{name} ({len(objs)} lamps)" for name, objs in lamps_by_group.items())
    conductors = sum(conductor is not None for *_, conductor in materials)
    switched = f" ({conductors} Physical Conductors)" if conductors else ""
    caveat = ""
    if approximate:
        caveat = (f"; {', '.join(sorted(approximate))} carry no light-group colors for "
                  f"{dominant.illuminant} (palettes of an older sharprgb): exact in Linear "
                  "Sharp RGB only — remake them with sharprgb palette --secondary")
    return edits, (f"light groups for {groups}; {len(materials)} materials{switched}; lamps "
                   f"set for dominant {dominant.illuminant}{caveat}")
