"""The memory budget: inputs too large for memory refused up front, with the file and the numbers.

Every refusal test sets ``SHARPRGB_MEMORY_LIMIT`` small, so the inputs stay kilobytes and no
test allocates what it guards against.
"""

from __future__ import annotations

import os
import tracemalloc
from pathlib import Path

import numpy as np
import pytest

from sharprgb import memory
from sharprgb.cli import main
from sharprgb.errors import InputError, SharpRGBError
from sharprgb.memory import (
    estimate_validate_bytes,
    format_bytes,
    memory_budget,
    parse_size,
    require,
)
from sharprgb.readers import read_spectra
from sharprgb.readers.bulk import SAMPLE_BYTES, estimate_read_bytes

WAVELENGTHS = np.arange(380, 781, 5)


def _error_lines(capsys) -> list[str]:
    return [line for line in capsys.readouterr().err.splitlines() if line.startswith("sharprgb:")]


def _rows_csv(path: Path, rows: int, digits: int = 4) -> Path:
    """One row per sample, 81 bands: the layout of the issue's 10⁶-row file."""
    values = np.random.default_rng(0).uniform(0.05, 0.9, (rows, WAVELENGTHS.size))
    lines = ["name," + ",".join(f"{w}nm" for w in WAVELENGTHS)]
    lines += [f"s{i}," + ",".join(f"{v:.{digits}f}" for v in row) for i, row in enumerate(values)]
    path.write_text("\n".join(lines) + "\n")
    return path


def test_sizes_read_and_print_in_binary_units():
    assert parse_size("4G") == 4 * 2**30
    assert parse_size("1.5GiB") == 3 * 2**29
    assert parse_size(" 512 MB ") == 512 * 2**20
    assert parse_size("123") == 123
    assert format_bytes(35.2 * 2**30) == "35.2 GiB"
    with pytest.raises(SharpRGBError, match="SHARPRGB_MEMORY_LIMIT"):
        parse_size("lots")


def test_available_memory_is_the_smallest_of_system_and_cgroup(tmp_path, monkeypatch):
    meminfo = tmp_path / "meminfo"
    meminfo.write_text("MemTotal: 32000000 kB\nMemAvailable: 24000000 kB\n")
    assert memory._meminfo_available(str(meminfo)) == 24000000 * 1024
    v2 = tmp_path / "v2"
    v2.mkdir()
    (v2 / "memory.max").write_text("8589934592\n")
    (v2 / "memory.current").write_text("1073741824\n")
    assert memory._cgroup_room(str(v2)) == 7 * 2**30
    (v2 / "memory.max").write_text("max\n")  # no limit
    assert memory._cgroup_room(str(v2)) is None
    v1 = tmp_path / "v1" / "memory"
    v1.mkdir(parents=True)
    (v1 / "memory.limit_in_bytes").write_text("9223372036854771712\n")  # v1's "no limit"
    (v1 / "memory.usage_in_bytes").write_text("1000\n")
    assert memory._cgroup_room(str(v1.parent)) is None
    (v1 / "memory.limit_in_bytes").write_text(f"{4 * 2**30}\n")
    assert memory._cgroup_room(str(v1.parent)) == 4 * 2**30 - 1000

    monkeypatch.delenv("SHARPRGB_MEMORY_LIMIT", raising=False)
    monkeypatch.setattr(memory, "_meminfo_available", lambda: 24 * 2**30)
    monkeypatch.setattr(memory, "_cgroup_room", lambda: 6 * 2**30)
    budget = memory_budget()
    assert budget.limit == 3 * 2**30
    assert budget.source == "50% of the 6.0 GiB available"
    monkeypatch.setattr(memory, "_cgroup_room", lambda: None)
    assert memory_budget().limit == 12 * 2**30
    monkeypatch.setattr(memory, "_meminfo_available", lambda: None)
    monkeypatch.setattr(memory, "_sysconf_available", lambda: None)
    assert memory_budget().limit is None
    require(2**60, "anything")  # unknown memory: nothing refused


def test_this_machine_reports_some_memory(monkeypatch):
    monkeypatch.delenv("SHARPRGB_MEMORY_LIMIT", raising=False)
    available = memory.available_memory()
    if os.path.exists("/proc/meminfo"):
        assert available is not None and 2**26 < available < 2**50


