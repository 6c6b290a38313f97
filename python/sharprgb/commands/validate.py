"""``sharprgb validate``: render a scene spectrally and in RGB, and report the errors."""

from __future__ import annotations

import argparse
import time

from sharprgb.errors import SharpRGBError

DEFAULT_OUT = "out/validation"
#: Default image width per backend.
DEFAULT_RESOLUTION = {"pyrender": 512, "mitsuba": 128, "cycles": 128}
#: Most pixels a run may ask for: the pyrender backend holds about 5 KB per pixel.
MAX_PIXELS = {"pyrender": 2048 * 2048, "mitsuba": 1024 * 1024, "cycles": 1024 * 1024}
#: Rendering spaces compared by default (cycles: every working space its Blender offers).
DEFAULT_SPACES = "xyz,srgb,sharp,acescg,rec2020"


def _bands(text: str) -> int | None:
    value = text.strip().lower()
    if value in ("1nm", "full", "all", "grid"):
        return None
    try:
        bands = int(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected a number of bands (69 = the paper's 5 nm) or 1nm, not {text!r}"
        ) from None
    if bands < 3:
        raise argparse.ArgumentTypeError(f"need at least 3 bands, got {bands}")
    return bands


def _positive(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, got {value}")
    return value


def _adapt_in(text: str) -> tuple[str, ...]:
    from sharprgb.render.validate import ADAPT_IN

    values = tuple(v.strip() for v in text.split(",") if v.strip())
    for value in values:
        if value not in ADAPT_IN:
            raise argparse.ArgumentTypeError(
                f"expected a comma-separated list of {', '.join(ADAPT_IN)}, not {value!r}")
    if not values:
        raise argparse.ArgumentTypeError("--adapt-in is empty")
    return values


def _resolution(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a width in pixels, not {text!r}") from None
    if not 8 <= value <= 8192:
        raise argparse.ArgumentTypeError(f"resolution must be 8-8192 pixels, got {value}")
    return value


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` sub-command."""
    parser = subparsers.add_parser(
        "validate",
        help="render a scene spectrally and in RGB, and report the errors",
        description=(
            "Render a scene (default: the paper's ward2002 room) with a spectral reference and "
            "in RGB - naive and prefiltered, in each rendering space - and write results.json, "
            "table.md, EXR renders, OCIO-displayed PNG previews, ΔE maps, charts and "
            "index.html.  --backend pyrender (default): the same float64 geometry for both "
            "(pyrender visibility buffer, exact shadows, one mirror bounce), exact where the "
            "theory says so.  --backend mitsuba: Mitsuba 3 path tracing with interreflections "
            "(spectral variant as reference, RGB variant fed the same colors), with a measured "
            "noise floor.  --backend cycles: Blender's Cycles (headless bpy, CPU), colors set "
            "by the sharprgb add-on from palettes; direct light and one mirror bounce against "
            "the pyrender reference, or with --max-depth above 2 interreflections against "
            "Mitsuba's, with a measured noise floor."
        ),
    )
    parser.add_argument("--scene", default="ward2002",
                        help="shipped scene name or TOML scene file (default: ward2002)")
    parser.add_argument("--backend", choices=("pyrender", "mitsuba", "cycles"),
                        default="pyrender",
                        help="pyrender: direct light and one mirror bounce, exact (default); "
                             "mitsuba: Mitsuba 3 path tracing with interreflections; cycles: "
                             "Blender Cycles (default direct light and one mirror bounce)")
    parser.add_argument("--resolution", type=_resolution, default=None,
                        help="image width in pixels (default: 512 pyrender, 128 mitsuba and "
                             "cycles)")
    parser.add_argument("--quality", choices=("test", "preview", "final"), default="preview",
                        help="mitsuba: samples per pixel of the reference / RGB renders: test "
                             "128/64, preview 512/256 (default), final 16384/8192; cycles: "
                             "16, 64, 1024")
    parser.add_argument("--spp", type=_positive, default=None, metavar="N",
                        help="mitsuba, cycles: samples per pixel of every render (overrides "
                             "--quality; Mitsuba's reference gets 2N)")
    parser.add_argument("--max-depth", type=_positive, default=None, metavar="N",
                        help="mitsuba: path depth, 2 = direct light only, 16 = full global "
                             "illumination with Russian roulette (default: 16); cycles: 2 = "
                             "direct light and one mirror bounce against pyrender (default), "
                             "more = interreflections against Mitsuba's spectral reference")
    parser.add_argument("--blender-version", default=None, metavar="X.Y.Z",
                        help="cycles: the bpy venv to run (default: the newest in .venv-bpy/)")
    parser.add_argument("--metal-model", choices=tuple(METAL_MODELS), default=None,
                        help="cycles: how the add-on builds metals: f82 (Principled BSDF, F0 "
                             "and the F82 tint; default) or physical-conductor (Metallic BSDF "
                             "with the palette's per-channel n, k; Blender 4.3 and later)")
    parser.add_argument("--adapt-in", type=_adapt_in, default=None, metavar="sharp,space",
                        help="white balance of the prefiltered renders: sharp (von Kries in "
                             "Sharp, the paper's), space (in the rendering space's own "
                             "primaries), or both (default: sharp for pyrender, sharp,space "
                             "for mitsuba)")
    parser.add_argument("--bands", type=_bands, default=None, metavar="N|1nm",
                        help="spectral bands of the reference: N boxes over 380-720 nm (69 = "
                             "the paper's) or 1nm, every sample of the integration grid "
                             "(default)")
    parser.add_argument("--spaces", default=None,
                        help=f"comma-separated rendering spaces (default: {DEFAULT_SPACES}; "
                             "cycles: the working spaces its Blender offers)")
    parser.add_argument("--out", default=DEFAULT_OUT,
                        help=f"output folder (default: {DEFAULT_OUT})")
    parser.add_argument("--ocio", default=None,
                        help="OCIO config for the previews (default: $OCIO, else the project's "
                             "ocio/config.ocio)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar or summary")
    parser.set_defaults(func=run)


class _RichProgress:
    """Adapter from run_validation's start/advance calls to a rich progress bar."""

    def __init__(self, progress) -> None:
        self.progress = progress
        self.task = None

    def start(self, name: str, total: int) -> None:
        if self.task is not None:
            self.progress.update(self.task, completed=self.progress.tasks[self.task].total)
        self.task = self.progress.add_task(name, total=total)

    def advance(self, amount: int = 1) -> None:
        self.progress.advance(self.task, amount)

    def finish(self) -> None:
        if self.task is not None:
            self.progress.update(self.task, completed=self.progress.tasks[self.task].total)


def _warn_about_lamps(scene, spaces: list[str]) -> None:
    """One warning line per lamp that leaves a rendering space's channel near zero."""
    import warnings

    from sharprgb.basis.lamps import lamp_warning
    from sharprgb.errors import SharpRGBWarning
    from sharprgb.spaces import get_space

    seen = set()
    for light in scene.lights:
        for name in spaces:
            space = get_space(name)
            if (light.illuminant.name, space.key) in seen:
                continue
            seen.add((light.illuminant.name, space.key))
            found = lamp_warning(light.illuminant, space)
            if found is not None:
                warnings.warn(found.line(), SharpRGBWarning, stacklevel=2)


#: ``--metal-model`` choices → the add-on's metal models (CyclesSettings.metal_model).
METAL_MODELS = {"f82": "F82", "physical-conductor": "PHYSICAL_CONDUCTOR"}


def _metal_model(args: argparse.Namespace) -> str:
    """The Cycles metal model ``--metal-model`` asks for; refused where it cannot be built."""
    if args.metal_model is None:
        return METAL_MODELS["f82"]
    if args.backend != "cycles":
        raise SharpRGBError("--metal-model applies to --backend cycles only")
    model = METAL_MODELS[args.metal_model]
    if model == "PHYSICAL_CONDUCTOR":
        import re

        from sharprgb.render.cycles.backend import bpy_python

        version, _ = bpy_python(args.blender_version)
        # The Metallic BSDF (its Physical Conductor) came with Blender 4.3.
        if tuple(int(part) for part in re.findall(r"\d+", version)[:2]) < (4, 3):
            raise SharpRGBError(f"--metal-model physical-conductor: Blender {version} has no "
                                "Metallic BSDF (4.3 and later); use --metal-model f82 or "
                                "--blender-version of a newer bpy venv")
    return model


def _pass_size(spp: int) -> int:
    """Samples per render call: a square (multijitter's strata), at most 256, dividing spp."""
    for size in (256, 64, 16, 4, 1):
        if spp % size == 0:
            return size
    return 1


def _backend(args: argparse.Namespace, resolution: int):
    """The renderer the options ask for (the pyrender one is the default of run_validation)."""
    if args.backend != "cycles" and args.blender_version is not None:
        raise SharpRGBError("--blender-version applies to --backend cycles only")
    metal_model = _metal_model(args)
    if args.backend == "pyrender":
        for option, given in (("--spp", args.spp), ("--max-depth", args.max_depth)):
            if given is not None:
                raise SharpRGBError(f"{option} applies to --backend mitsuba or cycles only")
        return None
    if args.backend == "cycles":
        return _cycles_backend(args, resolution, metal_model)
    if args.bands is not None:
        raise SharpRGBError("--bands applies to the pyrender backend only (Mitsuba samples "
                            "wavelengths continuously)")
    from sharprgb.render.mitsuba.backend import QUALITY, MitsubaBackend, MitsubaSettings

    spp_reference, spp_rgb = QUALITY[args.quality]
    if args.spp is not None:
        spp_reference, spp_rgb = 2 * args.spp, args.spp
    settings = MitsubaSettings(resolution=resolution, spp_reference=spp_reference,
                               spp_rgb=spp_rgb, max_depth=args.max_depth or 16,
                               pass_spp=_pass_size(spp_rgb))
    return MitsubaBackend(settings)


def _cycles_backend(args: argparse.Namespace, resolution: int, metal_model: str = "F82"):
    """Cycles against the pyrender reference; the add-on zip built here, Blender started."""
    import tempfile
    from pathlib import Path

    from sharprgb.commands.blender import default_config, package_extension
    from sharprgb.render.backends import PyrenderBackend
    from sharprgb.render.cycles.backend import QUALITY, CyclesBackend, CyclesSettings

    max_depth = args.max_depth or 2
    if max_depth > 2 and args.bands is not None:
        raise SharpRGBError("--bands applies to the pyrender reference (--max-depth 2) only")
    config = default_config()
    if config is None:
        raise SharpRGBError("no OCIO config to start Blender with: build it with "
                            "sharprgb ocio build (ocio/blender/config.ocio)")
    settings = CyclesSettings(resolution=resolution, spp=args.spp or QUALITY[args.quality],
                              blender_version=args.blender_version, max_depth=max_depth,
                              metal_model=metal_model)
    if settings.direct:
        reference = PyrenderBackend(resolution, args.bands)
    else:  # interreflections: the Mitsuba spectral reference of the same depth
        from sharprgb.render.mitsuba.backend import MitsubaBackend, MitsubaSettings

        spp_reference = 2 * settings.spp
        reference = MitsubaBackend(MitsubaSettings(
            resolution=resolution, spp_reference=spp_reference, spp_rgb=1,
            max_depth=max_depth, pass_spp=_pass_size(spp_reference)))
    with tempfile.TemporaryDirectory(prefix="sharprgb-addon-") as folder:
        addon = package_extension(Path(folder) / "sharprgb-blender.zip", config)
        # Blender installs the extension before it answers, so the zip can go afterwards.
        return CyclesBackend(settings, reference, addon, config)


def run(args: argparse.Namespace) -> int:
    """Run the validation and write the report."""
    from sharprgb.memory import estimate_validate_bytes, require
    from sharprgb.render.report import DisplayPipeline, ReportWriter, find_ocio_config
    from sharprgb.render.scene import load_scene
    from sharprgb.render.validate import run_validation
    from sharprgb.spaces import get_space

    spaces = [s.strip() for s in (args.spaces or DEFAULT_SPACES).split(",") if s.strip()]
    if not spaces:
        raise SharpRGBError("--spaces is empty")
    start = time.perf_counter()
    scene = load_scene(args.scene)
    resolution = args.resolution or DEFAULT_RESOLUTION[args.backend]
    width, height = scene.camera.size(resolution)
    if width * height > MAX_PIXELS[args.backend]:
        raise SharpRGBError(
            f"--resolution {resolution} gives {width}x{height} = {width * height:,} pixels; the "
            f"{args.backend} backend is limited to {MAX_PIXELS[args.backend]:,} on this machine")
    require(estimate_validate_bytes(scene, resolution, args.backend),
            f"validate at {width}x{height} on {args.backend}", scene.path, "lower --resolution")
    backend = _backend(args, resolution)
    if args.backend == "cycles":
        if args.spaces is None:
            spaces = list(backend.spaces)
        backend.check_spaces(spaces)
    _warn_about_lamps(scene, spaces)
    adapt_in = args.adapt_in or (("sharp", "space") if args.backend == "mitsuba" else ("sharp",))
    display = DisplayPipeline(find_ocio_config(args.ocio))
    for space in spaces:  # the previews need each space: fail before rendering, not after
        display.require(get_space(space).ocio_name)
    writer = ReportWriter(args.out, display)
    options = {"backend": backend, "adapt_in": adapt_in, "image_sink": writer}
    if args.quiet:
        result = run_validation(scene, resolution, args.bands, spaces, **options)
        writer.finish(result)
        return 1 if result.exactness["passed"] is False else 0
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    console = Console(stderr=True)
    with Progress("[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=console) as bar:
        progress = _RichProgress(bar)
        result = run_validation(scene, resolution, args.bands, spaces, progress=progress,
                                **options)
        progress.start("figures and report", 1)
        paths = writer.finish(result)
        progress.advance()
    exact = result.exactness
    sampling = f"{result.bands} bands" if result.bands else "spectral path tracing"
    print(f"scene {result.scene}: {result.resolution[0]}x{result.resolution[1]}, "
          f"{sampling}, {len(result.rows)} comparisons in "
          f"{time.perf_counter() - start:.1f} s ({result.backend})")
    if result.noise_floor:
        noise = result.noise_floor
        # Cycles against pyrender's exact reference measures its own renders' noise.
        exact_reference = result.settings.get("reference") == "pyrender"
        compared = "render vs render" if exact_reference else "reference vs reference"
        print(f"noise floor ({compared}): dE94 {noise['de94_p50']:.2f} / "
              f"{noise['de94_p98']:.2f}, dE2000 {noise['de2000_p50']:.2f} / "
              f"{noise['de2000_p98']:.2f} (50% / 98%)")
    if not exact["applies"] and result.backend != "pyrender":
        print(f"report: {paths['html']}")
        return 0
    verdict = {True: "ok", False: "FAILED", None: "bound applies to the 1 nm reference only"}
    print(f"exactness where theory says so: worst dE94 {exact['worst_de94']:.1e} "
          f"({verdict[exact['passed']]}, bound {exact['threshold_de94']:g})")
    print(f"report: {paths['html']}")
    return 1 if exact["passed"] is False else 0
