"""Issue 14's failure classes, end to end through the CLI, mostly on mutations of shipped files.

Each bad input must give one line naming the file (and line / field where it makes sense),
exit 2, no traceback and nothing at the output names; each valid-but-unusual input must read.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

from sharprgb.cli import main
from sharprgb.readers import read_spectra

DATA = Path(__file__).parent / "data"
METALS = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "metals"
GOLD = METALS / "gold_johnson_christy_1972.csv"
SHARED = Path(__file__).parents[1].parent / "shared" / "data" / "corpus" / "spectral"
WAVELENGTHS = list(range(380, 781, 10))


def run(capsys, *argv: str) -> tuple[int, str]:
    """Exit status and stderr of ``sharprgb argv``."""
    status = main(list(argv))
    return status, capsys.readouterr().err


def assert_one_line(err: str, *fragments: str) -> None:
    assert err.count("\n") == 1 and err.endswith("\n"), err
    assert "Traceback" not in err
    assert all(c >= " " for c in err[:-1]), repr(err)  # no raw control bytes or line breaks
    for fragment in fragments:
        assert fragment in err, (fragment, err)


def palette_fails(capsys, tmp_path, materials: str, *fragments: str, illuminant="A",
                  fmt="csv") -> None:
    output = tmp_path / "out" / f"p.{fmt}"
    status, err = run(capsys, "palette", "-m", materials, "-i", illuminant, "-o", str(output),
                      "-q")
    assert status == 2, err
    assert_one_line(err, *fragments)
    assert not output.parent.exists() or not any(output.parent.iterdir())


def palette_rows(path: Path) -> dict[str, np.ndarray]:
    lines = path.read_text().splitlines()[1:]
    return {cells[0]: np.array([float(c) for c in cells[1:4]])
            for cells in (line.split(",") for line in lines)}


# --- CGATS / delimited rows with the wrong number of fields ------------------------------------

def _cgats_with_text_fields(extra: str = "") -> str:
    """A tab-separated CGATS.17 whose names and Munsell notations hold spaces (BabelColor-like)."""
    bands = "\t".join(f"SPECTRAL_NM_{w}" for w in WAVELENGTHS)
    row = "\t".join(f"{0.05 + 0.001 * k:.4f}" for k in range(len(WAVELENGTHS)))
    lines = ["CGATS.17", "NUMBER_OF_FIELDS 45", "BEGIN_DATA_FORMAT",
             f"SAMPLE_ID\tSAMPLE_NAME\tMunsell\tISCC-NBS Name\t{bands}", "END_DATA_FORMAT",
             "NUMBER_OF_SETS 2", "BEGIN_DATA",
             f"1\tdark skin\t3YR 3.7/3.2\tmoderate brown\t{row}",
             f"13\tBlue\t7.5PB 2.9/12.7\tvivid purplish blue\t{row}{extra}", "END_DATA"]
    return "\r\n".join(lines) + "\r\n"


def test_cgats_row_with_one_value_too_many_is_an_error_not_a_resplit(tmp_path, capsys):
    good = tmp_path / "good.txt"
    good.write_text(_cgats_with_text_fields(), newline="")
    assert read_spectra(good).names == ("dark skin", "Blue")
    bad = tmp_path / "extra.txt"
    bad.write_text(_cgats_with_text_fields("\t0.3"), newline="")
    palette_fails(capsys, tmp_path, str(bad), "extra.txt:9", "46 fields", "lists 45")


@pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is not present")
def test_real_babelcolor_row_with_one_value_too_many(tmp_path, capsys):
    # The GPL file is read in place and mutated in tmp_path, never copied into the project.
    text = (SHARED / "babelcolor_cc_avg30_spectral_nm_.txt").read_bytes().decode()
    lines = text.split("\r\n")
    k = next(i for i, line in enumerate(lines) if "\tBlue\t" in line)
    lines[k] += "\t0.3"
    bad = tmp_path / "babel_extra.txt"
    bad.write_bytes("\r\n".join(lines).encode())
    palette_fails(capsys, tmp_path, str(bad), f"babel_extra.txt:{k + 1}", "tab-separated")


def test_delimited_row_with_one_cell_too_many(tmp_path, capsys):
    text = (DATA / "colour_colorchecker_n_ohta_transposed.csv").read_text().splitlines()
    text[3] += "\t0.5"
    bad = tmp_path / "ohta_extra.csv"
    bad.write_text("\n".join(text) + "\n")
    palette_fails(capsys, tmp_path, str(bad), "ohta_extra.csv:4", "the header has 82")


# --- two inputs, one output name ---------------------------------------------------------------

def test_two_lamps_with_one_file_name_are_an_error_before_anything_is_written(tmp_path, capsys):
    first, second = tmp_path / "studio" / "led.sp", tmp_path / "client" / "led.sp"
    for path in (first, second):
        path.parent.mkdir()
        shutil.copy(DATA / "synthetic_argyll_led.sp", path)
    lines = second.read_text().splitlines()
    data = lines.index("BEGIN_DATA") + 1
    lines[data] = " ".join(f"{0.5 * float(v):.6f}" for v in lines[data].split())  # dimmer
    second.write_text("\n".join(lines) + "\n")
    out = tmp_path / "palettes"
    status, err = run(capsys, "palette", "-i", str(first), "-i", str(second), "--format", "all",
                      "--out-dir", str(out), "-q")
    assert status == 2
    assert_one_line(err, '"led"', str(first), str(second), "rename")
    assert not out.exists() or not any(out.iterdir())


def test_one_lamp_named_twice_is_one_palette(tmp_path, capsys):
    lamp = DATA / "synthetic_argyll_led.sp"
    out = tmp_path / "palettes"
    status, err = run(capsys, "palette", "-i", str(lamp), "-i", f"{lamp.parent}/../data/"
                      f"{lamp.name}", "--out-dir", str(out), "-q")
    assert status == 0, err
    assert sorted(p.name for p in out.iterdir()) == ["metamerism.csv",
                                                     "synthetic_argyll_led_sharp.csv"]


# --- measured lamps as they come ---------------------------------------------------------------

def test_lamp_without_visible_power_is_an_error_in_every_format(tmp_path, capsys):
    lamp = tmp_path / "uv_lamp.csv"
    lamp.write_text("wavelength,power\n" + "".join(
        f"{w},{1.0 if w < 360 else 0.0}\n" for w in range(300, 831, 5)))
    for fmt in ("csv", "json"):
        palette_fails(capsys, tmp_path, "colorchecker", "uv_lamp.csv:1", "no power in 360-830",
                      illuminant=str(lamp), fmt=fmt)
    out = tmp_path / "batch"
    status, err = run(capsys, "palette", "-i", str(lamp), "--format", "all", "--out-dir",
                      str(out), "-q")
    assert status == 2 and not out.exists(), err
    assert_one_line(err, "no power")


def test_lamp_dark_noise_is_one_warning_and_the_colors_are_colours(tmp_path, capsys):
    import colour

    from sharprgb.colorimetry import white_XYZ
    from sharprgb.illuminants import get_illuminant

    lamp = DATA / "synthetic_oceanoptics_dark_noise.scope"
    output = tmp_path / "p.csv"
    status, err = run(capsys, "palette", "-i", str(lamp), "-o", str(output), "-q")
    assert status == 0, err
    assert_one_line(err, "sharprgb: warning:", "negative values", "-0.0013", "set to 0")
    # Independent: colour-science integrates the same file, negatives clipped, by itself.
    rows = [line.split("\t") for line in lamp.read_text().splitlines()[11:-1]]
    wl, power = np.array(rows, dtype=float).T
    inside = (wl >= 360) & (wl <= 830)
    sd = colour.SpectralDistribution(np.clip(power[inside], 0, None), wl[inside]).align(
        colour.SpectralShape(360, 830, 1), interpolator=colour.LinearInterpolator)
    cmfs = colour.MSDS_CMFS["CIE 1931 2 Degree Standard Observer"]
    expected = colour.XYZ_to_xy(colour.sd_to_XYZ(sd, cmfs, method="Integration"))
    with pytest.warns(UserWarning):
        light = get_illuminant(str(lamp))
    assert_allclose(colour.XYZ_to_xy(white_XYZ(light)), expected, atol=2e-4)


def test_lamp_negative_beyond_dark_noise_is_an_error(tmp_path, capsys):
    lines = (DATA / "synthetic_oceanoptics_dark_noise.scope").read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("550."))
    lines[k] = lines[k].split("\t")[0] + "\t-2.0000E-01"
    bad = tmp_path / "noisy.scope"
    bad.write_text("\n".join(lines) + "\n")
    palette_fails(capsys, tmp_path, "colorchecker", f"noisy.scope:{k + 1}", "dark noise",
                  illuminant=str(bad))


# --- RGB lists ---------------------------------------------------------------------------------

@pytest.mark.parametrize(("name", "text", "fragments"), [
    ("bools.json", '[{"name": "a", "rgb": [true, false, true]}]', ['"a"', "true/false"]),
    ("bool_map.json", '{"a": [true, 0.5, 0.2]}', ['"a"', "not RGB values"]),
    ("deep.json", "[" * 100_000 + "]" * 100_000, ["deep.json", "nested too deeply"]),
    ("huge_int.json", '{"a": [1' + "0" * 5000 + ", 0, 0]}", ['"a"', "finite"]),
    ("newline_name.csv", 'name,r,g,b\n"red\nline",1,0,0\nblue,0,0,1\n',
     ["newline_name.csv:2", "line break"]),
])
def test_bad_rgb_lists(tmp_path, capsys, name, text, fragments):
    path = tmp_path / name
    path.write_text(text)
    palette_fails(capsys, tmp_path, str(path), *fragments)


def test_rgb_csv_with_a_space_separated_header_reads_like_the_comma_one(tmp_path, capsys):
    spaced, commas = tmp_path / "spaced.csv", tmp_path / "commas.csv"
    spaced.write_text("name r g b\nred 0.8 0.1 0.1\nblue 0.1 0.1 0.8\n")
    commas.write_text("name,r,g,b\nred,0.8,0.1,0.1\n\"blue\",0.1,0.1,0.8,\n")
    results = []
    for path in (spaced, commas):
        output = tmp_path / f"{path.stem}_palette.csv"
        status, err = run(capsys, "palette", "-m", str(path), "-i", "A", "-o", str(output), "-q")
        assert status == 0, err
        results.append(palette_rows(output))
    assert list(results[0]) == ["red", "blue"] == list(results[1])
    assert_allclose(np.array(list(results[0].values())), np.array(list(results[1].values())),
                    rtol=0, atol=1e-15)


# --- metal n,k tables --------------------------------------------------------------------------

def _gold_palette(tmp_path, capsys, data: bytes, name: str) -> np.ndarray:
    table = tmp_path / name
    table.write_bytes(data)
    output = tmp_path / f"{name}.palette.csv"
    status, err = run(capsys, "palette", "-m", f"metal:{table}", "-i", "A", "-o", str(output),
                      "-q")
    assert status == 0, err
    return next(iter(palette_rows(output).values()))


def test_metal_tables_in_latin1_or_with_a_bom_read_like_utf8(tmp_path, capsys):
    text = GOLD.read_text(encoding="utf-8")
    reference = _gold_palette(tmp_path, capsys, text.encode(), "gold.csv")
    latin1 = text.replace("# Au", "# Au (Goldschmiede Müller, Köln)", 1).encode("latin-1")
    for name, data in (("latin1.csv", latin1), ("bom.csv", b"\xef\xbb\xbf" + text.encode())):
        assert_allclose(_gold_palette(tmp_path, capsys, data, name), reference, rtol=0, atol=0)


@pytest.mark.parametrize(("value", "field"), [("nan", "n"), ("inf", "k"), ("1e308", "n"),
                                               ("-1e400", "k")])
def test_metal_table_with_non_finite_or_huge_values(tmp_path, capsys, value, field):
    lines = GOLD.read_text().splitlines()
    wavelength, n, k = lines[10].split(",")
    lines[10] = ",".join([wavelength, value if field == "n" else n, value if field == "k" else k])
    bad = tmp_path / "gold_bad.csv"
    bad.write_text("\n".join(lines) + "\n")
    palette_fails(capsys, tmp_path, f"metal:{bad}", "gold_bad.csv:11", f'field "{field}"')


def test_metal_message_names_the_file_not_its_provenance_comment(tmp_path, capsys):
    lines = GOLD.read_text().splitlines()
    kept = lines[:2] + [line for line in lines[2:] if float(line.split(",")[0]) >= 450]
    narrow = tmp_path / "gold_from_450.csv"
    narrow.write_text("\n".join(kept) + "\n")
    palette_fails(capsys, tmp_path, f"metal:{narrow}", f"{narrow}:", "covers")
    assert len(lines[0]) > 300  # the provenance line the message used to start with


# --- one row per sample with sample IDs >= 100 -------------------------------------------------

def test_one_row_per_sample_with_ids_of_100_and_more(tmp_path):
    original = DATA / "colour_colorchecker_n_ohta_transposed.csv"
    lines = original.read_text().splitlines()
    renumbered = [lines[0]] + [f"{100 + k}\t{line.split(chr(9), 1)[1]}"
                               for k, line in enumerate(lines[1:]) if line.strip()]
    path = tmp_path / "ids_from_100.csv"
    path.write_text("\n".join(renumbered) + "\n")
    ours, reference = read_spectra(path), read_spectra(original)
    assert ours.names == tuple(str(100 + k) for k in range(len(reference)))
    assert_allclose(ours.wavelengths, reference.wavelengths, rtol=0, atol=0)
    assert_allclose(ours.values, reference.values, rtol=0, atol=0)


# --- output paths that cannot be written -------------------------------------------------------

def _named(output: Path) -> str:
    """What the message must name: the file, or for /proc and /sys the folder that refuses."""
    return str(output) if output.parent.is_relative_to("/tmp") or "folder" in output.name \
        else f"output folder {output.parent} is not writable"


@pytest.mark.parametrize("target", ["folder", "/proc/sharprgb.csv", "/sys/sharprgb.csv"])
def test_palette_output_that_cannot_be_written(tmp_path, capsys, target):
    output = tmp_path / "folder" if target == "folder" else Path(target)
    if target == "folder":
        output.mkdir()
    status, err = run(capsys, "palette", "-i", "A", "-f", "csv", "-o", str(output), "-q")
    assert status == 2
    assert_one_line(err, _named(output))


@pytest.mark.parametrize("target", ["folder.exr", "/proc/out.exr", "/sys/out.exr"])
def test_convert_output_that_cannot_be_written(tmp_path, capsys, target):
    import OpenImageIO as oiio

    source = tmp_path / "in.exr"
    image = oiio.ImageBuf(oiio.ImageSpec(4, 4, 3, oiio.FLOAT))
    assert image.write(str(source))
    output = tmp_path / target if target == "folder.exr" else Path(target)
    if target == "folder.exr":
        output.mkdir()
    status, err = run(capsys, "convert", str(source), str(output), "--to", "ACEScg")
    assert status == 2
    assert_one_line(err, _named(output))


def test_ocio_build_output_that_cannot_be_written(tmp_path, capsys):
    for output in (tmp_path / "folder.ocio", Path("/sys/config.ocio")):
        if output.parent == tmp_path:
            output.mkdir()
        status, err = run(capsys, "ocio", "build", "--output", str(output))
        assert status == 2
        assert_one_line(err, _named(output))


# --- messages ----------------------------------------------------------------------------------

def test_raw_control_bytes_in_a_file_come_out_as_one_line(tmp_path, capsys):
    text = (DATA / "colour_colorchecker_n_ohta.csv").read_text().splitlines()
    header = text[0].split(",")
    # A form feed (a line break to some terminals) becomes a space, a bell byte an escape.
    header[1] = header[2] = "dup\x0cname\x07"
    text[0] = ",".join(header)
    bad = tmp_path / "control.csv"
    bad.write_text("\n".join(text) + "\n")
    palette_fails(capsys, tmp_path, str(bad), "control.csv:1",
                  'duplicate sample name "dup name\\x07"')


def test_multi_line_library_messages_become_one_line(tmp_path, capfd):
    capsys = capfd  # libpng writes to file descriptor 2 itself: capture at that level
    source = tmp_path / "broken.png"
    png = tmp_path / "ok.png"
    import OpenImageIO as oiio

    image = oiio.ImageBuf(oiio.ImageSpec(64, 64, 3, oiio.UINT8))
    image.specmod().attribute("ImageDescription", "x" * 4000)
    assert image.write(str(png))
    source.write_bytes(png.read_bytes()[:300])
    # OpenImageIO's message has a line per layer (PNG reader, libpng), and libpng prints its own.
    status, err = run(capsys, "convert", str(source), str(tmp_path / "o.exr"), "--to", "ACEScg")
    assert status == 2
    assert_one_line(err, f"sharprgb: error: {source}: cannot read the image")
    assert not (tmp_path / "o.exr").exists()


def test_json_material_list_document_survives_round_trip(tmp_path, capsys):
    # The good path next to the bad ones above: numbers (ints and floats) are RGB values.
    path = tmp_path / "good.json"
    path.write_text(json.dumps({"red": [200, 30, 30], "grey": [0.5, 0.5, 0.5]}))
    output = tmp_path / "p.csv"
    status, err = run(capsys, "palette", "-m", str(path), "-i", "D65", "-o", str(output), "-q")
    assert status == 0, err
    assert list(palette_rows(output)) == ["red", "grey"]
