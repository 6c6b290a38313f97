"""Displays, views and the color spaces that bake a view, for one build and profile.

:func:`add_displays_and_views` adds the display reference, every display's color space, the
view transforms its views use and the views in menu order; :func:`add_output_spaces` and
:func:`add_view_outputs` the scene-referred spaces that bake a view into a file.  What a
profile cannot carry (HLG below 2.1, ACES 2.0 below 2.4) is left out.
"""

from __future__ import annotations

import PyOpenColorIO as ocio

from sharprgb.ocio import definitions as d
from sharprgb.ocio.blender_views import view_transform
from sharprgb.ocio.config_blender import (
    add_lut_view_transforms,
    lut_view_transform_name,
    lut_views,
)
from sharprgb.ocio.descriptions import stated_numbers
from sharprgb.ocio.files import slug
from sharprgb.ocio.hosts import Host
from sharprgb.ocio.transforms import (
    display_transform,
    group,
    set_interop_id,
    view_transform_from_scene,
)

__all__ = [
    "DISPLAY_INTEROP_IDS",
    "INTEROP_PROFILE",
    "displays_of",
    "views_of",
    "output_color_space_name",
    "add_displays_and_views",
    "add_output_spaces",
    "add_view_outputs",
]

#: ColorInterop display IDs by (display space key, curve or builtin).
DISPLAY_INTEROP_IDS: dict[tuple[str, str], str] = {
    ("srgb", "srgb"): "srgb_rec709_display",
    ("p3-d65", "srgb"): "srgb_p3d65_display",
    ("srgb", "gamma2.2"): "g22_rec709_display",
    ("srgb", "gamma2.4"): "g24_rec709_display",
    ("rec2020", "gamma2.4"): "g24_rec2020_display",
    ("rec2020", "DISPLAY - CIE-XYZ-D65_to_REC.2100-PQ"): "pq_rec2020_display",
    ("rec2020", "DISPLAY - CIE-XYZ-D65_to_REC.2100-HLG-1000nit"): "hlg_rec2020_display",
    ("p3-d65", "DISPLAY - CIE-XYZ-D65_to_ST2084-P3-D65"): "pq_p3d65_display",
}
#: First profile that carries interop IDs.
INTEROP_PROFILE = (2, 5)


def output_color_space_name(display: str, view: str) -> str:
    """Name of the color space that bakes ``view`` on ``display`` into a file."""
    return f"{display} ({view})"


def displays_of(host: Host, profile: tuple[int, int]) -> list[d.DisplayDevice]:
    """The displays of ``host`` a config of ``profile`` carries."""
    return [display for display in host.displays if display.min_profile <= profile]


def views_of(host: Host, display: d.DisplayDevice,
             profile: tuple[int, int]) -> list[tuple[str, str]]:
    """(view, view transform) pairs of ``display`` at ``profile``, Raw not included."""
    minimum = {view.name: view.min_profile for view in host.view_transforms}
    pairs = [(v, v) if isinstance(v, str) else v for v in display.views]
    return [(view, transform) for view, transform in pairs if minimum[transform] <= profile]


