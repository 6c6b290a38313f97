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

--host generic (default) writes ocio/config.ocio (profile 2.1), config-v2.0.ocio (OCIO 2.0
hosts), config-v2.4.ocio (OCIO 2.4+ hosts: adds the ACES 2.0 views) and config.ocioz.
--host blender writes ocio/blender/config.ocio (profile 2.1, Blender 3.4-5.x) and
config-v2.4.ocio (Blender 4.5+) with Blender's own color space, display and view names.
--profile X.Y (repeatable) picks the profiles: the first is OUTPUT, the others OUTPUT-vX.Y;
2.5 adds ColorInterop IDs.  --illuminant FILE --name NAME (repeatable, in pairs) adds the
same three for a measured light.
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
    build.add_argument("--host", choices=("generic", "blender"), default="generic",
                       help="which names, displays and views: generic (ACES-style, every "
                            "OCIO host) or blender (Blender's own); default generic")
    build.add_argument("--profile", action="append", default=[], metavar="X.Y",
                       help="an ocio_profile_version to write (2.0, 2.1, 2.4, 2.5; "
                            "repeatable; the first is OUTPUT); default: the host's set")
    build.add_argument("--output", default=None,
                       help="the main config to write (default: ocio/config.ocio, "
                            "ocio/blender/config.ocio for --host blender)")
    build.add_argument("--illuminant", action="append", default=[], metavar="FILE",
                       help="a measured light (CSV / CGATS / Argyll .sp) or any illuminant "
                            "name; adds its adaptation to D65")
    build.add_argument("--basis", action="append", default=[], metavar="FIT.json",
                       help="a rendering basis from `sharprgb basis fit` to add as a "
                            "scene-linear space with its own von Kries looks (repeatable)")
    build.add_argument("--basis-scene-linear", action="store_true",
                       help="make the (one) --basis scene_linear, rendering and default_float")
    build.add_argument("--name", action="append", default=[],
                       help="what the config calls the --illuminant of the same position")
    build.set_defaults(func=run_build)


def run_build(args: argparse.Namespace) -> int:
    """Build the configs; return 0."""
    from sharprgb.basis.space import fitted_space
    from sharprgb.ocio.adaptation import adaptation_for
    from sharprgb.ocio.config_files import default_output, write_configs
    from sharprgb.ocio.hosts import HOSTS

    if len(args.name) > len(args.illuminant):
        raise SharpRGBError("--name needs an --illuminant before it")
    names = args.name + [None] * (len(args.illuminant) - len(args.name))
    extra = [adaptation_for(light, label) for light, label in zip(args.illuminant, names,
                                                                     strict=True)]
    host = HOSTS[args.host]
    profiles = [_profile(text) for text in args.profile] or None
    if args.basis_scene_linear and len(args.basis) != 1:
        raise SharpRGBError("--basis-scene-linear needs exactly one --basis")
    bases = [fitted_space(path) for path in args.basis]
    paths = write_configs(args.output or default_output(host), extra, host, profiles, bases,
                          args.basis_scene_linear)
    for path in paths.values():
        print(f"wrote {path}")
    for basis in bases:
        print(f'added "{basis.ocio_name}"' + (" as scene_linear" if args.basis_scene_linear
                                               else ""))
    for adaptation in extra:
        print(f'added "{adaptation.look_name}", "{adaptation.named_transform_name}" and '
              f'"{adaptation.color_space_name}"')
    return 0


def _profile(text: str) -> tuple[int, int]:
    try:
        major, minor = (int(part) for part in text.strip().split("."))
    except ValueError:
        raise SharpRGBError(f"--profile {text!r}: expected MAJOR.MINOR, e.g. 2.1") from None
    return major, minor
