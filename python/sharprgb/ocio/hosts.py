"""Which config for which host: one table per build, read by the one generator.

:data:`GENERIC` is the ACES-style config every OCIO host reads (names as OCIO's built-in
CG config); :data:`BLENDER` carries Blender's own names, displays and views.  Each build is
written at several profiles: the first is the main file, the others are twins for older or
newer OCIO libraries (``config-v2.0.ocio``, ``config-v2.4.ocio``).
"""

from __future__ import annotations

from dataclasses import dataclass

from sharprgb.ocio import definitions as d
from sharprgb.ocio import definitions_blender as b

__all__ = ["Host", "GENERIC", "BLENDER", "HOSTS", "PROFILES", "profile_label"]

#: Profiles the generator writes (``ocio_profile_version``).
PROFILES: tuple[tuple[int, int], ...] = ((2, 0), (2, 1), (2, 4), (2, 5))


def profile_label(profile: tuple[int, int]) -> str:
    """``"2.1"`` for (2, 1)."""
    return f"{profile[0]}.{profile[1]}"


@dataclass(frozen=True)
class Host:
    """A build of the config: its tables, the profiles it is written at, the hosts it serves.

    Attributes
    ----------
    key
        ``--host`` value.
    profiles
        Profiles written by default; the first is the main ``config.ocio``.
    hosts
        Per profile, the hosts (with the OCIO they link) that load it: stated in the
        config's description.
    folder
        Folder under the generic config's folder the build goes to (``""``: beside it).
    """

    key: str
    profiles: tuple[tuple[int, int], ...]
    hosts: dict[tuple[int, int], str]
    scene_spaces: tuple[d.SceneSpace, ...]
    displays: tuple[d.DisplayDevice, ...]
    view_transforms: tuple[d.ViewTransformDefinition, ...]
    roles: dict[str, str]
    file_rules: tuple[d.FileRule, ...]
    texture_inputs: tuple[d.TextureInput, ...]
    srgb_texture: str
    raw: str
    display_reference: str
    default_view: str
    output_spaces: bool
    gamut_compression_look: str
    folder: str = ""
    #: Views baked into named color spaces: (name, display, view transform).
    view_outputs: tuple[tuple[str, str, str], ...] = ()
    #: Whether the build carries Blender's LUT views (AgX, Khronos PBR Neutral, False
    #: Color) and AgX's looks; their LUT files go beside the config.
    lut_views: bool = False


GENERIC = Host(
    key="generic",
    profiles=((2, 1), (2, 0), (2, 4), (2, 5)),
    hosts={
        (2, 0): "OCIO 2.0 hosts (VFX Reference Platform CY2021: Maya 2022, Nuke 13, "
                "Houdini 19)",
        (2, 1): "OCIO 2.1+ hosts (VFX Reference Platform CY2022 on: Maya, Nuke, Houdini, "
                "Katana, Blender 3.x-5.x, Resolve)",
        (2, 4): "OCIO 2.4+ hosts (VFX Reference Platform CY2025: Blender 4.5/5.x, "
                "Houdini 21, Nuke 16, Resolve 20); adds the ACES 2.0 output transforms",
        (2, 5): "OCIO 2.5+ hosts; adds interop IDs",
    },
    scene_spaces=d.SCENE_SPACES,
    displays=(*d.DISPLAYS, *d.HDR_DISPLAYS),
    view_transforms=d.VIEW_TRANSFORMS,
    roles=d.ROLES,
    file_rules=d.FILE_RULES,
    texture_inputs=d.TEXTURE_INPUTS,
    srgb_texture=d.SRGB_TEXTURE,
    raw=d.RAW,
    display_reference=d.DISPLAY_XYZ,
    default_view="Un-tone-mapped",
    output_spaces=True,
    gamut_compression_look=d.GAMUT_COMPRESSION_LOOK[0],
)

BLENDER = Host(
    key="blender",
    profiles=((2, 1), (2, 4)),
    hosts={
        (2, 1): "Blender 3.4-5.x (OCIO 2.1-2.4): Blender's color space, display and view "
                "names",
        (2, 4): "Blender 4.5/5.x (OCIO 2.4+): Blender's names plus the ACES 2.0 views",
        (2, 5): "Blender builds linking OCIO 2.5+: adds interop IDs",
    },
    scene_spaces=b.SCENE_SPACES,
    displays=b.DISPLAYS,
    view_transforms=b.VIEW_TRANSFORMS,
    roles=b.ROLES,
    file_rules=b.FILE_RULES,
    texture_inputs=b.TEXTURE_INPUTS,
    srgb_texture=b.SRGB,
    raw=b.NON_COLOR,
    display_reference=b.DISPLAY_XYZ,
    default_view="Standard",
    output_spaces=False,
    gamut_compression_look="ACES 1.3 - Reference Gamut Compression",
    folder="blender",
    view_outputs=b.VIEW_OUTPUTS,
    lut_views=True,
)

#: Builds by ``--host``.
HOSTS: dict[str, Host] = {host.key: host for host in (GENERIC, BLENDER)}
