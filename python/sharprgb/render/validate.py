"""The comparisons: every RGB render of a scene against its spectral reference, in ΔE94 and ΔE2000.

For each lighting of the scene (for ``ward2002``: fluorescent, tungsten, both) the spectral
reference is rendered once; then, in every rendering space, the scene is rendered

* **naive**: materials as under equal energy, lights in their own colors; the image is
  white-balanced *after* rendering by a Sharp von Kries step from the lighting's white;
* **prefiltered**, once for each distinct illuminant of the lighting as the dominant one:
  materials and lights from :mod:`sharprgb.prefilter`, white-balanced *before* rendering
  (``xyz``: after, from the dominant's white, as the paper's XYZ method prescribes);
* **groups** (prefiltered, per-illuminant light groups), for a lighting of several spectra:
  one render per spectrum with only its lamps on and the materials prefiltered for it, all
  balanced from the lighting's combined white
  (:func:`sharprgb.prefilter.light_group_transform`), summed; direct light is then exact
  under every lamp.

The white a naive render with several lights is balanced from is their *combined* white: the
XYZ of their unit-luminance spectra weighted by luminous power (the white a camera would
measure off a grey card lit by all of them).  The reference of each comparison is the
spectral XYZ taken through the same von Kries step from the same white, so the comparison
measures the rendering, not the white balance.

Errors are per pixel, in CIELAB relative to the display white (D65) scaled to ``Y_n``, the
99th percentile of the reference luminance of that lighting (the same for every method and
space of the lighting, and the exposure of the previews).
"""

from __future__ import annotations

import functools
import time
from collections.abc import Callable, Sequence

import colour
import numpy as np

from sharprgb.colorimetry import display_white_XYZ
from sharprgb.errors import SharpRGBError
from sharprgb.prefilter import ADAPT_IN_SPACE, display_matrix, get_cat
from sharprgb.render.backends import Backend, PyrenderBackend
from sharprgb.render.scene import Scene
from sharprgb.render.shading import rgb_tables
from sharprgb.render.validate_cases import (  # noqa: F401  (re-exported: the public names)
    PAPER_TABLE1,
    PAPER_TABLE1_AVERAGE,
    Case,
    Row,
    ValidationResult,
    _apply,
    _lab,
    _slug,
    _stats,
    combined_white,
    comparison_cases,
    delta_e_maps,
    light_groups,
)
from sharprgb.spaces import get_space, matrix_adaptation

__all__ = [
    "DEFAULT_SPACES",
    "EXACTNESS_THRESHOLD",
    "LAB_WHITE_PERCENTILE",
    "PAPER_TABLE1",
    "Case",
    "Row",
    "ValidationResult",
    "comparison_cases",
    "combined_white",
    "run_validation",
    "delta_e_maps",
]

#: Rendering spaces compared by default, in report order.
DEFAULT_SPACES: tuple[str, ...] = ("xyz", "srgb", "sharp", "acescg", "rec2020")

#: Largest ΔE94 allowed where the theory says prefiltering is exact.
EXACTNESS_THRESHOLD = 1e-3

#: The Lab white's luminance: this percentile of the reference luminance.
LAB_WHITE_PERCENTILE = 99.0

def _check_spaces(spaces: Sequence[str]) -> tuple[str, ...]:
    keys = []
    for name in spaces:
        key = get_space(name).key
        if key == "sharp-e":
            raise SharpRGBError(
                "sharp-e is not white-balanced and cannot be a prefiltered rendering space "
                "here; use sharp"
            )
        if key not in keys:
            keys.append(key)
    if not keys:
        raise SharpRGBError("no rendering spaces given")
    return tuple(keys)


ImageSink = Callable[..., None]

#: White-balance variants of the prefiltered method: von Kries in Sharp (the paper's), or in
#: the rendering space's own primaries (``space``, for the spaces where the two differ).
ADAPT_IN = ("sharp", ADAPT_IN_SPACE)


