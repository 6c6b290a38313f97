"""``sharprgb illuminants``: list the light sources sharprgb knows, with their white points."""

from __future__ import annotations

import argparse

import colour
import numpy as np

from sharprgb.colorimetry import white_XYZ
from sharprgb.illuminants import ALIASES, get_illuminant, shipped_illuminant_names


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``illuminants`` sub-command."""
    parser = subparsers.add_parser(
        "illuminants",
        help="list known illuminants with chromaticity and CCT",
        description=(
            "List every illuminant colour-science ships, with its white point (CIE 1931 xy), "
            "correlated colour temperature (Ohno 2013) and whether it is a line spectrum. "
            "Besides these names, any command accepts aliases (F2, tungsten, cool-white, tl84), "
            "blackbody-<K> / <K>K, daylight-<K>, and the path of a measured spectrum."
        ),
    )
    parser.add_argument("names", nargs="*", help="only these (names, aliases, CCTs or files)")
    parser.add_argument("--aliases", action="store_true", help="also list the aliases")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print one line per illuminant."""
    names = args.names or shipped_illuminant_names()
    print(f"{'name':<40} {'x':>7} {'y':>7} {'CCT K':>7}  kind")
    for name in names:
        illuminant = get_illuminant(name)
        xy = colour.XYZ_to_xy(white_XYZ(illuminant))
        uv = colour.xy_to_UCS_uv(xy)
        cct = colour.temperature.uv_to_CCT(uv, method="Ohno 2013")[0]
        kind = "line spectrum" if illuminant.spiky else "smooth"
        print(
            f"{illuminant.name:<40} {xy[0]:7.4f} {xy[1]:7.4f} {float(np.round(cct)):7.0f}  {kind}"
        )
    if args.aliases:
        print()
        for alias, target in ALIASES.items():
            print(f"{alias:<24} = {target}")
    return 0
