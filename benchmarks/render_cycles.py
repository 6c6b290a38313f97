"""Cycles validation timings (headless Blender, CPU): time per render, and the direct-light table.

Prints, from this one run on the ward2002 scene:

* Blender's start-up with the add-on installed from its zip, and the scene build;
* seconds per Cycles render of one lamp (what the backend renders and sums), as Cycles reports
  it and as the whole job (the add-on's operators, the EXR written and read), its seconds per
  sample per pixel, and its ratio to pyrender's float64 RGB shading of the same colors and
  lamp in this process (the baseline);
* with ``--table``: the whole ``sharprgb validate --backend cycles`` table (every method ×
  every working space of this Blender), split into geometry, renders and ΔE.

    .venv/bin/python benchmarks/render_cycles.py [--resolution 128] [--spp 64] [--table]
        [--blender-version 5.0.1]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from sharprgb.commands.blender import default_config, package_extension
from sharprgb.render.backends import PyrenderBackend
from sharprgb.render.cycles.backend import CyclesBackend, CyclesSettings
from sharprgb.render.scene import load_scene
from sharprgb.render.shading import rgb_tables
from sharprgb.render.validate import run_validation


class _Quiet:
    def start(self, name, total):
        pass

    def advance(self, amount=1):
        pass


def _backend(resolution: int, spp: int, version: str | None) -> tuple[CyclesBackend, float]:
    start = time.perf_counter()
    with tempfile.TemporaryDirectory() as folder:
        zip_path = package_extension(Path(folder) / "sharprgb-blender.zip", default_config())
        backend = CyclesBackend(CyclesSettings(resolution=resolution, spp=spp,
                                               blender_version=version),
                                PyrenderBackend(resolution), zip_path, default_config())
    return backend, time.perf_counter() - start


def _timed_render(backend: CyclesBackend, render, tables, lights) -> tuple[float, float]:
    """(job wall seconds, Cycles' own seconds) of one render not done before."""
    before = backend.timings["cycles_render_s"]
    start = time.perf_counter()
    render(tables, lights)
    return time.perf_counter() - start, backend.timings["cycles_render_s"] - before


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=128)
    parser.add_argument("--spp", type=int, default=64)
    parser.add_argument("--blender-version", default=None)
    parser.add_argument("--table", action="store_true", help="also time the whole table")
    args = parser.parse_args()
    scene = load_scene("ward2002")
    backend, started = _backend(args.resolution, args.spp, args.blender_version)
    try:
        print(f"Blender {backend.info['blender']} started, add-on installed: {started:.2f} s; "
              f"working spaces: {', '.join(backend.spaces)}")
        start = time.perf_counter()
        backend.prepare(scene, _Quiet())
        print(f"pyrender view + scene built in Blender: {time.perf_counter() - start:.2f} s")
        reference = backend.reference
        lamp = (0,)
        pixels = args.resolution * scene.camera.size(args.resolution)[1]
        rows = []
        for space in backend.spaces:
            tables = rgb_tables(scene, space, "prefiltered", scene.lights[0].illuminant)
            job, cycles = _timed_render(backend, backend.render, tables, lamp)
            second_job, second = _timed_render(backend, backend.second_render, tables, lamp)
            start = time.perf_counter()
            reference.render(tables, lamp)
            baseline = time.perf_counter() - start
            rows.append((space, job, cycles, second_job, second, baseline))
        print(f"\none lamp, {args.resolution}² ({pixels} pixels), {args.spp} spp; baseline: "
              "pyrender's RGB shading of the same colors")
        print("space     job s   Cycles s  µs/spp/px  2nd seed job s  pyrender s  "
              "Cycles / pyrender")
        for space, job, cycles, second_job, _second, baseline in rows:
            per = cycles / args.spp / pixels * 1e6
            print(f"{space:8s} {job:6.2f}   {cycles:7.2f}   {per:8.3f}   {second_job:13.2f}  "
                  f"{baseline:10.4f}  {cycles / baseline:14.0f}")
        if args.table:
            backend.close()
            backend, started = _backend(args.resolution, args.spp, args.blender_version)
            start = time.perf_counter()
            result = run_validation(scene, args.resolution, spaces=list(backend.spaces),
                                    backend=backend)
            total = time.perf_counter() - start
            timings = result.timings
            print(f"\nwhole table: {len(result.rows)} comparisons ({', '.join(backend.spaces)}) "
                  f"in {total + started:.1f} s: Blender start {started:.1f}, geometry "
                  f"{timings['geometry_s']:.1f}, renders {timings['rgb_shading_s']:.1f} (Cycles "
                  f"{timings['cycles_render_s']:.1f}, with the noise floor's second seeds), "
                  f"ΔE {timings['delta_e_s']:.1f}; noise floor ΔE94 p98 "
                  f"{result.noise_floor['de94_p98']:.2f}")
    finally:
        backend.close()


if __name__ == "__main__":
    main()
