"""``sharprgb palette``: measured (or picked) materials prefiltered for a scene's dominant light."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from rich.console import Console

from sharprgb.errors import SharpRGBError
from sharprgb.memory import require

__all__ = ["register", "run"]

DESCRIPTION = """\
Prefilter materials for the scene's dominant light (Ward & Eydelberg-Vileshin 2002): each
material's color is its spectral XYZ under that light, white-balanced by von Kries in Sharp
space to the display white, in the rendering space you render in.  Direct light from the
dominant source then renders exactly; a white reflector is (1, 1, 1).

Materials (--materials, repeat or mix): colorchecker (default), babelcolor, iso17321, mgf;
CSV / CGATS / X-Rite / Argyll / CxF3 measurement files (--condition M1 picks a CxF
measurement condition); metals gold, silver, copper (normal-incidence
Fresnel color plus edge tint), metal:FILE for a wavelength_nm,n,k table; RGB-only lists (.json,
or a CSV with name,r,g,b) passed through or spectrally upsampled (--rgb-method).

One palette is written per (illuminant, space, format): --output FILE for one, --out-dir DIR
for a batch (files <illuminant>_<space>.<ext>, plus metamerism.csv).  Out-of-gamut colors are
kept and flagged; display-referred formats (ase, gpl, kpl, css, png, compare) go through the
OCIO config's "sRGB - Display" view and mark the swatches they had to clip.

--inconstancy reports instead how far each swatch moves between lamps for a viewer adapted to
each (ΔE2000 against the first --illuminant, or --reference), worst first, with the CIE
special metamerism index of --pair standard,sample: a table on screen and, with --out-dir,
inconstancy.csv, .json and .png (palettes too when --format is given).
"""

EXAMPLES = """\
examples:
  sharprgb palette --materials colorchecker --illuminant A --space sharp --format csv --output p.csv
  sharprgb palette --materials swatches.cgats --materials gold --illuminant FL2 \\
      --format mtlx --output lookdev.mtlx
  sharprgb palette --materials colorchecker --materials gold --illuminant A --illuminant FL2 \\
      --illuminant D65 --format all --out-dir out/palettes
  sharprgb palette --illuminants all --space sharp --space srgb --space acescg --format csv \\
      --out-dir out/all-lights
  sharprgb palette --materials swatches.cxf --condition M1 --illuminant FL2 --format all \\
      --out-dir out/cxf
  sharprgb palette --inconstancy --materials paints.cxf --illuminant A --illuminant FL2 \\
      --illuminant LED-B3 --pair "red,red 2" --out-dir out/inconstancy
