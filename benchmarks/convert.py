"""Image conversion speed: ``sharprgb convert`` against ``oiiotool --colorconvert``, same files.

Writes a 4K (3840x2160) RGBA half-float EXR (zip) in a temporary folder, converts it with
both tools through ``ocio/config.ocio`` - a matrix (ACEScg -> Linear Sharp RGB) and a curve
(ACEScg -> sRGB Encoded Rec.709 (sRGB)) - and prints best-of-N times, the speed ratio
oiiotool time / sharprgb time (target >= 0.9) and how far apart the two outputs are.  The
runs of the three are interleaved, so a burst of load on a shared machine hits each alike.

    .venv/bin/python benchmarks/convert.py [--repeats 3] [--width 3840 --height 2160]
"""

from __future__ import annotations

import argparse
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from sharprgb.ocio.convert import convert_image, load_config

REPO = Path(__file__).resolve().parents[1]
CONFIG = REPO / "ocio" / "config.ocio"
CASES = (("ACEScg", "Linear Sharp RGB"), ("ACEScg", "sRGB Encoded Rec.709 (sRGB)"))


def make_image(path: Path, width: int, height: int) -> None:
    """A smooth HDR gradient with noise and a soft alpha, as renders look."""
    rng = np.random.default_rng(0)
    y, x = np.mgrid[0:height, 0:width].astype(np.float32)
    pixels = np.empty((height, width, 4), np.float32)
    pixels[..., 0] = 4 * x / width
    pixels[..., 1] = 2 * y / height
    pixels[..., 2] = 0.5 + 0.5 * np.sin(x / 97) * np.cos(y / 61)
    pixels[..., :3] *= rng.uniform(0.8, 1.2, (height, width, 1)).astype(np.float32)
    pixels[..., 3] = np.clip(1.2 - 0.5 * (x / width + y / height), 0, 1)
    spec = oiio.ImageSpec(width, height, 4, "half")
    spec.attribute("compression", "zip")
    out = oiio.ImageOutput.create(str(path))
    out.open(str(path), spec)
    out.write_image(pixels)
    out.close()


def best_of(functions: dict[str, object], repeats: int) -> dict[str, float]:
    """Best time of each function, the runs interleaved so a load burst hits all alike."""
    times: dict[str, list[float]] = {name: [] for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            times[name].append(time.perf_counter() - start)
    return {name: min(values) for name, values in times.items()}


def pixels_of(path: Path) -> np.ndarray:
    image = oiio.ImageInput.open(str(path))
    data = image.read_image(0, 0, 0, image.spec().nchannels, oiio.FLOAT)
    image.close()
    return data


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--width", type=int, default=3840)
    parser.add_argument("--height", type=int, default=2160)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    oiiotool = shutil.which("oiiotool", path=str(Path(sys.executable).parent)) or "oiiotool"
    sharprgb = shutil.which("sharprgb", path=str(Path(sys.executable).parent)) or "sharprgb"
    config = load_config(CONFIG)

    with tempfile.TemporaryDirectory() as folder:
        folder = Path(folder)
        source = folder / "render.exr"
        make_image(source, args.width, args.height)
        print(f"{args.width}x{args.height} RGBA half EXR (zip), best of {args.repeats}, "
              f"config {CONFIG.relative_to(REPO)}")
        for src, dst in CASES:
            ours, theirs, command = (folder / n for n in ("ours.exr", "oiio.exr", "cli.exr"))
            oiio_args = [oiiotool, "--colorconfig", str(CONFIG), str(source),
                         "--colorconvert", src, dst, "-o", str(theirs)]
            cli_args = [sharprgb, "convert", str(source), str(command), "--from", src,
                        "--to", dst, "--config", str(CONFIG)]
            best = best_of({
                "library": lambda s=src, d=dst, o=ours: convert_image(source, o, s, d,
                                                                      config=config),
                "tool": lambda a=oiio_args: subprocess.run(a, check=True),
                "cli": lambda a=cli_args: subprocess.run(a, check=True, capture_output=True),
            }, args.repeats)
            library, tool, cli = best["library"], best["tool"], best["cli"]
            difference = np.abs(pixels_of(ours) - pixels_of(theirs)).max()
            print(f"\n{src} -> {dst}")
            print(f"  oiiotool --colorconvert     {tool:7.3f} s")
            print(f"  convert_image (library)     {library:7.3f} s   speed vs oiiotool "
                  f"{tool / library:5.2f}x  (target >= 0.90x)")
            print(f"  sharprgb convert (command)  {cli:7.3f} s   speed vs oiiotool "
                  f"{tool / cli:5.2f}x  (includes Python start-up and imports)")
            print(f"  max |ours - oiiotool|       {difference:.2g} (half-float output)")


if __name__ == "__main__":
    main()
