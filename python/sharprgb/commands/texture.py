"""``sharprgb texture``: spectral and RGB textures prefiltered for a scene's dominant light."""

from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from rich.console import Console

from sharprgb.errors import SharpRGBError

__all__ = ["register", "run"]

DESCRIPTION = """\
Prefilter textures for the scene's dominant light, as `sharprgb palette` does for swatches:
each texel's spectrum becomes its XYZ under that light, white-balanced by von Kries in Sharp
space to the display white, in the rendering space you render in.  The texel equals the
palette color of the same spectrum.

Inputs: spectral OpenEXR (Fichet et al. 2021 layout: channels T.550,00nm reflective or
S0.550,00nm emissive), ENVI cubes (.hdr beside the raw file; BSQ/BIL/BIP, any data type and
byte order, reflectance scale factor), and RGB textures (sRGB - Texture, Linear Rec.709,
ACEScg; upsampled by Mallett & Yuksel 2019 as one 3x3 matrix).  Files, folders and globs.

One OpenEXR per (file, illuminant, space) with the space's chromaticities and a JSON sidecar
(input XXH3-128 hash, illuminant, space, method, version).  With --out-dir a run is resumable:
outputs whose sidecar matches are skipped; texture-summary.csv lists every file's outcome.
"""

EXAMPLES = """\
examples:
  sharprgb texture scan.exr --illuminant A --space sharp --output scan_A.exr
  sharprgb texture cubes/ --illuminant A --illuminant FL2 --space sharp --space acescg \\
      --out-dir out/textures --tiled
  sharprgb texture 'library/**/*.exr' -i FL2 --out-dir out/lib --dask
  sharprgb texture 'library/*.hdr' -i D50 --out-dir out/lib --dask tcp://scheduler:8786
  sharprgb texture albedo.png --rgb-space srgb-texture -i FL2 -o albedo_FL2.exr
  sharprgb texture luts -i FL2 -i A --output luts/textures   # Jakob 2019 CLF LUTs
"""

