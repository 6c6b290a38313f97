"""Issue 2's bad inputs, end to end through ``sharprgb palette``: one line, exit 2, no file."""

from __future__ import annotations

import subprocess
import sys

import pytest

from sharprgb.cli import main

WAVELENGTHS = list(range(380, 781, 10))


def csv_text(rows: list[tuple[float, float]]) -> str:
    return "wavelength,paint\n" + "".join(f"{w},{v}\n" for w, v in rows)


GOOD_ROWS = [(w, 0.5) for w in WAVELENGTHS]


def cgats_text(sets: int, fields_declared: int = 3, end: bool = True, rows: int = 2) -> str:
    bands = "SAMPLE_NAME " + " ".join(f"SPECTRAL_NM{w}" for w in WAVELENGTHS)
    lines = [
        "CGATS.17",
        f"NUMBER_OF_FIELDS {fields_declared if fields_declared != 3 else len(WAVELENGTHS) + 1}",
        "BEGIN_DATA_FORMAT",
        bands,
        "END_DATA_FORMAT",
        f"NUMBER_OF_SETS {sets}",
        "BEGIN_DATA",
    ]
    lines += [f'"swatch {i}" ' + " ".join("0.4" for _ in WAVELENGTHS) for i in range(rows)]
    if end:
        lines.append("END_DATA")
    return "\n".join(lines) + "\n"


CASES = {
    "truncated.cgats": (cgats_text(sets=3, end=False), ["truncated.cgats", "END_DATA"]),
    "wrong_fields.cgats": (cgats_text(sets=2, fields_declared=7), ["wrong_fields.cgats:2",
                                                                    "NUMBER_OF_FIELDS"]),
    "unsorted.csv": (
        csv_text(GOOD_ROWS[:5] + [GOOD_ROWS[6], GOOD_ROWS[5]] + GOOD_ROWS[7:]),
        ["unsorted.csv", "sorted"],
    ),
    "duplicate.csv": (csv_text(GOOD_ROWS[:6] + GOOD_ROWS[5:]), ["duplicate.csv", "duplicate"]),
    "nan.csv": (csv_text([(w, "nan" if w == 550 else 0.5) for w in WAVELENGTHS]),
                ["nan.csv:19", "paint"]),
    "negative.csv": (csv_text([(w, -0.2 if w == 450 else 0.5) for w in WAVELENGTHS]),
                     ["negative.csv:9", "paint"]),
    "too_high.csv": (csv_text([(w, 1.7 if w == 450 else 0.5) for w in WAVELENGTHS]),
                     ["too_high.csv:9", "paint"]),
    "short_range.csv": (csv_text([(w, 0.5) for w in WAVELENGTHS if w >= 450]),
                        ["short_range.csv", "400"]),
}


@pytest.mark.parametrize("name", sorted(CASES))
def test_bad_file_is_one_clear_line(tmp_path, capsys, name):
    text, expected = CASES[name]
    source = tmp_path / name
    source.write_text(text)
    output = tmp_path / "p.csv"
    status = main(["palette", "--materials", str(source), "--illuminant", "A",
                   "--format", "csv", "--output", str(output)])
    err = capsys.readouterr().err
    assert status == 2
    assert err.count("\n") == 1 and "Traceback" not in err, err
    for fragment in expected:
        assert fragment in err, (fragment, err)
    assert not output.exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == [name]


def test_real_process_exit_code_and_no_traceback(tmp_path):
    source = tmp_path / "truncated.cgats"
    source.write_text(cgats_text(sets=3, end=False))
    output = tmp_path / "p.csv"
    result = subprocess.run(
        [sys.executable, "-m", "sharprgb", "palette", "--materials", str(source),
         "--illuminant", "A", "--output", str(output)],
        capture_output=True, text=True,
    )
    assert result.returncode == 2
    assert "Traceback" not in result.stderr and "truncated.cgats" in result.stderr
    assert not output.exists()


def test_good_file_passes(tmp_path, capsys):
    source = tmp_path / "good.csv"
    source.write_text(csv_text(GOOD_ROWS))
    output = tmp_path / "p.csv"
    assert main(["palette", "--materials", str(source), "--illuminant", "A", "--output",
                 str(output)]) == 0
    assert output.read_text().startswith("name,r,g,b")
