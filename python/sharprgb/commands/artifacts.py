"""``sharprgb artifacts``: regenerate everything committed that a command makes."""

from __future__ import annotations

import argparse
import importlib
from pathlib import Path

PARTS = (
    "ocio",
    "luts",
    "lut-figures",
    "view-figures",
    "palette-figures",
    "texture-figures",
    "texture-luts",
    "validation-figures",
    "validation-gi",
    "validation-gi-focus",
    "validation-gi-final",
    "cycles-figures",
    "cycles-light-groups",
    "specular-study",
    "basis-figures",
    "basis-other-scenes",
)

#: The parts written by one ``write_…(docs)`` function each (module, function), in PARTS'
#: order; imported only when asked for (they pull in Mitsuba, bpy or matplotlib).
DOC_WRITERS = {
    "validation-figures": ("sharprgb.render.doc_figures", "write_validation_doc_figures"),
    "validation-gi": ("sharprgb.render.doc_gi", "write_gi_doc"),
    "validation-gi-focus": ("sharprgb.render.doc_gi_focus", "write_focus_doc"),
    "validation-gi-final": ("sharprgb.render.doc_gi_final", "write_final_doc"),
    "cycles-figures": ("sharprgb.render.cycles.doc_figures", "write_cycles_doc"),
    "cycles-light-groups": ("sharprgb.render.cycles.groups_study", "write_groups_doc"),
    "specular-study": ("sharprgb.render.specular_study", "write_specular_doc"),
    "basis-figures": ("sharprgb.basis.doc_figures", "write_basis_doc"),
    "basis-other-scenes": ("sharprgb.basis.other_scenes", "write_other_scenes_doc"),
}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``artifacts`` sub-command."""
    parser = subparsers.add_parser(
        "artifacts",
        help="regenerate the committed configs, LUTs and docs pictures",
        description=(
            "Regenerate every committed artifact in order: ocio/ (sharprgb ocio build), luts/ "
            "(sharprgb luts build), docs/images/luts/, docs/images/hosts/, docs/images/palettes/, "
            "docs/images/textures/, luts/textures/ (the Jakob 2019 texture CLFs, 1-4 "
            "minutes), docs/images/validation/ with the results table of "
            "docs/validation.md, docs/images/validation-gi/ (the path-traced table, a "
            "few minutes), docs/images/validation-gi-focus/ (the focused high-spp GI study, "
            "about six minutes), docs/images/validation-gi-final/ (the final-quality GI table, "
            "128² at the noise-floor target: about an hour on 2 cores), docs/images/blender/ "
            "(Cycles renders, about two minutes), "
            "docs/images/blender/light-groups/ (the add-on's Set Up Light Groups compositor "
            "against the spectral reference, bpy 5.0.1 and 4.2.23, about two minutes), "
            "docs/images/specular/ with the colored-specular table of docs/validation.md "
            "(gold before and after in pyrender, Mitsuba and Cycles, a few minutes), "
            "docs/images/spaces/ with the tables of docs/spaces.md, and "
            "docs/images/spaces/other-scenes/ (the ward2002 fit on other scenes, pyrender and "
            "Mitsuba, about eight minutes). "
            "Tests fail when the committed ones are stale."
        ),
    )
    parser.add_argument("--root", default=".", help="repository root (default: .)")
    parser.add_argument("--only", choices=PARTS, action="append", help="regenerate only these")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Regenerate the chosen parts."""
    from sharprgb.cli import main

    root = Path(args.root)
    parts = args.only or PARTS
    if "ocio" in parts:
        for host, output in (("generic", root / "ocio" / "config.ocio"),
                             ("blender", root / "ocio" / "blender" / "config.ocio")):
            status = main(["ocio", "build", "--host", host, "--output", str(output)])
            if status:
                return status
    if "luts" in parts:
        status = main(["luts", "build", "--output", str(root / "luts")])
        if status:
            return status
    if "lut-figures" in parts:
        from sharprgb.ocio.lut_figures import DOC_FIGURE, write_lut_figure

        print(write_lut_figure(root / "docs" / DOC_FIGURE, root / "luts"))
    if "view-figures" in parts:
        from sharprgb.ocio.view_figures import DOC_FIGURE as VIEW_FIGURE
        from sharprgb.ocio.view_figures import write_view_figure

        print(write_view_figure(root / "docs" / VIEW_FIGURE, root / "ocio"))
    if "palette-figures" in parts:
        from sharprgb.palette.figures import write_doc_figures

        for path in write_doc_figures(root / "docs" / "images" / "palettes"):
            print(path)
    if "texture-figures" in parts:
        from sharprgb.texture.figures import DOC_FIGURE as TEXTURE_FIGURE
        from sharprgb.texture.figures import write_texture_figure

        print(write_texture_figure(root / "docs" / TEXTURE_FIGURE))
    if "texture-luts" in parts:
        status = main(["texture", "luts", "--output", str(root / "luts" / "textures")])
        if status:
            return status
    for part, (module, function) in DOC_WRITERS.items():
        if part in parts:
            for path in getattr(importlib.import_module(module), function)(root / "docs"):
                print(path)
    return 0