_ADDRESS = re.compile(r"^([a-z]+://|[\w.\-]+:\d+$)")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``texture`` sub-command."""
    parser = subparsers.add_parser(
        "texture",
        help="prefilter spectral and RGB textures for a scene's dominant light",
        description=DESCRIPTION,
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("inputs", nargs="*", metavar="INPUT", help="texture files, folders, globs")
    what = parser.add_argument_group("what the texels are")
    what.add_argument(
        "--layer",
        default="auto",
        choices=["auto", "reflective", "emissive"],
        help="spectral EXR layer: T (reflective, default when present) or S0 (emissive)",
    )
    what.add_argument(
        "--rgb-space",
        metavar="SPACE",
        help="RGB textures: srgb-texture (encoded), srgb (Linear Rec.709), acescg ... "
        "(default: sRGB - Texture for 8/16-bit files, the file's chromaticities for float)",
    )
    light = parser.add_argument_group("light and color (as in sharprgb palette)")
    light.add_argument(
        "--illuminant",
        "-i",
        action="append",
        default=[],
        metavar="LIGHT",
        help="dominant illuminant: A, FL2, D65, 3200K, a spectrum file (repeatable)",
    )
    light.add_argument(
        "--illuminants",
        action="append",
        default=[],
        metavar="LIST",
        help="comma-separated illuminants, or 'all' for every shipped one",
    )
    light.add_argument(
        "--space",
        "-s",
        action="append",
        metavar="SPACE",
        help="rendering space: sharp (default), sharp-e, srgb, acescg, rec2020, xyz, or all",
    )
    light.add_argument(
        "--display-white",
        default="D65",
        metavar="WHITE",
        help="white the scene is balanced to (default D65)",
    )
    light.add_argument("--cat", default="sharp",
                       help="sharp (default), bradford, cat02, cat16, or space (von Kries in "
                            "each rendering space's own primaries)")
    light.add_argument("--adapt-in", choices=("sharp", "space"), default=None,
                       help="white balance in Sharp primaries (the paper's; = --cat sharp) or "
                            "in the rendering space's own primaries (= --cat space)")
    light.add_argument("--observer", default="1931", help="1931 (2°, default) or 1964 (10°)")
    out = parser.add_argument_group("output")
    where = out.add_mutually_exclusive_group()
    where.add_argument(
        "--output", "-o", metavar="FILE", help="the EXR for one file × light × space"
    )
    where.add_argument("--out-dir", metavar="DIR", help="folder for <stem>_<light>_<space>.exr")
    out.add_argument(
        "--pixel-type", default="half", choices=["half", "float"], help="EXR pixels (default half)"
    )
    out.add_argument("--tiled", action="store_true", help="tiled, mip-mapped (OIIO make_texture)")
    out.add_argument("--force", action="store_true", help="redo outputs whose sidecar matches")
    out.add_argument("--quiet", "-q", action="store_true", help="no progress bar and no summary")
    run_on = parser.add_argument_group("where it runs")
    run_on.add_argument(
        "--dask",
        nargs="?",
        const="local",
        metavar="SCHEDULER",
        help="run on dask.distributed: a LocalCluster, or the scheduler at this address",
    )
    run_on.add_argument("--workers", type=int, default=2, help="LocalCluster workers (default 2)")
    parser.add_argument("--lut-size", type=int, default=None, metavar="N",
                        help="`texture luts`: LUT3D size (default 33)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Resolve names once, plan the outputs, convert, and report."""
    from sharprgb.colorimetry import display_white_XYZ, observer_name
    from sharprgb.commands.palette import illuminant_names
    from sharprgb.io_utils import ensure_writable_dir
    from sharprgb.palette.batch import resolve_illuminants, resolve_spaces
    from sharprgb.prefilter import get_cat
    from sharprgb.texture.batch import (
        SUMMARY_FILE,
        expand_inputs,
        failures,
        plan_targets,
        run_dask,
        run_local,
        write_summary_csv,
    )
    from sharprgb.texture.convert import Options, Target, convert_texture, open_texture
    from sharprgb.texture.rgb import resolve_rgb_space

    if args.inputs[:1] == ["luts"]:  # `sharprgb texture luts` (a folder named luts: ./luts)
        return _run_luts(args)
    inputs = list(args.inputs)
    if args.dask not in (None, "local") and not _ADDRESS.match(args.dask):
        inputs.insert(0, args.dask)  # `--dask folder/`: the folder is an input, not an address
        args.dask = "local"
    if not inputs:
        raise SharpRGBError("give the texture files, folders or globs to convert")
    names = illuminant_names(args)
    if not names:
        raise SharpRGBError("say which light dominates the scene: --illuminant A (repeatable)")
    illuminants = resolve_illuminants(names)
    spaces = resolve_spaces(args.space or ["sharp"])
    if args.rgb_space:
        resolve_rgb_space(args.rgb_space)
    options = Options(
        display_white=args.display_white,
        cat=args.adapt_in or args.cat,
        observer=args.observer,
        pixel_type=args.pixel_type,
        tiled=args.tiled,
        layer=args.layer,
        rgb_space=args.rgb_space,
        force=args.force,
    )
    for space in spaces:  # every name is checked before the first file is read
        get_cat(options.cat, space)
    observer_name(args.observer)
    display_white_XYZ(args.display_white)
    if args.dask and not args.out_dir:
        raise SharpRGBError("--dask runs a batch: give --out-dir DIR")
    if args.workers < 1:
        raise SharpRGBError(f"--workers must be at least 1, not {args.workers}")
    files = expand_inputs(inputs)
    err = Console(stderr=True)

    if not args.out_dir:
        count = len(files) * len(illuminants) * len(spaces)
        if not args.output or count != 1:
            raise SharpRGBError(
                f"{len(files)} file(s) × {len(illuminants)} illuminant(s) × {len(spaces)} "
                f"space(s) make {count} textures: give --out-dir DIR"
                + ("" if args.output else " (or --output FILE for one)")
            )
        source = open_texture(files[0], options.layer, options.rgb_space)
        target = Target(illuminants[0], spaces[0], Path(args.output))
        rows = convert_texture(source, [target], options)
        if not args.quiet:
            err.print(f"{rows[0]['status']} {args.output} in {rows[0]['seconds']:.2f} s")
        return 0

    plan = plan_targets(files, illuminants, spaces, args.out_dir)
    ensure_writable_dir(args.out_dir)
    show = not args.quiet
    if args.dask:
        address = None if args.dask == "local" else args.dask

        def announce(link: str) -> None:
            if show:
                where = "LocalCluster" if address is None else address
                err.print(f"Dask: {where}, dashboard {link}")

        rows = run_dask(
            plan, options, address, args.workers, show_progress=show, console=err, on_start=announce
        )
    else:
        rows = run_local(plan, options, show, err)
    summary = write_summary_csv(rows, Path(args.out_dir) / SUMMARY_FILE)
    failed = failures(rows)
    if show:
        counts = {s: sum(r["status"] == s for r in rows) for s in ("written", "skipped")}
        err.print(
            f"{counts['written']} written, {counts['skipped']} skipped, {len(failed)} file(s) "
            f"failed; summary in {summary}"
        )
    for row in failed:
        print(f"sharprgb: error: {row['message']}", file=sys.stderr)
    return 2 if failed else 0


def _run_luts(args: argparse.Namespace) -> int:
    """``sharprgb texture luts``: bake the Jakob 2019 prefiltering CLFs and measure them."""
    from sharprgb.commands.palette import illuminant_names
    from sharprgb.palette.batch import resolve_illuminants
    from sharprgb.texture.jakob_luts import CUBE_SIZE, DEFAULT_ILLUMINANTS, build_texture_luts

    if len(args.inputs) > 1 or args.out_dir:
        raise SharpRGBError("`texture luts` takes no inputs: give --illuminant and --output DIR")
    illuminants = resolve_illuminants(illuminant_names(args) or list(DEFAULT_ILLUMINANTS))
    paths = build_texture_luts(args.output or "luts/textures", illuminants,
                               args.lut_size or CUBE_SIZE)
    if not args.quiet:
        for path in paths:
            print(path)
    return 0