def test_message_names_the_file_the_need_and_the_budget(monkeypatch):
    monkeypatch.delenv("SHARPRGB_MEMORY_LIMIT", raising=False)
    monkeypatch.setattr(memory, "available_memory", lambda: int(23.4 * 2**30))
    with pytest.raises(InputError) as caught:
        require(35.2 * 2**30, "reading about 10 values", "big.csv", "split the file")
    text = str(caught.value)
    assert text.startswith("big.csv: reading about 10 values needs 35.2 GiB, more than 50% of "
                           "the 23.4 GiB available (11.7 GiB); split the file")
    assert "SHARPRGB_MEMORY_LIMIT" in text and "\n" not in text
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64G")
    require(35.2 * 2**30, "the same step")  # the override lets it through


def test_large_spectral_file_refused_before_reading(tmp_path, monkeypatch, capsys):
    path = _rows_csv(tmp_path / "many rows.csv", 2000)  # 1.1 MiB, 164 000 cells
    out = tmp_path / "out" / "palette.json"
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "1M")
    code = main(["palette", "--materials", str(path), "--illuminant", "A", "--output", str(out)])
    lines = _error_lines(capsys)
    assert code == 2 and len(lines) == 1
    assert "many rows.csv" in lines[0] and "reading about 16" in lines[0]
    needs = format_bytes(estimate_read_bytes(path, path.stat().st_size)[0])
    assert f"needs {needs}, more than the limit SHARPRGB_MEMORY_LIMIT=1M" in lines[0]
    assert needs.endswith(" MiB") and 3 < float(needs.split()[0]) < 5  # 1.1 MiB + 18 B/cell
    assert not out.parent.exists() or not any(out.parent.iterdir())
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64M")  # enough: the same file reads
    assert read_spectra(path).values.shape == (2000, WAVELENGTHS.size)


def test_lamp_files_are_guarded_too(tmp_path, monkeypatch):
    from sharprgb.readers import read_illuminant_spectrum

    lines = ["nm;power"] + [f"{380 + k * 0.01:.2f};{1 + k % 7},5" for k in range(40000)]
    path = tmp_path / "lamp.csv"
    path.write_text("\n".join(lines) + "\n")
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "2M")
    with pytest.raises(InputError, match=r"lamp\.csv: reading about 8[0-9],[0-9]{3} values"):
        read_illuminant_spectrum(path)


@pytest.mark.parametrize("layout", ["rows", "short cells", "decimal comma"])
def test_read_estimate_bounds_the_measured_peak(tmp_path, layout):
    """tracemalloc peak of read_spectra against the up-front estimate.  Measured here (and at
    20 000-50 000 rows): 4-digit rows 0.81, one-digit cells 1.00, decimal-comma (careful path)
    0.92; CGATS 0.93 and one column per spectrum 0.71 at 20 000 rows."""
    path = _rows_csv(tmp_path / "t.csv", 3000, digits=0 if layout == "short cells" else 4)
    if layout == "decimal comma":
        path.write_text(path.read_text().replace(",", ";").replace(".", ","))
    size = path.stat().st_size
    assert size > SAMPLE_BYTES
    estimate, cells = estimate_read_bytes(path, size)
    assert 0.9 < cells / (3001 * 82) < 1.1
    tracemalloc.start()
    try:
        read_spectra(path)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert 0.6 < peak / estimate < 1.1


def test_real_work_fits_the_budget(tmp_path, monkeypatch):
    """The guard does not fire on real work: the shipped tables read within 64 MiB, and the
    issue's 10⁶-row file (570 MB of text; the 200 MB benchmark file peaked at 672 MB) is
    estimated at about 2 GiB, inside the budget of any machine with 5 GiB available."""
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64M")
    data = Path(__import__("sharprgb").__file__).parent / "data"
    tables = sorted(data.glob("*.csv"))
    assert tables
    for path in tables:
        read_spectra(path)
    sample = _rows_csv(tmp_path / "sample.csv", 3000)
    per_row = sample.stat().st_size / 3000
    estimate, cells = estimate_read_bytes(sample, int(per_row * 10**6))
    assert 0.9 < cells / (82 * 10**6) < 1.1
    assert 1.5 * 2**30 < estimate < 2.5 * 2**30
    on_200_mb = estimate_read_bytes(sample, 200 * 10**6)[0]
    assert 0.85 < 672e6 / on_200_mb < 1.1  # benchmarks/readers.py's measured peak


