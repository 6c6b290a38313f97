"""Prefilter throughput: 1,000,000 spectra of 81 bands, against a bare numpy product and colour.

Prints ratios measured in this one run (targets: >= 0.8x the bare product, >= 10x colour).

    .venv/bin/python benchmarks/prefilter.py [--spectra 1000000] [--colour-spectra 20000]
"""

from __future__ import annotations

import argparse
import time
import warnings

import colour
import numpy as np

from sharprgb.colorimetry import display_white_XYZ
from sharprgb.prefilter import Prefilter
from timing import best_time

warnings.filterwarnings("ignore")



def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spectra", type=int, default=1_000_000)
    parser.add_argument("--colour-spectra", type=int, default=5_000)
    args = parser.parse_args()

    wavelengths = np.arange(380.0, 781.0, 5.0)  # 81 bands
    rng = np.random.default_rng(0)
    spectra = rng.uniform(0.0, 1.0, (args.spectra, wavelengths.size))

    start = time.perf_counter()
    prefilter = Prefilter.build(wavelengths, "FL2", "sharp")
    build = time.perf_counter() - start
    matrix = np.array(prefilter.matrix)

    bare = best_time(lambda: spectra @ matrix)
    ours = best_time(lambda: prefilter.apply(spectra))

    subset = spectra[: args.colour_spectra]
    msds = colour.MultiSpectralDistributions(dict(zip(wavelengths, subset.T, strict=False)))
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    illuminant = colour.SDS_ILLUMINANTS["FL2"]
    shape = colour.SpectralShape(360, 830, 1)

    def colour_run():
        XYZ = colour.msds_to_XYZ(msds, cmfs, illuminant, method="Integration", shape=shape) / 100
        return colour.chromatic_adaptation(
            XYZ, prefilter.xyz(np.ones(81)), display_white_XYZ("D65"), transform="Sharp"
        )

    colour_time = best_time(colour_run, 1) * args.spectra / args.colour_spectra
    check = np.abs(
        colour_run() @ np.array(prefilter.space.matrix_from_XYZ_D65).T - prefilter.apply(subset)
    ).max()

    n = args.spectra
    print(f"spectra: {n:,} x {wavelengths.size} bands (FL2, sharp); build {build * 1e3:.1f} ms")
    print(f"bare numpy product : {bare:8.3f} s  {n / bare / 1e6:8.1f} M spectra/s")
    print(f"sharprgb prefilter : {ours:8.3f} s  {n / ours / 1e6:8.1f} M spectra/s")
    print(
        f"colour.msds_to_XYZ : {colour_time:8.3f} s  (measured on {args.colour_spectra:,}, "
        f"scaled; same 1 nm integration, max |diff| {check:.1e})"
    )
    print(f"ratio vs bare product : {bare / ours:6.2f}x  (target >= 0.8x)")
    print(f"ratio vs colour       : {colour_time / ours:6.1f}x  (target >= 10x)")


if __name__ == "__main__":
    main()