def add_displays_and_views(config: ocio.Config, host: Host, profile: tuple[int, int]) -> None:
    """The display reference, the displays, their view transforms and views, in menu order."""
    config.addColorSpace(
        ocio.ColorSpace(
            ocio.REFERENCE_SPACE_DISPLAY, name=host.display_reference,
            aliases=[a for a in d.DISPLAY_REFERENCE.aliases if a != host.display_reference],
            encoding="display-linear", description=d.DISPLAY_REFERENCE.description,
            bitDepth=ocio.BIT_DEPTH_F32,
        )
    )
    displays = displays_of(host, profile)
    for display in displays:
        space = ocio.ColorSpace(
            ocio.REFERENCE_SPACE_DISPLAY, name=display.name, aliases=list(display.aliases),
            family="Display", encoding=display.encoding,
            description=stated_numbers(display.description, None, display.round_trip),
            bitDepth=ocio.BIT_DEPTH_F32, categories=["file-io"],
            fromReference=display_transform(display),
        )
        interop = DISPLAY_INTEROP_IDS.get((display.space, display.builtin or display.curve))
        if profile >= INTEROP_PROFILE and interop:
            set_interop_id(space, interop)
        config.addColorSpace(space)
    used = {transform for display in displays for _, transform in views_of(host, display, profile)}
    shared = {v for display in displays for v in display.views if isinstance(v, str)}
    for view in host.view_transforms:
        if view.name not in used:
            continue
        config.addViewTransform(
            ocio.ViewTransform(
                ocio.REFERENCE_SPACE_SCENE, name=view.name, description=view.description,
                family=view.family, fromReference=view_transform_from_scene(view),
            )
        )
        if view.name in shared:
            config.addSharedView(
                view.name, view.name, ocio.OCIO_VIEW_USE_DISPLAY_NAME, "", view.rule or "",
                view.description,
            )
    lut = lut_views(profile, [display.name for display in displays]) if host.lut_views else []
    add_lut_view_transforms(config, lut)
    config.setDefaultViewTransformName(host.default_view)
    rules = {view.name: view.rule or "" for view in host.view_transforms}
    active: list[str] = []  # every display's views in its own order, merged
    for display in displays:
        previous = None
        for view, transform in views_of(host, display, profile):
            if view == transform and view in shared:
                config.addDisplaySharedView(display.name, view)
            else:
                config.addDisplayView(display.name, view, transform, display.name, "",
                                      rules[transform], "")
            previous = _merge(active, view, previous)
        for view in (v for v in lut if v.display == display.name):
            config.addDisplayView(display.name, view.name, lut_view_transform_name(view),
                                  display.name, "", "", "")
            previous = _merge(active, view.name, previous)
        config.addDisplayView(display.name, "Raw", host.raw)
    # Hosts take their default display and view from these orders.
    config.setActiveDisplays(", ".join(display.name for display in displays))
    config.setActiveViews(", ".join([*active, "Raw"]))


def _merge(order: list[str], view: str, previous: str | None) -> str:
    """Put ``view`` into ``order`` right after ``previous`` (first if None) unless present.

    ``active_views`` orders every display's menu, so a view new to a later display must land
    after the view it follows there.
    """
    if view not in order:
        order.insert(order.index(previous) + 1 if previous is not None else 0, view)
    return view


def add_output_spaces(config: ocio.Config, host: Host, profile: tuple[int, int]) -> None:
    """Per display and view that asks for it, ``"<display> (<view>)"``: the view baked."""
    views = {view.name: view for view in host.view_transforms}
    for display in displays_of(host, profile):
        names = [v for v, _ in views_of(host, display, profile)]
        for view_name in (v for v in names if views[v].output_spaces):
            name = output_color_space_name(display.name, view_name)
            config.addColorSpace(
                ocio.ColorSpace(
                    ocio.REFERENCE_SPACE_SCENE, name=name,
                    aliases=[slug(f"{display.aliases[0]} {view_name}")],
                    family="Output", encoding="sdr-video",
                    description=f"The {view_name} view on {display.name}, baked into a file.",
                    bitDepth=ocio.BIT_DEPTH_F32, categories=["file-io"],
                    fromReference=group(
                        view_transform_from_scene(views[view_name]),
                        display_transform(display), name=name,
                    ),
                )
            )


def add_view_outputs(config: ocio.Config, host: Host, profile: tuple[int, int]) -> None:
    """The host's named baked views (Blender's ``ACES 1.3 sRGB``...), scene-referred."""
    views = {view.name: view for view in host.view_transforms}
    displays = {display.name: display for display in host.displays}
    lut = {lut_view_transform_name(view): view
           for view in (lut_views(profile, list(displays)) if host.lut_views else [])}
    for name, display_name, view_name in host.view_outputs:
        if view_name in lut:
            transform = view_transform(lut[view_name])
        elif view_name in views and views[view_name].min_profile <= profile:
            transform = view_transform_from_scene(views[view_name])
        else:
            continue
        config.addColorSpace(
            ocio.ColorSpace(
                ocio.REFERENCE_SPACE_SCENE, name=name, family="Output", encoding="sdr-video",
                description=f"The {view_name} view on {display_name}, baked into a file.",
                bitDepth=ocio.BIT_DEPTH_F32, categories=["file-io"],
                fromReference=group(transform, display_transform(displays[display_name]),
                                    name=name),
            )
        )