@pytest.mark.parametrize("kind", ["openexr", "envi"])
def test_texture_refused_up_front_nothing_written(tmp_path, monkeypatch, capsys, kind):
    from sharprgb.texture import colorchecker_mosaic, write_envi, write_spectral_exr

    wl = np.arange(400.0, 701.0, 10.0)
    cube = colorchecker_mosaic(wl, patch=2)
    if kind == "envi":
        path = write_envi(tmp_path / "cc.hdr", cube, wl, "bil", "uint16", 1, 10000.0)
    else:
        path = write_spectral_exr(tmp_path / "cc.exr", cube, wl)
    out = tmp_path / "out"
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "16M")
    code = main(["texture", str(path), "-i", "A", "-o", str(out / "x.exr"), "-q"])
    lines = _error_lines(capsys)
    assert code == 2 and len(lines) == 1
    assert path.name in lines[0] and "12×8 texels of 31 bands into 1 output(s) needs" in lines[0]
    assert "more than the limit SHARPRGB_MEMORY_LIMIT=16M" in lines[0]
    assert not out.exists() or not any(out.iterdir())
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "256M")  # the fixed cost and a chunk fit
    assert main(["texture", str(path), "-i", "A", "-o", str(out / "x.exr"), "-q"]) == 0
    assert (out / "x.exr").is_file()


def test_tiled_texture_estimate_counts_the_whole_image():
    from sharprgb.texture import Options, TextureSource
    from sharprgb.texture.convert import TEXTURE_FIXED_BYTES, texture_bytes

    cube = TextureSource(Path("t.hdr"), "envi", "reflective", 16384, 16384, np.arange(31.0))
    scanline = texture_bytes(cube, 4)
    tiled = texture_bytes(cube, 4, Options(tiled=True))
    assert TEXTURE_FIXED_BYTES < scanline < TEXTURE_FIXED_BYTES + 160 * 2**20  # one chunk
    assert tiled - scanline == 16384 * 16384 * 3 * 4 * 5  # 4 targets' images + OIIO's copy


def test_convert_refuses_a_large_image_nothing_written(tmp_path, monkeypatch, capsys):
    import OpenImageIO as oiio

    source = tmp_path / "plate.exr"
    buffer = oiio.ImageBuf(oiio.ImageSpec(512, 256, 4, "half"))
    oiio.ImageBufAlgo.fill(buffer, (0.18, 0.18, 0.18, 1.0))
    assert buffer.write(str(source))
    out = tmp_path / "out.exr"
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "1M")
    code = main(["convert", str(source), str(out), "--from", "ACEScg", "--to", "Linear Sharp RGB"])
    lines = _error_lines(capsys)
    assert code == 2 and len(lines) == 1
    # 512 × 256 texels × 2 bytes × (2 × 4 channels) = 2.0 MiB
    assert "plate.exr: converting the image needs 2.0 MiB, more than the limit" in lines[0]
    assert not out.exists() and list(tmp_path.iterdir()) == [source]
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "4M")
    assert main(["convert", str(source), str(out), "--from", "ACEScg",
                 "--to", "Linear Sharp RGB"]) == 0


def test_scene_triangles_refused_before_gathering(monkeypatch):
    from sharprgb.render.geometry import scene_mesh
    from sharprgb.render.scene import load_scene

    scene = load_scene("ward2002")
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "8M")
    with pytest.raises(InputError, match=r"ward2002\.toml: the scene's 40,972 triangles needs "
                                         r"25\.0 MiB"):
        scene_mesh(scene)
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64M")
    assert len(scene_mesh(scene).faces) == 40972


