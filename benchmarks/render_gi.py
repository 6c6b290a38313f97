"""Path-traced validation timings (Mitsuba 3, LLVM): time per spp per render, and the GI table.

Prints, from this one run on the ward2002 scene:

* seconds per sample per pixel of one spectral and one RGB render at the given width (after
  their JIT compile, which is reported on its own), and the spectral / RGB ratio;
* the cost of a parameter update (new material colors, no recompile) against a fresh scene;
* the whole ``sharprgb validate --backend mitsuba`` at the given width and samples, split
  into scene set-up, references, RGB renders and ΔE, and the projected time of the final
  quality (16384 / 8192 spp) from the measured per-spp rates.

    .venv/bin/python benchmarks/render_gi.py [--resolution 128] [--spp 64] [--table]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from sharprgb.illuminants import get_illuminant
from sharprgb.render.doc_gi_final import FINAL_SETTINGS
from sharprgb.render.mitsuba.backend import QUALITY, MitsubaBackend, MitsubaSettings
from sharprgb.render.mitsuba.scene_dict import (
    RGB_VARIANT,
    SPECTRAL_VARIANT,
    rgb_scene_dict,
    spectral_scene_dict,
)
from sharprgb.render.scene import load_scene
from sharprgb.render.shading import rgb_tables
from sharprgb.render.validate import run_validation


class _Quiet:
    def start(self, name, total):
        pass

    def advance(self, amount=1):
        pass


def _per_spp(mi, build, variant: str, spp: int) -> tuple[float, float]:
    mi.set_variant(variant)
    start = time.perf_counter()
    scene = mi.load_dict(build())
    np.asarray(mi.render(scene, spp=spp, seed=0))
    first = time.perf_counter() - start
    start = time.perf_counter()
    np.asarray(mi.render(scene, spp=spp, seed=1))
    return first, (time.perf_counter() - start) / spp


def _single_lamp_renders(scene) -> int:
    """(color set, lamp) pairs the default GI table renders (what the backend caches by)."""
    from sharprgb.render.validate import (
        DEFAULT_SPACES,
        _adapt_variants,
        comparison_cases,
        light_groups,
    )

    pairs = set()
    for case in comparison_cases(scene):
        for space in DEFAULT_SPACES:
            adapts = ["sharp"] if case.method == "naive" else _adapt_variants(
                space, ("sharp", "space"))
            for adapt in adapts:
                if case.method == "groups":
                    for illuminant, lamps in light_groups(scene, case.light_indices):
                        pairs.update((space, "groups", illuminant.name, adapt, lamp)
                                     for lamp in lamps)
                else:
                    dominant = None if case.dominant is None else case.dominant.name
                    pairs.update((space, case.method, dominant, adapt, lamp)
                                 for lamp in case.light_indices)
    return len(pairs)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--resolution", type=int, default=128)
    parser.add_argument("--spp", type=int, default=64, help="spp of the timed renders")
    parser.add_argument("--table", action="store_true",
                        help="also time the whole GI table at --spp (reference 2x)")
    args = parser.parse_args()

    scene = load_scene("ward2002")
    backend = MitsubaBackend(MitsubaSettings(resolution=args.resolution))
    mi = backend.mi
    width, height = scene.camera.size(args.resolution)
    first_s, spectral = _per_spp(mi, lambda: spectral_scene_dict(
        mi, scene, 0, width, height, args.spp, 16), SPECTRAL_VARIANT, args.spp)
    first_r, rgb = _per_spp(mi, lambda: rgb_scene_dict(
        mi, scene, 0, width, height, args.spp, 16), RGB_VARIANT, args.spp)
    print(f"{width}x{height}, full GI (max depth 16), {args.spp} spp per call")
    print(f"  spectral: {spectral * 1e3:.2f} ms per spp (first call with load + JIT "
          f"{first_s:.2f} s)")
    print(f"  RGB:      {rgb * 1e3:.2f} ms per spp (first call with load + JIT {first_r:.2f} s)")
    print(f"  spectral / RGB: {spectral / rgb:.2f}")

    backend.prepare(scene, _Quiet())
    tables = [rgb_tables(scene, space, "prefiltered", get_illuminant("A"))
              for space in ("sharp", "srgb")]
    backend.settings = MitsubaSettings(resolution=args.resolution, spp_reference=args.spp,
                                       spp_rgb=args.spp, pass_spp=args.spp)
    start = time.perf_counter()
    backend.render(tables[0], (0,))
    warm = time.perf_counter() - start
    start = time.perf_counter()
    backend.render(tables[1], (0,))
    update = time.perf_counter() - start
    print(f"  new colors by parameter update: {update:.2f} s for {len(scene.lights)} lights "
          f"(first, with JIT: {warm:.2f} s); update / first: {update / warm:.2f}")

    renders_rgb = _single_lamp_renders(scene)
    print(f"  the GI table needs {renders_rgb} single-lamp RGB renders and 4 spectral ones")
    committed = (FINAL_SETTINGS["spp_reference"], FINAL_SETTINGS["spp_rgb"])
    for label, (spp_reference, spp_rgb) in (("--quality final", QUALITY["final"]),
                                            ("the committed final table", committed)):
        projected = 4 * spp_reference * spectral + renders_rgb * spp_rgb * rgb
        print(f"  projected {label} ({spp_reference}/{spp_rgb} spp): {projected / 60:.1f} min "
              f"of rendering (target 20 min)")

    if args.table:
        settings = MitsubaSettings(resolution=args.resolution, spp_reference=2 * args.spp,
                                   spp_rgb=args.spp, pass_spp=args.spp)
        table_backend = MitsubaBackend(settings)
        start = time.perf_counter()
        result = run_validation(scene, backend=table_backend, adapt_in=("sharp", "space"))
        total = time.perf_counter() - start
        t = result.timings
        print(f"GI table, {len(result.rows)} rows: {total:.1f} s = set-up "
              f"{t['compile_and_load_s']:.1f} + references {t['reference_s']:.1f} + RGB "
              f"{t['rgb_s']:.1f} + ΔE {t['delta_e_s']:.1f} s")


if __name__ == "__main__":
    main()
