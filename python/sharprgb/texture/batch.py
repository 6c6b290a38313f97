"""Many textures: plan the outputs, run them here or on Dask, and report every file's outcome.

Each input file is one task: a worker opens it, streams its chunks through the stacked
matrices and writes its outputs; nothing but the summary rows comes back.  A file that fails
(bad header, truncated data) becomes a ``failed`` row naming what is wrong, and the others go
on.  The summary CSV lists every (file, output) with its time and status.
"""

from __future__ import annotations

import csv
import glob
import io
import time
from collections.abc import Callable, Sequence
from pathlib import Path

from rich.console import Console
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from sharprgb.errors import SharpRGBError
from sharprgb.illuminants import Illuminant
from sharprgb.io_utils import atomic_write
from sharprgb.palette.names import slug
from sharprgb.spaces import ColorSpace
from sharprgb.texture.convert import (
    RGB_SUFFIXES,
    SPECTRAL_SUFFIXES,
    Options,
    Target,
    convert_texture,
    open_texture,
)

__all__ = [
    "SUMMARY_FILE",
    "SUMMARY_COLUMNS",
    "expand_inputs",
    "plan_targets",
    "convert_file",
    "run_local",
    "run_dask",
    "write_summary_csv",
    "failures",
]

SUMMARY_FILE = "texture-summary.csv"
SUMMARY_COLUMNS = ("file", "output", "illuminant", "space", "status", "seconds", "message")
_TEXTURE_SUFFIXES = (*SPECTRAL_SUFFIXES, *RGB_SUFFIXES)


def expand_inputs(arguments: Sequence[str | Path]) -> list[Path]:
    """Files named by ``arguments``: files as given, folders' and globs' textures.

    Folders and globs keep only texture endings (``.exr``, ``.hdr``, RGB images), so an ENVI
    cube's raw data file is not taken for a texture of its own.

    A name that matches nothing is kept, so that it is reported as a failed file.
    """
    files: list[Path] = []
    for argument in arguments:
        text = str(argument)
        if Path(text).is_dir():
            hits = sorted(p for p in Path(text).iterdir() if p.suffix.lower() in _TEXTURE_SUFFIXES)
        elif any(c in text for c in "*?["):
            hits = sorted(
                Path(p)
                for p in glob.glob(text, recursive=True)
                if Path(p).is_file() and Path(p).suffix.lower() in _TEXTURE_SUFFIXES
            )
        else:
            hits = [Path(text)]
        files.extend(h for h in hits if h not in files)
    if not files:
        raise SharpRGBError(f"no texture files in {', '.join(map(str, arguments))}")
    return files


def plan_targets(
    files: Sequence[Path],
    illuminants: Sequence[Illuminant],
    spaces: Sequence[ColorSpace],
    out_dir: str | Path,
) -> dict[Path, list[Target]]:
    """Outputs of each file: ``<out_dir>/<stem>_<illuminant>_<space>.exr``; clashes are errors."""
    out_dir = Path(out_dir)
    plan: dict[Path, list[Target]] = {}
    owners: dict[Path, Path] = {}
    for file in files:
        plan[file] = []
        for illuminant in illuminants:
            for space in spaces:
                path = out_dir / f"{slug(file.stem)}_{slug(illuminant.name)}_{slug(space.key)}.exr"
                if path in owners:
                    raise SharpRGBError(
                        f"{owners[path]} and {file} would both write {path.name}: "
                        "rename one, or convert them into different --out-dir folders"
                    )
                owners[path] = file
                plan[file].append(Target(illuminant, space, path))
    return plan


def convert_file(path: Path, targets: Sequence[Target], options: Options) -> list[dict]:
    """Open and convert one file; a user error becomes one ``failed`` row instead of raising."""
    started = time.perf_counter()
    try:
        return convert_texture(
            open_texture(path, options.layer, options.rgb_space), targets, options
        )
    except SharpRGBError as error:
        message = str(error)
    except OSError as error:  # unreadable or vanished file, full disk
        message = f"{error.filename or path}: {error.strerror or error}"
    return [_failed(path, message, time.perf_counter() - started)]


