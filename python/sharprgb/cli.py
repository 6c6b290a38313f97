"""The ``sharprgb`` command: a thin shell over the library; each sub-command lives in commands/."""

from __future__ import annotations

import argparse
import importlib
import sys
from collections.abc import Sequence

from sharprgb import __version__
from sharprgb.errors import SharpRGBError

__all__ = ["main", "build_parser", "requested_command"]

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


def requested_command(argv: Sequence[str] | None) -> str | None:
    """The sub-command ``argv`` names, or ``None`` when every one must be registered.

    The top-level parser takes no option with a value, so the first argument that is not an
    option is the command.  Any option before it (``--help``, ``--version``) or a name that is
    no command means the full parser: help lists every command and argparse names the valid
    ones.

    Examples
    --------
    >>> requested_command(["convert", "in.exr", "out.exr"])
    'convert'
    >>> requested_command(["--help"]) is None
    True
    """
    for arg in sys.argv[1:] if argv is None else argv:
        if arg.startswith("-"):
            return None
        return arg if arg in COMMANDS else None
    return None


def build_parser(only: str | None = None) -> argparse.ArgumentParser:
    """Return the argument parser with every available sub-command (or just ``only``) registered.

    Importing a command's module can be slow (colour-science, matplotlib), so :func:`main`
    registers only the command it runs.
    """
    parser = argparse.ArgumentParser(
        prog="sharprgb",
        description=DESCRIPTION,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--version", action="version", version=f"sharprgb {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS if only is None else (only,):
        try:
            module = importlib.import_module(f"sharprgb.commands.{name}")
        except ModuleNotFoundError as error:
            if error.name == f"sharprgb.commands.{name}":
                if only is not None:  # not installed: let argparse name the ones that are
                    return build_parser()
                continue
            raise
        module.register(subparsers)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; return the exit status (0 ok, 2 user error)."""
    parser = build_parser(requested_command(argv))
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
