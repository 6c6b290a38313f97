"""Shared fixtures: the shipped ColorChecker and the illuminant list."""

from __future__ import annotations

import os
import warnings

import pytest

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
warnings.filterwarnings("ignore", module="colour")


@pytest.fixture(scope="session")
def colorchecker():
    from sharprgb.datasets import load_materials

    return load_materials("colorchecker")
