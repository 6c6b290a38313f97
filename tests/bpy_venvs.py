"""Headless Blender for the tests: the PyPI ``bpy`` wheels, each in its own venv.

Each venv lives at ``.venv-bpy/<version>/`` (ignored by git, about 0.5-1 GB).  ``make test``
makes the missing ones first (``python tests/bpy_venvs.py``, which checks before it installs);
a test that finds one missing makes it the same way, so ``pytest`` alone works too.

Blender reads ``$OCIO`` once, at start-up, so every Blender run is a fresh interpreter:
:func:`run_blender` starts ``<venv>/bin/python script.py args...`` with the config given
and returns what the script printed as its last line of JSON.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

from venvs import VenvError, ensure_venv, installed_version

REPO = Path(__file__).resolve().parents[1]
VENVS = REPO / ".venv-bpy"

#: One 4.x LTS (OCIO 2.3.2) and the newest 5.0 (OCIO 2.4.2), both on Python 3.11.
VERSIONS = ("4.2.23", "5.0.1")


#: What a venv prints when it holds the bpy wheel.
PROBE = "import importlib.metadata as m; print(m.version('bpy'))"


class BlenderError(RuntimeError):
    """A Blender venv could not be made, or a script in it failed."""


def bpy_python(version: str) -> Path:
    """The interpreter of the venv holding ``bpy==version``, made if missing."""
    if installed_version(VENVS / version / "bin" / "python", PROBE) == version:
        return VENVS / version / "bin" / "python"
    if sys.version_info[:2] != (3, 11):
        raise BlenderError(f"the bpy {version} wheels need Python 3.11, not {sys.version}")
    try:
        return ensure_venv(VENVS / version, [f"bpy=={version}"], PROBE, version, timeout=1800)
    except VenvError as error:
        raise BlenderError(str(error)) from None


def blender_datafiles(version: str) -> Path:
    """Blender's ``datafiles`` folder inside the wheel (its own OCIO config is under it)."""
    python = bpy_python(version)
    major_minor = ".".join(version.split(".")[:2])
    site = next((python.parent.parent / "lib").glob("python3.*/site-packages"))
    return site / "bpy" / major_minor / "datafiles"


def blender_config(version: str) -> Path:
    """Blender's own (GPL) ``config.ocio`` in the wheel: a numerical reference, never copied."""
    return blender_datafiles(version) / "colormanagement" / "config.ocio"


def _last_json(stdout: str) -> dict | None:
    """The last JSON object printed, even where Blender's log left a line unterminated."""
    for line in reversed(stdout.splitlines()):
        start = line.find("{")
        while start != -1:
            try:
                found = json.loads(line[start:])
            except json.JSONDecodeError:
                start = line.find("{", start + 1)
                continue
            if isinstance(found, dict):
                return found
            break
    return None


def run_blender(version: str, script: Path, *args: str, config: Path | None = None,
                timeout: int = 600, env: dict[str, str] | None = None) -> dict:
    """Run ``script`` in Blender ``version`` with ``$OCIO`` = ``config`` (Blender's own if None).

    The script prints one JSON object as its last line of stdout; that object is returned.
    A non-zero exit or no JSON raises :class:`BlenderError` with the script's stderr tail.
    """
    environment = {key: value for key, value in os.environ.items()
                   if key not in ("OCIO", "BLENDER_OCIO")}
    if config is not None:
        environment["OCIO"] = str(config)
    environment.update(env or {})
    run = subprocess.run([str(bpy_python(version)), str(script), *args], capture_output=True,
                         text=True, timeout=timeout, env=environment)
    result = _last_json(run.stdout)
    if run.returncode != 0 or result is None:
        raise BlenderError(
            f"{script.name} in bpy {version} exited {run.returncode}:\n"
            f"{run.stderr[-3000:]}\n{run.stdout[-1500:]}"
        )
    result["_log"] = run.stdout + run.stderr
    return result


if __name__ == "__main__":
    for needed in VERSIONS:
        print(f"bpy {needed}: {bpy_python(needed)}")
