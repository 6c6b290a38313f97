"""Texture prefiltering speed: one big spectral EXR end to end, and a library on Dask vs a loop.

Prints ratios measured in this one run:

1. One ``--size``² × ``--bands`` float32 spectral EXR (generated, uncompressed): ``sharprgb``'s
   whole conversion (XXH3-128 of the input, chunked read, product, half EXR written, sidecar)
   against a bare numpy product over the same chunks read from the same file (target >= 0.8x),
   and the conversion's peak RSS, measured in a child process (target < 2 GB).
2. ``--files`` textures of ``--file-size``² × 31 bands: the per-file overhead of the loop over
   the bare read + product and over the data path alone (read, product, EXR written), and a
   2-worker ``LocalCluster`` (single-threaded worker processes, started and warmed once, its
   start reported apart) against the single-process loop (aim >= 1.6x on 2 cores).

Every comparison is interleaved, best of ``--repeats``: the load on a shared machine drifts
between runs, and the load average is printed beside each part.

Small sizes by default (a few minutes on a laptop).  ``--issue-sizes`` runs the issue's:
4096² × 81 (≈ 5.4 GB on disk) and 200 × 1024² × 31 (≈ 26 GB): needs that much disk and time.

    .venv/bin/python benchmarks/texture.py [--issue-sizes] [--keep DIR]
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import OpenImageIO as oiio
import xxhash

from sharprgb.illuminants import get_illuminant
from sharprgb.prefilter import Prefilter
from sharprgb.spaces import get_space
from sharprgb.texture import Options, Target, colorchecker_mosaic, open_texture, texel_matrix
from sharprgb.texture.batch import convert_file, plan_targets, run_dask, run_local
from sharprgb.texture.convert import stream_texture
from sharprgb.texture.samples import exr_channel_name

CHILD = """
import json, pathlib, sys, time
import numpy as np
from sharprgb.illuminants import get_illuminant
from sharprgb.spaces import get_space
from sharprgb.texture import Options, Target, convert_texture, open_texture, texel_matrix
from sharprgb.texture.convert import stream_texture
from sharprgb.texture.samples import write_spectral_exr
source = open_texture(sys.argv[1])
light, space = get_illuminant("FL2"), get_space("sharp")
start = time.perf_counter()
texel_matrix(source, light, space)  # cold: the integration weights (cached afterwards)
# cold: OpenImageIO's plugins, the hash thread; an 8² file of the same bands, converted once
small = pathlib.Path(sys.argv[2]).with_name("warm.exr")
write_spectral_exr(small, np.full((8, 8, source.channels), 0.5), source.wavelengths)
convert_texture(open_texture(small), [Target(light, space, small.with_name("warm_out.exr"))])
setup = time.perf_counter() - start
def whole():
    start = time.perf_counter()
    target = Target(light, space, pathlib.Path(sys.argv[2]))
    convert_texture(source, [target], Options(force=True))
    return time.perf_counter() - start
def data():
    start = time.perf_counter()
    matrix = texel_matrix(source, light, space)
    stream_texture(source, [(Target(light, space, pathlib.Path(sys.argv[3])), matrix)], Options())
    return time.perf_counter() - start
# whole, data, whole: the first big run also pays the allocator's first page faults
first = whole()
# VmHWM: this process's own peak (ru_maxrss would include the parent's, kept across exec)
status = pathlib.Path("/proc/self/status").read_text().split("VmHWM:")[1]
rss = int(status.split()[0])
data_path = data()
seconds = min(first, whole())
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


def load() -> str:
    """The 1, 5 and 15 minute load averages (2 cores: above 2, others were running)."""
    return "load average " + ", ".join(f"{x:.1f}" for x in os.getloadavg())


def one_big_file(folder: Path, size: int, bands: int, repeats: int) -> None:
    path = folder / "big.exr"
    write_big_exr(path, size, bands)
    source = open_texture(path)
    matrix = Prefilter.build(source.wavelengths, "FL2", "sharp").matrix.astype(np.float32)
    rows = 64
    outputs = [str(folder / "big_FL2_sharp.exr"), str(folder / "big_stream.exr")]
    child = [sys.executable, "-c", CHILD, str(path), *outputs]
    # interleaved, best of each: on a shared machine the load drifts between runs
    print(f"1. ({load()})", flush=True)
    bare_times, runs = [], []
    for _ in range(repeats):
        bare_times.append(bare_read_and_product(path, matrix, rows))
        runs.append(json.loads(subprocess.check_output(child, text=True)))
    bare = min(bare_times)
    ours = min(r["seconds"] for r in runs)
    setup = min(r["setup"] for r in runs)
    data_path = min(r["data_path"] for r in runs)
    probe = np.random.default_rng(0).bytes(64 * 2**20)  # random: zero pages would flatter it
    started = time.perf_counter()
    xxhash.xxh3_128(probe)
    hash_speed = len(probe) / (time.perf_counter() - started) / 1e9
    rss = max(r["rss_kb"] for r in runs) / 2**20
    gb = path.stat().st_size / 1e9
    print(f"1. one {size}² × {bands}-band float32 EXR ({gb:.2f} GB)")
    print(f"   bare read + numpy product : {bare:7.2f} s  {gb / bare:6.2f} GB/s")
    print(f"   sharprgb texture (all)    : {ours:7.2f} s  {gb / ours:6.2f} GB/s")
    print(f"   data path only (no hash)  : {data_path:7.2f} s  {gb / data_path:6.2f} GB/s")
    print(f"   (matrix build, once per process: {setup:.2f} s, not counted; the XXH3-128 of the")
    print(f"   input runs in a thread beside the read: {hash_speed:.2f} GB/s in memory here)")
    print(
        f"   ratio vs bare : {bare / ours:5.2f}x all, {bare / data_path:5.2f}x data path "
        f"(target >= 0.8x); peak RSS {rss:.2f} GB (< 2)"
    )
    print(f"   ({load()})")