def test_scene_objects_estimate_and_mesh_files(tmp_path, monkeypatch):
    import trimesh

    from sharprgb.render.scene_shapes import (
        MESH_FILE_FACTOR,
        SPHERE_TRIANGLE_BYTES,
        build_object,
        objects_bytes,
    )

    spheres = [{"shape": "sphere", "subdivisions": 7}] * 3
    assert objects_bytes(spheres, tmp_path) == 3 * 327680 * (
        SPHERE_TRIANGLE_BYTES + memory.TRIANGLE_BYTES)
    mesh = tmp_path / "bunny.obj"
    trimesh.creation.icosphere(subdivisions=3).export(mesh)
    table = {"shape": "mesh", "file": "bunny.obj", "material": "white"}
    assert objects_bytes([table], tmp_path / "scene.toml") == MESH_FILE_FACTOR * mesh.stat().st_size
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64K")
    with pytest.raises(InputError, match=r"bunny\.obj: reading the mesh needs"):
        build_object(0, table, {"white": None}, tmp_path / "scene.toml")


def test_validate_estimate_matches_the_measured_peaks():
    """pyrender, ward2002 (peak RSS, see VALIDATE_BYTES_PER_PIXEL): the default 512² run is well
    inside any budget; 8192² (the issue's ~48 GB) is refused on a machine with < 96 GB."""
    from sharprgb.render.scene import load_scene

    scene = load_scene("ward2002")
    at_512 = estimate_validate_bytes(scene, 512, "pyrender")
    assert 200 * 2**20 < at_512 < 300 * 2**20  # measured rise 64² → 512²: 232 MiB
    at_8192 = estimate_validate_bytes(scene, 8192, "pyrender")
    assert 0.9 < at_8192 / 48e9 < 1.3
    assert estimate_validate_bytes(scene, 1024, "mitsuba") > estimate_validate_bytes(
        scene, 1024, "pyrender")


def test_palette_with_many_materials_refused_before_computing(tmp_path, monkeypatch, capsys):
    from sharprgb.commands.palette import PALETTE_BYTES_PER_MATERIAL, WRITE_BYTES_PER_MATERIAL

    path = _rows_csv(tmp_path / "paints.csv", 2000)
    out = tmp_path / "out"
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "5M")  # the file reads (3.9 MiB), 4 palettes not
    arguments = ["palette", "--materials", str(path), "-i", "A", "-i", "FL2", "--space", "sharp",
                 "--space", "srgb", "--out-dir", str(out), "--quiet"]
    code = main(arguments)
    lines = _error_lines(capsys)
    assert code == 2 and len(lines) == 1
    needs = format_bytes(2000 * (4 * PALETTE_BYTES_PER_MATERIAL + WRITE_BYTES_PER_MATERIAL))
    assert f"2,000 materials × 4 palette(s) needs {needs}, more than the limit" in lines[0]
    assert not out.exists()
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "8M")  # within it: 4 palettes written
    assert main([*arguments, "--format", "csv"]) == 0
    assert len(list(out.glob("*.csv"))) >= 4


def test_cxf_book_refused_before_parsing(tmp_path, monkeypatch):
    path = _rows_csv(tmp_path / "paints.csv", 200)
    book = tmp_path / "paints.cxf"
    assert main(["palette", "--materials", str(path), "-i", "A", "--format", "cxf",
                 "--output", str(book), "--quiet"]) == 0
    needs = format_bytes(12 * book.stat().st_size)
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64K")
    with pytest.raises(InputError, match=rf"paints\.cxf: parsing the CxF3 file needs {needs}"):
        read_spectra(book)
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "64M")
    assert read_spectra(book).values.shape == (200, WAVELENGTHS.size)


def test_validate_and_scene_loading_are_refused_up_front(tmp_path, monkeypatch, capsys):
    """The two call sites the lead wired: validate's render buffers and a scene's objects."""
    from sharprgb.cli import main

    out = tmp_path / "report"
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "50M")  # 512² pyrender needs about 225 MiB
    assert main(["validate", "--resolution", "512", "--quiet", "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert "ward2002.toml" in error and "validate at 512x512 on pyrender needs" in error
    assert "\n" not in error and not out.exists()
    monkeypatch.setenv("SHARPRGB_MEMORY_LIMIT", "1K")  # below one sphere's triangles
    assert main(["validate", "--resolution", "16", "--quiet", "--out", str(out)]) == 2
    error = capsys.readouterr().err.strip()
    assert "building 3 objects needs" in error and not out.exists()