def _adapt_variants(space: str, adapt_in: Sequence[str]) -> list[str]:
    """The white balances a prefiltered render in ``space`` is compared with."""
    variants = []
    for adapt in adapt_in:
        if adapt == ADAPT_IN_SPACE and space in ("sharp", "xyz"):
            adapt = "sharp"  # Sharp's own primaries are Sharp; XYZ is balanced after rendering
        if adapt not in variants:
            variants.append(adapt)
    return variants


def _delta_e_stats(de94: np.ndarray, de2000: np.ndarray) -> dict:
    p94 = np.percentile(de94, [50, 98])
    p2000 = np.percentile(de2000, [50, 98])
    return {"de94_p50": float(p94[0]), "de94_p98": float(p94[1]),
            "de2000_p50": float(p2000[0]), "de2000_p98": float(p2000[1])}


def _one_blas_thread(function):
    """Run ``function`` with OpenBLAS on one thread.

    The shading's products are thin ((P, 2) by (2, 3)); on them OpenBLAS's worker threads
    only spin, and on a busy 2-core machine they made each product ~10x slower.
    """

    @functools.wraps(function)
    def wrapper(*args, **kwargs):
        from threadpoolctl import threadpool_limits

        with threadpool_limits(1, user_api="blas"):
            return function(*args, **kwargs)

    return wrapper


