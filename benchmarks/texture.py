"""Texture prefiltering speed: one big spectral EXR end to end, and a library on Dask vs a loop.

Prints ratios measured in this one run:

1. One ``--size``² × ``--bands`` float32 spectral EXR (generated, uncompressed): ``sharprgb``'s
   whole conversion (SHA-256 of the input, chunked read, product, half EXR written, sidecar)
   against a bare numpy product over the same chunks read from the same file (target >= 0.8x),
   and the conversion's peak RSS, measured in a child process (target < 2 GB).
2. ``--files`` textures of ``--file-size``² × 31 bands: a 2-worker ``LocalCluster`` against
   the single-process loop (aim >= 1.6x on 2 cores), and the per-file overhead of the loop
   over the bare read + product.

Small sizes by default (a minute on a laptop).  ``--issue-sizes`` runs the issue's: 4096² × 81
(≈ 5.4 GB on disk) and 200 × 1024² × 31 (≈ 26 GB): needs that much free disk and time.

    .venv/bin/python benchmarks/texture.py [--issue-sizes] [--keep DIR]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio

from sharprgb.illuminants import get_illuminant
from sharprgb.prefilter import Prefilter
from sharprgb.spaces import get_space
from sharprgb.texture import Options, colorchecker_mosaic, open_texture
from sharprgb.texture.batch import plan_targets, run_dask, run_local
from sharprgb.texture.samples import exr_channel_name

CHILD = """
import json, pathlib, sys, time
from sharprgb.illuminants import get_illuminant
from sharprgb.spaces import get_space
from sharprgb.texture import Options, Target, convert_texture, open_texture, texel_matrix
from sharprgb.texture.convert import stream_texture
source = open_texture(sys.argv[1])
light, space = get_illuminant("FL2"), get_space("sharp")
start = time.perf_counter()
texel_matrix(source, light, space)  # cold: the integration weights (cached afterwards)
setup = time.perf_counter() - start
start = time.perf_counter()
convert_texture(source, [Target(light, space, pathlib.Path(sys.argv[2]))], Options(force=True))
seconds = time.perf_counter() - start
# VmHWM: this process's own peak (ru_maxrss would include the parent's, kept across exec)
status = pathlib.Path("/proc/self/status").read_text().split("VmHWM:")[1]
rss = int(status.split()[0])
start = time.perf_counter()
matrix = texel_matrix(source, light, space)
stream_texture(source, [(Target(light, space, pathlib.Path(sys.argv[3])), matrix)], Options())
data_path = time.perf_counter() - start
print(json.dumps({"seconds": seconds, "setup": setup, "rss_kb": rss, "data_path": data_path}))
"""


def write_big_exr(path: Path, size: int, bands: int, rows: int = 64) -> None:
    """A size² × bands float32 spectral EXR, written row block by row block (little memory)."""
    wavelengths = np.linspace(380.0, 780.0, bands)
    spec = oiio.ImageSpec(size, size, bands, "float")
    spec.channelnames = [exr_channel_name("T", w) for w in wavelengths]
    spec.attribute("compression", "none")
    mosaic = colorchecker_mosaic(wavelengths, patch=max(1, size // 6), noise=0.02)
    block = np.ascontiguousarray(
        np.resize(mosaic[:rows].astype(np.float32), (rows, size, bands)), dtype=np.float32
    )
    output = oiio.ImageOutput.create(str(path))
    output.open(str(path), spec)
    for start in range(0, size, rows):
        stop = min(start + rows, size)
        output.write_scanlines(start, stop, 0, block[: stop - start])
    output.close()


def bare_read_and_product(path: Path, matrix: np.ndarray, rows: int) -> float:
    """The baseline: the same chunks read with OpenImageIO, one numpy product each."""
    start = time.perf_counter()
    image = oiio.ImageInput.open(str(path))
    spec = image.spec()
    for y in range(0, spec.height, rows):
        texels = image.read_scanlines(0, 0, y, min(y + rows, spec.height), 0, 0, spec.nchannels)
        texels @ matrix
    image.close()
    return time.perf_counter() - start


def one_big_file(folder: Path, size: int, bands: int) -> None:
    path = folder / "big.exr"
    write_big_exr(path, size, bands)
    source = open_texture(path)
    matrix = Prefilter.build(source.wavelengths, "FL2", "sharp").matrix.astype(np.float32)
    rows = 64
    outputs = [str(folder / "big_FL2_sharp.exr"), str(folder / "big_stream.exr")]
    child = [sys.executable, "-c", CHILD, str(path), *outputs]
    # interleaved, best of three each: on a shared machine the load drifts between runs
    bare_times, runs = [], []
    for _ in range(3):
        bare_times.append(bare_read_and_product(path, matrix, rows))
        runs.append(json.loads(subprocess.check_output(child, text=True)))
    bare = min(bare_times)
    ours = min(r["seconds"] for r in runs)
    setup = min(r["setup"] for r in runs)
    data_path = min(r["data_path"] for r in runs)
    sha = hashlib.sha256()
    probe = bytes(64 * 2**20)
    started = time.perf_counter()
    sha.update(probe)
    sha_speed = len(probe) / (time.perf_counter() - started) / 1e9
    rss = max(r["rss_kb"] for r in runs) / 2**20
    gb = path.stat().st_size / 1e9
    print(f"1. one {size}² × {bands}-band float32 EXR ({gb:.2f} GB)")
    print(f"   bare read + numpy product : {bare:7.2f} s  {gb / bare:6.2f} GB/s")
    print(f"   sharprgb texture (all)    : {ours:7.2f} s  {gb / ours:6.2f} GB/s")
    print(f"   data path only (no SHA-256): {data_path:5.2f} s  {gb / data_path:6.2f} GB/s")
    print(f"   (matrix build, once per process: {setup:.2f} s, not counted; the SHA-256 of the")
    print(f"   input runs in a thread beside the read: {sha_speed:.2f} GB/s on this machine)")
    print(
        f"   ratio vs bare : {bare / ours:5.2f}x all, {bare / data_path:5.2f}x data path "
        f"(target >= 0.8x); peak RSS {rss:.2f} GB (< 2)"
    )


def many_files(folder: Path, count: int, size: int) -> None:
    wavelengths = np.linspace(400.0, 700.0, 31)
    inputs = folder / "library"
    inputs.mkdir()
    for i in range(count):
        write_big_exr(inputs / f"t{i:03d}.exr", size, 31)
    files = sorted(inputs.glob("*.exr"))
    lights, spaces = [get_illuminant("FL2")], [get_space("sharp")]
    options = Options(force=True)
    matrix = Prefilter.build(wavelengths, "FL2", "sharp").matrix.astype(np.float32)
    bare = sum(bare_read_and_product(f, matrix, 64) for f in files)

    start = time.perf_counter()
    run_local(plan_targets(files, lights, spaces, folder / "loop"), options, False)
    loop = time.perf_counter() - start
    ready = []
    start = time.perf_counter()
    plan = plan_targets(files, lights, spaces, folder / "dask")
    run_dask(
        plan,
        options,
        workers=2,
        show_progress=False,
        on_start=lambda _: ready.append(time.perf_counter()),
    )
    total = time.perf_counter() - start
    startup = ready[0] - start
    work = total - startup
    print(f"2. {count} textures of {size}² × 31 bands")
    print(f"   bare read + product, loop : {bare:7.2f} s")
    print(
        f"   sharprgb, one process     : {loop:7.2f} s  ({(loop - bare) / count * 1e3:.1f} ms "
        "per-file overhead over bare)"
    )
    print(f"   sharprgb, LocalCluster ×2 : {total:7.2f} s  (cluster start {startup:.1f} s)")
    print(
        f"   ratio Dask vs loop : {loop / total:5.2f}x with start-up, {loop / work:5.2f}x "
        "without (aim >= 1.6x on 2 cores)"
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=768, help="big file side (default 768)")
    parser.add_argument("--bands", type=int, default=81)
    parser.add_argument("--files", type=int, default=16)
    parser.add_argument("--file-size", type=int, default=256)
    parser.add_argument("--issue-sizes", action="store_true", help="4096² × 81; 200 × 1024²")
    parser.add_argument("--keep", metavar="DIR", help="generate into DIR and keep it")
    args = parser.parse_args()
    if args.issue_sizes:
        args.size, args.bands, args.files, args.file_size = 4096, 81, 200, 1024
    folder = Path(args.keep or tempfile.mkdtemp(prefix="sharprgb-texture-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    try:
        one_big_file(folder, args.size, args.bands)
        many_files(folder, args.files, args.file_size)
    finally:
        if not args.keep:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
