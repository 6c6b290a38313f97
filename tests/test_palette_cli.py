"""``sharprgb palette`` on the command line: the files it writes and the mistakes it refuses."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import numpy as np
import pytest

from sharprgb.cli import main
from sharprgb.datasets import load_materials
from sharprgb.prefilter import prefilter_reflectances


def _rows(path: Path) -> list[dict]:
    with open(path, newline="", encoding="utf-8") as handle:
        return list(csv.DictReader(handle))


def test_issue_command_writes_one_row_per_material(tmp_path, capsys):
    out = tmp_path / "p.csv"
    argv = [
        "palette",
        "--materials",
        "colorchecker",
        "--illuminant",
        "A",
        "--space",
        "sharp",
        "--format",
        "csv",
        "--output",
        str(out),
    ]
    assert main(argv) == 0
    assert out.read_text().startswith("name,r,g,b,")
    rows = _rows(out)
    cc = load_materials("colorchecker")
    assert [r["name"] for r in rows] == list(cc.names)
    expected = prefilter_reflectances(cc.values, cc.wavelengths, "A", "sharp")
    got = np.array([[float(r[c]) for c in "rgb"] for r in rows])
    assert np.array_equal(got, expected)
    assert "naive vs prefiltered" in capsys.readouterr().out


def test_json_to_stdout_has_provenance(capsys):
    assert (
        main(
            [
                "palette",
                "-m",
                "mgf",
                "-i",
                "FL11",
                "-s",
                "acescg",
                "-f",
                "json",
                "-q",
                "--observer",
                "1964",
                "--cat",
                "bradford",
                "--display-white",
                "D50",
            ]
        )
        == 0
    )
    document = json.loads(capsys.readouterr().out)
    provenance = document["provenance"]
    assert provenance["illuminant"]["name"] == "FL11"
    assert provenance["observer"] == "CIE 1964 10 Degree Standard Observer"
    assert provenance["cat"] == "bradford" and provenance["display_white"]["name"] == "D50"
    assert provenance["space"]["key"] == "acescg"
    assert provenance["inputs"][0]["argument"] == "mgf"
    assert len(document["materials"]) == 5


def test_csv_to_stdout_when_no_output(capsys):
    assert main(["palette", "-i", "D65", "-q"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("name,r,g,b,") and len(out.splitlines()) == 25


def test_demo_batch_writes_every_format(tmp_path, capsys):
    out = tmp_path / "palettes"
    argv = [
        "palette",
        "--materials",
        "colorchecker",
        "--materials",
        "gold",
        "--illuminant",
        "A",
        "--illuminant",
        "FL2",
        "--illuminant",
        "D65",
        "--format",
        "all",
        "--out-dir",
        str(out),
    ]
    assert main(argv) == 0
    names = sorted(p.name for p in out.iterdir())
    assert len(names) == 3 * 12 + 1 and "metamerism.csv" in names
    for light in ("A", "FL2", "D65"):
        for ending in (
            ".csv",
            ".json",
            ".mtlx",
            ".usda",
            ".cxf",
            ".ase",
            ".gpl",
            ".kpl",
            ".css",
            ".exr",
            ".png",
            "_compare.png",
        ):
            assert (out / f"{light}_sharp{ending}").stat().st_size > 0
    assert not [n for n in names if n.startswith(".")]  # no temporary files left
    summary = _rows(out / "metamerism.csv")
    assert [r["illuminant"] for r in summary] == ["A", "FL2", "D65"]
    assert float(summary[1]["max_delta_e2000"]) > float(summary[2]["max_delta_e2000"])
    printed = capsys.readouterr().out
    assert "FL2" in printed and "wrote 37 files" in printed


def test_secondary_light_rows(tmp_path):
    out = tmp_path / "p.csv"
    assert main(["palette", "-i", "A", "--secondary", "FL2", "-o", str(out), "-q"]) == 0
    lights = [r for r in _rows(out) if r["kind"] == "light"]
    assert [r["name"] for r in lights] == ["light: A", "light: FL2"]
    assert [float(lights[0][c]) for c in "rgb"] == pytest.approx([1, 1, 1], abs=1e-12)
    assert float(lights[1]["b"]) > 1.5  # FL2 is far bluer than A


def _refused(argv, capsys, folder: Path, *words: str) -> str:
    before = sorted(folder.rglob("*"))
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("sharprgb: error: ") and err.count("\n") == 1
    assert "Traceback" not in err
    for word in words:
        assert word in err, err
    assert sorted(folder.rglob("*")) == before  # nothing written, not even a temp file
    return err


def test_bad_inputs_give_one_line_exit_2_and_no_file(tmp_path, capsys):
    out = tmp_path / "out"
    out.mkdir()
    target = ["--out-dir", str(out)]
    folder_as_file = tmp_path / "folder.csv"
    folder_as_file.mkdir()
    _refused(
        ["palette", "-m", str(folder_as_file), "-i", "A", *target], capsys, tmp_path, "not a file"
    )
    garbage = tmp_path / "garbage.csv"
    garbage.write_bytes(b"\x00\x01\x02 nothing, here\n\xff\xfe")
    _refused(["palette", "-m", str(garbage), "-i", "A", *target], capsys, tmp_path, "garbage.csv")
    _refused(
        ["palette", "-m", str(tmp_path / "missing.cgats"), "-i", "A", *target],
        capsys,
        tmp_path,
        "missing.cgats",
        "not found",
    )
    _refused(
        ["palette", "-m", "colorchecker", "-m", "colorchecker", "-i", "A", *target],
        capsys,
        tmp_path,
        '"dark skin"',
        "colorchecker",
    )
    no_k = tmp_path / "no_k.csv"
    no_k.write_text("wavelength_nm,n\n400,1\n500,1\n600,1\n700,1\n")
    _refused(
        ["palette", "-m", f"metal:{no_k}", "-i", "A", *target], capsys, tmp_path, "no k column"
    )
    _refused(
        ["palette", "-m", "metal:unobtainium", "-i", "A", *target],
        capsys,
        tmp_path,
        "unknown metal",
    )
    _refused(["palette", "-i", "FL22", *target], capsys, tmp_path, "FL22", "FL2")
    _refused(["palette", "-i", "A", "--secondary", "nope", *target], capsys, tmp_path, "nope")
    _refused(["palette", "-i", "A", "-s", "prophoto", *target], capsys, tmp_path, "prophoto")
    _refused(["palette", "-i", "A", "-f", "pdf", *target], capsys, tmp_path, "pdf")
    _refused(
        ["palette", "-i", "A", "-i", "FL2", "-o", str(out / "p.csv")], capsys, tmp_path, "--out-dir"
    )
    _refused(["palette", "-i", "A", "-f", "mtlx"], capsys, tmp_path, "--output")


def test_unwritable_output_folder(tmp_path, capsys):
    blocker = tmp_path / "a_file"
    blocker.write_text("not a folder")
    _refused(
        ["palette", "-i", "A", "--out-dir", str(blocker / "palettes")],
        capsys,
        tmp_path,
        "cannot create output folder",
    )
    _refused(
        ["palette", "-i", "A", "-o", str(blocker / "p.csv")],
        capsys,
        tmp_path,
        "cannot create output folder",
    )


@pytest.mark.parametrize(
    "fmt, module, function",
    [
        ("csv", "sharprgb.palette.tabular", "_cell"),
        ("usda", "sharprgb.palette.usd", "_vec3"),
        ("png", "sharprgb.palette.charts", "_fit"),
    ],
)
def test_a_writer_failing_midway_leaves_nothing(tmp_path, monkeypatch, fmt, module, function):
    import importlib

    target = importlib.import_module(module)
    calls = {"n": 0}
    original = getattr(target, function)

    def fail_later(*args, **kwargs):
        calls["n"] += 1
        if calls["n"] > 3:
            raise OSError("disk full")
        return original(*args, **kwargs)

    monkeypatch.setattr(target, function, fail_later)
    with pytest.raises(OSError, match="disk full"):
        main(["palette", "-i", "A", "-f", fmt, "-q", "-o", str(tmp_path / f"p.{fmt}")])
    assert list(tmp_path.iterdir()) == []


def test_help_reads_well(capsys):
    with pytest.raises(SystemExit):
        main(["palette", "--help"])
    text = capsys.readouterr().out
    for word in (
        "--materials",
        "--illuminants",
        "--secondary",
        "--out-dir",
        "mtlx",
        "compare",
        "Sharp",
    ):
        assert word in text
    assert io.StringIO(text).readline().startswith("usage: sharprgb palette")