@_one_blas_thread
def run_validation(
    scene: Scene,
    resolution: int = 512,
    bands: int | None = None,
    spaces: Sequence[str] = DEFAULT_SPACES,
    display_white: str = "D65",
    observer: str = "1931",
    image_sink: ImageSink | None = None,
    progress=None,
    backend: Backend | None = None,
    adapt_in: Sequence[str] = ("sharp",),
) -> ValidationResult:
    """Render ``scene`` spectrally and in RGB and measure every comparison.

    Parameters
    ----------
    scene
        A loaded scene (:func:`sharprgb.render.scene.load_scene`).
    resolution
        Image width in pixels (height from the camera's aspect), for the default backend.
    bands
        ``None``: the spectral reference uses every sample of the 1 nm integration grid;
        ``N``: N box bands over 380-720 nm (69 is the paper's sampling); default backend.
    spaces
        Rendering spaces to compare (keys or names from :mod:`sharprgb.spaces`).
    image_sink
        Called as ``image_sink(kind=..., key=..., space=..., display_xyz=..., white_Y=...,
        de94=..., de2000=..., case=..., shape=...)`` for the reference (``kind="reference"``)
        and every render (``kind="render"``), so a report can write them as they come.
    progress
        Optional object with ``start(name, total)`` and ``advance(amount=1)``.
    backend
        The renderer (:mod:`sharprgb.render.backends`); default
        :class:`~sharprgb.render.backends.PyrenderBackend` at ``resolution`` and ``bands``.
    adapt_in
        White balances of the prefiltered renders: ``sharp`` (von Kries in Sharp, then into
        the space: the paper's) and/or ``space`` (von Kries in the space's own primaries).

    Returns
    -------
    ValidationResult

    Examples
    --------
    >>> from sharprgb.render.scene import load_scene
    >>> result = run_validation(load_scene("ward2002"), resolution=16, spaces=["sharp", "srgb"])
    >>> result.exactness["passed"], len(result.rows)
    (True, 16)
    """
    spaces = _check_spaces(spaces)
    for adapt in adapt_in:
        if adapt not in ADAPT_IN:
            raise SharpRGBError(f'adapt-in must be one of {", ".join(ADAPT_IN)}, not "{adapt}"')
    progress = progress or _Silent()
    backend = backend or PyrenderBackend(resolution, bands, observer)
    timings: dict[str, float] = {}
    start = time.perf_counter()
    frame = backend.prepare(scene, progress)
    timings["geometry_s"] = time.perf_counter() - start
    height, width = frame.height, frame.width
    cases = comparison_cases(scene, observer)

    start = time.perf_counter()
    lightings = list(scene.lightings)
    names = [light.name for light in scene.lights]
    light_sets = [tuple(names.index(n) for n in lighting.lights) for lighting in lightings]
    references = backend.references(light_sets, progress)
    seconds = backend.second_references(light_sets)
    timings["spectral_s"] = time.perf_counter() - start

    white = display_white_XYZ(display_white, observer)
    white_Y = {
        lighting.name: float(np.percentile(ref[:, 1], LAB_WHITE_PERCENTILE))
        for lighting, ref in zip(lightings, references, strict=True)
    }
    for name, value in white_Y.items():
        if not value > 0:
            raise SharpRGBError(f'lighting "{name}" leaves the image black: check the lights')
    reference_of = {lighting.name: ref for lighting, ref in zip(lightings, references, strict=True)}
    second_of = None if seconds is None else {
        lighting.name: ref for lighting, ref in zip(lightings, seconds, strict=True)
    }

    surface = frame.surface
    conductor = np.array([scene.materials[s.material].kind == "conductor"
                          for s in scene.surfaces] + [False])
    gold = conductor[surface]
    pixel_lights = frame.pixel_lights
    noisy = hasattr(backend, "second_render")  # renders with their own noise (Cycles)

    rows: list[Row] = []
    exact_cases: list[dict] = []
    by_surface: list[dict] = []
    noise_cases: list[dict] = []
    surface_names = [s.name for s in scene.surfaces]
    surface_pixels = [np.flatnonzero(surface == i) for i in range(len(surface_names))]
    timings["rgb_shading_s"] = 0.0
    timings["delta_e_s"] = 0.0
    timings["image_sink_s"] = 0.0
    row_timings: list[dict] = []
    references_sent: set[str] = set()
    total = sum(len(_adapt_variants(space, adapt_in)) if case.method != "naive" else 1
                for case in cases for space in spaces)
    progress.start("RGB renders", total)
    for case in cases:
        Y_n = white_Y[case.lighting.name]
        other_light = np.zeros(frame.pixels, dtype=bool)
        if case.dominant is not None and pixel_lights is not None:
            for index in case.light_indices:
                if scene.lights[index].illuminant.name != case.dominant.name:
                    other_light |= pixel_lights[:, index]
        lab_references: dict[tuple[str, str], np.ndarray] = {}
        for space in spaces:
            variants = _adapt_variants(space, adapt_in) if case.method != "naive" \
                else ["sharp"]
            for adapt in variants:
                # The reference goes through the same von Kries as the render (in Sharp, or in
                # the space's primaries), so the comparison measures rendering, not balance.
                cone = "sharp" if adapt == "sharp" else space
                if (cone, adapt) not in lab_references:
                    adaptation = matrix_adaptation(
                        case.white / case.white[1], white, get_cat(adapt, space))
                    reference_xyz = _apply(reference_of[case.lighting.name], adaptation)
                    lab_references[(cone, adapt)] = _lab(reference_xyz, Y_n, white)
                    reference_key = (f"reference_{_slug(case.lighting.name)}_"
                                     f"{_slug(case.white_name)}-white")
                    if adapt != "sharp":
                        reference_key += f"_{_slug(space)}-balance"
                    if image_sink is not None and reference_key not in references_sent:
                        references_sent.add(reference_key)
                        t0 = time.perf_counter()
                        image_sink(kind="reference", key=reference_key, space="xyz",
                                   display_xyz=reference_xyz, white_Y=Y_n, de94=None,
                                   de2000=None, case=case, shape=(height, width))
                        timings["image_sink_s"] += time.perf_counter() - t0
                    if second_of is not None and adapt == "sharp" and not any(
                            n["lighting"] == case.lighting.name
                            and n["white"] == case.white_name for n in noise_cases):
                        second_lab = _lab(_apply(second_of[case.lighting.name], adaptation), Y_n,
                                          white)
                        noise_cases.append({
                            "lighting": case.lighting.name, "white": case.white_name,
                            **_delta_e_stats(*delta_e_maps(lab_references[(cone, adapt)],
                                                           second_lab)),
                        })
                lab_reference = lab_references[(cone, adapt)]
                t0 = time.perf_counter()
                if case.method == "groups":
                    rendered = np.zeros((frame.pixels, 3))
                    render_s = 0.0
                    for illuminant, lamps in light_groups(scene, case.light_indices):
                        rgb_table = rgb_tables(scene, space, "groups", illuminant, display_white,
                                               adapt, observer, scene_white=case.white)
                        rendered += backend.render(rgb_table, lamps)
                        render_s += backend.render_seconds(rgb_table, lamps)
                else:
                    rgb_table = rgb_tables(scene, space, case.method, case.dominant,
                                           display_white, adapt, observer)
                    rendered = backend.render(rgb_table, case.light_indices)
                    render_s = backend.render_seconds(rgb_table, case.light_indices)
                timings["rgb_shading_s"] += time.perf_counter() - t0
                t0 = time.perf_counter()
                balance = "naive" if case.method == "naive" else "prefiltered"
                to_display = display_matrix(space, balance, case.white, display_white, adapt,
                                            observer)
                display_xyz = _apply(rendered, to_display)
                de94, de2000 = delta_e_maps(lab_reference, _lab(display_xyz, Y_n, white))
                timings["delta_e_s"] += time.perf_counter() - t0
                stats = _delta_e_stats(de94, de2000)
                if second_of is None and noisy and adapt == "sharp" and \
                        case.method != "groups" and not any(
                            n["lighting"] == case.lighting.name
                            and n["white"] == case.white_name for n in noise_cases):
                    # A noisy renderer against an exact reference: its noise is the ΔE between
                    # two renders of the same colors with independent random numbers.
                    second = backend.second_render(rgb_table, case.light_indices)
                    noise_cases.append({
                        "lighting": case.lighting.name, "white": case.white_name,
                        "space": space, **_delta_e_stats(*delta_e_maps(
                            _lab(display_xyz, Y_n, white),
                            _lab(_apply(second, to_display), Y_n, white))),
                    })
                dominant = None if case.dominant is None else case.dominant.name
                rows.append(Row(
                    lighting=case.lighting.name,
                    method=case.method,
                    dominant=dominant,
                    space=space,
                    de94_max=float(de94.max()),
                    adapt_in=adapt,
                    **stats,
                ))
                row_timings.append({"lighting": case.lighting.name, "method": case.method,
                                    "dominant": dominant, "space": space, "adapt_in": adapt,
                                    "render_s": render_s})
                by_surface.append({
                    "lighting": case.lighting.name,
                    "method": case.method,
                    "dominant": dominant,
                    "space": space,
                    **({"adapt_in": adapt} if adapt != "sharp" else {}),
                    "surfaces": {
                        name: _stats(de94[pixels])
                        for name, pixels in zip(surface_names, surface_pixels, strict=True)
                        if pixels.size
                    },
                })
                if case.method != "naive" and adapt == "sharp":
                    # Light groups light every pixel only by lamps its pass was prefiltered for.
                    expected = ~gold & ~other_light
                    gold_table = None
                    if case.method == "prefiltered" and hasattr(backend, "gold_with_table") \
                            and gold.any():
                        tabled = backend.gold_with_table(rgb_table, case.light_indices)
                        chosen = gold & ~other_light  # ΔE on these pixels only: it is the cost
                        de94_table, _ = delta_e_maps(
                            lab_reference[chosen],
                            _lab(_apply(tabled[chosen], to_display), Y_n, white))
                        gold_table = _stats(de94_table)
                    exact_cases.append({
                        "lighting": case.lighting.name,
                        "dominant": case.white_name if case.dominant is None
                        else case.dominant.name,
                        "method": case.method,
                        "space": space,
                        "expected_exact": _stats(de94[expected]),
                        "gold": _stats(de94[gold]),
                        "gold_lit_by_dominant": _stats(de94[gold & ~other_light]),
                        **({"gold_fresnel_table": gold_table} if gold_table else {}),
                        "other_light": _stats(de94[other_light & ~gold]),
                    })
                if image_sink is not None:
                    suffix = "" if adapt == "sharp" else f"_{_slug(space)}-balance"
                    t0 = time.perf_counter()
                    image_sink(kind="render", key=f"{case.key}_{space}{suffix}", space=space,
                               display_xyz=display_xyz, white_Y=Y_n, de94=de94, de2000=de2000,
                               case=case, shape=(height, width))
                    timings["image_sink_s"] += time.perf_counter() - t0
                progress.advance()
    exactness = _exactness(exact_cases, bands, pixel_lights is not None, noisy)
    geometry = {
        **frame.geometry,
        "gold_pixels": int(gold.sum()),
        "surface_pixels": {
            name: int(pixels.size)
            for name, pixels in zip(surface_names, surface_pixels, strict=True)
        },
    }
    lab_white = {
        "display_white": display_white,
        "xy": [float(v) for v in colour.XYZ_to_xy(white)],
        "Y_percentile": LAB_WHITE_PERCENTILE,
        "Y_n": white_Y,
    }
    noise_floor = None
    if noise_cases:
        noise_floor = {
            "method": getattr(backend, "noise_method",
                              "the spectral reference rendered twice with independent random "
                              "numbers; ΔE between the two, per lighting and white; "
                              "differences between table cells below the worst of these are "
                              "ties"),
            "cases": noise_cases,
            **{key: max(n[key] for n in noise_cases)
               for key in ("de94_p50", "de94_p98", "de2000_p50", "de2000_p98")},
        }
    timings["total_s"] = sum(timings.values())
    timings["rows"] = row_timings
    timings.update(getattr(backend, "timings", {}))
    return ValidationResult(
        scene=scene.name,
        resolution=(width, height),
        bands=frame.spectral.get("bands"),
        spaces=spaces,
        rows=rows,
        exactness=exactness,
        lab_white=lab_white,
        geometry=geometry,
        spectral=frame.spectral,
        by_surface=by_surface,
        timings=timings,
        settings=frame.settings,
        noise_floor=noise_floor,
        conductor_fits=list(getattr(backend, "conductor_fits", {}).values()),
    )


