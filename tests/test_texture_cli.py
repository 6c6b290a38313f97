"""``sharprgb texture``: batches, resuming, and bad input (one line, exit 2, no partial output)."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from sharprgb.cli import main
from sharprgb.texture import colorchecker_mosaic, paint_gradient
from sharprgb.texture.samples import exr_channel_name, write_envi, write_spectral_exr

WL = np.arange(400.0, 701.0, 10.0)


@pytest.fixture
def library(tmp_path):
    folder = tmp_path / "in"
    wl5 = np.arange(380.0, 731.0, 5.0)
    write_spectral_exr(folder / "cc.exr", colorchecker_mosaic(wl5, patch=2), wl5, pixel_type="half")
    write_envi(folder / "grad.hdr", paint_gradient(WL, 16, 4), WL, "bip", "uint16", 1, 10000.0)
    return folder


def _error_lines(capsys) -> list[str]:
    return [line for line in capsys.readouterr().err.splitlines() if line.startswith("sharprgb:")]


def _outputs(folder):
    return sorted(p.name for p in folder.iterdir()) if folder.exists() else []


def test_batch_writes_every_file_light_space_and_resumes(library, tmp_path, capsys):
    out = tmp_path / "out"
    argv = [
        str(library),
        "-i",
        "A",
        "-i",
        "FL2",
        "-s",
        "sharp",
        "-s",
        "srgb",
        "--out-dir",
        str(out),
    ]
    assert main(["texture", *argv, "-q"]) == 0
    names = _outputs(out)
    for stem in ("cc", "grad"):
        for light in ("A", "FL2"):
            for space in ("sharp", "srgb"):
                assert f"{stem}_{light}_{space}.exr" in names
                assert f"{stem}_{light}_{space}.json" in names
    with open(out / "texture-summary.csv", newline="") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["status"] for r in rows] == ["written"] * 8
    # second run: everything matches its sidecar; a changed illuminant set writes only the new one
    assert main(["texture", *argv, "-q"]) == 0
    with open(out / "texture-summary.csv", newline="") as handle:
        assert {r["status"] for r in csv.DictReader(handle)} == {"skipped"}
    sidecar = out / "cc_A_sharp.json"
    document = json.loads(sidecar.read_text())
    assert document["settings"]["input_hash"]["algorithm"] == "xxh3_128"
    document["settings"]["input_hash"]["hexdigest"] = "0" * 32  # as if the input had changed
    sidecar.write_text(json.dumps(document))
    assert main(["texture", *argv, "-q"]) == 0
    with open(out / "texture-summary.csv", newline="") as handle:
        written = [r["output"] for r in csv.DictReader(handle) if r["status"] == "written"]
    assert written == [str(out / "cc_A_sharp.exr")]


def test_single_output_and_options_like_palette(library, tmp_path):
    target = tmp_path / "one.exr"
    assert main(["texture", str(library / "cc.exr"), "-i", "FL2", "-o", str(target), "-q"]) == 0
    assert target.exists() and target.with_suffix(".json").exists()


def test_one_output_needs_one_texture(library, tmp_path, capsys):
    code = main(["texture", str(library), "-i", "A", "-o", str(tmp_path / "x.exr")])
    assert code == 2
    assert "give --out-dir DIR" in _error_lines(capsys)[-1]


def _bad_exr_channels(folder):
    cube = colorchecker_mosaic(WL, patch=1)
    names = [f"band{i}" for i in range(WL.size)]
    return write_spectral_exr(folder / "bands.exr", cube, WL, channel_names=names)


def _missing_band(folder):
    keep = WL != 560.0
    return write_spectral_exr(folder / "gap.exr", colorchecker_mosaic(WL[keep], 1), WL[keep])


def _duplicate_band(folder):
    names = [exr_channel_name("T", w) for w in WL]
    names[15] = "T.0,55um"  # 550 nm again, in micrometers
    names[16] = exr_channel_name("T", 550.0)
    return write_spectral_exr(
        folder / "dup.exr", colorchecker_mosaic(WL, 1), WL, channel_names=names
    )


def _no_wavelengths(folder):
    header = write_envi(folder / "nowl.hdr", colorchecker_mosaic(WL, 1), WL)
    text = header.read_text()
    header.write_text(text[: text.index("wavelength =")])
    return header


def _size_mismatch(folder):
    header = write_envi(folder / "short.hdr", colorchecker_mosaic(WL, 1), WL)
    raw = header.with_suffix(".raw")
    raw.write_bytes(raw.read_bytes()[:-100])
    return header


def _truncated_exr(folder):
    path = write_spectral_exr(folder / "cut.exr", colorchecker_mosaic(WL, patch=8), WL)
    path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    return path


def _mismatching_layers(folder):
    """A two-part EXR: the reflective layer 8×4, the emissive one 4×2."""
    import OpenImageIO as oiio

    specs = []
    for layer, (width, height) in (("T", (8, 4)), ("S0", (4, 2))):
        spec = oiio.ImageSpec(width, height, WL.size, "float")
        spec.channelnames = [exr_channel_name(layer, w) for w in WL]
        spec.full_width, spec.full_height = 8, 4
        spec.attribute("name", layer)
        specs.append(spec)
    path = folder / "parts.exr"
    output = oiio.ImageOutput.create(str(path))
    assert output.open(str(path), specs)
    for i, spec in enumerate(specs):
        if i:
            assert output.open(str(path), spec, "AppendSubimage")
        assert output.write_image(np.zeros((spec.height, spec.width, WL.size), np.float32))
    output.close()
    return path


BAD = {
    "layers": (_mismatching_layers, "layers of mismatching size: T 8×4, S0 4×2"),
    "channels": (_bad_exr_channels, "no channel name reads as a wavelength"),
    "missing": (_missing_band, "band(s) missing at 560 nm"),
    "duplicate": (_duplicate_band, "duplicate band"),
    "no-wavelengths": (_no_wavelengths, "no wavelength list"),
    "size": (_size_mismatch, "data file short.raw holds 2876 bytes but the header"),
    "truncated": (_truncated_exr, "unreadable"),
}


@pytest.mark.parametrize("case", BAD)
def test_bad_input_one_line_exit_2_nothing_written(tmp_path, capsys, case):
    make, message = BAD[case]
    path = make(tmp_path)
    out = tmp_path / "out"
    code = main(["texture", str(path), "-i", "A", "-o", str(out / "x.exr"), "-q"])
    lines = _error_lines(capsys)
    assert code == 2
    assert len(lines) == 1 and message in lines[0] and path.name in lines[0]
    assert _outputs(out) == []  # no output and no temporary file left behind


def test_batch_goes_on_and_lists_failures(library, tmp_path, capsys):
    _truncated_exr(library)
    _no_wavelengths(library)
    out = tmp_path / "out"
    code = main(["texture", str(library / "*"), "-i", "A", "--out-dir", str(out), "-q"])
    assert code == 2
    lines = _error_lines(capsys)
    assert len(lines) == 2
    assert any("cut.exr" in line for line in lines) and any("nowl.hdr" in line for line in lines)
    assert {"cc_A_sharp.exr", "grad_A_sharp.exr"} <= set(_outputs(out))
    assert not any(n.startswith(("cut", "nowl", ".")) for n in _outputs(out))
    with open(out / "texture-summary.csv", newline="") as handle:
        status = {r["file"].rsplit("/", 1)[-1]: r["status"] for r in csv.DictReader(handle)}
    assert status == {
        "cc.exr": "written",
        "cut.exr": "failed",
        "grad.hdr": "written",
        "nowl.hdr": "failed",
    }


def test_unknown_names_fail_before_any_file(library, tmp_path, capsys):
    out = tmp_path / "out"
    assert main(["texture", str(library), "-i", "FL22", "--out-dir", str(out)]) == 2
    assert main(["texture", str(library), "-i", "A", "-s", "rec709x", "--out-dir", str(out)]) == 2
    assert (
        main(["texture", str(library), "-i", "A", "--rgb-space", "p3x", "--out-dir", str(out)]) == 2
    )
    assert len(_error_lines(capsys)) == 3
    assert not out.exists()


@pytest.mark.parametrize("tiled", [False, True])
def test_two_runs_give_byte_identical_files(library, tmp_path, tiled):
    outputs = []
    for run in ("first", "second"):
        out = tmp_path / run
        argv = [str(library / "cc.exr"), "-i", "FL2", "-s", "srgb", "--out-dir", str(out), "-q"]
        assert main(["texture", *argv, *(["--tiled"] if tiled else [])]) == 0
        outputs.append({p.name: p.read_bytes() for p in sorted(out.iterdir())
                        if p.suffix in (".exr", ".json")})
    assert outputs[0].keys() == outputs[1].keys() and outputs[0]
    for name, data in outputs[0].items():
        assert data == outputs[1][name], f"{name} differs between two identical runs"
