"""``sharprgb convert``: convert images between the config's color spaces (OCIO + OpenImageIO)."""

from __future__ import annotations

import argparse

__all__ = ["register", "run"]

DESCRIPTION = """\
Convert an image through the OCIO config with OCIO's CPU processor, keeping every channel
beyond R, G, B and writing the EXR chromaticities of the output space:

  sharprgb convert in.exr out.exr --from ACEScg --to "Linear Sharp RGB"
  sharprgb convert render.exr preview.png --display "sRGB - Display" --view "ACES 1.0 - SDR Video"
  sharprgb convert tungsten.exr balanced.exr --to "Linear Sharp RGB" --look "A to D65"

--from defaults to the config's file rules (EXR: Linear Sharp RGB; PNG/JPEG: sRGB texture).
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``convert`` sub-command."""
    parser = subparsers.add_parser(
        "convert", help="convert images between the config's color spaces",
        description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("input", help="image to read (any format OpenImageIO reads)")
    parser.add_argument("output", help="image to write (format from the extension)")
    parser.add_argument("--from", dest="source", default=None, metavar="SPACE",
                        help="input color space (default: from the config's file rules)")
    target = parser.add_mutually_exclusive_group(required=True)
    target.add_argument("--to", dest="target", metavar="SPACE", help="output color space")
    target.add_argument("--display", help="display for a display-referred output")
    parser.add_argument("--view", help="view of --display (default: the display's default)")
    parser.add_argument("--look", action="append", default=[], metavar="LOOK",
                        help='look to apply, e.g. "FL2 to D65" (repeatable, in order)')
    parser.add_argument("--config", default=None,
                        help="OCIO config (default: the sharprgb config, as ocio/config.ocio)")
    parser.add_argument("--unpremult", action="store_true",
                        help="convert color divided by alpha, then multiply back (for curves "
                             "on premultiplied images; off by default, as in oiiotool)")
    parser.add_argument("--threads", type=int, default=None, help="worker threads (default: all)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Convert one image; return 0."""
    from sharprgb.errors import SharpRGBError
    from sharprgb.ocio.convert import convert_image

    if args.view and not args.display:
        raise SharpRGBError("--view needs --display")
    done = convert_image(
        args.input, args.output, source=args.source, target=args.target, display=args.display,
        view=args.view, looks=args.look, config=args.config, threads=args.threads,
        unpremultiply=args.unpremult,
    )
    width, height = done.size
    looks = f" + {', '.join(done.looks)}" if done.looks else ""
    print(f"wrote {done.output} ({width}x{height}, {done.source}{looks} -> {done.target})")
    return 0