def _exactness(exact_cases: list[dict], bands: int | None, classes_known: bool,
               noisy: bool = False) -> dict:
    worst = max([c["expected_exact"]["de94_max"] or 0.0 for c in exact_cases], default=0.0)
    # The bound is a property of the reference integrating on the prefilter's own grid; with
    # coarse box bands the same numbers measure the coarser quadrature instead.  With global
    # illumination no pixel is exact by construction (every light reaches it by some path).
    # A path-traced render against the exact reference is exact only to within its noise.
    applies = bands is None and classes_known and not noisy
    exactness = {
        "threshold_de94": EXACTNESS_THRESHOLD,
        "applies": applies,
        "passed": bool(worst < EXACTNESS_THRESHOLD) if applies else None,
        "worst_de94": worst,
        "classes": {
            "expected_exact": "not gold, and every light reaching the pixel (directly or in a "
                              "mirror) has the dominant illuminant's spectrum",
            "gold": "the conductor's pixels (colored specular: approximate in RGB)",
            "other_light": "non-gold pixels lit partly or wholly by a non-dominant illuminant",
        },
        "cases": exact_cases,
    }
    if not classes_known:
        exactness["classes"]["expected_exact"] = (
            "every non-gold pixel: with interreflections no pixel is exact by construction, "
            "so these numbers are errors, not a check"
        )
    if noisy:
        exactness["noisy_renders"] = ("the RGB renders are path traced: compare expected_exact "
                                      "with the noise floor, not with the threshold")
    return exactness


class _Silent:
    def start(self, name: str, total: int) -> None:
        pass

    def advance(self, amount: int = 1) -> None:
        pass
