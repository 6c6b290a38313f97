"""Validation renderer timings: prefiltered vs naive RGB shading, spectral vs RGB, full validate.

Prints, from this one run on the ward2002 scene:

* prefiltered RGB shading / naive RGB shading of the same geometry (the paper: 1.00, since
  prefiltering only changes the colors fed to the renderer);
* spectral reference shading / RGB shading (same lighting, same geometry);
* the whole ``sharprgb validate`` (geometry, reference, 35 renders, ΔE, EXR/PNG, figures,
  HTML) at each size, and its ratio to the smallest size.  Target: under 60 s at 512².

    .venv/bin/python benchmarks/render.py [--sizes 512,1024] [--repeat 7]
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time

from sharprgb.render.geometry import compute_view
from sharprgb.render.report import DisplayPipeline, ReportWriter, find_ocio_config
from sharprgb.render.scene import load_scene
from sharprgb.render.shading import render_rgb, render_spectral, rgb_tables, spectral_tables
from sharprgb.render.validate import run_validation
from timing import median_time

TARGET_512_S = 60.0



def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="512,1024", help="validate widths, comma-separated")
    parser.add_argument("--shading-size", type=int, default=512)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--ocio", default=None, help="OCIO config (default: the project's)")
    args = parser.parse_args()

    scene = load_scene("ward2002")
    start = time.perf_counter()
    view = compute_view(scene, args.shading_size)
    geometry = time.perf_counter() - start
    both = (0, 1)
    tungsten = scene.lights[0].illuminant
    prefiltered = rgb_tables(scene, "sharp", "prefiltered", tungsten)
    naive = rgb_tables(scene, "sharp", "naive")
    spectral = spectral_tables(scene)

    # Interleave so drift on a shared machine hits both alike.
    naive_s, prefiltered_s = [], []
    for _ in range(args.repeat):
        naive_s.append(median_time(lambda: render_rgb(view, naive, both), 1))
        prefiltered_s.append(median_time(lambda: render_rgb(view, prefiltered, both), 1))
    naive_t = statistics.median(naive_s)
    prefiltered_t = statistics.median(prefiltered_s)
    spectral_t = median_time(
        lambda: render_spectral(view, spectral, [both]), max(1, args.repeat // 3)
    )
    size = f"{view.width}x{view.height}"
    print(f"geometry ({size}, once per view): {geometry:.2f} s")
    print(f"RGB shading ({size}, both lights): naive {naive_t * 1e3:.1f} ms, "
          f"prefiltered {prefiltered_t * 1e3:.1f} ms")
    print(f"  prefiltered / naive RGB shading: {prefiltered_t / naive_t:.2f}  (paper: 1.00)")
    print(f"spectral reference shading ({spectral.bands} bands): {spectral_t:.2f} s")
    print(f"  spectral / RGB shading: {spectral_t / naive_t:.0f}")

    display = DisplayPipeline(find_ocio_config(args.ocio))
    baseline = None
    for width in (int(s) for s in args.sizes.split(",")):
        with tempfile.TemporaryDirectory(prefix="sharprgb-bench-") as out:
            start = time.perf_counter()
            writer = ReportWriter(out, display)
            result = run_validation(scene, width, image_sink=writer)
            writer.finish(result)
            total = time.perf_counter() - start
        baseline = baseline or (width, total)
        parts = ", ".join(f"{k[:-2]} {v:.1f}" for k, v in result.timings.items() if k != "total_s")
        print(f"validate {width}²: {total:.1f} s ({parts}; rest is writing the report)"
              f"  ratio to {baseline[0]}²: {total / baseline[1]:.2f}")
        if width == 512:
            verdict = "meets" if total < TARGET_512_S else "MISSES"
            print(f"  {verdict} the {TARGET_512_S:.0f} s target for the 512² table")


if __name__ == "__main__":
    main()
