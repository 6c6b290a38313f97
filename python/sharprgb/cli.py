"""The ``sharprgb`` command: a thin shell over the library; each sub-command lives in commands/."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from sharprgb import __version__
from sharprgb.errors import SharpRGBError

__all__ = ["main", "build_parser"]

#: Sub-command modules under ``sharprgb.commands``, in the order ``--help`` lists them.
COMMANDS = ("palette", "validate", "ocio", "luts", "convert", "illuminants", "artifacts")

DESCRIPTION = """\
Color-accurate RGB rendering by spectral prefiltering and Sharp RGB primaries
(Ward & Eydelberg-Vileshin, EGWR 2002).

  sharprgb palette   prefilter measured materials for a scene's dominant light
  sharprgb validate  render a scene spectrally and in RGB, and report the errors
  sharprgb ocio      build the OpenColorIO config (Linear Sharp RGB scene-linear)
  sharprgb luts      bake LUTs and CLFs for hosts without OCIO v2
  sharprgb convert   convert images between the config's color spaces
"""


def build_parser() -> argparse.ArgumentParser:
    """Return the argument parser with every available sub-command registered."""
    parser = argparse.ArgumentParser(
        prog="sharprgb",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"sharprgb {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"sharprgb.commands.{name}")
        except ModuleNotFoundError as error:
            if error.name == f"sharprgb.commands.{name}":
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (0 ok, 2 user error)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    try:
        return int(args.func(args) or 0)
    except SharpRGBError as error:
        print(f"sharprgb: error: {error}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("sharprgb: interrupted", file=sys.stderr)
        return 130