def data_path_loop(files: list[Path], folder: Path) -> float:
    """Open, matrix and stream each file (no hash, sidecar or summary): the work itself."""
    light, space = get_illuminant("FL2"), get_space("sharp")
    folder.mkdir(exist_ok=True)
    start = time.perf_counter()
    for file in files:
        source = open_texture(file)
        target = Target(light, space, folder / file.name)
        stream_texture(source, [(target, texel_matrix(source, light, space))], Options())
    return time.perf_counter() - start


def many_files(folder: Path, count: int, size: int, repeats: int) -> None:
    from dask.distributed import Client, LocalCluster

    wavelengths = np.linspace(400.0, 700.0, 31)
    inputs = folder / "library"
    inputs.mkdir()
    for i in range(count):
        write_big_exr(inputs / f"t{i:03d}.exr", size, 31)
    files = sorted(inputs.glob("*.exr"))
    lights, spaces = [get_illuminant("FL2")], [get_space("sharp")]
    options = Options(force=True)
    matrix = Prefilter.build(wavelengths, "FL2", "sharp").matrix.astype(np.float32)
    loop_plan = plan_targets(files, lights, spaces, folder / "loop")
    dask_plan = plan_targets(files, lights, spaces, folder / "dask")
    warm = plan_targets(files[:1], lights, spaces, folder / "warm")
    print(f"2. {count} textures of {size}² × 31 bands ({load()})", flush=True)
    run_local(warm, options, False)  # this process: the 31-band matrix, OpenImageIO's plugins

    # The cluster is started and warmed once, apart: what a library run pays once, not per file
    started = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                           dashboard_address=":0", silence_logs=50)
    client = Client(cluster)
    startup = time.perf_counter() - started
    started = time.perf_counter()
    client.run(convert_file, *next(iter(warm.items())), options)  # every worker: same as above
    warm_up = time.perf_counter() - started
    bare, data, loop, loop_cpu, dask = [], [], [], [], []
    try:
        for _ in range(repeats):
            bare.append(sum(bare_read_and_product(f, matrix, 64) for f in files))
            data.append(data_path_loop(files, folder / "data"))
            start, cpu = time.perf_counter(), time.process_time()
            run_local(loop_plan, options, False)
            loop.append(time.perf_counter() - start)
            loop_cpu.append((time.process_time() - cpu) / loop[-1])
            start = time.perf_counter()
            run_dask(dask_plan, options, address=cluster.scheduler_address, show_progress=False)
            dask.append(time.perf_counter() - start)
    finally:
        client.close()
        cluster.close()
    bare_s, data_s, loop_s, dask_s = min(bare), min(data), min(loop), min(dask)
    cpu = loop_cpu[loop.index(loop_s)]
    print(f"   bare read + product, loop : {bare_s:7.2f} s")
    print(f"   data path (+ EXR written) : {data_s:7.2f} s")
    print(
        f"   sharprgb, one process     : {loop_s:7.2f} s  (per file: "
        f"{(loop_s - bare_s) / count * 1e3:.1f} ms over bare, "
        f"{(loop_s - data_s) / count * 1e3:.1f} ms over the data path; "
        f"{cpu:.2f} cores busy)"
    )
    print(
        f"   sharprgb, LocalCluster ×2 : {dask_s:7.2f} s  (cluster start {startup:.1f} s and "
        f"warm-up {warm_up:.1f} s, once, not counted)"
    )
    print(
        f"   ratio Dask vs loop : {loop_s / dask_s:5.2f}x (aim >= 1.6x on 2 cores); "
        f"with start-up {loop_s / (dask_s + startup + warm_up):5.2f}x"
    )
    # the loop is not single-threaded (OpenEXR compresses the output on its own threads; the
    # hash thread): with it already keeping that many cores busy, 2 free cores allow at most
    print(f"   (bound on {os.cpu_count()} free cores: {os.cpu_count() / max(cpu, 1.0):4.2f}x)")
    print(f"   ({load()})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--size", type=int, default=768, help="big file side (default 768)")
    parser.add_argument("--bands", type=int, default=81)
    parser.add_argument("--files", type=int, default=32)
    parser.add_argument("--file-size", type=int, default=512)
    parser.add_argument("--repeats", type=int, default=3, help="interleaved runs, best kept")
    parser.add_argument("--only", choices=("big", "many"), help="run one part")
    parser.add_argument("--issue-sizes", action="store_true", help="4096² × 81; 200 × 1024²")
    parser.add_argument("--keep", metavar="DIR", help="generate into DIR and keep it")
    args = parser.parse_args()
    if args.issue_sizes:
        args.size, args.bands, args.files, args.file_size = 4096, 81, 200, 1024
    folder = Path(args.keep or tempfile.mkdtemp(prefix="sharprgb-texture-bench-"))
    folder.mkdir(parents=True, exist_ok=True)
    try:
        if args.only in (None, "big"):
            one_big_file(folder, args.size, args.bands, args.repeats)
        if args.only in (None, "many"):
            many_files(folder, args.files, args.file_size, args.repeats)
    finally:
        if not args.keep:
            shutil.rmtree(folder, ignore_errors=True)


if __name__ == "__main__":
    main()
