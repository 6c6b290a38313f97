"""Validation renderer timings: the whole ``sharprgb validate`` by stage, and what made it fast.

Prints, from this one run on the ward2002 scene (wall and process CPU seconds, and the load
average, since the development machine's 2 cores are shared):

* the command ``make demo`` runs (``sharprgb validate --out DIR``, 512², 471 bands), timed as
  a child process, against the 20 s target;
* the same run in this process by stage: geometry, spectral reference, RGB shading, ΔE,
  queueing images, and the report (figures, tables, HTML, the last images);
* in-process ratios against the way each stage was done before, on the same data:
  thin (P, 2) x (2, 3) products with OpenBLAS's default threads / with one; PNG previews with
  libpng's default filters / with ``PNG_SETTINGS``; ΔE maps in one colour-science call / in
  row chunks on threads; a 40-panel ΔE figure as a constrained-layout subplot grid / as one
  mosaic image;
* prefiltered / naive RGB shading (the paper: 1.00) and spectral / RGB shading.

    .venv/bin/python benchmarks/render.py [--sizes 512] [--repeat 5] [--skip-command]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from sharprgb.render.geometry import compute_view
from sharprgb.render.report import (
    PNG_SETTINGS,
    DisplayPipeline,
    ReportWriter,
    find_ocio_config,
    write_png,
)
from sharprgb.render.report_figures import _error_maps, thumbnail
from sharprgb.render.scene import load_scene
from sharprgb.render.shading import render_rgb, render_spectral, rgb_tables, spectral_tables
from sharprgb.render.validate import run_validation
from sharprgb.render.validate_cases import _lab, delta_e_maps
from sharprgb.spaces import get_space
from timing import median_time

TARGET_S = 20.0
ROOT = Path(__file__).resolve().parents[1]


def _clock() -> tuple[float, float]:
    return time.perf_counter(), time.process_time()


def _since(start: tuple[float, float]) -> str:
    wall, cpu = _clock()
    return f"{wall - start[0]:.1f} s wall, {cpu - start[1]:.1f} s CPU"


def _ratio(label: str, before, after, repeat: int) -> None:
    """Median times of two ways of doing the same work, interleaved, and their ratio."""
    first, second = [], []
    for _ in range(repeat):
        first.append(median_time(before, 1))
        second.append(median_time(after, 1))
    a, b = statistics.median(first), statistics.median(second)
    print(f"  {label}: {a * 1e3:.0f} ms / {b * 1e3:.0f} ms = {a / b:.1f}")


def time_command(out: str) -> None:
    """The whole command as ``make demo`` runs it, imports included."""
    env = {**os.environ, "PYOPENGL_PLATFORM": "egl"}
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run([str(Path(sys.executable).with_name("sharprgb")), "validate", "--quiet",
                    "--out", out], check=True, env=env)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    verdict = "meets" if wall <= TARGET_S else "MISSES"
    print(f"sharprgb validate --out DIR (512², as make demo): {wall:.1f} s wall, {cpu:.1f} s "
          f"CPU; {verdict} the {TARGET_S:.0f} s target")


def time_stages(scene, width: int, display) -> tuple:
    """One validate in this process, by stage."""
    with tempfile.TemporaryDirectory(prefix="sharprgb-bench-") as out:
        writer = ReportWriter(out, display)
        start = _clock()
        result = run_validation(scene, width, image_sink=writer)
        run = _since(start)
        report = _clock()
        writer.finish(result)
        report = _since(report)
        total = _since(start)
    stages = ", ".join(f"{key[:-2].replace('_', ' ')} {value:.1f}"
                       for key, value in result.timings.items()
                       if key.endswith("_s") and key != "total_s")
    print(f"validate {width}² in this process: {total} (run_validation {run}: {stages} s "
          f"wall; report {report})")
    return result, writer


def grid_figure(plt, maps: list[np.ndarray], rows: int, columns: int, path: Path) -> None:
    """The ΔE figure as it was drawn before: a subplot grid under constrained layout."""
    figure, axes = plt.subplots(rows, columns, figsize=(1.6 * columns + 0.9, 1.6 * rows + 0.5),
                                squeeze=False, constrained_layout=True)
    for index, axis in enumerate(axes.flat):
        axis.set_xticks([])
        axis.set_yticks([])
        image = axis.imshow(maps[index], cmap="inferno", vmin=0, vmax=10,
                            interpolation="nearest")
        axis.set_title(f"space {index}: 0.00 / 0.00", fontsize=7)
        if index % columns == 0:
            axis.set_ylabel("method", fontsize=7)
    figure.colorbar(image, ax=axes, shrink=0.8, extend="max").set_label("ΔE*94")
    figure.suptitle("ΔE*94 per pixel")
    figure.savefig(path, dpi=110, metadata={"Software": None})
    plt.close(figure)


def ratios(scene, view, result, writer, repeat: int) -> None:
    """Each change against the way it was done before, on the same data."""
    import matplotlib
    from threadpoolctl import threadpool_limits

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    print("before / after, same data, this process:")
    colors = np.ascontiguousarray(np.random.default_rng(0).random((view.direct.shape[1], 3)))
    with threadpool_limits(1, user_api="blas"):
        one = median_time(lambda: view.direct @ colors, repeat)
    default = median_time(lambda: view.direct @ colors, repeat)
    print(f"  (P, 2) @ (2, 3) with OpenBLAS's default threads / one thread: {default * 1e3:.0f} "
          f"ms / {one * 1e3:.0f} ms = {default / one:.1f}")

    rng = np.random.default_rng(1)
    preview = np.clip(writer.display.to_display(
        np.full((view.height, view.width, 3), 0.18) * rng.uniform(0.5, 1.5, (view.height,
                                                                            view.width, 1)),
        get_space("sharp").ocio_name), 0, 1)
    with tempfile.TemporaryDirectory() as folder:
        plain = Path(folder) / "plain.png"

        def default_png() -> None:
            import OpenImageIO as oiio

            spec = oiio.ImageSpec(view.width, view.height, 3, "uint8")
            output = oiio.ImageOutput.create(str(plain))
            output.open(str(plain), spec)
            output.write_image(np.ascontiguousarray(preview, dtype=np.float32))
            output.close()

        _ratio(f"PNG preview, libpng defaults / {PNG_SETTINGS}", default_png,
               lambda: write_png(Path(folder) / "set.png", preview), repeat)

    from sharprgb.colorimetry import display_white_XYZ

    white = display_white_XYZ("D65")
    rgb = render_rgb(view, rgb_tables(scene, "srgb", "naive"), (0, 1))
    lab = _lab(rgb, 1.0, white)
    lab_test = _lab(rgb * 1.01, 1.0, white)

    def one_call():
        import warnings

        import colour

        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            colour.delta_E(lab, lab_test, method="CIE 1994")
            colour.delta_E(lab, lab_test, method="CIE 2000")

    _ratio(f"ΔE94 + ΔE2000 maps, one call / row chunks on {os.cpu_count()} threads", one_call,
           lambda: delta_e_maps(lab, lab_test), max(1, repeat // 2))

    lighting = writer.renders[-1]["lighting"]
    renders = [r for r in writer.renders if r["lighting"] == lighting]
    cases = list(dict.fromkeys((r["method"], r["dominant"]) for r in renders))
    maps = [thumbnail(writer._de94[r["key"]]) for r in renders]
    with tempfile.TemporaryDirectory() as folder, plt.rc_context({"font.size": 8}):
        figures = Path(folder)
        _ratio(f"ΔE94 figure of '{lighting}' ({len(renders)} panels), constrained-layout "
               "subplot grid / one mosaic image",
               lambda: grid_figure(plt, maps, len(cases), len(result.spaces),
                                   figures / "grid.png"),
               lambda: _error_maps(plt, result, writer.renders, lighting, "de94",
                                   writer._de94, figures / "mosaic.png"), max(1, repeat // 2))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="512", help="validate widths, comma-separated")
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--skip-command", action="store_true",
                        help="do not time the command as a child process")
    parser.add_argument("--ocio", default=None, help="OCIO config (default: the project's)")
    args = parser.parse_args()
    print(f"load average before: {' '.join(f'{v:.2f}' for v in os.getloadavg())}; "
          f"{os.cpu_count()} cores")
    if not args.skip_command:
        with tempfile.TemporaryDirectory(prefix="sharprgb-bench-") as out:
            time_command(out)

    scene = load_scene("ward2002")
    display = DisplayPipeline(find_ocio_config(args.ocio))
    widths = [int(s) for s in args.sizes.split(",")]
    baseline = None
    for width in widths:
        start = time.perf_counter()
        result, writer = time_stages(scene, width, display)
        total = time.perf_counter() - start
        baseline = baseline or (width, total)
        if width != baseline[0]:
            print(f"  ratio to {baseline[0]}²: {total / baseline[1]:.2f}")

    view = compute_view(scene, widths[0])
    ratios(scene, view, result, writer, args.repeat)

    both = (0, 1)
    tungsten = scene.lights[0].illuminant
    prefiltered = rgb_tables(scene, "sharp", "prefiltered", tungsten)
    naive = rgb_tables(scene, "sharp", "naive")
    spectral = spectral_tables(scene)
    naive_s, prefiltered_s = [], []
    from threadpoolctl import threadpool_limits

    with threadpool_limits(1, user_api="blas"):  # as run_validation shades
        for _ in range(args.repeat):  # interleaved: drift on a shared machine hits both alike
            naive_s.append(median_time(lambda: render_rgb(view, naive, both), 1))
            prefiltered_s.append(median_time(lambda: render_rgb(view, prefiltered, both), 1))
        spectral_t = median_time(lambda: render_spectral(view, spectral, [both]), 1)
    naive_t, prefiltered_t = statistics.median(naive_s), statistics.median(prefiltered_s)
    print(f"RGB shading ({view.width}x{view.height}, both lights): naive {naive_t * 1e3:.1f} "
          f"ms, prefiltered {prefiltered_t * 1e3:.1f} ms; prefiltered / naive "
          f"{prefiltered_t / naive_t:.2f} (paper: 1.00)")
    print(f"spectral reference shading ({spectral.bands} bands): {spectral_t:.2f} s; "
          f"spectral / RGB {spectral_t / naive_t:.0f}")
    print(f"load average after: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
