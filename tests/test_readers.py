"""Spectral file readers: real files vs. colour-science and their own numbers; dialects; errors."""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import colour
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from sharprgb.errors import InputError, SharpRGBWarning
from sharprgb.readers import read_illuminant_spectrum, read_spectra
from sharprgb.spectra import check_reflectances

DATA = Path(__file__).parent / "data"
SHARED = Path(__file__).resolve().parents[2] / "shared" / "data"
CORPUS = SHARED / "corpus" / "spectral"
needs_shared = pytest.mark.skipif(not SHARED.is_dir(), reason="../shared/data is not present")

OBSERVER_2 = "CIE 1931 2 Degree Standard Observer"
OBSERVER_10 = "CIE 1964 10 Degree Standard Observer"


def _XYZ_Lab(values, wavelengths, illuminant: str, observer: str):
    """XYZ (Y of the white = 1) and Lab of a reflectance, by colour-science (ASTM E308)."""
    sd = colour.SpectralDistribution(dict(zip(wavelengths, values, strict=True)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        XYZ = colour.sd_to_XYZ(sd, colour.MSDS_CMFS[observer], colour.SDS_ILLUMINANTS[illuminant])
    XYZ = XYZ / 100
    return XYZ, colour.XYZ_to_Lab(XYZ, colour.CCS_ILLUMINANTS[observer][illuminant])


def _file_columns(spectra, names) -> np.ndarray:
    """The file's own non-spectral columns (e.g. LAB_L) as numbers, one row per sample."""
    fields = spectra.metadata["fields"]
    return np.array([[float(fields[n][i].replace(",", ".")) for n in names]
                     for i in range(len(spectra))])


def _write(tmp_path: Path, name: str, text: str, newline: str = "\n") -> Path:
    path = tmp_path / name
    path.write_bytes(text.replace("\n", newline).encode("utf-8"))
    return path


# --- real files --------------------------------------------------------------------------------

XRITE = [DATA / "xrite_colorport_spectrolino_nm380.txt",
         SHARED / "cgats" / "X-Rite_Digital_Colour_Checker.txt"]


@pytest.mark.parametrize("path", XRITE, ids=["tests-data", "shared-cgats"])
def test_xrite_colorport_export_matches_colour(path):
    if not path.exists():
        pytest.skip(f"{path} not present")
    spectra = read_spectra(path)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reference = colour.io.read_sds_from_xrite_file(str(path))
    assert spectra.names == tuple(reference)  # SAMPLE_NAME X1..X10, not SampleID
    for name, sd in reference.items():
        assert_array_equal(spectra.wavelengths, sd.wavelengths)
        assert_allclose(spectra.get(name), sd.values, rtol=0, atol=1e-12)
    assert spectra.lines == tuple(range(15, 25))  # CRLF file, data from line 15
    assert spectra.metadata["fields"]["SampleID"][:3] == ("1", "2", "3")
    assert "no identifier line" in spectra.notes[0]
    assert not any("percent" in note for note in spectra.notes)


@pytest.mark.parametrize("name", ["colour_colorchecker_n_ohta.csv",
                                  "colour_colorchecker_n_ohta_transposed.csv"])
def test_colour_csv_files_match_colour_reader_and_dataset(name):
    spectra = read_spectra(DATA / name)
    reference = colour.SDS_COLOURCHECKERS["ColorChecker N Ohta"]
    assert spectra.names == tuple(str(k) for k in range(1, 25))
    assert_array_equal(spectra.wavelengths, np.arange(380, 781, 5))
    expected = np.array([sd.values for sd in reference.values()])
    assert_allclose(spectra.values, expected, rtol=0, atol=1e-12)
    if "transposed" not in name:
        by_colour = colour.io.read_sds_from_csv_file(str(DATA / name))
        assert_allclose(spectra.values, np.array([sd.values for sd in by_colour.values()]),
                        rtol=0, atol=1e-12)
        assert spectra.lines == (1,) * 24  # one column per spectrum: the header line
    else:
        assert spectra.lines == tuple(range(2, 26))


def test_i1pro_comma_decimal_pairs_agree_with_the_files_own_Lab():
    spectra = read_spectra(DATA / "i1pro_de_commadecimal_nm_dec_pairs.txt")
    assert spectra.names[:4] == ("0", "5", "10", "15")  # quoted SampleID
    assert_array_equal(spectra.wavelengths, np.arange(380, 731, 10))
    assert spectra.values[0, :2].tolist() == [0.180005, 0.233768]  # "0,180005", "0,233768"
    assert spectra.lines[0] == 15
    assert any("decimal comma" in note for note in spectra.notes)
    assert any("SPECTRAL_NM/SPECTRAL_DEC" in note for note in spectra.notes)
    # The instrument's Lab (D50, 2°) against colour-science's integration of our spectra:
    # measured max ΔE2000 0.017 (the instrument integrates its own wider range).
    Lab_file = _file_columns(spectra, ("LAB_L", "LAB_A", "LAB_B"))
    Lab_ours = np.array([_XYZ_Lab(v, spectra.wavelengths, "D50", OBSERVER_2)[1]
                         for v in spectra.values])
    assert colour.delta_E(Lab_file, Lab_ours, method="CIE 2000").max() < 0.05


def test_colorport_is126422_single_sample():
    path = DATA / "colorport_is126422_single.txt"
    spectra = read_spectra(path)
    assert spectra.names == ("1",) and spectra.lines == (18,)
    assert "IS126422" in spectra.notes[0]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reference = colour.io.read_sds_from_xrite_file(str(path))
    assert_allclose(spectra.values[0], reference["1"].values, rtol=0, atol=1e-12)
    # The file's Lab is written as whole numbers (45 58 14); ours integrates to 45.80 58.10 14.12.
    Lab_file = _file_columns(spectra, ("LAB_L", "LAB_A", "LAB_B"))[0]
    Lab_ours = _XYZ_Lab(spectra.values[0], spectra.wavelengths, "D50", OBSERVER_2)[1]
    assert np.all(np.abs(Lab_file - Lab_ours) < 1)


BABELCOLOR = [SHARED / "cgats" / "CC_Avg30_spectrum_CGATS.txt",
              CORPUS / "babelcolor_cc_avg30_spectral_nm_.txt"]


@needs_shared
@pytest.mark.parametrize("path", BABELCOLOR, ids=["shared-cgats", "corpus"])
def test_babelcolor_average_file_that_colour_cannot_read(path):
    """colour-science 0.4.7's reader stops at the unquoted name "dark skin"; we read all 24."""
    spectra = read_spectra(path)
    assert spectra.names[:3] == ("dark skin", "orange", "Blue")  # file order: chart columns
    assert spectra.metadata["fields"]["Munsell"][0] == "3YR 3.7/3.2"
    assert spectra.lines[0] == 24
    reference = list(colour.SDS_COLOURCHECKERS["BabelColor Average"].values())
    ids = [int(i) for i in spectra.metadata["fields"]["SAMPLE_ID"]]
    assert sorted(ids) == list(range(1, 25))
    for values, patch in zip(spectra.values, ids, strict=True):
        sd = reference[patch - 1]
        assert_array_equal(sd.wavelengths, spectra.wavelengths)
        assert_allclose(values, sd.values, rtol=0, atol=0.0005 + 1e-12)  # measured max 0.0005


@needs_shared
def test_barbieri_spectral_nnn_and_empty_field_agree_with_its_own_XYZ():
    spectra = read_spectra(CORPUS / "barbieri_spectropad_truncated.txt")
    assert len(spectra) == 10 and spectra.names[0] == "1"
    assert_array_equal(spectra.wavelengths, np.arange(380, 781, 10))
    assert any("empty field name" in note for note in spectra.notes)
    # File: D50, 10°; measured max |ΔXYZ| 1.9e-4 (Y = 1 scale), ΔE2000 0.025.
    XYZ_file = _file_columns(spectra, ("XYZ_X", "XYZ_Y", "XYZ_Z")) / 100
    XYZ_ours = np.array([_XYZ_Lab(v, spectra.wavelengths, "D50", OBSERVER_10)[0]
                         for v in spectra.values])
    assert_allclose(XYZ_ours, XYZ_file, atol=5e-4)


@needs_shared
def test_dcamprof_cti3_percent_agrees_with_its_own_XYZ():
    spectra = read_spectra(CORPUS / "dcamprof_cc24_ref_cti3.cie")
    assert spectra.names[:2] == ("A01", "A02") and len(spectra) == 24
    assert_array_equal(spectra.wavelengths, np.arange(380, 731, 5))
    assert any("percent" in note for note in spectra.notes)
    assert spectra.values[0, 0] == pytest.approx(0.05475)  # "5.47500"
    # The XYZ columns fit D50 / 10° (measured max |ΔXYZ| 3.2e-4; 2° gives 0.028).
    XYZ_file = _file_columns(spectra, ("XYZ_X", "XYZ_Y", "XYZ_Z")) / 100
    XYZ_ours = np.array([_XYZ_Lab(v, spectra.wavelengths, "D50", OBSERVER_10)[0]
                         for v in spectra.values])
    assert_allclose(XYZ_ours, XYZ_file, atol=1e-3)


def _one_set(path: Path) -> list[float]:
    """The numbers of a one-set .sp file's data line, split by hand."""
    lines = path.read_text().splitlines()
    return [float(v) for v in lines[lines.index("BEGIN_DATA") + 1].split()]


@needs_shared
def test_argyll_office_sp_keywords_disagree_with_field_names():
    path = CORPUS / "argyll_Office.sp"
    light = read_illuminant_spectrum(path)
    assert_array_equal(light.wavelengths, np.arange(355, 751, 5))
    assert light.values[0].tolist() == _one_set(path)  # as written: no scaling
    assert light.values[0, :4].tolist() == [0.0, 3.0, 5.0, 6.0]
    assert any("disagree" in note for note in light.notes)
    assert light.names == ("argyll_Office",) and light.lines == (102,)


@needs_shared
def test_argyll_spotread_sp_rounded_field_names_use_the_keyword_grid():
    path = CORPUS / "argyll_spotread_Gepe-G-2001-LED.sp"
    light = read_illuminant_spectrum(path)
    assert_allclose(light.wavelengths, np.linspace(380, 730, 106), rtol=0, atol=1e-12)
    assert light.values[0].tolist() == _one_set(path)
    assert light.values.max() == 52.3846


@needs_shared
def test_oceanoptics_scope_dark_noise_and_far_samples_are_accepted():
    # Issue 14: -0.0093 dark noise (1.8 % of the 0.527 peak) within 360-830 nm is set to 0 with
    # one warning; the -0.077 at 201.6 nm (line 77) lies outside the range and is dropped.
    with pytest.warns(SharpRGBWarning, match=r"61 negative values .* set to 0"):
        light = read_illuminant_spectrum(CORPUS / "oceanoptics_spectrasuite_pos1-20x.scope")
    assert light.wavelengths[0] < 360 <= light.wavelengths[1]
    assert light.wavelengths[-2] <= 830 < light.wavelengths[-1]
    assert light.values.min() == 0 and light.values.max() == pytest.approx(0.52702)
    assert any("samples outside 360-830 nm ignored" in note for note in light.notes)


# --- synthetic fixtures (closed forms in tests/data/PROVENANCE.md) -----------------------------

def test_synthetic_argyll_led_sp():
    light = read_illuminant_spectrum(DATA / "synthetic_argyll_led.sp")
    wl = 380 + 350 * np.arange(106) / 105
    expected = [float(f"{v:.6f}") for v in 100 * np.exp(-0.5 * ((wl - 450) / 10) ** 2)
                + 60 * np.exp(-0.5 * ((wl - 560) / 50) ** 2) + 0.5]
    assert_allclose(light.wavelengths, wl, rtol=0, atol=1e-12)
    assert light.values[0].tolist() == expected
    assert light.names == ("synthetic_argyll_led",)
    assert light.metadata["keywords"]["SPECTRAL_NORM"] == "1.000000"


def test_synthetic_cti3_percent_reads_the_first_table():
    spectra = read_spectra(DATA / "synthetic_cti3_percent.ti3")
    wl = np.arange(380, 731, 10)
    assert_array_equal(spectra.wavelengths, wl)
    assert spectra.names == ("1", "2", "3") and spectra.lines == (20, 21, 22)
    assert spectra.metadata["fields"]["SAMPLE_LOC"] == ("A1", "A2", "A3")
    for values, c in zip(spectra.values, (500, 550, 600), strict=True):
        percent = [float(f"{v:.4f}") for v in 100 * (0.1 + 0.8 / (1 + np.exp(-(wl - c) / 20)))]
        assert_allclose(values, np.array(percent) / 100, rtol=1e-15)
    assert any("first table only" in note for note in spectra.notes)
    assert any("percent" in note for note in spectra.notes)


def test_synthetic_semicolon_csv_with_decimal_commas_and_quoted_names():
    spectra = read_spectra(DATA / "synthetic_semicolon_decimal_comma.csv")
    wl = np.arange(380, 731, 10)
    assert spectra.names == ("Rot; matt", "Blau glänzend")
    red = [float(f"{v:.5f}") for v in 0.05 + 0.85 / (1 + np.exp(-(wl - 600) / 15))]
    blue = [float(f"{v:.5f}") for v in 0.05 + 0.6 * np.exp(-0.5 * ((wl - 460) / 40) ** 2)]
    assert spectra.values.tolist() == [red, blue]
    assert "semicolon" in spectra.notes[0]
    assert any("decimal comma" in note for note in spectra.notes)


def _babelcolor_dialect(tmp_path: Path) -> tuple[Path, list[str], np.ndarray]:
    """colour's BabelColor Average written as the colorSpec file lays it out: CRLF, tabs only,
    unquoted names with spaces and parentheses, rows in chart-column order."""
    sds = colour.SDS_COLOURCHECKERS["BabelColor Average"]
    names, values = list(sds), np.array([sd.values for sd in sds.values()])
    wl = next(iter(sds.values())).wavelengths.astype(int)
    order = [r + 6 * c for r in range(6) for c in range(4)]  # 1, 7, 13, 19, 2, ...
    head = ["CGATS.17", "#   a comment right after the identifier",
            'ORIGINATOR\t"sharprgb test"', 'WEIGHTING_FUNCTION\t"ILLUMINANT, Unknown"',
            'WEIGHTING_FUNCTION\t"OBSERVER, Unknown degree"', 'KEYWORD\t"SAMPLE_ID"',
            f"NUMBER_OF_FIELDS\t{2 + wl.size}", "BEGIN_DATA_FORMAT",
            "\t".join(["SAMPLE_ID", "SAMPLE_NAME", *(f"SPECTRAL_NM_{w}" for w in wl)]),
            "END_DATA_FORMAT", f"NUMBER_OF_SETS\t{len(names)}", "BEGIN_DATA"]
    rows = ["\t".join([str(k + 1), names[k], *map(repr, values[k].tolist())]) for k in order]
    path = _write(tmp_path, "babel.txt", "\n".join([*head, *rows, "END_DATA", ""]), "\r\n")
    return path, [names[k] for k in order], values[order]


def test_babelcolor_dialect_from_colour_dataset(tmp_path):
    path, names, values = _babelcolor_dialect(tmp_path)
    spectra = read_spectra(path)
    assert spectra.names == tuple(names) and "white 9.5 (.05 D)" in names
    assert_array_equal(spectra.values, values)
    assert spectra.lines == tuple(range(13, 37))
    assert spectra.metadata["keywords"]["WEIGHTING_FUNCTION"] == (
        "ILLUMINANT, Unknown; OBSERVER, Unknown degree")


SPELLINGS = ["SPECTRAL_NM{}", "SPECTRAL_NM_{}", "SPECTRAL_{}", "nm{}", "SPEC_{}", "NM_{}"]


@pytest.mark.parametrize("spelling", SPELLINGS)
@pytest.mark.parametrize("separator", ["\t", " "])
def test_cgats_spectral_field_spellings_and_quoted_names(tmp_path, spelling, separator):
    wl = [400, 500, 600, 700]
    fields = separator.join(["SAMPLE_ID", "SAMPLE_NAME", *(spelling.format(w) for w in wl)])
    text = "\n".join([
        "CGATS.17", "NUMBER_OF_FIELDS 6", "BEGIN_DATA_FORMAT", fields, "END_DATA_FORMAT",
        "NUMBER_OF_SETS 2", "BEGIN_DATA",
        separator.join(["1", '"light grey"', "0.5", "0.51", "0.52", "0.53"]),
        separator.join(["2", '"dark  blue"', "0.2", "0.1", "0.05", "0.04"]), "END_DATA"])
    spectra = read_spectra(_write(tmp_path, "s.txt", text))
    assert spectra.names == ("light grey", "dark  blue")
    assert_array_equal(spectra.wavelengths, wl)
    assert spectra.values.tolist() == [[0.5, 0.51, 0.52, 0.53], [0.2, 0.1, 0.05, 0.04]]
    assert spectra.lines == (8, 9)


def test_cgats_unquoted_names_with_spaces_in_a_space_separated_file(tmp_path):
    text = CGATS_OK.replace('"grey card"', "grey card (matt)")
    spectra = read_spectra(_write(tmp_path, "unquoted.txt", text))
    assert spectra.names == ("grey card (matt)", "white")
    assert spectra.values[0].tolist() == [0.18] * 4
    # A stray extra number is not swallowed into the name:
    with pytest.raises(InputError, match="set has 6 fields.*quote names"):
        read_spectra(_write(tmp_path, "extra.txt", text.replace("white 0.9", "white 0.9 0.9")))


def test_cgats_spectral_pct_pairs_are_percent(tmp_path):
    pairs = " ".join(["SPECTRAL_NM SPECTRAL_PCT"] * 3)
    text = "\n".join(["CGATS.17", "BEGIN_DATA_FORMAT", f"SAMPLE_ID {pairs}", "END_DATA_FORMAT",
                      "BEGIN_DATA", "A 400 1 550 1 700 1", "END_DATA"])
    spectra = read_spectra(_write(tmp_path, "p.txt", text))
    assert spectra.values.tolist() == [[0.01, 0.01, 0.01]]
    assert any("declared percent" in note for note in spectra.notes)


def test_cgats_repeated_names_are_made_unique_with_the_id(tmp_path):
    text = "\n".join(["CGATS.17", "BEGIN_DATA_FORMAT", "SAMPLE_ID\tSAMPLE_NAME\tnm400\tnm700",
                      "END_DATA_FORMAT", "BEGIN_DATA", "1\twhite\t0.9\t0.9", "2\twhite\t0.8\t0.8",
                      "END_DATA"])
    spectra = read_spectra(_write(tmp_path, "w.txt", text))
    assert spectra.names == ("1 white", "2 white")


def test_csv_layouts(tmp_path):
    column = ('# a comment\nWavelength (nm),"blue sky",grass\n'
              "400,0.3,0.05\n550,0.2,0.4\n700,0.1,0.1\n")
    by_row = ("name\t380nm\t550nm\t730nm\tL*\n\"blue sky\"\t0.3\t0.2\t0.1\t50\n"
              "grass\t0.05\t0.4\t0.1\t60\n")
    headerless = "400 10.5\n550 80\n700 99.5\n"
    spectra = read_spectra(_write(tmp_path, "column.csv", column))
    assert spectra.names == ("blue sky", "grass") and spectra.lines == (2, 2)
    assert spectra.values.tolist() == [[0.3, 0.2, 0.1], [0.05, 0.4, 0.1]]
    spectra = read_spectra(_write(tmp_path, "row.tsv", by_row, "\r\n"))
    assert spectra.names == ("blue sky", "grass") and spectra.lines == (2, 3)
    assert spectra.wavelengths.tolist() == [380, 550, 730]
    assert any("L*" in note for note in spectra.notes)  # ignored, and said so
    spectra = read_spectra(_write(tmp_path, "paint.txt", headerless))
    assert spectra.names == ("paint",)
    assert_allclose(spectra.values, [[0.105, 0.8, 0.995]], rtol=1e-15)


def test_percent_threshold_is_1_5(tmp_path):
    exact = read_spectra(_write(tmp_path, "a.csv", "nm,x\n400,1.5\n700,0.2\n"))
    assert exact.values.tolist() == [[1.5, 0.2]]
    over = read_spectra(_write(tmp_path, "b.csv", "nm,x\n400,1.5001\n700,0.2\n"))
    assert_allclose(over.values, [[0.015001, 0.002]], rtol=1e-15)
    assert "percent" in over.notes[-1]


def test_latin1_file_is_decoded_and_said_so(tmp_path):
    path = tmp_path / "latin.csv"
    path.write_bytes("nm;Türkis\n400;0,5\n700;0,6\n".encode("latin-1"))
    spectra = read_spectra(path)
    assert spectra.names == ("Türkis",) and any("Latin-1" in note for note in spectra.notes)


def test_results_pass_the_reflectance_checks():
    for path in sorted(DATA.glob("*")):
        if path.suffix in (".txt", ".csv", ".ti3"):
            check_reflectances(read_spectra(path))


# --- errors ------------------------------------------------------------------------------------

CGATS_OK = """CGATS.17
NUMBER_OF_FIELDS 5
BEGIN_DATA_FORMAT
SAMPLE_NAME nm400 nm500 nm600 nm700
END_DATA_FORMAT
NUMBER_OF_SETS 2
BEGIN_DATA
"grey card" 0.18 0.18 0.18 0.18
white 0.9 0.9 0.9 0.9
END_DATA
"""
CSV_OK = "wavelength,grey,white\n400,0.18,0.9\n500,0.18,0.9\n600,0.18,0.9\n700,0.18,0.9\n"

# (name, text, line, field, words in the message)
BAD_INPUT = [
    ("truncated.txt", CGATS_OK.split("END_DATA\n")[0], 9, "END_DATA", "truncated"),
    ("fewer_sets.txt", CGATS_OK.replace("white 0.9 0.9 0.9 0.9\n", ""), 6, "NUMBER_OF_SETS",
     "truncated: NUMBER_OF_SETS is 2 but only 1 sets"),
    ("more_sets.txt", CGATS_OK.replace("SETS 2", "SETS 1"), 6, "NUMBER_OF_SETS", "is 1 but 2"),
    ("fields.txt", CGATS_OK.replace("FIELDS 5", "FIELDS 6"), 2, "NUMBER_OF_FIELDS",
     "lists 5 fields"),
    ("short_row.txt", CGATS_OK.replace("white 0.9 0.9 0.9 0.9", "white 0.9 0.9 0.9"), 9,
     "nm700", "set has 4 fields"),
    ("long_row.txt", CGATS_OK.replace("white 0.9 0.9", "white 0.9 0.9 0.9"), 9,
     "NUMBER_OF_FIELDS", "set has 6 fields"),
    ("word.txt", CGATS_OK.replace("white 0.9 0.9", "white 0.9 O.9"), 9, "nm500",
     "not a number: 'O.9'"),
    ("nan.txt", CGATS_OK.replace("white 0.9 0.9", "white 0.9 NaN"), 9, "nm500",
     'sample "white" at 500 nm is not a number'),
    ("unsorted.txt", CGATS_OK.replace("nm500 nm600", "nm600 nm500"), 4, "nm500",
     "not sorted: 500 nm follows 600 nm"),
    ("duplicate_field.txt", CGATS_OK.replace("nm500 nm600", "nm500 nm500"), 4, "nm500",
     "duplicate wavelength 500 nm"),
    ("no_format_end.txt", CGATS_OK.replace("END_DATA_FORMAT\n", ""), 3, "END_DATA_FORMAT",
     "no END_DATA_FORMAT"),
    ("no_spectra.txt", CGATS_OK.replace("nm", "XX"), 3, "BEGIN_DATA_FORMAT", "no spectral fields"),
    ("bad_count.txt", CGATS_OK.replace("SETS 2", "SETS two"), 6, "NUMBER_OF_SETS",
     "whole number"),
    ("negative.txt", CGATS_OK.replace("white 0.9", "white -0.01"), 9, "nm400",
     'sample "white" at 400 nm is -0.01: a reflectance must lie in [0, 1.5]'),
    ("too_big.txt", CGATS_OK.replace("0.9 0.9 0.9 0.9", "90 90 90 160").replace("0.18", "18"),
     9, "nm700", "is 1.6 (after dividing the percent values by 100)"),
    ("narrow.txt", CGATS_OK.replace("nm400", "nm450"), 4, "nm450", "do not cover 400-700 nm"),
    ("same_name.txt", CGATS_OK.replace('"grey card"', "white"), 9, "white",
     'duplicate sample name "white"'),
    ("unsorted.csv", CSV_OK.replace("500,", "X").replace("600,", "500,").replace("X", "600,"), 4,
     "wavelength", "not sorted: 500 nm follows 600 nm"),
    ("duplicate.csv", CSV_OK.replace("600,", "500,"), 4, "wavelength",
     "duplicate wavelength 500 nm"),
    ("nan.csv", CSV_OK.replace("600,0.18", "600,nan"), 4, "grey",
     'sample "grey" at 600 nm is not a number'),
    ("negative.csv", CSV_OK.replace("500,0.18", "500,-0.2"), 3, "grey", "is -0.2"),
    ("over.csv", CSV_OK.replace("0.18", "18").replace("0.9", "90").replace("90", "160", 1), 2,
     "white", "is 1.6 (after dividing the percent values by 100)"),
    ("narrow.csv", CSV_OK.replace("700,", "690,"), 2, "wavelength", "400-690 nm do not cover"),
    ("ragged.csv", CSV_OK.replace("500,0.18,0.9", "500,0.18"), 3, "white", "row has 2 cells"),
    ("word.csv", CSV_OK.replace("500,0.18", "500,0.1.8"), 3, "grey", "not a number: '0.1.8'"),
    ("empty_cell.csv", CSV_OK.replace("500,0.18", "500,"), 3, "grey", "empty value"),
    ("header_only.csv", "wavelength,grey\n", 1, None, "no data rows"),
]


@pytest.mark.parametrize(("name", "text", "line", "field", "words"), BAD_INPUT,
                         ids=[case[0] for case in BAD_INPUT])
def test_bad_input_names_file_line_and_field(tmp_path, name, text, line, field, words):
    path = _write(tmp_path, name, text)
    with pytest.raises(InputError) as error:
        read_spectra(path)
    assert (error.value.path, error.value.line, error.value.field) == (str(path), line, field)
    assert words in error.value.message
    where = f"{path}:{line}: " + (f'field "{field}": ' if field else "")
    assert str(error.value).startswith(where)


def test_missing_empty_and_binary_files(tmp_path):
    with pytest.raises(InputError, match="cannot read the file"):
        read_spectra(tmp_path / "nowhere.csv")
    with pytest.raises(InputError, match="cannot read the file"):
        read_spectra(tmp_path)
    with pytest.raises(InputError, match="empty"):
        read_spectra(_write(tmp_path, "empty.csv", " \n\n"))
    binary = tmp_path / "image.png"
    binary.write_bytes(bytes(range(256)) * 4)
    with pytest.raises(InputError):
        read_spectra(binary)


def test_illuminant_csv_and_its_errors(tmp_path):
    lamp = read_illuminant_spectrum(_write(tmp_path, "lamp.csv", "nm,power\n380,5\n780,250\n"))
    assert lamp.values.tolist() == [[5.0, 250.0]] and lamp.names == ("power",)
    cases = [
        ("two.csv", "nm,a,b\n380,1,2\n780,1,2\n", 1, None, "expected one spectrum, found 2"),
        ("zero.csv", "nm,p\n380,0\n780,0\n", 1, "p", "no power in 360-830 nm"),
        ("negative.csv", "nm,p\n380,1\n550,-0.2\n780,1\n", 3, "p",
         'spectrum "p" at 550 nm is -0.2, more negative than dark noise'),
        ("inf.csv", "nm,p\n380,1\n550,inf\n780,1\n", 3, "p", "is not a number"),
        ("narrow.csv", "nm,p\n420,1\n780,1\n", 2, "nm", "do not cover"),
    ]
    for name, text, line, field, words in cases:
        with pytest.raises(InputError) as error:
            read_illuminant_spectrum(_write(tmp_path, name, text))
        assert (error.value.line, error.value.field) == (line, field), name
        assert words in error.value.message, name
    assert not math.isnan(lamp.values.sum())
