"""MaterialX palettes: one ``surfacematerial`` per swatch, colors tagged with a colorspace.

Shading models: ``open_pbr_surface`` (default) and ``standard_surface``.  Diffuse materials get
``base_color`` (and ``base = 1`` for Standard Surface, whose default 0.8 would darken the
prefiltered albedo); metals get ``base_color`` = F0, metalness 1 and their edge tint as
``specular_color`` (OpenPBR: the F82 tint; Standard Surface: Gulbrandsen's edge color, see
:mod:`sharprgb.palette.metal_tints`).

Color spaces: a palette in a space MaterialX names (``lin_rec709``, ``acescg``,
``lin_displayp3``, checked against the color-management nodes of the installed MaterialX
libraries) is written as it is and tagged with that name.  Any other space (Sharp RGB, Rec.2020
in MaterialX 1.39, ACES2065-1, the XYZ method) is recomputed in ``fallback_space`` (ACEScg by
default) -- the same prefiltered colors expressed there -- and the config's own space name is
recorded in the document's ``sharprgb_rendering_space`` attribute and a comment.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import MaterialX as mx
import numpy as np

from sharprgb.errors import SharpRGBError
from sharprgb.io_utils import atomic_path
from sharprgb.palette.compute import Palette
from sharprgb.palette.names import identifiers
from sharprgb.spaces import COLOR_SPACES, get_space

__all__ = [
    "SHADERS",
    "materialx_standard_colorspaces",
    "materialx_space",
    "build_document",
    "write_materialx",
]

#: Shading models a palette can be written for.
SHADERS = ("open_pbr_surface", "standard_surface")


@lru_cache(maxsize=1)
def _standard_library() -> mx.Document:
    library = mx.createDocument()
    mx.loadLibraries(mx.getDefaultDataLibraryFolders(), mx.getDefaultDataSearchPath(), library)
    return library


@lru_cache(maxsize=1)
def materialx_standard_colorspaces() -> frozenset[str]:
    """Colorspace names the installed MaterialX libraries can convert (``ND_<name>_to_...``)."""
    names = {"lin_rec709"}
    suffix = "_to_lin_rec709_color3"
    for nodedef in _standard_library().getNodeDefs():
        name = nodedef.getName()
        if name.startswith("ND_") and name.endswith(suffix):
            names.add(name[len("ND_") : -len(suffix)])
    return frozenset(names)


def materialx_space(space_key: str, fallback_space: str = "acescg") -> str:
    """Key of the space a palette in ``space_key`` is written in for MaterialX.

    Examples
    --------
    >>> materialx_space("srgb"), materialx_space("sharp"), materialx_space("xyz", "lin_rec709")
    ('srgb', 'acescg', 'srgb')
    """
    name = get_space(space_key).materialx_name  # get_space: fit:FIT.json too
    if space_key != "xyz" and name in materialx_standard_colorspaces():
        return space_key
    by_materialx_name = {s.materialx_name: k for k, s in COLOR_SPACES.items() if s.materialx_name}
    fallback_space = by_materialx_name.get(fallback_space, fallback_space)
    fallback = COLOR_SPACES.get(fallback_space)
    if fallback is None or fallback.materialx_name not in materialx_standard_colorspaces():
        usable = sorted(
            k
            for k, s in COLOR_SPACES.items()
            if s.materialx_name in materialx_standard_colorspaces()
        )
        raise SharpRGBError(
            f'"{fallback_space}" has no MaterialX colorspace name; use one of {", ".join(usable)}'
        )
    return fallback_space


def _color(value: np.ndarray) -> str:
    # MaterialX's own formatting keeps 6 digits; 9 round-trip a float32 exactly.
    return ", ".join(f"{float(v):.9g}" for v in value)


def _add_input(node, name: str, kind: str, value, colorspace: str | None = None):
    element = node.addInput(name, kind)
    element.setValueString(value if isinstance(value, str) else f"{float(value):.9g}")
    if colorspace:
        element.setColorSpace(colorspace)
    return element


def build_document(
    palette: Palette, shader: str = "open_pbr_surface", fallback_space: str = "acescg"
) -> mx.Document:
    """The MaterialX document of ``palette`` (validated; raises if MaterialX rejects it).

    Examples
    --------
    >>> from sharprgb.palette.materials import gather_materials
    >>> from sharprgb.palette.compute import compute_palette
    >>> doc = build_document(compute_palette(gather_materials(["gold"]), "A", "acescg"))
    >>> doc.getColorSpace(), [m.getName() for m in doc.getMaterialNodes()]
    ('acescg', ['M_gold'])
    """
    if shader not in SHADERS:
        raise SharpRGBError(f'unknown MaterialX shader "{shader}"; use one of {", ".join(SHADERS)}')
    written = palette
    target_key = materialx_space(palette.space.key, fallback_space)
    if target_key != palette.space.key:
        written = palette.recompute(target_key)
    colorspace = COLOR_SPACES[target_key].materialx_name
    doc = mx.createDocument()
    doc.setColorSpace(colorspace)
    doc.setAttribute("sharprgb_rendering_space", palette.space.ocio_name)
    doc.setAttribute("sharprgb_illuminant", palette.illuminant.name)
    note = (
        f" sharprgb palette: {len(palette.names)} materials prefiltered for illuminant "
        f"{palette.illuminant.name}, display white {palette.display_white}, CAT {palette.cat}, "
        f'{palette.observer}; rendering space "{palette.space.ocio_name}"'
    )
    if written is not palette:
        note += (
            f', written in MaterialX colorspace {colorspace} ("{written.space.ocio_name}")'
            " because MaterialX has no name for the rendering space"
        )
    comment = doc.addChildOfCategory("comment")
    comment.setDocString(note + " ")
    ids = identifiers(palette.names)
    for i, material in enumerate(palette.materials.materials):
        node = doc.addNode(shader, f"SR_{ids[i]}", "surfaceshader")
        base = written.rgb[i]
        metal = material.kind == "metal"
        if shader == "open_pbr_surface":
            _add_input(node, "base_color", "color3", _color(base), colorspace)
            if metal:
                _add_input(node, "base_metalness", "float", 1.0)
                _add_input(
                    node, "specular_color", "color3", _color(written.f82_tint[i]), colorspace
                )
        else:
            _add_input(node, "base", "float", 1.0)
            _add_input(node, "base_color", "color3", _color(base), colorspace)
            if metal:
                _add_input(node, "metalness", "float", 1.0)
                _add_input(
                    node, "specular_color", "color3", _color(written.edge_color[i]), colorspace
                )
        material_node = doc.addMaterialNode(f"M_{ids[i]}", node)
        material_node.setDocString(palette.description(i, written.gamut[i]))
    for light, light_id in zip(
        palette.lights, identifiers(l.name for l in palette.lights), strict=True
    ):
        light_rgb = written.lights[[l.name for l in written.lights].index(light.name)].rgb
        node = doc.addNode("directional_light", f"L_{light_id}", "lightshader")
        _add_input(node, "color", "color3", _color(light_rgb), colorspace)
        node.setDocString(f"{light.role} light {light.name}, relative to the dominant one")
    doc.setDataLibrary(_standard_library())
    valid, message = doc.validate()
    doc.setDataLibrary(None)
    if not valid:  # a bug, not a user error: MaterialX must accept what we write
        raise RuntimeError(f"MaterialX rejected the palette document: {message}")
    return doc


def write_materialx(
    palette: Palette,
    path: str | Path,
    shader: str = "open_pbr_surface",
    fallback_space: str = "acescg",
) -> Path:
    """Write ``palette`` as a ``.mtlx`` document to ``path`` atomically; return the path."""
    doc = build_document(palette, shader, fallback_space)
    with atomic_path(path, suffix=".mtlx") as temp:
        mx.writeToXmlFile(doc, str(temp))
    return Path(path)