def _failed(path: Path, message: str, seconds: float = 0.0) -> dict:
    return {
        "file": str(path),
        "output": "",
        "illuminant": "",
        "space": "",
        "status": "failed",
        "seconds": round(seconds, 3),
        "message": message,
    }


def _progress(console: Console | None, enabled: bool) -> Progress:
    return Progress(
        TextColumn("[progress.description]{task.description:<36}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        console=console or Console(stderr=True),
        disable=not enabled,
    )


def run_local(
    plan: dict[Path, list[Target]],
    options: Options,
    show_progress: bool = True,
    console: Console | None = None,
) -> list[dict]:
    """Convert every planned file in this process, one after the other."""
    rows: list[dict] = []
    with _progress(console, show_progress) as progress:
        task = progress.add_task("textures", total=len(plan))
        for path, targets in plan.items():
            progress.update(task, description=path.name[:36])
            rows.extend(convert_file(path, targets, options))
            progress.advance(task)
    return rows


def run_dask(
    plan: dict[Path, list[Target]],
    options: Options,
    address: str | None = None,
    workers: int = 2,
    processes: bool = True,
    show_progress: bool = True,
    console: Console | None = None,
    on_start: Callable[[str], None] | None = None,
) -> list[dict]:
    """Convert every planned file on ``dask.distributed``: one task per file.

    Parameters
    ----------
    address
        A running scheduler (``tcp://host:8786``), or ``None`` for a ``LocalCluster`` of
        ``workers`` single-threaded workers (``processes=False``: threads, for tests).
    on_start
        Called with the dashboard address once the cluster is up.
    """
    from dask.distributed import Client, LocalCluster, as_completed

    cluster = None
    if address is None:
        cluster = LocalCluster(
            n_workers=workers,
            threads_per_worker=1,
            processes=processes,
            dashboard_address=":0",
            silence_logs=50,
        )
    try:
        client = Client(cluster if cluster is not None else address, timeout="20s")
    except OSError as error:
        raise SharpRGBError(f"cannot reach the Dask scheduler {address}: {error}") from None
    rows: list[dict] = []
    try:
        client.run(_warm_worker)  # imports once per worker, before the clock of the first file
        if on_start is not None:
            on_start(client.dashboard_link)
        futures = {
            client.submit(
                convert_file, path, targets, options, key=f"texture-{i}-{path.name}"
            ): path
            for i, (path, targets) in enumerate(plan.items())
        }
        with _progress(console, show_progress) as progress:
            task = progress.add_task("textures on Dask", total=len(futures))
            for future in as_completed(futures):
                try:
                    rows.extend(future.result())
                except Exception as error:  # a worker lost (killed, out of memory): go on
                    path = futures[future]
                    rows.append(_failed(path, f"{path}: the Dask task failed: {error!r}"))
                progress.update(task, advance=1, description=futures[future].name[:36])
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    order = {str(p): i for i, p in enumerate(plan)}
    return sorted(rows, key=lambda r: order.get(r["file"], len(order)))


def _warm_worker() -> None:
    import sharprgb.texture.convert  # noqa: F401  (colour-science, OpenImageIO, the readers)


def failures(rows: Sequence[dict]) -> list[dict]:
    """The ``failed`` rows."""
    return [r for r in rows if r["status"] == "failed"]


def write_summary_csv(rows: Sequence[dict], path: str | Path) -> Path:
    """Write the summary (one row per output, one per failed file) atomically."""
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=SUMMARY_COLUMNS, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: row.get(k, "") for k in SUMMARY_COLUMNS})
    with atomic_write(path) as handle:
        handle.write(buffer.getvalue())
    return Path(path)
