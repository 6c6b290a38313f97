"""The command line: help that reads well, one-line errors with exit code 2."""

from __future__ import annotations

import subprocess
import sys

from sharprgb.cli import main


def test_module_entry_point_shows_help():
    result = subprocess.run(
        [sys.executable, "-m", "sharprgb", "--help"], capture_output=True, text=True, check=True
    )
    assert "Sharp" in result.stdout and "palette" in result.stdout


def test_illuminants_lists_every_shipped_one(capsys):
    assert main(["illuminants"]) == 0
    out = capsys.readouterr().out
    for name in ["A ", "FL2 ", "FL3.15", "HP5", "LED-V2"]:
        assert name in out
    # CCT of illuminant A is 2856 K by definition.
    line = next(line for line in out.splitlines() if line.startswith("A "))
    assert "2856" in line


def test_unknown_illuminant_is_one_line_exit_2(capsys):
    assert main(["illuminants", "FL22"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "FL2" in err and "Traceback" not in err
