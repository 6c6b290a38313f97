"""The committed configs on every OCIO release on PyPI, each in its own venv.

Each venv lives at ``.venv-ocio/<version>/`` (ignored by git) and is created here when
missing: ``python -m venv`` with this interpreter, then ``pip install opencolorio==<version>``
and this venv's numpy (``tests/ocio_versions/round_trips.py`` computes with it).
A failed install fails the test.  ``tests/ocio_versions/check_config.py`` then runs inside
it: load, ``validate()``, a processor for every color space / view / look / named transform,
and ``ociocheck`` where the wheel ships it (2.3 on; the 2.2 wheels have no command-line tools).
"""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy
import pytest

from venvs import VenvError, ensure_venv

REPO = Path(__file__).resolve().parents[1]
VENVS = REPO / ".venv-ocio"
CHECKER = Path(__file__).with_name("ocio_versions") / "check_config.py"
CONFIGS = [REPO / "ocio" / name for name in ("config.ocio", "config-v2.0.ocio", "config.ocioz",
                                            "config-v2.4.ocio", "config-v2.5.ocio",
                                            "blender/config.ocio", "blender/config.ocioz",
                                            "blender/config-v2.4.ocio")]
#: The profile each of :data:`CONFIGS` declares.
PROFILES = ["2.1", "2.0", "2.1", "2.4", "2.5", "2.1", "2.1", "2.4"]

#: What a venv prints when it imports both numpy and PyOpenColorIO.
PROBE = "import numpy, PyOpenColorIO; print(PyOpenColorIO.__version__)"

#: Every OpenColorIO release on PyPI with Python wheels, newest patch of each minor.
VERSIONS = ("2.2.1", "2.3.2", "2.4.2", "2.5.1", "2.6.0")


def venv_python(version: str) -> Path:
    """The interpreter of the venv holding ``opencolorio==version`` and numpy, made if missing."""
    try:
        return ensure_venv(VENVS / version, [f"opencolorio=={version}",
                                             f"numpy=={numpy.__version__}"], PROBE, version)
    except VenvError as error:
        pytest.fail(str(error))


def run_checker(python: Path, paths: list[Path]) -> tuple[int, dict]:
    run = subprocess.run([str(python), str(CHECKER), *map(str, paths)],
                         capture_output=True, text=True, timeout=300)
    try:
        return run.returncode, json.loads(run.stdout)
    except json.JSONDecodeError:
        pytest.fail(f"checker printed no JSON (rc={run.returncode}): {run.stderr[-800:]}")


@pytest.mark.parametrize("version", VERSIONS)
def test_configs_pass_validate_and_ociocheck(version: str) -> None:
    """Every config the library can read validates; a newer profile is refused by OCIO itself."""
    returncode, report = run_checker(venv_python(version), CONFIGS)
    assert report["opencolorio"] == version
    library = tuple(int(part) for part in version.split(".")[:2])
    readable = [tuple(int(part) for part in p.split(".")) <= library for p in PROFILES]
    results = report["results"]
    problems = {r["config"]: r["problems"] for r, ok in zip(results, readable, strict=True)
                if ok and r["problems"]}
    assert not problems, problems
    for result, ok, profile in zip(results, readable, PROFILES, strict=True):
        if not ok:  # OCIO's own message names the versions; the docs say which file to use
            assert any("not able to load that config version" in p and profile in p
                       for p in result["problems"]), result
    assert returncode == (0 if all(readable) else 1)
    expected = "absent" if version.startswith("2.2.") else "passed"
    assert [r["ociocheck"] for r, ok in zip(results, readable, strict=True) if ok] == (
        [expected] * sum(readable))
    assert [r["profile"] for r, ok in zip(results, readable, strict=True) if ok] == (
        [p for p, ok in zip(PROFILES, readable, strict=True) if ok])


def test_checker_reports_a_config_the_library_cannot_load(tmp_path: Path) -> None:
    """The same config declared profile 2.3 must fail on OCIO 2.2 (so the check can fail)."""
    text = (REPO / "ocio" / "config.ocio").read_text()
    newer = tmp_path / "config-2.3.ocio"
    newer.write_text(text.replace("ocio_profile_version: 2.1", "ocio_profile_version: 2.3", 1))
    returncode, report = run_checker(venv_python("2.2.1"), [newer])
    assert returncode == 1
    assert any("2.3" in p or "version" in p.lower() for p in report["results"][0]["problems"])
