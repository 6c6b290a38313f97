"""One interpreter per pinned package version, each in its own venv, made when missing.

The OCIO release venvs (``tests/test_ocio_versions.py``) and the headless Blender venvs
(``tests/bpy_venvs.py``) are made the same way: ``python -m venv`` with this interpreter,
then ``pip install`` of the pinned requirements, then a probe that the venv imports the
version asked for.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

__all__ = ["VenvError", "installed_version", "ensure_venv"]


class VenvError(RuntimeError):
    """A venv could not be made, or does not import what it was made for."""


def installed_version(python: Path, probe: str) -> str | None:
    """What ``python -c probe`` prints (the installed version), or ``None`` if it fails."""
    if not python.exists():
        return None
    run = subprocess.run([str(python), "-c", probe], capture_output=True, text=True,
                         timeout=120)
    return run.stdout.strip() if run.returncode == 0 else None


def ensure_venv(venv: Path, requirements: list[str], probe: str, version: str,
                timeout: int = 900) -> Path:
    """The interpreter of ``venv``, made and filled with ``requirements`` unless ``probe``
    already prints ``version`` there; raise :class:`VenvError` when that fails."""
    python = venv / "bin" / "python"
    if installed_version(python, probe) == version:
        return python
    if not python.exists():
        made = subprocess.run([sys.executable, "-m", "venv", str(venv)],
                              capture_output=True, text=True, timeout=300)
        if made.returncode != 0:
            raise VenvError(f"cannot create {venv}: {made.stderr.strip()[-500:]}")
    environment = {**os.environ, "PIP_DISABLE_PIP_VERSION_CHECK": "1"}
    pip = subprocess.run([str(python), "-m", "pip", "install", "--quiet", *requirements],
                         capture_output=True, text=True, timeout=timeout, env=environment)
    if pip.returncode != 0:
        raise VenvError(f"pip could not install {' '.join(requirements)}: "
                        f"{pip.stderr.strip()[-800:]}")
    installed = installed_version(python, probe)
    if installed != version:
        raise VenvError(f"{venv} imports {installed}, not {version}")
    return python
