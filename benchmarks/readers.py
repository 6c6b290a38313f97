"""Reading a large spectral CSV, against a bare ``numpy.loadtxt`` of the same file.

Writes a one-row-per-sample CSV (name + 81 bands, 380-780 nm) of about ``--mb`` MB to a
temporary folder, then reads it in fresh processes: ``sharprgb.readers.read_spectra`` and
``numpy.loadtxt`` (numbers only).  Prints the seconds and peak memory of each and their ratios
(targets for 200 MB: <= 10 s, <= 1 GB peak).  Then times the tristimulus weights of spectra
with 10⁵ and 10⁶ bands, whose ratio shows the resampling is linear in the bands.

    .venv/bin/python benchmarks/readers.py [--mb 200]
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

WAVELENGTHS = np.arange(380, 781, 5)


def write_csv(path: Path, megabytes: float) -> int:
    """Write about ``megabytes`` MB of reflectances; return the number of samples."""
    rng = np.random.default_rng(0)
    header = "name," + ",".join(str(w) for w in WAVELENGTHS) + "\n"
    row_bytes = 8 * WAVELENGTHS.size + 12
    rows = int(megabytes * 1e6 / row_bytes)
    with open(path, "w", encoding="ascii") as handle:
        handle.write(header)
        for start in range(0, rows, 20_000):
            block = rng.uniform(0.01, 0.95, (min(20_000, rows - start), WAVELENGTHS.size))
            lines = (f"s{start + k}," + ",".join(f"{v:.5f}" for v in values)
                     for k, values in enumerate(block))
            handle.write("\n".join(lines) + "\n")
    return rows


def child(mode: str, path: str) -> None:
    """Read ``path`` one way; print seconds and peak memory (MB) as JSON."""
    if mode == "sharprgb":
        from sharprgb.readers import read_spectra

        def read():
            return read_spectra(path).values
    else:
        columns = range(1, WAVELENGTHS.size + 1)

        def read():
            return np.loadtxt(path, delimiter=",", skiprows=1, usecols=columns)
    before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    start = time.perf_counter()
    values = read()
    seconds = time.perf_counter() - start
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    print(json.dumps({"seconds": seconds, "peak_mb": peak, "added_mb": peak - before,
                      "shape": list(values.shape)}))


def measure(mode: str, path: Path) -> dict:
    result = subprocess.run([sys.executable, __file__, "--child", mode, str(path)],
                            capture_output=True, text=True, check=True)
    return json.loads(result.stdout.strip().splitlines()[-1])


def weights_seconds(bands: int) -> float:
    """Seconds for the tristimulus weights of a reflectance sampled at ``bands`` wavelengths."""
    from sharprgb.colorimetry import tristimulus_weights

    wavelengths = np.sort(np.random.default_rng(bands).uniform(350.0, 850.0, bands))
    start = time.perf_counter()
    weights = tristimulus_weights("A", wavelengths)
    assert weights.shape == (bands, 3)
    return time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mb", type=float, default=200.0)
    parser.add_argument("--child", nargs=2, metavar=("MODE", "PATH"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(*args.child)
        return
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "large.csv"
        rows = write_csv(path, args.mb)
        size = path.stat().st_size / 1e6
        ours, bare = measure("sharprgb", path), measure("loadtxt", path)
    assert ours["shape"] == [rows, WAVELENGTHS.size] == bare["shape"]
    print(f"{size:.0f} MB, {rows} samples x {WAVELENGTHS.size} bands")
    for label, r in (("read_spectra", ours), ("numpy.loadtxt", bare)):
        print(f"  {label:<14} {r['seconds']:6.2f} s  peak {r['peak_mb']:6.0f} MB "
              f"(+{r['added_mb']:.0f} MB while reading)")
    print(f"  ratio read_spectra / loadtxt: time {ours['seconds'] / bare['seconds']:.2f}x, "
          f"peak memory {ours['peak_mb'] / bare['peak_mb']:.2f}x")
    small, large = weights_seconds(100_000), weights_seconds(1_000_000)
    print(f"tristimulus weights: 1e5 bands {small:.2f} s, 1e6 bands {large:.2f} s "
          f"(ratio {large / small:.1f}x for 10x the bands)")


if __name__ == "__main__":
    main()
