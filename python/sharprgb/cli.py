"""The ``sharprgb`` command: a thin shell over the library; each sub-command lives in commands/."""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from sharprgb import __version__, interrupts
from sharprgb.errors import SharpRGBError, SharpRGBWarning, one_line

__all__ = ["main", "build_parser", "requested_command"]

#: Sub-command modules under ``sharprgb.commands``, in the order ``--help`` lists them.
COMMANDS = (
    "palette", "texture", "validate", "basis", "ocio", "luts", "convert", "illuminants",
    "artifacts", "blender",
)

DESCRIPTION = """\
Color-accurate RGB rendering by spectral prefiltering and Sharp RGB primaries
(Ward & Eydelberg-Vileshin, EGWR 2002).

  sharprgb palette   prefilter measured materials for a scene's dominant light
  sharprgb texture   prefilter spectral and RGB textures the same way
  sharprgb validate  render a scene spectrally and in RGB, and report the errors
  sharprgb basis     fit or choose the rendering basis for a scene's materials and lamps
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
    """Run the command line; return the exit status (0 ok, 2 user error, 130 interrupted).

    Errors a user can cause print as one line; Ctrl-C at any moment (even while a native library
    swallows the ``KeyboardInterrupt``) ends with one line and 130, never a traceback.
    """
    with interrupts.guard():
        try:
            return _run(argv)
        except KeyboardInterrupt:
            return _interrupted(exit_now=argv is None)
        except SharpRGBError as error:
            if interrupts.interrupted():
                return _interrupted(exit_now=argv is None)
            print(f"sharprgb: error: {one_line(str(error))}", file=sys.stderr)
            return 2
        except Exception:
            if interrupts.interrupted():  # an interrupt that native code turned into an error
                return _interrupted(exit_now=argv is None)
            raise


def _run(argv: Sequence[str] | None) -> int:
    parser = build_parser(requested_command(argv))
    args = parser.parse_args(argv)
    if not getattr(args, "func", None):
        parser.print_help()
        return 0
    with warnings.catch_warnings():
        warnings.simplefilter("default", SharpRGBWarning)  # each distinct line once
        warnings.showwarning = _show_warning
        status = int(args.func(args) or 0)
    interrupts.check()
    return status


def _show_warning(message, category, filename, lineno, file=None, line=None) -> None:
    if issubclass(category, SharpRGBWarning):
        print(f"sharprgb: warning: {one_line(str(message))}", file=sys.stderr)
    else:
        sys.stderr.write(warnings.formatwarning(message, category, filename, lineno, line))


def _interrupted(exit_now: bool = False) -> int:
    interrupts.stopping()
    print("sharprgb: interrupted", file=sys.stderr)
    if exit_now:
        # Run as the program: leave at once.  A KeyboardInterrupt that usd-core's module loader
        # caught leaves CPython's "unhandled interrupt" mark set, and the interpreter would
        # then end by killing itself with SIGINT after finalizing instead of returning 130.
        sys.stdout.flush()
        sys.stderr.flush()
        os._exit(130)
    return 130
