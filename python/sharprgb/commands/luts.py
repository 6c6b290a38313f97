"""``sharprgb luts build``: bake LUTs and CLFs for hosts without OCIO v2, with measured errors."""

from __future__ import annotations

import argparse

CUBE_SIZE = 33  # sharprgb.ocio.luts.CUBE_SIZE, kept here so --help imports no OCIO

__all__ = ["register", "run_build"]

DESCRIPTION = """\
Bake, for every display/view seen from Linear Sharp RGB, a Resolve .cube (65536-entry Sharp
Log shaper + 33^3 3D LUT), a .spi3d (input Sharp Log; apply sharp_log.spi1d first) and an
exact .clf (or .ctf for the ACES views); the Sharp Log shaper; and each adaptation matrix as
.spimtx and .clf.  For the Un-tone-mapped views (a matrix and a per-channel curve) also a
near-exact chain for OCIO v1 hosts: <view>.spimtx, display_shaper.spi1d, <view>.spi1d.  For
the ACES views a matrix-first 3D LUT (Linear Sharp RGB to ACEScg, ACEScg Log, 3D LUT to
display-linear, display curve), as one pure CLF v3 <view>.clf and as a chain of files
(<view>.spimtx, acescg_log.spi1d, <view>_acescg_log.spi3d, then the display curve files).
Each file is read back by OCIO and compared with the config on a dense grid; the errors
(overall, ColorChecker, greys, and cells free of display clipping) go into manifest.json and
README.md in the output folder.

The Sharp Log 3D LUTs are close on greys (2e-3 to 3e-3 at 33^3, 5e-4 to 1.6e-3 at 65^3) but
not near the display's gamut edge, where a display channel is a small difference of large
Sharp RGB values and the display curve and clamp bend inside a LUT cell; that error falls
only like 1 / size.  The matrix-first ACES LUTs are three to six times closer there.
--cube-size 65 bakes 65^3 LUTs (about 250 MB in all, against about 50 MB at 33^3).
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``luts`` sub-command."""
    parser = subparsers.add_parser(
        "luts", help="bake LUTs and CLFs for hosts without OCIO v2", description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    actions = parser.add_subparsers(dest="luts_action", metavar="ACTION", required=True)
    build = actions.add_parser("build", help="bake and measure every LUT",
                               description=DESCRIPTION,
                               formatter_class=argparse.RawDescriptionHelpFormatter)
    build.add_argument("--output", default="luts", help="LUT folder (default: luts)")
    build.add_argument("--cube-size", type=int, default=CUBE_SIZE, choices=range(2, 130),
                       metavar="N", help=f"edge of the 3D LUTs, 2-129 (default: {CUBE_SIZE})")
    build.add_argument("--grid", type=int, default=97, metavar="N",
                       help="points per axis of the measurement grid (default: 97)")
    build.add_argument("--quiet", action="store_true", help="no progress bar")
    build.set_defaults(func=run_build)


def run_build(args: argparse.Namespace) -> int:
    """Bake the LUTs; print the worst errors; return 0."""
    from sharprgb.errors import SharpRGBError
    from sharprgb.ocio.luts import build_luts

    if args.grid < 2:
        raise SharpRGBError("--grid needs at least 2 points per axis")
    results = build_luts(args.output, cube_size=args.cube_size, progress=not args.quiet,
                         steps=args.grid)
    exact = max(r.max_error for r in results if r.kind in ("exact", "matrix"))
    print(f"wrote {len(results)} files and manifest.json, README.md to {args.output}")
    for label, kinds in (("Sharp Log 3D LUTs", ("3D LUT", "3D LUT + shaper")),
                         ("matrix-first 3D LUTs", ("matrix + 3D LUT",))):
        chosen = [r for r in results if r.kind in kinds]
        worst = max(chosen, key=lambda r: r.max_error)
        p99 = max(r.p99_error for r in chosen)
        print(f"{label}: worst {worst.max_error:.2g} ({worst.name}), p99 up to {p99:.2g}")
    print(f"exact files within {exact:.2g}")
    return 0
