"""``sharprgb validate``: render a scene spectrally and in RGB, and report the errors."""

from __future__ import annotations

import argparse
import time

from sharprgb.errors import SharpRGBError

DEFAULT_OUT = "out/validation"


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
            "in RGB - naive and prefiltered, in each rendering space - on the same float64 "
            "geometry (pyrender visibility buffer, exact shadows, one mirror bounce), and write "
            "results.json, table.md, EXR renders, OCIO-displayed PNG previews, ΔE maps, charts "
            "and index.html."
        ),
    )
    parser.add_argument("--scene", default="ward2002",
                        help="shipped scene name or TOML scene file (default: ward2002)")
    parser.add_argument("--resolution", type=_resolution, default=512,
                        help="image width in pixels (default: 512)")
    parser.add_argument("--bands", type=_bands, default=None, metavar="N|1nm",
                        help="spectral bands of the reference: N boxes over 380-720 nm (69 = "
                             "the paper's) or 1nm, every sample of the integration grid "
                             "(default)")
    parser.add_argument("--spaces", default="xyz,srgb,sharp,acescg,rec2020",
                        help="comma-separated rendering spaces "
                             "(default: xyz,srgb,sharp,acescg,rec2020)")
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


def run(args: argparse.Namespace) -> int:
    """Run the validation and write the report."""
    from sharprgb.render.report import DisplayPipeline, ReportWriter, find_ocio_config
    from sharprgb.render.scene import load_scene
    from sharprgb.render.validate import run_validation

    spaces = [s.strip() for s in args.spaces.split(",") if s.strip()]
    if not spaces:
        raise SharpRGBError("--spaces is empty")
    start = time.perf_counter()
    scene = load_scene(args.scene)
    display = DisplayPipeline(find_ocio_config(args.ocio))
    writer = ReportWriter(args.out, display)
    if args.quiet:
        result = run_validation(scene, args.resolution, args.bands, spaces, image_sink=writer)
        writer.finish(result)
        return 1 if result.exactness["passed"] is False else 0
    from rich.console import Console
    from rich.progress import BarColumn, MofNCompleteColumn, Progress, TimeElapsedColumn

    console = Console(stderr=True)
    with Progress("[progress.description]{task.description}", BarColumn(), MofNCompleteColumn(),
                  TimeElapsedColumn(), console=console) as bar:
        progress = _RichProgress(bar)
        result = run_validation(scene, args.resolution, args.bands, spaces, image_sink=writer,
                                progress=progress)
        progress.start("figures and report", 1)
        paths = writer.finish(result)
        progress.advance()
    exact = result.exactness
    print(f"scene {result.scene}: {result.resolution[0]}x{result.resolution[1]}, "
          f"{result.bands} bands, {len(result.rows)} comparisons in "
          f"{time.perf_counter() - start:.1f} s")
    verdict = {True: "ok", False: "FAILED", None: "bound applies to the 1 nm reference only"}
    print(f"exactness where theory says so: worst dE94 {exact['worst_de94']:.1e} "
          f"({verdict[exact['passed']]}, bound {exact['threshold_de94']:g})")
    print(f"report: {paths['html']}")
    return 1 if exact["passed"] is False else 0
