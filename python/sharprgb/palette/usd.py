"""USD palettes (``.usda``): one UsdPreviewSurface material per swatch, in the rendering space.

Values are written in the palette's own rendering space and tagged with ``UsdColorSpaceAPI``
on the root prim: USD's standard names (``lin_rec709_scene``, ``lin_ap1_scene``,
``lin_rec2020_scene``, ``lin_p3d65_scene``, ``lin_ap0_scene``) where they exist, and for Sharp
RGB a ``ColorSpaceDefinitionAPI`` with its primaries and white under the config's own name
("Linear Sharp RGB"), so nothing is converted.  The XYZ method's colors (XYZ divided by the
scene white) are no color space's values; they are written as the same palette recomputed in
ACEScg.  Metals use the metallic workflow (``metallic = 1``, ``diffuseColor`` = F0).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from sharprgb import __version__, interrupts

with interrupts.deferred():  # usd-core's module loader would print and swallow a Ctrl-C
    from pxr import Gf, Sdf, Usd, UsdGeom, UsdLux, UsdShade
from sharprgb.io_utils import atomic_path
from sharprgb.palette.compute import Palette
from sharprgb.palette.names import identifiers

__all__ = ["USD_COLOR_SPACES", "usd_color_space", "build_stage", "write_usd"]

#: Rendering-space key → USD's standard color space name (pxr Gf.ColorSpaceNames).
USD_COLOR_SPACES: dict[str, str] = {
    "srgb": str(Gf.ColorSpaceNames.LinearRec709),
    "acescg": str(Gf.ColorSpaceNames.LinearAP1),
    "rec2020": str(Gf.ColorSpaceNames.LinearRec2020),
    "p3-d65": str(Gf.ColorSpaceNames.LinearP3D65),
    "aces2065-1": str(Gf.ColorSpaceNames.LinearAP0),
}

#: The space the XYZ method's palettes are written in.
XYZ_FALLBACK = "acescg"


def usd_color_space(space_key: str) -> tuple[str, str]:
    """``(key of the space written, color space name)`` for a palette in ``space_key``.

    Examples
    --------
    >>> usd_color_space("acescg"), usd_color_space("sharp")
    (('acescg', 'lin_ap1_scene'), ('sharp', 'Linear Sharp RGB'))
    """
    from sharprgb.spaces import get_space

    if space_key == "xyz":
        return XYZ_FALLBACK, USD_COLOR_SPACES[XYZ_FALLBACK]
    if space_key in USD_COLOR_SPACES:
        return space_key, USD_COLOR_SPACES[space_key]
    return space_key, get_space(space_key).ocio_name  # fit:FIT.json too


def _vec3(values: np.ndarray) -> Gf.Vec3f:
    return Gf.Vec3f(*(float(v) for v in values))


def build_stage(palette: Palette, stage: Usd.Stage) -> Usd.Stage:
    """Author ``palette`` into ``stage`` under ``/Palette``; return the stage."""
    written_key, color_space = usd_color_space(palette.space.key)
    written = palette if written_key == palette.space.key else palette.recompute(written_key)
    space = written.space
    root = UsdGeom.Scope.Define(stage, "/Palette").GetPrim()
    stage.SetDefaultPrim(root)
    # A palette holds no geometry, but validators (usdchecker) and hosts want the stage's units
    # and up axis said: USD's own fallbacks (centimetres, Y up), so nothing changes for a host.
    UsdGeom.SetStageMetersPerUnit(stage, UsdGeom.LinearUnits.centimeters)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.y)
    if written_key not in USD_COLOR_SPACES:
        definition = Usd.ColorSpaceDefinitionAPI.Apply(root, identifiers([space.ocio_name])[0])
        primaries = space.primaries
        definition.CreateColorSpaceAttrsWithChroma(
            Gf.Vec2f(*primaries[0]),
            Gf.Vec2f(*primaries[1]),
            Gf.Vec2f(*primaries[2]),
            Gf.Vec2f(*space.white_xy),
            1.0,
            0.0,
        )
        definition.CreateNameAttr(color_space)
    Usd.ColorSpaceAPI.Apply(root).CreateColorSpaceNameAttr().Set(color_space)
    note = (
        f"sharprgb {__version__} palette: prefiltered for illuminant {palette.illuminant.name}, "
        f"display white {palette.display_white}, CAT {palette.cat}, {palette.observer}; "
        f'rendering space "{palette.space.ocio_name}"'
    )
    if written is not palette:
        note += f'; written as "{space.ocio_name}" ({color_space})'
    stage.GetRootLayer().documentation = note
    root.SetCustomDataByKey("sharprgb:renderingSpace", palette.space.ocio_name)
    root.SetCustomDataByKey("sharprgb:illuminant", palette.illuminant.name)
    looks = UsdGeom.Scope.Define(stage, "/Palette/Looks")
    ids = identifiers(palette.names)
    for i, material in enumerate(palette.materials.materials):
        path = looks.GetPath().AppendChild(ids[i])
        usd_material = UsdShade.Material.Define(stage, path)
        prim = usd_material.GetPrim()
        prim.SetDisplayName(material.name)
        prim.SetDocumentation(palette.description(i, written.gamut[i]))
        prim.SetCustomDataByKey("sharprgb:name", material.name)
        shader = UsdShade.Shader.Define(stage, path.AppendChild("PreviewSurface"))
        shader.CreateIdAttr("UsdPreviewSurface")
        shader.CreateInput("diffuseColor", Sdf.ValueTypeNames.Color3f).Set(_vec3(written.rgb[i]))
        if material.kind == "metal":
            shader.CreateInput("metallic", Sdf.ValueTypeNames.Float).Set(1.0)
            shader.CreateInput("useSpecularWorkflow", Sdf.ValueTypeNames.Int).Set(0)
        surface = shader.CreateOutput("surface", Sdf.ValueTypeNames.Token)
        usd_material.CreateSurfaceOutput().ConnectToSource(surface)
    if palette.lights:
        UsdGeom.Scope.Define(stage, "/Palette/Lights")
        for light, light_id in zip(
            written.lights, identifiers(lt.name for lt in written.lights), strict=True
        ):
            usd_light = UsdLux.DistantLight.Define(stage, f"/Palette/Lights/{light_id}")
            usd_light.CreateColorAttr(_vec3(light.rgb))
            usd_light.CreateIntensityAttr(1.0)
            usd_light.GetPrim().SetDocumentation(
                f"{light.role} light {light.name}, relative to the dominant one"
            )
    return stage


def write_usd(palette: Palette, path: str | Path) -> Path:
    """Write ``palette`` as a ``.usda`` layer to ``path`` atomically; return the path.

    Examples
    --------
    >>> import tempfile, pathlib
    >>> from pxr import Usd
    >>> from sharprgb.palette.materials import gather_materials
    >>> from sharprgb.palette.compute import compute_palette
    >>> target = pathlib.Path(tempfile.mkdtemp()) / "gold.usda"
    >>> _ = write_usd(compute_palette(gather_materials(["gold"]), "A"), target)
    >>> stage = Usd.Stage.Open(str(target))
    >>> stage.GetPrimAtPath("/Palette/Looks/gold").IsValid()
    True
    """
    with atomic_path(path, suffix=".usda") as temp, interrupts.deferred():
        stage = Usd.Stage.CreateNew(str(temp))  # loads plugins: a Ctrl-C waits for the end
        build_stage(palette, stage)
        stage.GetRootLayer().Save()
    return Path(path)
