"""``sharprgb ocio build``: write the OpenColorIO config, its 2.0 twin and its .ocioz archive."""

from __future__ import annotations

import argparse

from sharprgb.errors import SharpRGBError

__all__ = ["register", "run_build"]

DESCRIPTION = """\
Generate the sharprgb OpenColorIO config from its definitions: Linear Sharp RGB as
scene_linear (reference CIE XYZ-D65, ACES2065-1 for aces_interchange), ACES, Rec.709,
Rec.2020, P3 and texture spaces, four displays with Un-tone-mapped / ACES 1.0 SDR / Raw views,
and a von Kries white balance to D65 for A, D50, D55, D75, E, FL2, FL7, FL11 and LED-B1..B5 as
a look, a named transform and an input color space.

Writes OUTPUT (profile 2.1), OUTPUT-v2.0 (profile 2.0, for OCIO 2.0 hosts) and OUTPUT.ocioz.
--illuminant FILE --name NAME (repeatable, in pairs) adds the same three for a measured light.
"""


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``ocio`` sub-command."""
    parser = subparsers.add_parser(
        "ocio", help="build the OpenColorIO config", description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    actions = parser.add_subparsers(dest="ocio_action", metavar="ACTION", required=True)
    build = actions.add_parser(
        "build", help="write config.ocio, its 2.0 twin and the .ocioz archive",
        description=DESCRIPTION, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    build.add_argument("--output", default="ocio/config.ocio",
                       help="the main config to write (default: ocio/config.ocio)")
    build.add_argument("--illuminant", action="append", default=[], metavar="FILE",
                       help="a measured light (CSV / CGATS / Argyll .sp) or any illuminant "
                            "name; adds its adaptation to D65")
    build.add_argument("--name", action="append", default=[],
                       help="what the config calls the --illuminant of the same position")
    build.set_defaults(func=run_build)


def run_build(args: argparse.Namespace) -> int:
    """Build the configs; return 0."""
    from sharprgb.ocio.adaptation import adaptation_for
    from sharprgb.ocio.config import write_configs

    if len(args.name) > len(args.illuminant):
        raise SharpRGBError("--name needs an --illuminant before it")
    names = args.name + [None] * (len(args.illuminant) - len(args.name))
    extra = [adaptation_for(light, label) for light, label in zip(args.illuminant, names,
                                                                     strict=True)]
    paths = write_configs(args.output, extra)
    for path in paths.values():
        print(f"wrote {path}")
    for adaptation in extra:
        print(f'added "{adaptation.look_name}", "{adaptation.named_transform_name}" and '
              f'"{adaptation.color_space_name}"')
    return 0
