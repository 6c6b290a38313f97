"""Palette batch speed: every shipped illuminant × the ColorChecker × 3 spaces.

Prints, from one process: the bare prefilter of the same numbers (``Prefilter.build`` +
``apply`` per illuminant and space, nothing else) as the baseline; the palette computation
(adds naive colors, ΔE2000, gamut flags, grid sentences); each writer on its own over every
palette; and the whole ``run_batch`` (compute + write + summary, progress bar off) for the
formats asked for.  Times are medians of ``--repeat`` runs after one warm-up pass, so the
lru-cached tristimulus weights are built once for everything alike.

Usage: ``python benchmarks/palettes.py [--format csv --format mtlx ...] [--repeat 3]``
"""

from __future__ import annotations

import argparse
import tempfile
from pathlib import Path

from sharprgb.datasets import load_materials
from sharprgb.illuminants import get_illuminant, shipped_illuminant_names
from sharprgb.palette.batch import compute_palettes, resolve_spaces, run_batch
from sharprgb.palette.display import DisplayEncoder
from sharprgb.palette.formats import FORMATS, WriteOptions, resolve_formats, write_palette
from sharprgb.palette.materials import gather_materials
from sharprgb.prefilter import Prefilter
from timing import median_time

SPACES = ("sharp", "srgb", "acescg")



def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument(
        "--format", action="append", help="formats for the run_batch line (default csv and json)"
    )
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    formats = resolve_formats(args.format or ["csv", "json"])

    checker = load_materials("colorchecker")
    materials = gather_materials(["colorchecker"])
    illuminants = [get_illuminant(n) for n in shipped_illuminant_names()]
    spaces = resolve_spaces(list(SPACES))
    count = len(illuminants) * len(spaces)

    def bare() -> None:
        for illuminant in illuminants:
            for space in spaces:
                Prefilter.build(checker.wavelengths, illuminant, space).apply(checker.values)

    def compute() -> dict:
        return compute_palettes(materials, illuminants, spaces)

    bare()  # warm-up: builds and caches every weight matrix once
    palettes = compute()
    baseline = median_time(bare, args.repeat)
    computing = median_time(compute, args.repeat)

    print(
        f"{len(illuminants)} illuminants x ColorChecker ({len(checker)} patches) x "
        f"{len(spaces)} spaces = {count} palettes; median of {args.repeat} runs"
    )
    print(f"{'bare prefilter (build + apply)':<40} {baseline:8.3f} s   1.00x")
    print(
        f"{'palette compute (+naive, dE2000, flags)':<40} {computing:8.3f} s "
        f"{computing / baseline:6.2f}x"
    )

    options = WriteOptions(encoder=DisplayEncoder())
    with tempfile.TemporaryDirectory() as folder:
        for fmt, spec in FORMATS.items():

            def write(fmt=fmt, spec=spec) -> None:
                for (light, space), palette in palettes.items():
                    path = Path(folder) / f"{light}_{space}{spec.ending}".replace(" ", "-")
                    write_palette(palette, fmt, path, options)

            seconds = median_time(write, 1)
            print(
                f"{'  write ' + fmt + f' ({count} files)':<40} {seconds:8.3f} s "
                f"{seconds / baseline:6.2f}x   {1000 * seconds / count:6.2f} ms/file"
            )

        def batch() -> None:
            run_batch(
                materials,
                illuminants,
                list(SPACES),
                formats,
                Path(folder) / "batch",
                options=options,
                show_progress=False,
            )

        seconds = median_time(batch, args.repeat)
        label = f"run_batch total ({','.join(formats)})"
        print(f"{label:<40} {seconds:8.3f} s {seconds / baseline:6.2f}x")


if __name__ == "__main__":
    main()
