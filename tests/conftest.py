"""Shared fixtures: the shipped ColorChecker and the illuminant list."""

from __future__ import annotations

import os
import warnings
from pathlib import Path

import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")

#: Scripts that run inside Blender (they import bpy, which only the bpy venvs have): never
#: imported here, not even for doctests.
collect_ignore_glob = ["blender/*.py"]
warnings.filterwarnings("ignore", module="colour")


@pytest.fixture(scope="session")
def colorchecker():
    from sharprgb.datasets import load_materials

    return load_materials("colorchecker")


#: The paper's scene as shipped.
WARD_SCENE = Path(__file__).parents[1] / "python" / "sharprgb" / "data" / "scenes" / "ward2002.toml"


@pytest.fixture(scope="session")
def coarse_scene(tmp_path_factory):
    """ward2002 with coarser spheres (subdivision 3), to keep render tests fast."""
    from sharprgb.render.scene import load_scene

    path = tmp_path_factory.mktemp("scene") / "coarse.toml"
    path.write_text(WARD_SCENE.read_text().replace("subdivisions = 5", "subdivisions = 3"))
    return load_scene(path)