"""


#: Bytes per material of every (illuminant, space) palette held at once, and of writing one
#: file (tracemalloc, 20 000 materials, 2 illuminants × 2 spaces: computing 451 per material and
#: palette; writing JSON 659, USDA 420 on the Python side, CSV 8).
PALETTE_BYTES_PER_MATERIAL = 512
WRITE_BYTES_PER_MATERIAL = 1024


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``palette`` sub-command."""
    from sharprgb.palette.formats import FORMATS
    from sharprgb.palette.materialx import SHADERS
    from sharprgb.palette.rgb_inputs import RGB_METHODS

    parser = subparsers.add_parser(
        "palette",
        help="prefilter measured materials for a scene's dominant light",
        description=DESCRIPTION,
        epilog=EXAMPLES
        + "\nformats:\n"
        + "\n".join(f"  {f.name:<8} {f.description}" for f in FORMATS.values())
        + "\n  all      every format above",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    what = parser.add_argument_group("what to prefilter")
    what.add_argument(
        "--materials",
        "-m",
        action="append",
        metavar="SET",
        help="dataset name, metal, measurement file or RGB list (repeatable; default colorchecker)",
    )
    what.add_argument(
        "--condition",
        metavar="COND",
        help="CxF3 files: the measurement condition to read, M0-M3 or a ColorSpecification Id "
        "(needed when a file holds several)",
    )
    what.add_argument(
        "--rgb-method",
        default="mallett2019",
        choices=list(RGB_METHODS),
        help="how RGB-only materials are brought in (default mallett2019)",
    )
    light = parser.add_argument_group("light and color")
    light.add_argument(
        "--illuminant",
        "-i",
        action="append",
        default=[],
        metavar="LIGHT",
        help="dominant illuminant: A, FL2, D65, LED-B3, 3200K, a spectrum file "
        "(repeatable: one palette each)",
    )
    light.add_argument(
        "--illuminants",
        action="append",
        default=[],
        metavar="LIST",
        help="comma-separated illuminants, or 'all' for every shipped one",
    )
    light.add_argument(
        "--secondary",
        action="append",
        default=[],
        metavar="LIGHT",
        help="also give this light's color relative to the dominant one",
    )
    light.add_argument(
        "--space",
        "-s",
        action="append",
        metavar="SPACE",
        help="rendering space: sharp (default), sharp-e, srgb, acescg, rec2020, "
        "xyz, or all (repeatable)",
    )
    light.add_argument(
        "--display-white",
        default="D65",
        metavar="WHITE",
        help="white the scene is balanced to (default D65)",
    )
    light.add_argument(
        "--cat",
        default="sharp",
        help="chromatic adaptation: sharp (default), bradford, cat02, cat16, or space (von "
        "Kries in each rendering space's own primaries)",
    )
    light.add_argument(
        "--adapt-in",
        choices=("sharp", "space"),
        default=None,
        help="white balance in Sharp primaries (the paper's; same as --cat sharp) or in the "
        "rendering space's own primaries (same as --cat space)",
    )
    light.add_argument("--observer", default="1931", help="1931 (2°, default) or 1964 (10°)")
    out = parser.add_argument_group("output")
    out.add_argument(
        "--format",
        "-f",
        action="append",
        metavar="FORMAT",
        help=f"{', '.join(FORMATS)} or all (repeatable; default: from --output's name, else csv)",
    )
    where = out.add_mutually_exclusive_group()
    where.add_argument(
        "--output",
        "-o",
        metavar="FILE",
        help="file for a single palette ('-' or none: csv/json to stdout)",
    )
    where.add_argument("--out-dir", metavar="DIR", help="folder for a batch of palettes")
    out.add_argument(
        "--shader",
        default="open_pbr_surface",
        choices=list(SHADERS),
        help="MaterialX shading model (default open_pbr_surface)",
    )
    out.add_argument(
        "--mtlx-colorspace",
        default="acescg",
        metavar="SPACE",
        help="space MaterialX files use when the rendering space has no "
        "MaterialX name (default acescg)",
    )
    out.add_argument("--quiet", "-q", action="store_true", help="no progress bar and no summary")
    report = parser.add_argument_group("color inconstancy report")
    report.add_argument(
        "--inconstancy",
        action="store_true",
        help="per swatch, ΔE2000 between each lamp and the reference lamp, each adapted to "
        "its own white (table; with --out-dir also inconstancy.csv/.json/.png)",
    )
    report.add_argument(
        "--reference",
        metavar="LIGHT",
        help="reference lamp of the report (default: the first --illuminant)",
    )
    report.add_argument(
        "--pair",
        action="append",
        default=[],
        metavar="STD,SAMPLE",
        help="also give the CIE special metamerism index of these two swatches (repeatable)",
    )
    parser.set_defaults(func=run)


def illuminant_names(args: argparse.Namespace) -> list[str]:
    """The names of ``--illuminant`` (repeated) and ``--illuminants`` (comma lists), in order.

    ``sharprgb texture`` takes the same two options and reads them with this.
    """
    names = list(args.illuminant)
    for value in args.illuminants:
        names.extend(part.strip() for part in value.split(",") if part.strip())
    return names


def run(args: argparse.Namespace) -> int:
    """Gather, prefilter and write; print the metamerism summary."""
    from sharprgb.palette.batch import (
        compute_palettes,
        metamerism_rows,
        resolve_illuminants,
        resolve_spaces,
        run_batch,
        summary_table,
    )
    from sharprgb.palette.formats import (
        WriteOptions,
        format_for_path,
        resolve_formats,
        write_palette,
    )
    from sharprgb.palette.materials import gather_materials
    from sharprgb.palette.materialx import materialx_space

    names = illuminant_names(args)
    if not names:
        raise SharpRGBError(
            "say which light dominates the scene: --illuminant A "
            "(several allowed, or --illuminants all)"
        )
    illuminants = resolve_illuminants(names)
    spaces = resolve_spaces(args.space or ["sharp"])
    _warn_dead_channels(illuminants, spaces)
    if args.format:
        formats = resolve_formats(args.format)
    elif args.output and args.output != "-":
        formats = [format_for_path(args.output)]
    else:
        formats = ["csv"]
    materialx_space("sharp", args.mtlx_colorspace)
    for light in args.secondary:
        resolve_illuminants([light])
    materials = gather_materials(
        args.materials or ["colorchecker"], args.rgb_method, args.condition
    )
    if args.condition and not any(i.kind == "CxF3 file" for i in materials.inputs):
        raise SharpRGBError("--condition chooses a CxF3 measurement condition; no CxF3 file given")
    palettes = len(illuminants) * len(spaces)
    require(len(materials) * (palettes * PALETTE_BYTES_PER_MATERIAL + WRITE_BYTES_PER_MATERIAL),
            f"{len(materials):,} materials × {palettes} palette(s)",
            hint="split the materials into several files or give fewer illuminants and spaces")
    options = WriteOptions(shader=args.shader, mtlx_colorspace=args.mtlx_colorspace)
    settings = dict(
        display_white=args.display_white,
        cat=args.adapt_in or args.cat,
        observer=args.observer,
        secondary=args.secondary,
    )
    count = len(illuminants) * len(spaces) * len(formats)
    err = Console(stderr=True)
    show = not args.quiet
    if args.inconstancy or args.pair or args.reference:
        _inconstancy(args, materials, illuminants, settings)
        if not args.format:
            return 0

    if args.out_dir:
        result = run_batch(
            materials,
            illuminants,
            [s.key for s in spaces],
            formats,
            args.out_dir,
            options=options,
            show_progress=show,
            console=err,
            **settings,
        )
        if not args.quiet:
            console = Console()
            console.print(summary_table(result.summary))
            console.print(f"wrote {len(result.files)} files to {args.out_dir}")
        return 0

    if count != 1:
        raise SharpRGBError(
            f"{len(illuminants)} illuminant(s) × {len(spaces)} space(s) × {len(formats)} "
            f"format(s) make {count} palettes: give --out-dir DIR instead of --output"
        )
    fmt = formats[0]
    to_stdout = args.output in (None, "-")
    if to_stdout and fmt not in ("csv", "json"):
        raise SharpRGBError(f"{fmt} palettes need a file: give --output FILE or --out-dir DIR")
    palette = compute_palettes(materials, illuminants, spaces, **settings)[
        (illuminants[0].name, spaces[0].key)
    ]
    if to_stdout:
        _print_to_stdout(palette, fmt, options)
    else:
        write_palette(palette, fmt, Path(args.output), options)
    if not args.quiet:
        target = err if to_stdout else Console()
        target.print(summary_table(metamerism_rows([palette])))
    return 0


def _warn_dead_channels(illuminants, spaces) -> None:
    """One warning line per lamp that leaves a channel of a rendering space near zero."""
    import warnings

    from sharprgb.basis.lamps import lamp_warning
    from sharprgb.errors import SharpRGBWarning

    for illuminant in illuminants:
        for space in spaces:
            found = lamp_warning(illuminant, space)
            if found is not None:
                warnings.warn(found.line(), SharpRGBWarning, stacklevel=2)


def _inconstancy(args: argparse.Namespace, materials, illuminants, settings: dict) -> None:
    """Compute, print and (with --out-dir) write the color inconstancy report."""
    from sharprgb.palette.batch import resolve_illuminants
    from sharprgb.palette.inconstancy import compute_inconstancy, parse_pair
    from sharprgb.palette.inconstancy_report import inconstancy_table, write_inconstancy

    if not args.inconstancy:
        raise SharpRGBError("--reference and --pair belong to the report: add --inconstancy")
    if args.output:
        raise SharpRGBError("the inconstancy report is three files: give --out-dir DIR")
    reference = resolve_illuminants([args.reference])[0] if args.reference else None
    report = compute_inconstancy(
        materials,
        illuminants,
        reference,
        [parse_pair(p) for p in args.pair],
        settings["display_white"],
        settings["cat"],
        settings["observer"],
    )
    files = write_inconstancy(report, args.out_dir) if args.out_dir else []
    if not args.quiet:
        console = Console()
        console.print(inconstancy_table(report))
        if files:
            console.print(f"wrote {', '.join(p.name for p in files)} to {args.out_dir}")


def _print_to_stdout(palette, fmt: str, options) -> None:
    import json
    import tempfile

    from sharprgb.palette.tabular import palette_document, write_csv

    if fmt == "json":
        json.dump(
            palette_document(palette, options.extra_provenance),
            sys.stdout,
            indent=2,
            ensure_ascii=False,
            allow_nan=False,
        )
        sys.stdout.write("\n")
        return
    with tempfile.TemporaryDirectory() as folder:
        path = write_csv(palette, Path(folder) / "palette.csv")
        sys.stdout.write(path.read_text(encoding="utf-8"))
